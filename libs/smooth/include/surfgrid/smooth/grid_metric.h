// grid_metric: the grid metric and the parametric Jacobian at one node.
//
// In:  the surface metric ḡ11, ḡ12, ḡ22 at the node (surface_metric.h) and the derivatives of the
//      parameters along the grid, u_xi, u_eta, v_xi, v_eta (parameter units per index step; central
//      differences in the interior).
// Out: grid_g11 = s_xi.s_xi, grid_g12 = s_xi.s_eta, grid_g22 = s_eta.s_eta (model units^2 per index
//      step^2), Khamayseh & Mastin 1996 Eq. (3.18), and param_jacobian J = u_xi v_eta - u_eta v_xi
//      (Eq. (2.19)), parameter units^2 per index step^2.
// noexcept. Cost: ~20 flops. Symbols: docs/method.md. See also: elliptic_residual.h.
#pragma once

#include "surfgrid/smooth/surface_metric.h"

namespace sg::smooth {

struct GridMetric {
  double grid_g11 = 0, grid_g12 = 0, grid_g22 = 0; // g11, g12, g22 of (3.18)
  double param_jacobian = 0;                       // J of (2.19)
};

inline GridMetric grid_metric(const SurfaceMetric& m, double u_xi, double u_eta, double v_xi,
                              double v_eta) noexcept {
  GridMetric g;
  g.grid_g11 =
      m.surface_g11 * u_xi * u_xi + 2.0 * m.surface_g12 * u_xi * v_xi + m.surface_g22 * v_xi * v_xi;
  g.grid_g12 = m.surface_g11 * u_xi * u_eta + m.surface_g12 * (u_xi * v_eta + u_eta * v_xi) +
               m.surface_g22 * v_xi * v_eta;
  g.grid_g22 = m.surface_g11 * u_eta * u_eta + 2.0 * m.surface_g12 * u_eta * v_eta +
               m.surface_g22 * v_eta * v_eta;
  g.param_jacobian = u_xi * v_eta - u_eta * v_xi;
  return g;
}

} // namespace sg::smooth
