#include "surfgrid/io/export_block.h"

#include "surfgrid/core/error.h"

#include <cstdint>
#include <cstring>
#include <set>

namespace sg::io {

ByteOrder native_byte_order() {
  const uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  return first == 1 ? ByteOrder::little_endian : ByteOrder::big_endian;
}

void validate_export_blocks(const std::vector<ExportBlock>& blocks, const std::string& output) {
  if (blocks.empty()) throw_bad_input(output, "", "no grid blocks to export");
  for (size_t b = 0; b < blocks.size(); ++b) {
    const ExportBlock& block = blocks[b];
    const std::string place = "block " + std::to_string(b + 1) +
                              (block.name.empty() ? std::string() : " (" + block.name + ")");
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
}

std::vector<ExportBlock> export_blocks(const std::vector<Grid>& grids) {
  std::vector<ExportBlock> blocks;
  for (size_t b = 0; b < grids.size(); ++b)
    blocks.push_back({&grids[b], "block" + std::to_string(b + 1), {}});
  return blocks;
}

} // namespace sg::io
