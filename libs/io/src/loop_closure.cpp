#include "surfgrid/io/loop_closure.h"

#include "surfgrid/nurbs/evaluate.h"

#include <algorithm>
#include <cmath>

namespace sg::io {

std::vector<LoopGap> loop_gaps(const Patch& patch, const PatchFile* file) {
  std::vector<LoopGap> out;
  const double du = std::max(patch.u_max - patch.u_min, 1e-300),
               dv = std::max(patch.v_max - patch.v_min, 1e-300);
  const double size = std::max(nurbs::bounding_box_diagonal(patch.surface.poles), 1e-300);
  for (int l = 0; l < int(patch.loops.size()); ++l) {
    const std::vector<EdgeUse>& uses = patch.loops[size_t(l)].edges;
    const int m = int(uses.size());
    for (int k = 0; k < m; ++k) {
      const EdgeUse &a = uses[size_t(k)], &b = uses[size_t((k + 1) % m)];
      const Vec3 end = nurbs::curve_point(a.pcurve, a.reversed ? a.t_first : a.t_last);
      const Vec3 start = nurbs::curve_point(b.pcurve, b.reversed ? b.t_last : b.t_first);
      if (std::abs(end.x - start.x) <= kClosedUvFraction * du &&
          std::abs(end.y - start.y) <= kClosedUvFraction * dv)
        continue;
      double tolerance = kClosedModelFraction * size;
      for (const EdgeUse* use : {&a, &b})
        if (const Edge* e = file ? file->find_edge(use->edge_id) : nullptr)
          tolerance = std::max(tolerance, kEdgeToleranceFactor * e->tolerance);
      const double gap = distance(nurbs::surface_point(patch.surface, end.x, end.y),
                                  nurbs::surface_point(patch.surface, start.x, start.y));
      if (gap > tolerance) out.push_back({l, k, gap, tolerance});
    }
  }
  return out;
}

} // namespace sg::io
