#include "surfgrid/io/block_grids.h"

#include "surfgrid/core/error.h"

#include <set>

namespace sg::io {

std::vector<const Block*> blocks_of_grids(const BlocksFile& blocks, const std::string& blocks_path,
                                          const std::string& blocks_hash,
                                          const std::vector<const Grid*>& grids,
                                          const std::vector<std::string>& names) {
  std::vector<const Block*> out;
  std::set<int> seen;
  for (size_t k = 0; k < grids.size(); ++k) {
    const Grid& g = *grids[k];
    const std::string place = "grid " + names[k];
    if (g.block_id == 0)
      throw_bad_input(blocks_path, place, "was not made from a blocks file (sg-tfi --blocks)");
    if (g.blocks_hash != blocks_hash)
      throw_bad_input(blocks_path, place,
                      "was made from another blocks file ('" + g.blocks_file + "', hash " +
                          g.blocks_hash.substr(0, 12) + ")");
    const Block* b = blocks.find_block(g.block_id);
    if (!b)
      throw_bad_input(blocks_path, place,
                      "names block " + std::to_string(g.block_id) + ", which the file lacks");
    if (b->ni != g.ni || b->nj != g.nj)
      throw_bad_input(blocks_path, place,
                      "is " + std::to_string(g.ni) + "x" + std::to_string(g.nj) + ", block " +
                          std::to_string(b->id) + " is " + std::to_string(b->ni) + "x" +
                          std::to_string(b->nj));
    if (!seen.insert(g.block_id).second)
      throw_bad_input(blocks_path, place,
                      "is block " + std::to_string(g.block_id) + " a second time");
    out.push_back(b);
  }
  return out;
}

int side_nodes(const Grid& grid, Side side) {
  return side == Side::imin || side == Side::imax ? grid.nj : grid.ni;
}

std::array<int, 2> side_node(const Grid& grid, Side side, int k) {
  switch (side) {
  case Side::imin:
    return {0, k};
  case Side::imax:
    return {grid.ni - 1, k};
  case Side::jmin:
    return {k, 0};
  case Side::jmax:
    return {k, grid.nj - 1};
  }
  return {0, 0};
}

std::array<int, 2> side_inward(Side side) {
  switch (side) {
  case Side::imin:
    return {1, 0};
  case Side::imax:
    return {-1, 0};
  case Side::jmin:
    return {0, 1};
  case Side::jmax:
    return {0, -1};
  }
  return {0, 0};
}

} // namespace sg::io
