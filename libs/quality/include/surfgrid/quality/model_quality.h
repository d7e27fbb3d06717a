// model_quality: whether the grids of a multi-block model close up, and how the spacing behaves
// across their interfaces (sg-quality --blocks; docs/quality-report.md "Model").
//
// In: a blocks file (io/blocks.h) and grids made from it with their blocks (io/block_grids.h
// blocks_of_grids), in any order and any subset of the model.
// Out (ModelQuality):
//   interface_nodes: node pairs compared across the declared interfaces between the given grids,
//     periodic seams included (imin with imax, or jmin with jmax, of one grid), each pair once;
//   unmatched: pairs whose x, y, z are not equal to the bit; max_gap: their largest distance
//     (model units) and max_gap_relative = max_gap / model_size (bounding-box diagonal of all
//     nodes);
//   undeclared_free_edges: boundary cell edges (two consecutive nodes of a side, of non-zero
//     length) that no other boundary cell edge of the given grids has at the same two points and
//     that no free side of the blocks file covers: holes in the surface, found from the
//     coordinates alone; open_by_omission: those on interfaces to blocks not given;
//   skipped_faces: faces the blocks file left out (sg-block --skip-unsupported): holes it knows;
//   max_interface_jump: the largest ratio max(h, h_d) / min(h, h_d) over the interface pairs,
//     h and h_d the distances from the node to the next node into each grid (the first cell
//     sizes across the interface); worst_interface says where;
//   max_growth_ratio: the largest of grid_max_growth, every grid's max growth_ratio with the
//     neighbours across interfaces included (cell_metrics.h raised by interface_growth), so that
//     it equals the largest max.growth_ratio of the blocks.
// interface_growth: per grid, per cell (cell_metrics.h order), the largest growth ratio
//   max(h, h_d) / min(h, h_d) between the cell and the cells it meets across the declared
//   interfaces its sides lie on (1 for a cell on none), h and h_d the two cells' sizes across the
//   shared side (cell_metrics.h cell_size: |s_xi| across an i side, |s_eta| across a j side), the
//   cells paired by the interface's node ranges; an interface of a block with itself pairs its
//   own cells. The seam of a periodic grid (not listed as an interface) cell_metrics already wraps.
//   The per-cell growth_ratio of a model is the larger of the two.
// Preconditions: grids[k] is the grid of blocks_of[k]. Cost: O(boundary nodes log) plus the
// grids' cell metrics for the growth ratio.
#pragma once

#include "surfgrid/io/blocks.h"
#include "surfgrid/io/grid.h"

#include <string>
#include <vector>

namespace sg::quality {

struct ModelQuality {
  std::string blocks_file;
  int blocks = 0;
  long long interface_nodes = 0, unmatched = 0;
  double max_gap = 0, model_size = 0, max_gap_relative = 0;
  long long undeclared_free_edges = 0, open_by_omission = 0;
  int skipped_faces = 0;
  double max_interface_jump = 1;
  std::string worst_interface;
  double max_growth_ratio = 1;
};

ModelQuality model_quality(const io::BlocksFile& blocks,
                           const std::vector<const io::Block*>& blocks_of,
                           const std::vector<const io::Grid*>& grids,
                           const std::vector<double>& grid_max_growth);

std::vector<std::vector<double>> interface_growth(const io::BlocksFile& blocks,
                                                  const std::vector<const io::Block*>& blocks_of,
                                                  const std::vector<const io::Grid*>& grids);

/// A model figure by its gate name ("unmatched", "interface_nodes", "max_gap",
/// "max_gap_relative", "undeclared_free_edges", "open_by_omission", "skipped_faces",
/// "max_interface_jump", "max_growth_ratio", "blocks"); false for an unknown name.
bool model_figure(const ModelQuality& model, const std::string& name, double& value);

} // namespace sg::quality
