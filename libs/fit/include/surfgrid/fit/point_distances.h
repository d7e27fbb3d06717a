// point_distances: the distance from each point to a fitted surface by closest-point projection,
// and their statistics (what sg-fit reports before and after parameter correction).
//
// In: the surface (domain [0,1]^2), m points (model units), their current parameters (the Newton
// hints). Out: ClosestPoints, per point the projected (u,v) (the corrected parameters: Newton
// closest-point parameter correction, Hoschek & Lasser 1993 §4.4 / Piegl & Tiller §6.1), the
// distance (model units, >= 0) and, with `signed_distance`, the distance signed by the side of
// S_u x S_v the point lies on. Projection: for a bicubic non-rational surface (every default
// fit) Newton from the hint on the surface's power form per knot-span cell (S and its first and
// second derivatives by two Horner passes), to a step of 1e-12; nurbs::project_point hinted by
// the current parameters (its robust start the fallback) where that does not converge or ends
// farther than the hint, and for other degrees.
// error_stats: RMS, max, mean and 95th percentile (nearest-rank) of distances.
// noexcept apart from allocation. Cost: a few surface evaluations per point, parallel over fixed
// blocks (`threads`, 0 = all cores); the result does not depend on the thread count. Measured
// (bench_fit stages, 1e6 points, 64x64): 0.13 s CPU from the fit's parameters to the converged
// feet, 0.07 s for one Newton step per point (hinted by the feet).
// See also: nurbs/project.h, fit_surface.h.
#pragma once

#include "surfgrid/fit/point_parameters.h"
#include "surfgrid/nurbs/bspline.h"

#include <vector>

namespace sg::fit {

struct ClosestPoints {
  PointParameters parameters;          // foot points' (u,v)
  std::vector<double> distance;        // m, model units
  std::vector<double> signed_distance; // m, or empty
};

struct ErrorStats {
  double rms = 0, max = 0, mean = 0, p95 = 0; // model units
  size_t count = 0;
};

ClosestPoints project_points(const nurbs::BSplineSurface& surface, const std::vector<Vec3>& points,
                             const PointParameters& hints, bool signed_distance = false,
                             int threads = 0);

ErrorStats error_stats(const std::vector<double>& distances);

} // namespace sg::fit
