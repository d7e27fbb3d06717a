#include "surfgrid/io/export_plot3d.h"

#include "export_bytes.h"
#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"

#include <cstdint>
#include <limits>
#include <ostream>

namespace sg::io {
namespace {

bool multi_block_form(const std::vector<ExportBlock>& blocks, const Plot3dLayout& layout,
                      const std::string& path) {
  switch (layout.blocks) {
  case Plot3dBlocks::multiple:
    return true;
  case Plot3dBlocks::single:
    if (blocks.size() != 1)
      throw_bad_input(path, "",
                      "the single-block Plot3D form holds one block, got " +
                          std::to_string(blocks.size()));
    return false;
  case Plot3dBlocks::automatic:
    break;
  }
  return blocks.size() > 1;
}

// ---- binary ------------------------------------------------------------------------------------

// One Fortran sequential record: [byte count] payload [byte count], or the payload alone.
void write_record(std::ostream& out, const std::vector<char>& payload, const Plot3dLayout& layout,
                  const std::string& path) {
  std::vector<char> marker;
  if (layout.record_markers) {
    // Fortran splits records over 2 GiB into sub-records with signed markers; we do not.
    if (payload.size() > size_t(std::numeric_limits<int32_t>::max()))
      throw Error(ErrorKind::Output, path, "",
                  "a Plot3D record of " + std::to_string(payload.size()) +
                      " bytes is too large for 32-bit record markers");
    detail::append_binary<int32_t>(marker, int32_t(payload.size()), layout.byte_order);
    out.write(marker.data(), std::streamsize(marker.size()));
  }
  out.write(payload.data(), std::streamsize(payload.size()));
  if (layout.record_markers) out.write(marker.data(), std::streamsize(marker.size()));
}

void write_binary(std::ostream& out, const std::vector<ExportBlock>& blocks, bool multi,
                  const Plot3dLayout& layout, const std::string& path) {
  const ByteOrder order = layout.byte_order;
  std::vector<char> record;
  if (multi) {
    detail::append_binary<int32_t>(record, int32_t(blocks.size()), order);
    write_record(out, record, layout, path);
  }
  record.clear();
  for (const ExportBlock& block : blocks) {
    detail::append_binary<int32_t>(record, block.grid->ni, order);
    detail::append_binary<int32_t>(record, block.grid->nj, order);
    detail::append_binary<int32_t>(record, 1, order);
  }
  write_record(out, record, layout, path);
  for (const ExportBlock& block : blocks) {
    const Grid& g = *block.grid;
    record.clear();
    const size_t real_size = layout.precision == Precision::double_precision ? 8 : 4;
    record.reserve(g.node_count() * (3 * real_size + (layout.iblank ? 4 : 0)));
    detail::append_reals(record, g.x, layout.precision, order);
    detail::append_reals(record, g.y, layout.precision, order);
    detail::append_reals(record, g.z, layout.precision, order);
    if (layout.iblank)
      for (size_t n = 0; n < g.node_count(); ++n) detail::append_binary<int32_t>(record, 1, order);
    write_record(out, record, layout, path);
  }
}

// ---- ASCII -------------------------------------------------------------------------------------

constexpr int values_per_line = 6;

template <typename Text> void write_values(std::ostream& out, size_t count, Text text) {
  for (size_t n = 0; n < count; ++n) {
    out << text(n);
    out << ((n + 1) % values_per_line == 0 || n + 1 == count ? '\n' : ' ');
  }
}

void write_ascii(std::ostream& out, const std::vector<ExportBlock>& blocks, bool multi,
                 const Plot3dLayout& layout) {
  if (multi) out << blocks.size() << '\n';
  for (const ExportBlock& block : blocks) out << block.grid->ni << ' ' << block.grid->nj << " 1\n";
  for (const ExportBlock& block : blocks) {
    const Grid& g = *block.grid;
    for (const std::vector<double>* coordinate : {&g.x, &g.y, &g.z})
      write_values(out, g.node_count(),
                   [&](size_t n) { return detail::real_text((*coordinate)[n], layout.precision); });
    if (layout.iblank) write_values(out, g.node_count(), [](size_t) { return "1"; });
  }
}

} // namespace

void write_plot3d(const std::vector<ExportBlock>& blocks, const std::string& path,
                  const Plot3dLayout& layout) {
  validate_export_blocks(blocks, path);
  const bool multi = multi_block_form(blocks, layout, path);
  const bool binary = layout.encoding == Plot3dEncoding::binary;
  AtomicFile file(path, binary);
  if (binary)
    write_binary(file.stream(), blocks, multi, layout, path);
  else
    write_ascii(file.stream(), blocks, multi, layout);
  file.commit();
}

} // namespace sg::io
