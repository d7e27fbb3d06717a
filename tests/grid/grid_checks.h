// Checks shared by the grid tests: nodes on the surface (independent closest-point projection),
// cell orientation in (u,v), coincidence of seam columns.
#pragma once

#include "surfgrid/io/grid.h"
#include "surfgrid/nurbs/bspline.h"
#include "surfgrid/nurbs/project.h"

#include <algorithm>
#include <cmath>

namespace sg::test {

/// The largest closest-point distance of the grid's nodes to the surface, relative to the model
/// size; robust projection (sampled start), not hinted by the node's own (u,v).
inline double max_surface_distance(const io::Grid& g, const nurbs::BSplineSurface& s) {
  const double size = nurbs::bounding_box_diagonal(s.poles);
  nurbs::ProjectOptions o;
  o.max_samples = 24;
  double worst = 0;
  for (int k = 0; k < int(g.node_count()); ++k) {
    const nurbs::SurfaceProjection p = nurbs::project_point(s, {g.x[k], g.y[k], g.z[k]}, o);
    worst = std::max(worst, p.distance / size);
  }
  return worst;
}

/// The smallest cross product of the cell diagonals in (u,v) (positive: no cell folded).
inline double min_cell_orientation(const io::Grid& g) {
  double worst = 1e300;
  for (int j = 0; j + 1 < g.nj; ++j)
    for (int i = 0; i + 1 < g.ni; ++i) {
      const int a = g.index(i, j), b = g.index(i + 1, j), c = g.index(i + 1, j + 1),
                d = g.index(i, j + 1);
      const double e1u = g.u[c] - g.u[a], e1v = g.v[c] - g.v[a];
      const double e2u = g.u[d] - g.u[b], e2v = g.v[d] - g.v[b];
      worst = std::min(worst, e1u * e2v - e1v * e2u);
    }
  return worst;
}

/// The largest 3D distance between the nodes of columns i = 0 and i = ni-1.
inline double seam_gap_i(const io::Grid& g) {
  double worst = 0;
  for (int j = 0; j < g.nj; ++j)
    worst = std::max(worst, distance(g.point(0, j), g.point(g.ni - 1, j)));
  return worst;
}
inline double seam_gap_j(const io::Grid& g) {
  double worst = 0;
  for (int i = 0; i < g.ni; ++i)
    worst = std::max(worst, distance(g.point(i, 0), g.point(i, g.nj - 1)));
  return worst;
}

/// The largest spread of a side's nodes about its first node (0 for a collapsed side).
inline double row_spread(const io::Grid& g, int j) {
  double worst = 0;
  for (int i = 1; i < g.ni; ++i) worst = std::max(worst, distance(g.point(i, j), g.point(0, j)));
  return worst;
}

} // namespace sg::test
