// cell_metrics: every quality metric of every cell (and the angle metrics of every node) of one
// structured surface grid; the numbers sg-quality reports and gates on.
//
// In: grid (ni x nj nodes, i fastest, x,y,z in model units, u,v on the patch), options (optional
// surface for the distance checks). Cell (i,j), 0 <= i < ni-1, 0 <= j < nj-1, has the corners
// (i,j), (i+1,j), (i+1,j+1), (i,j+1); every per-cell array has (ni-1)*(nj-1) entries, i fastest.
// Per index step, at the cell centre: s_xi = ((p1-p0)+(p2-p3))/2, s_eta = ((p3-p0)+(p2-p1))/2.
// Out (CellMetrics, one line per field below):
//   Verdict (verdict_quad.h, identical to vtkMeshQuality): jacobian, scaled_jacobian, skew,
//     aspect_ratio, taper, warpage, stretch, condition, and area (signed, model units^2).
//   CFD: equiangle_skew (Verdict's, 0 best); orthogonality = max over the 4 corners of
//     |corner angle - 90 deg| (degrees); area_ratio_i / area_ratio_j = the largest of
//     max(|A|,|A_n|)/min(|A|,|A_n|) over the cell's neighbours n in i / in j (1 without a
//     neighbour; periodic grids wrap across the seam; +inf next to a zero-area cell);
//     growth_ratio = the largest of max(h,h_n)/min(h,h_n) over the cell's neighbours n, with
//     h = |s_xi| towards the i neighbours and |s_eta| towards the j neighbours: how fast cells
//     grow along a grid line (CFD guidelines ask for <= 1.25-1.3; Verdict's stretch measures one
//     cell's shape, not this); length_ratio = |s_xi| / |s_eta|. Across a model's interfaces
//     model_quality.h interface_growth adds the neighbours in the other blocks.
//   Paper (Khamayseh & Mastin 1996, Eqs. (2.2)-(2.3), docs/method.md): conformality_angle =
//     s_xi.s_eta / (|s_xi||s_eta|) (0 for an orthogonal cell, signed); conformality_length =
//     |F|s_xi| - |s_eta|| / |s_eta| with F = mean_aspect_ratio, the mean over non-degenerate
//     cells of |s_eta|/|s_xi| (so that (2.3) F|s_xi| = |s_eta| holds on average).
//   param_jacobian = u_xi v_eta - u_eta v_xi at the cell centre (same differences in (u,v)); empty
//     when the grid's u,v are all equal (no parametrization).
//   With options.surface: surface_distance_centre = distance of the bilinear cell centre
//     (p0+p1+p2+p3)/4 from the surface, surface_distance_edge = the largest distance of the
//     4 edge midpoints (model units); empty otherwise.
//   node_orthogonality (ni*nj, degrees): at an interior node |angle(s_xi, s_eta) - 90| with
//     central differences; at a boundary node the angle between the grid line leaving the
//     boundary and the boundary normal (in the plane of that line and the boundary tangent);
//     at a corner the larger of the two. Degenerate nodes (zero difference) give NaN.
//   folded_cells / degenerate_cells: (i,j) of each cell, in storage order, as io::grid_folds
//     defines them (the one definition sg-tfi and the blocking use too): folded in space or in
//     (u,v), degenerate (poles, collapsed sides, flat corners; never folded). Degenerate cells
//     have their Jacobian and angle metrics left out (NaN). Never averaged away: the report
//     lists them separately.
// Preconditions: ni, nj >= 2, field sizes ni*nj, finite values; else sg::Error(BadInput).
// Cost: per cell ~1.5 kflops (all metrics); with a surface add 5 hinted projections per cell
// (centre + shared edge midpoints, ~2.5 per cell), each a few Newton steps.
// See also: verdict_quad.h, cell_metric_fields.h, metric_table.h, quality_report.h.
#pragma once

#include "surfgrid/io/grid.h"
#include "surfgrid/io/grid_folds.h"
#include "surfgrid/nurbs/bspline.h"

#include <utility>
#include <vector>

namespace sg::quality {

struct CellMetricsOptions {
  const nurbs::BSplineSurface* surface = nullptr; // the patch's surface for distances; or none
  double degenerate_tolerance = 1e-10;            // relative to the mean edge length
};

using CellIndex = io::CellIndex;

struct CellMetrics {
  int cells_i = 0, cells_j = 0; // ni-1, nj-1
  // Verdict (vtkMeshQuality) metrics
  std::vector<double> jacobian, scaled_jacobian, skew, aspect_ratio, taper, warpage, stretch,
      condition, area;
  // CFD metrics
  std::vector<double> equiangle_skew, orthogonality, area_ratio_i, area_ratio_j, growth_ratio,
      length_ratio;
  // Paper (2.2)-(2.3)
  std::vector<double> conformality_angle, conformality_length;
  double mean_aspect_ratio = 0; // F of (2.3)
  // Parametric and surface checks (may be empty, see above)
  std::vector<double> param_jacobian, surface_distance_centre, surface_distance_edge;
  // Per node, ni*nj
  std::vector<double> node_orthogonality;
  std::vector<CellIndex> folded_cells, degenerate_cells;

  size_t cell_count() const { return size_t(cells_i) * size_t(cells_j); }
  int cell_index(int i, int j) const { return i + cells_i * j; }
};

CellMetrics cell_metrics(const io::Grid& grid, const CellMetricsOptions& options = {});

/// The size h of cell (i,j) that growth_ratio compares: |s_xi| (along = 0) or |s_eta| (along = 1).
double cell_size(const io::Grid& grid, int i, int j, int along);
/// max(|a|,|b|) / min(|a|,|b|), as the area and growth ratios compare two cells: 1 when both are
/// 0, +inf when one is.
double larger_over_smaller(double a, double b);

} // namespace sg::quality
