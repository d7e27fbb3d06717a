// elliptic_residual: the residual of the elliptic system at one node, from its 3x3 stencil.
//
// In:  NodeStencil: u and v at the 9 nodes around (i,j) (parameter units), index [a + 3 b] for
//      the node (i + a - 1, j + b - 1), or their differences from the centre (then s.u[4] = 0:
//      the solver gathers them so, in extended precision); the surface metric at the centre node
//      (surface_metric.h); control_p, control_q at the node (per index step, Eq. (3.22));
//      beltrami_scale (1 for the paper's system; 0 drops the Beltramians, which gives Winslow's
//      equations in (u,v)).
// Out: the operator N = g22 (u_xixi + P u_xi) - 2 g12 u_xieta + g11 (u_etaeta + Q u_eta) - J^2 Δ2u
//      (and likewise for v), Khamayseh & Mastin 1996 Eqs. (3.20)-(3.21) with second-order central
//      differences at unit index spacing; `diagonal` = -dN/du_centre = 2 (g11 + g22) (the metric
//      coefficients do not depend on the centre node); `scale` = the sum of the absolute values
//      of the terms; `rounding` = the rounding error the operator carries (the differences of
//      nearby (u,v) cancel: ~eps x (|g11| + |g22| + |g12|) x max|u| over the stencil), the floor
//      below which a residual means nothing. Units: model units^2 x parameter units per index
//      step^4. Every term scales as h^-4 under a uniform change h of the index spacing (with P, Q
//      ~ h^-1), which is what the multigrid's coarse levels rely on.
// noexcept. Cost: ~70 flops. Symbols: docs/method.md.
#pragma once

#include "surfgrid/smooth/grid_metric.h"

#include <cmath>

namespace sg::smooth {

struct NodeStencil {
  double u[9], v[9]; // (i + a - 1, j + b - 1) at [a + 3 b]
};

struct NodeResidual {
  double operator_u = 0, operator_v = 0; // N_u, N_v
  double diagonal = 0;                   // 2 (g11 + g22) (+ J^2 beltrami_stiffness) > 0
  double scale_u = 0, scale_v = 0;       // sums of |terms|
  double rounding_u = 0, rounding_v = 0; // the rounding level of operator_u, operator_v
  GridMetric metric;                     // g_ij and J at the node
};

/// Norms = false: operator, diagonal and metric only (scale and rounding left 0), for the sweeps
/// that only take a step (~25% fewer flops; the same bits in what is computed).
template <bool Norms = true>
inline NodeResidual elliptic_residual(const NodeStencil& s, const SurfaceMetric& m,
                                      double control_p, double control_q,
                                      double beltrami_scale = 1.0) noexcept {
  // Differences from the centre first: nearby doubles subtract exactly (Sterbenz), so the
  // second differences carry a rounding of eps x (index step x |u_xi|), not eps x |u|. Summing
  // u[5] - 2 u[4] + u[3] directly lost eps |u| and put the solver's floor ~1/h higher.
  double du[9], dv[9];
  for (int k = 0; k < 9; ++k) du[k] = s.u[k] - s.u[4], dv[k] = s.v[k] - s.v[4];
  const double u_xi = 0.5 * (du[5] - du[3]), u_eta = 0.5 * (du[7] - du[1]);
  const double v_xi = 0.5 * (dv[5] - dv[3]), v_eta = 0.5 * (dv[7] - dv[1]);
  const double u_xixi = du[5] + du[3], u_etaeta = du[7] + du[1];
  const double v_xixi = dv[5] + dv[3], v_etaeta = dv[7] + dv[1];
  const double u_xieta = 0.25 * ((du[8] - du[6]) - (du[2] - du[0]));
  const double v_xieta = 0.25 * ((dv[8] - dv[6]) - (dv[2] - dv[0]));
  NodeResidual r;
  r.metric = grid_metric(m, u_xi, u_eta, v_xi, v_eta);
  const double g11 = r.metric.grid_g11, g12 = r.metric.grid_g12, g22 = r.metric.grid_g22;
  const double jj = r.metric.param_jacobian * r.metric.param_jacobian * beltrami_scale;
  const double a_u = g22 * (u_xixi + control_p * u_xi), b_u = 2.0 * g12 * u_xieta;
  const double c_u = g11 * (u_etaeta + control_q * u_eta), d_u = jj * m.beltrami_u;
  const double a_v = g22 * (v_xixi + control_p * v_xi), b_v = 2.0 * g12 * v_xieta;
  const double c_v = g11 * (v_etaeta + control_q * v_eta), d_v = jj * m.beltrami_v;
  r.operator_u = a_u - b_u + c_u - d_u; // (3.20)
  r.operator_v = a_v - b_v + c_v - d_v; // (3.21)
  // Beside a C0 knot line the node's Beltramians move with it (SurfaceMetric::beltrami_stiffness).
  r.diagonal = 2.0 * (g11 + g22) + jj * m.beltrami_stiffness;
  if (!Norms) return r;
  r.scale_u = std::fabs(a_u) + std::fabs(b_u) + std::fabs(c_u) + std::fabs(d_u);
  r.scale_v = std::fabs(a_v) + std::fabs(b_v) + std::fabs(c_v) + std::fabs(d_v);
  // The rounding level: the kernel's own (eps x the terms, eps x the coefficients times the
  // stencil's differences) plus, for a stencil of absolute values, the quantization of unknowns
  // stored in double: the nearest doubles to the discrete solution differ from it by eps |u| / 2
  // per node, which moves the operator by up to the diagonal times that (dominant on fine
  // grids). A centre-relative stencil (s.u[4] = 0) comes from extended-precision unknowns.
  double du_max = 0, dv_max = 0;
  // fmax without the libm call (it was ~4% of a multigrid cycle): a NaN difference is skipped,
  // as fmax skips it.
  for (int k = 0; k < 9; ++k) du_max = std::fabs(du[k]) > du_max ? std::fabs(du[k]) : du_max;
  for (int k = 0; k < 9; ++k) dv_max = std::fabs(dv[k]) > dv_max ? std::fabs(dv[k]) : dv_max;
  const double eps = 2.220446049250313e-16, coef = 4.0 * (g11 + g22 + std::fabs(g12));
  const double plain = 2.0 * (g11 + g22);
  r.rounding_u = eps * (r.scale_u + coef * du_max + 0.5 * plain * std::fabs(s.u[4]));
  r.rounding_v = eps * (r.scale_v + coef * dv_max + 0.5 * plain * std::fabs(s.v[4]));
  return r;
}

} // namespace sg::smooth
