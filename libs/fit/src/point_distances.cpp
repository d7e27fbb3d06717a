#include "surfgrid/fit/point_distances.h"

#include "surfgrid/fit/parallel_blocks.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/project.h"

#include <algorithm>
#include <cmath>

namespace sg::fit {

ClosestPoints project_points(const nurbs::BSplineSurface& surface, const std::vector<Vec3>& points,
                             const PointParameters& hints, bool signed_distance, int threads) {
  const size_t m = points.size();
  ClosestPoints out;
  out.parameters.u.resize(m);
  out.parameters.v.resize(m);
  out.distance.resize(m);
  if (signed_distance) out.signed_distance.resize(m);
  nurbs::ProjectOptions options;
  options.parameter_tolerance = 1e-12; // 1e-12 of the unit domain: far below any fit error
  options.max_iterations = 20;
  parallel_blocks(m, 8192, threads, [&](size_t, size_t first, size_t last) {
    for (size_t k = first; k < last; ++k) {
      const nurbs::SurfaceProjection pr =
          nurbs::project_point(surface, points[k], hints.u[k], hints.v[k], options);
      out.parameters.u[k] = pr.u;
      out.parameters.v[k] = pr.v;
      out.distance[k] = pr.distance;
      if (signed_distance) {
        const nurbs::SurfaceDerivatives d = nurbs::evaluate_surface(surface, pr.u, pr.v);
        const double side = dot(points[k] - d.s, cross(d.s_u, d.s_v));
        out.signed_distance[k] = side < 0 ? -pr.distance : pr.distance;
      }
    }
  });
  return out;
}

ErrorStats error_stats(const std::vector<double>& distances) {
  ErrorStats s;
  s.count = distances.size();
  if (distances.empty()) return s;
  double sum2 = 0, sum = 0;
  for (double d : distances) sum2 += d * d, sum += d, s.max = std::max(s.max, d);
  s.rms = std::sqrt(sum2 / double(distances.size()));
  s.mean = sum / double(distances.size());
  std::vector<double> sorted = distances;
  const size_t rank = size_t(std::ceil(0.95 * double(sorted.size()))) - 1;
  std::nth_element(sorted.begin(), sorted.begin() + rank, sorted.end());
  s.p95 = sorted[rank];
  return s;
}

} // namespace sg::fit
