#include "surfgrid/fit/surface_parameters.h"

#include "surfgrid/core/parallel.h"
#include "surfgrid/nurbs/project.h"

namespace sg::fit {

PointParameters surface_parameters(const std::vector<Vec3>& points,
                                   const nurbs::BSplineSurface& base, double u_min, double u_max,
                                   double v_min, double v_max, bool fit_bounding_box, int threads) {
  PointParameters par;
  const size_t m = points.size();
  par.u.resize(m);
  par.v.resize(m);
  parallel_blocks(m, 4096, threads, [&](size_t, size_t first, size_t last) {
    nurbs::SurfaceProjection prev;
    for (size_t k = first; k < last; ++k) {
      // Scattered neighbours in a file are often near each other; a hint that is far off only
      // costs the fallback to the robust start inside project_point.
      nurbs::SurfaceProjection pr = k == first
                                        ? nurbs::project_point(base, points[k])
                                        : nurbs::project_point(base, points[k], prev.u, prev.v);
      // The hinted Newton may stop in a local minimum; a robust start wins if it is nearer.
      if (k != first && pr.distance > 2 * prev.distance + 1e-300) {
        nurbs::SurfaceProjection robust = nurbs::project_point(base, points[k]);
        if (robust.distance < pr.distance) pr = robust;
      }
      par.u[k] = (pr.u - u_min) / (u_max - u_min);
      par.v[k] = (pr.v - v_min) / (v_max - v_min);
      prev = pr;
    }
  });
  if (fit_bounding_box) normalize_to_unit_square(par);
  return par;
}

} // namespace sg::fit
