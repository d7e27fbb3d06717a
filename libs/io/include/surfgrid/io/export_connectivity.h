// add_block_connectivity: the interfaces and boundaries of a blocks file (blocks.h) attached to
// the export blocks of its grids, so that CGNS gets GridConnectivity1to1_t and BC_t nodes.
//
// In: the blocks file as read, the SHA-256 of its bytes, and export blocks whose grids were made
// from it (Grid::block_id, blocks_hash; sg-tfi --blocks). Out: each export block's interfaces and
// boundaries, named after the CAD edge ("edge12"), both sides of every interface written;
//   a periodic block's seam: an interface of the block with itself (imin-imax or jmin-jmax);
//   a collapsed side (the pole of a three-sided face, or a degenerate CAD edge whose nodes all
//     sit at one point): a boundary "pole<vertex id>";
//   an interface whose donor block is not among the grids: a boundary "edge<id>" like a free
//     side (the export covers part of the model; the solver sees an open edge there).
// Errors: sg::Error(BadInput) naming the grid for a grid not made from this blocks file (no
// block, another hash, a block id it does not hold, another size); `output` names the export.
// Cost: O(blocks + interfaces).
#pragma once

#include "surfgrid/io/blocks.h"
#include "surfgrid/io/export_block.h"

#include <string>
#include <vector>

namespace sg::io {

void add_block_connectivity(const BlocksFile& blocks, const std::string& blocks_path,
                            const std::string& blocks_hash, std::vector<ExportBlock>& exported);

} // namespace sg::io
