// surface_metric: the surface metric, its Jacobian and the Beltramians at one parameter point.
//
// In:  the NURBS derivatives S_u, S_v, S_uu, S_uv, S_vv at (u,v) (nurbs::SurfaceDerivatives, model
//      units per parameter unit).
// Out: surface_g11 = S_u.S_u, surface_g12 = S_u.S_v, surface_g22 = S_v.S_v (model units^2 per
//      parameter unit^2), surface_jacobian J̄ = sqrt(g11 g22 - g12^2), and the Beltramians
//      beltrami_u = J̄[(ḡ22/J̄)_u - (ḡ12/J̄)_v], beltrami_v = J̄[(ḡ11/J̄)_v - (ḡ12/J̄)_u]
//      (Khamayseh & Mastin 1996, Eqs. (3.14)-(3.15)), i.e. J̄^2 times the surface Laplace-Beltrami
//      operator applied to the coordinate functions u and v. Evaluated analytically from the second
//      derivatives (no differencing): ḡ11_u = 2 S_u.S_uu, ḡ12_u = S_uu.S_v + S_u.S_uv, ...
// Example: a cylinder (cos θ(u), sin θ(u), v) gives beltrami_u = -θ''/θ', beltrami_v = 0.
// Precondition: a regular point (J̄ > 0). At a singular point (pole, apex) J̄ = 0 and the
// Beltramians are not finite; callers keep such nodes fixed. noexcept. Cost: ~60 flops.
// Symbols: docs/method.md "Symbol table". See also: grid_metric.h, elliptic_residual.h.
#pragma once

#include "surfgrid/nurbs/evaluate.h"

#include <cmath>

namespace sg::smooth {

struct SurfaceMetric {
  double surface_g11 = 0, surface_g12 = 0, surface_g22 = 0; // ḡ11, ḡ12, ḡ22
  double surface_jacobian = 0;                              // J̄ = sqrt(ḡ11 ḡ22 - ḡ12^2)
  double beltrami_u = 0, beltrami_v = 0;                    // Δ2u, Δ2v of (3.14)-(3.15)
};

inline SurfaceMetric surface_metric(const nurbs::SurfaceDerivatives& d) noexcept {
  SurfaceMetric m;
  const double g11 = dot(d.s_u, d.s_u), g12 = dot(d.s_u, d.s_v), g22 = dot(d.s_v, d.s_v);
  const double jac = std::sqrt(std::max(g11 * g22 - g12 * g12, 0.0));
  // Derivatives of the metric from the second derivatives of the surface.
  const double g11_u = 2.0 * dot(d.s_u, d.s_uu), g11_v = 2.0 * dot(d.s_u, d.s_uv);
  const double g12_u = dot(d.s_uu, d.s_v) + dot(d.s_u, d.s_uv);
  const double g12_v = dot(d.s_uv, d.s_v) + dot(d.s_u, d.s_vv);
  const double g22_u = 2.0 * dot(d.s_v, d.s_uv), g22_v = 2.0 * dot(d.s_v, d.s_vv);
  // J̄_u = (ḡ11_u ḡ22 + ḡ11 ḡ22_u - 2 ḡ12 ḡ12_u) / (2 J̄), likewise J̄_v.
  const double jac_u = (g11_u * g22 + g11 * g22_u - 2.0 * g12 * g12_u) / (2.0 * jac);
  const double jac_v = (g11_v * g22 + g11 * g22_v - 2.0 * g12 * g12_v) / (2.0 * jac);
  m.surface_g11 = g11;
  m.surface_g12 = g12;
  m.surface_g22 = g22;
  m.surface_jacobian = jac;
  // (3.14): J̄[(ḡ22/J̄)_u - (ḡ12/J̄)_v] = ḡ22_u - ḡ12_v - (ḡ22 J̄_u - ḡ12 J̄_v)/J̄.
  m.beltrami_u = g22_u - g12_v - (g22 * jac_u - g12 * jac_v) / jac;
  // (3.15): J̄[(ḡ11/J̄)_v - (ḡ12/J̄)_u] = ḡ11_v - ḡ12_u - (ḡ11 J̄_v - ḡ12 J̄_u)/J̄.
  m.beltrami_v = g11_v - g12_u - (g11 * jac_v - g12 * jac_u) / jac;
  return m;
}

} // namespace sg::smooth
