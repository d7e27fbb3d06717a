// Point and derivative evaluation of NURBS curves and surfaces, up to second order.
//
// evaluate_surface(s, u, v): S, S_u, S_v, S_uu, S_uv, S_vv at one (u,v), rational surfaces by the
// quotient rule on the homogeneous derivatives (Piegl & Tiller A4.4). Parameters outside the domain
// are clamped to it, or wrapped in a periodic direction. Cost: one span search per direction and
// (p+1)(q+1) poles touched; ~110 ns for a bicubic with second derivatives (bench/nurbs, shared
// 2-core machine), ~2x GeomAdaptor_Surface::D2's throughput.
// evaluate_curve(c, t): C, C', C''.
// For many parameters use SurfaceGridEvaluator (evaluate_batch.h), which reuses spans and basis
// values and is much faster.
// Preconditions: validate() has passed, degrees <= kMaxDegree. noexcept.
#pragma once

#include "surfgrid/nurbs/bspline.h"

namespace sg::nurbs {

struct SurfaceDerivatives {
  Vec3 s, s_u, s_v, s_uu, s_uv, s_vv;
};

struct CurveDerivatives {
  Vec3 c, c_t, c_tt;
};

SurfaceDerivatives evaluate_surface(const BSplineSurface& surface, double u, double v) noexcept;
Vec3 surface_point(const BSplineSurface& surface, double u, double v) noexcept;

CurveDerivatives evaluate_curve(const BSplineCurve& curve, double t) noexcept;
Vec3 curve_point(const BSplineCurve& curve, double t) noexcept;

} // namespace sg::nurbs
