#include "surfgrid/io/export_block.h"

#include "surfgrid/io/block_grids.h"

#include "surfgrid/core/error.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <set>

namespace sg::io {

ByteOrder native_byte_order() {
  const uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  return first == 1 ? ByteOrder::little_endian : ByteOrder::big_endian;
}

namespace {

std::string block_place(size_t b, const ExportBlock& block) {
  return "block " + std::to_string(b + 1) +
         (block.name.empty() ? std::string() : " (" + block.name + ")");
}

// A range that is not on its side, or is empty, is refused naming the block and what it is.
void check_range(const Grid& g, const SideRange& r, bool may_run_backwards,
                 const std::string& output, const std::string& place, const std::string& what) {
  const int n = side_nodes(g, r.side), lo = std::min(r.begin, r.end), hi = std::max(r.begin, r.end);
  if (lo < 0 || hi >= n || r.begin == r.end || (!may_run_backwards && r.begin > r.end))
    throw_bad_input(output, place,
                    what + " range " + std::to_string(r.begin) + ".." + std::to_string(r.end) +
                        " is not a range of side " + side_name(r.side) + " (nodes 0.." +
                        std::to_string(n - 1) + ")");
}

void validate_connectivity(const std::vector<ExportBlock>& blocks, const ExportBlock& block,
                           const std::string& output, const std::string& place) {
  for (const ExportInterface& f : block.interfaces) {
    const std::string what = "interface '" + f.name + "'";
    check_range(*block.grid, f.range, false, output, place, what);
    if (f.donor >= blocks.size() || !blocks[f.donor].grid)
      throw_bad_input(output, place,
                      what + ": donor " + std::to_string(f.donor + 1) +
                          " is not a block of the export");
    check_range(*blocks[f.donor].grid, f.donor_range, true, output, place, what + " donor");
    if (std::abs(f.donor_range.end - f.donor_range.begin) != f.range.end - f.range.begin)
      throw_bad_input(output, place, what + ": the donor range has another node count");
  }
  for (const ExportBoundary& b : block.boundaries)
    check_range(*block.grid, b.range, false, output, place, "boundary '" + b.name + "'");
}

} // namespace

void validate_export_blocks(const std::vector<ExportBlock>& blocks, const std::string& output) {
  if (blocks.empty()) throw_bad_input(output, "", "no grid blocks to export");
  for (size_t b = 0; b < blocks.size(); ++b) {
    const ExportBlock& block = blocks[b];
    const std::string place = block_place(b, block);
    if (!block.grid) throw_bad_input(output, place, "no grid");
    const Grid& g = *block.grid;
    if (g.ni < 2 || g.nj < 2)
      throw_bad_input(output, place,
                      "grid is " + std::to_string(g.ni) + "x" + std::to_string(g.nj) +
                          ", needs at least 2x2 nodes");
    const size_t nodes = g.node_count();
    const std::pair<const char*, const std::vector<double>*> fields[] = {
        {"u", &g.u}, {"v", &g.v}, {"x", &g.x}, {"y", &g.y}, {"z", &g.z}};
    for (const auto& [name, values] : fields)
      if (values->size() != nodes)
        throw_bad_input(output, place,
                        std::string("field ") + name + " has " + std::to_string(values->size()) +
                            " values, expected ni*nj = " + std::to_string(nodes));
    const size_t cells = size_t(g.ni - 1) * size_t(g.nj - 1);
    std::set<std::string> names;
    for (const CellField& field : block.cell_fields) {
      if (field.name.empty()) throw_bad_input(output, place, "a cell field has no name");
      if (!names.insert(field.name).second)
        throw_bad_input(output, place, "cell field '" + field.name + "' given twice");
      if (field.values.size() != cells)
        throw_bad_input(output, place,
                        "cell field '" + field.name + "' has " +
                            std::to_string(field.values.size()) +
                            " values, expected (ni-1)*(nj-1) = " + std::to_string(cells));
    }
  }
  // Donor ranges are checked against their donor's grid, so only once every grid is known good.
  for (size_t b = 0; b < blocks.size(); ++b)
    validate_connectivity(blocks, blocks[b], output, block_place(b, blocks[b]));
}

std::vector<ExportBlock> export_blocks(const std::vector<Grid>& grids) {
  std::vector<ExportBlock> blocks;
  for (size_t b = 0; b < grids.size(); ++b)
    blocks.push_back({&grids[b], "block" + std::to_string(b + 1), {}, {}, {}});
  return blocks;
}

} // namespace sg::io
