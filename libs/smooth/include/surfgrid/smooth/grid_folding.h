// find_folded_cell: the first cell of a grid whose Jacobian in (u,v) or on the surface is <= 0.
//
// In:  the patch's surface and a grid (ni x nj, u,v and x,y,z filled). For every cell (i,j)
//      (0 <= i < ni-1, 0 <= j < nj-1), j outer, i inner, at each of its 4 corners: the
//      parametric Jacobian (2D cross product of the cell's two edges at the corner, oriented
//      +xi, +eta) and the surface Jacobian (3D cross product of the same edges, dotted with the
//      unit normal S_u x S_v / |S_u x S_v| at the cell's centre, or the mean of the corners' unit
//      normals where the centre's is more than 60 degrees from it: a singular point of the
//      parametrization inside the cell turns the centre's over). An edge of zero length (below
//      1e-8 of the cell's longest, in (u,v) or on the surface) is the geometry of a collapsed side
//      (pole, apex: declared degenerate, or all its nodes at one point) and skipped there;
//      anywhere else, if it is below 1e-12 of the cell (merged to rounding), it is reported as
//      jacobian "edge_length" (nodes merged: a degenerate cell). At the grid's four corners a
//      Jacobian within 1e-3 of its edges' product of zero (the boundary running straight on through
//      the corner) is the face's geometry and not reported.
//      Then io::grid_folds (the one definition sg-quality counts by): a cell it calls folded is
//      reported as jacobian "grid_folds" (value 0), so sg-smooth never writes a grid that
//      sg-quality would count folded cells in.
// Out: FoldReport: folded, the cell (i,j), the corner, which Jacobian and its value (parameter
//      units^2 or model units^2).
// noexcept apart from allocation. Cost: one surface evaluation per cell and one per node (the
// span-cached evaluator, evaluate_batch.h: agrees with evaluate_surface to rounding).
#pragma once

#include "surfgrid/io/grid.h"
#include "surfgrid/nurbs/bspline.h"
#include "surfgrid/nurbs/evaluate_batch.h"

#include <string>
#include <vector>

namespace sg::smooth {

struct FoldReport {
  bool folded = false;
  int i = -1, j = -1;               // the cell
  int corner_i = -1, corner_j = -1; // the corner node where the Jacobian is <= 0
  std::string jacobian;             // "param_jacobian", "surface_jacobian", "edge_length"
                                    // (from the corner node), "grid_folds" or "not_finite"
  double value = 0;                 // that Jacobian or length
  std::string describe() const;     // "cell (i,j): param_jacobian = -1e-3 <= 0 at node (i,j)"
};

/// The unit normal S_u x S_v / |S_u x S_v| that the tests above take at a node, from the
/// surface's derivatives there; zero where it is not defined (a pole: |S_u x S_v| rounding).
Vec3 fold_node_normal(const nurbs::SurfaceDerivatives& d);

/// evaluator: one already made for `surface` (the solver's), null: a new one. threads: the nodes
/// and cells by rows on that many threads (the same verdict for any count). node_normals: the
/// grid's fold_node_normal at every node (ni*nj, at its u,v with `evaluator`) where the caller
/// evaluated the surface there already; null: evaluated here.
FoldReport find_folded_cell(const nurbs::BSplineSurface& surface, const io::Grid& grid,
                            const nurbs::SurfaceGridEvaluator* evaluator = nullptr, int threads = 1,
                            const std::vector<Vec3>* node_normals = nullptr);

} // namespace sg::smooth
