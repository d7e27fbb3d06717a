// block_grid: the TFI grid of one block of a blocks file (sg-tfi --blocks; docs/blocking.md
// "Grids of blocks").
//
// Boundary nodes come from the blocks file, not from the face: a node on edge E at node k is the
// point C_E(t_k) of E's own 3D curve (the edge's end nodes: its vertices' points), so every grid
// holding the node has the same x, y, z bit for bit; its (u, v) are the block's face's pcurve of
// that edge use at t_k (imported edges are "same parameter"). A collapsed side (a point side or a
// degenerate edge) has all its nodes at its vertex. The interior is paper §4: the distribution
// grid (4.4)-(4.5) from the boundary's normalized chord lengths, TFI in (u,v), x,y,z = S(u,v)
// (4.6).
// In:  the patch file, the blocks file (and its name and hash, recorded in the grid), the block.
// Out: BlockGrid: the io::Grid (block id/name/file/hash and shared node ranges in its header),
//      the largest distance between S(u,v) and the stored edge point over its boundary nodes.
// Errors: sg::Error(BadInput) if the block's patch, edge uses or edges are missing from the patch
//      file; sg::Error(Numerical) for a non-finite node.
#pragma once

#include "surfgrid/io/blocks.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"

#include <string>

namespace sg::block {

struct BlockGrid {
  io::Grid grid;
  double max_edge_gap = 0; // max |S(u,v) - edge point| on the boundary, model units
  std::string folds;       // io::describe_folds of the grid, "" when none
};

BlockGrid block_grid(const io::PatchFile& patches, const io::BlocksFile& blocks,
                     const io::Block& block, const std::string& blocks_name,
                     const std::string& blocks_hash);

} // namespace sg::block
