// An independent on-surface check for the real-data tests: each node's xyz against the surface
// point at the node's (u,v) as OpenCASCADE evaluates it (Geom_BSplineSurface built from the patch's
// poles, weights and knots), not libs/nurbs. (A closest-point search is no independent judge here:
// GeomAPI_ProjectPointOnSurf, like any projection, can stall at the C0 creases that imported
// surfaces have, e.g. cone_bspline.igs and k1_alias_nurbs.stp.)
#pragma once

#include "surfgrid/core/vec3.h"
#include "surfgrid/nurbs/bspline.h"

#include <vector>

namespace sg::test {

/// The largest |S_occt(u_k, v_k) - points_k|, model units; +inf if a (u,v) lies outside the
/// surface's domain (periodic directions are wrapped into it first).
double occt_max_gap(const nurbs::BSplineSurface& surface, const std::vector<double>& u,
                    const std::vector<double>& v, const std::vector<Vec3>& points);

} // namespace sg::test
