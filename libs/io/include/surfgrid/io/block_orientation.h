// orient_blocks: which blocks of a model to turn over so that every block's normal (x_i cross x_j,
// i.e. i x j) points the same way across every interface, and out of the solid where the
// blocks close up; for exporters whose readers need it (Plot3D: hyperbolic volume marchers
// such as HYPGEN and pyHyp march along i x j and find interfaces by matching points).
//
// In: a blocks file, the block of each grid (block_grids.h) and the grids. Consistency: two
// blocks are consistently oriented when they run along their shared edge in opposite directions
// on their counter-clockwise boundaries (jmin +i, imax +j, jmax -i, imin -j); a breadth-first walk
// over the interfaces gives every block its turn relative to the first of its component.
// Outward: a component is turned over as a whole when the enclosed volume its cells' normals give
// (1/3 sum of centroid . area vector) is negative; for an open component that sign is as good as
// arbitrary, but the component stays consistent.
// Out: turn[k] true where grid k must be turned over (reversed_in_i). Interfaces between two
// blocks that cannot both be satisfied (a non-orientable set) leave the later one as it is;
// `conflicts` counts them. Cost: O(nodes).
#pragma once

#include "surfgrid/io/blocks.h"
#include "surfgrid/io/grid.h"

#include <vector>

namespace sg::io {

struct BlockTurns {
  std::vector<bool> turn;
  int conflicts = 0;
};

BlockTurns orient_blocks(const BlocksFile& blocks, const std::vector<const Block*>& blocks_of,
                         const std::vector<const Grid*>& grids);

/// The grid with i reversed (node (i,j) of the result is node (ni-1-i, j)): its normal turned
/// over. Periodicity and units are kept; side descriptions and the block header are dropped
/// (they describe the unturned grid).
Grid reversed_in_i(const Grid& grid);

} // namespace sg::io
