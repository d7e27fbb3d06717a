// grid_folds: which cells of a structured surface grid are folded and which are degenerate, the
// one definition sg-tfi warns by, sg-quality counts by and the blocking checks by.
//
// In: a grid (ni x nj nodes, i fastest, x,y,z and u,v), the degenerate tolerance (relative to the
// grid's mean edge length). Cell (i,j) has the corners p0 (i,j), p1 (i+1,j), p2 (i+1,j+1),
// p3 (i,j+1).
// Degenerate: an edge shorter than `degenerate_tolerance` x the mean edge, a corner area below
// that squared, or a corner whose signed area is below kFlatCorner of its two edges' product (a
// pole's or an apex's triangles, merged nodes): its orientation is rounding, so it is never
// called folded.
// Folded (a non-degenerate cell): a negative signed corner area (quad_corner_areas: a
// non-convex or bow-tie cell), or a parametric Jacobian u_xi v_eta - u_eta v_xi (centre
// differences) of the minority sign over the grid (folded in (u,v)), or its normal
// (p2-p0) x (p3-p1) opposing the sum of its neighbours' unit normals (flipped over whole, which
// its own corner areas do not see; periodic grids wrap). Grids whose u,v are all equal (no
// parametrization) skip the (u,v) test.
// Out: both lists in storage order (j outer, i inner). Preconditions: ni, nj >= 2 and fields of
// ni*nj finite values (not checked here). Cost: ~100 flops per cell, by rows on `run_rows` if
// given (a caller's threads), serially if not; the same lists either way.
#pragma once

#include "surfgrid/core/vec3.h"
#include "surfgrid/io/grid.h"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace sg::io {

constexpr double kFlatCorner = 1e-12;
constexpr double kDegenerateTolerance = 1e-10; // grid_folds' default

struct CellIndex {
  int i = 0, j = 0;
};

struct GridFolds {
  std::vector<CellIndex> folded, degenerate;
  std::vector<char> is_degenerate; // (ni-1)*(nj-1), i fastest
};

/// Runs f(first_row, end_row) over [0, rows) in chunks, on any threads and in any order.
using RowRunner = std::function<void(int rows, const std::function<void(int, int)>& f)>;

GridFolds grid_folds(const Grid& grid, double degenerate_tolerance = kDegenerateTolerance,
                     const RowRunner& run_rows = nullptr);

/// Whether the cells' parametric Jacobians (grid_folds' centre differences of u, v over ni x nj
/// nodes, i fastest) take both signs: the grid folds in (u,v), whichever way it is oriented.
bool folds_in_parameters(int ni, int nj, const std::vector<double>& u,
                         const std::vector<double>& v);

/// The mean length of the grid's edges (both directions): the scale "degenerate" is relative to.
double mean_edge_length(const Grid& grid);

/// "12 of 600 cells folded (in space or in (u,v)), the first at cell (3,4)", or "" when none.
std::string describe_folds(const GridFolds& folds, const Grid& grid);

/// Verdict's signed corner areas of a quad (vtkMeshQuality): each corner's edge cross product
/// projected on the unit normal at the centre (from the diagonals' cross product), corner k
/// between edges k-1 and k.
std::array<double, 4> quad_corner_areas(const std::array<Vec3, 4>& p) noexcept;

} // namespace sg::io
