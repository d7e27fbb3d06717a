// Grids and their blocks: which block of a blocks file each grid is, and how a block side's nodes
// are indexed in its grid. Shared by the exporters (CGNS connectivity) and the model quality.
//
// blocks_of_grids: In: a blocks file as read, its path and the SHA-256 of its bytes, grids made
// from it (Grid::block_id, blocks_hash; sg-tfi --blocks) with their names for messages. Out: the
// Block of each grid, in the same order. Errors: sg::Error(BadInput) naming the grid for one not
// made from this blocks file (no block, another hash, a block id the file lacks, another size)
// and for a block given twice.
// side_nodes / side_node / side_inward: a side's node count, grid index (i, j) of its node k
// (counted in increasing grid index along the side, as blocks.h and the grid file count), and
// the index step from the side into the grid.
#pragma once

#include "surfgrid/io/blocks.h"
#include "surfgrid/io/grid.h"

#include <array>
#include <string>
#include <vector>

namespace sg::io {

std::vector<const Block*> blocks_of_grids(const BlocksFile& blocks, const std::string& blocks_path,
                                          const std::string& blocks_hash,
                                          const std::vector<const Grid*>& grids,
                                          const std::vector<std::string>& names);

int side_nodes(const Grid& grid, Side side);
std::array<int, 2> side_node(const Grid& grid, Side side, int k);
std::array<int, 2> side_inward(Side side);

} // namespace sg::io
