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
// Knot lines (surface_metric_in_cell): where the surface is only C1 (a rational circle's double
// knots every quarter turn, the seam of a closed circle), S_uu (S_vv) jumps across a line u = const
// (v = const), so do the Beltramians. The central second differences of the exact grid at a node
// whose stencil straddles such a line are the hat-weighted averages of the exact second
// derivatives, which jump there, while the pointwise Beltramians hold one side's value: an O(1)
// truncation error on a line of nodes (a line source), first-order accuracy. surface_metric_in_cell
// adds to the pointwise Beltramians at such a node their jump across the line times the share of
// the node's discrete operator that lies beyond it: the hat weight (1 - t)^2 / 2 beyond the
// fraction t of the way to the neighbour, per index direction, weighted by how the line cuts the
// stencil (the jump of the exact map's second derivatives across a line x = const is a n n^T with
// n = (x_xi, x_eta)). The jump is evaluated at the node's own v (u) just either side of the line.
// Exact for grid lines along the parameter lines (surfaces of revolution); otherwise the cross
// term's share is the mean of the two directions'. docs/method.md "Knot lines" has the measured
// figures (and why the flux form alone is not enough).
// Cost of surface_metric_in_cell: 2 extra evaluations per straddled line, only at nodes beside
// knot lines; a scan of the (few) lines otherwise.
// Symbols: docs/method.md "Symbol table". See also: grid_metric.h, elliptic_residual.h.
#pragma once

#include "surfgrid/nurbs/bspline.h"
#include "surfgrid/nurbs/evaluate.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sg::smooth {

struct SurfaceMetric {
  double surface_g11 = 0, surface_g12 = 0, surface_g22 = 0; // ḡ11, ḡ12, ḡ22
  double surface_jacobian = 0;                              // J̄ = sqrt(ḡ11 ḡ22 - ḡ12^2)
  double beltrami_u = 0, beltrami_v = 0;                    // Δ2u, Δ2v of (3.14)-(3.15)
  // How fast a knot line's correction of the Beltramians grows as the node moves towards the
  // line (d(share x jump)/dx0 where positive; surface_metric_in_cell): added to the node's
  // Newton diagonal (elliptic_residual.h), which the lagged Beltramians otherwise leave out.
  double beltrami_stiffness = 0;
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

/// Parameter lines across which the surface's second derivatives may jump: interior knots of
/// multiplicity >= degree - 1 (continuity C1 or less) strictly inside the domain, per direction,
/// plus the domain's ends in a direction where the grid wraps round a seam (a closed rational
/// circle is only C1 there; on a smooth seam the cell difference is merely another second-order
/// discretization).
struct KnotLines {
  std::vector<double> u, v;
  // For C0 lines (unfold_across_c0_lines): the ends of the knot spans, i.e. the distinct knots in
  // the domain and the domain's ends, per direction.
  std::vector<double> ends_u, ends_v;
  bool empty() const { return u.empty() && v.empty(); }
};

/// Whether the grid resolves the knot span on the node's side of the C0 line `line`: the node's
/// stencil [x0 + lo, x0 + hi] does not reach the span's other end. A span that lies within one
/// cell (fuselage_bare.stp faces 1-4: the nose cap's span [2, 3] between the first two rows) is
/// not resolved, and the C0 treatment is not used there: the pointwise operator and the initial
/// grid's controls hold it.
inline bool own_span_resolved(const std::vector<double>& ends, double line, double x0,
                              bool node_below, double lo, double hi) noexcept {
  const double tol = 1e-12 * std::max(1.0, std::fabs(line));
  if (node_below) {
    double end = -HUGE_VAL;
    for (double e : ends)
      if (e < line - tol) end = std::max(end, e);
    return !(x0 + lo <= end + tol);
  }
  double end = HUGE_VAL;
  for (double e : ends)
    if (e > line + tol) end = std::min(end, e);
  return !(x0 + hi >= end - tol);
}

inline std::vector<double> c1_knots(const std::vector<double>& knots, int degree, double lo,
                                    double hi) {
  std::vector<double> out;
  const double tol = 1e-12 * std::max(1.0, std::fabs(hi - lo));
  for (size_t k = 0; k < knots.size();) {
    size_t e = k;
    while (e < knots.size() && knots[e] == knots[k]) ++e;
    const int multiplicity = int(e - k);
    if (multiplicity >= std::max(1, degree - 1) && knots[k] > lo + tol && knots[k] < hi - tol)
      out.push_back(knots[k]);
    k = e;
  }
  return out;
}

/// Whether the first derivatives are continuous across the knot line x = line (x = u if along_u,
/// else v), sampled at 9 points along it: a knot of multiplicity = degree is C1 on a rational
/// circle (equal weights either side) but only C0 where the parametric speed jumps
/// (fuselage_bare.stp faces 1-4: |S_u| halves across u = 2). The correction of
/// surface_metric_in_cell's C1 correction is for jumps of the second derivatives; across a C0
/// line the Beltramians hold a line of delta functions that it does not represent, and alone it
/// made the solver diverge there (residual x1e4, then a fold of the row beside the line). C0 lines
/// are unfolded first (unfold_across_c0_lines) and then take the same correction.
inline bool first_derivatives_continuous(const nurbs::BSplineSurface& s, double line, bool along_u,
                                         double lo, double hi) {
  const double eps = 1e-9 * std::max(1.0, std::fabs(line));
  for (int k = 0; k <= 8; ++k) {
    const double t = lo + (hi - lo) * (k + 0.5) / 9.0;
    const nurbs::SurfaceDerivatives a = along_u ? nurbs::evaluate_surface(s, line - eps, t)
                                                : nurbs::evaluate_surface(s, t, line - eps);
    const nurbs::SurfaceDerivatives b = along_u ? nurbs::evaluate_surface(s, line + eps, t)
                                                : nurbs::evaluate_surface(s, t, line + eps);
    const Vec3 da = along_u ? a.s_u : a.s_v, db = along_u ? b.s_u : b.s_v;
    if (norm(da - db) > 1e-4 * std::max(norm(da), norm(db))) return false;
  }
  return true;
}

/// The interior knot lines of a surface across which its first derivatives jump (C0 lines,
/// first_derivatives_continuous), c0 = true, or those across which they are continuous and only
/// the second derivatives may jump (C1 lines), c0 = false.
inline KnotLines knot_lines_of_continuity(const nurbs::BSplineSurface& s, double u_min,
                                          double u_max, double v_min, double v_max, bool c0) {
  KnotLines k;
  k.u = c1_knots(s.knots_u, s.degree_u, u_min, u_max);
  k.v = c1_knots(s.knots_v, s.degree_v, v_min, v_max);
  auto keep = [&](std::vector<double>& lines, bool along_u) {
    std::vector<double> kept;
    for (double line : lines)
      if (c0 != (along_u ? first_derivatives_continuous(s, line, true, v_min, v_max)
                         : first_derivatives_continuous(s, line, false, u_min, u_max)))
        kept.push_back(line);
    lines.swap(kept);
  };
  keep(k.u, true);
  keep(k.v, false);
  return k;
}

inline KnotLines c1_knot_lines(const nurbs::BSplineSurface& s, double u_min, double u_max,
                               double v_min, double v_max, bool seam_u, bool seam_v) {
  // C0 lines are not here: they are unfolded first and passed separately (surface_metric_in_cell).
  KnotLines k = knot_lines_of_continuity(s, u_min, u_max, v_min, v_max, false);
  if (seam_u) k.u.push_back(u_min), k.u.push_back(u_max);
  if (seam_v) k.v.push_back(v_min), k.v.push_back(v_max);
  return k;
}

/// The share of a central second difference from a node towards a neighbour at offset `d`
/// (parameter difference, index step 1) that lies beyond a line at offset `k` from the node:
/// the hat function's weight (1 - t)^2 / 2 beyond t = k / d (t clamped to [0, 1]: a node that
/// sits on the line, or numerically just past it but evaluated on this side, gives 1/2); 0 if the
/// neighbour is on the node's side of the line.
inline double beyond_weight(double k, double d) noexcept {
  if (d == 0 || (d > 0 && k >= d) || (d < 0 && k <= d)) return 0.0;
  const double t = std::min(std::max(k / d, 0.0), 1.0);
  return 0.5 * (1 - t) * (1 - t);
}

/// Across a C0 line x = const (dir 0: x = u, y = v; dir 1: x = v, y = u): the far side's
/// derivative across the line in the near side's terms, S_x(far) ~ a S_x(near) + b S_y (S_y, along
/// the line, is continuous across it), by least squares in the near side's metric. False if
/// degenerate.
inline bool c0_unfolding(const nurbs::SurfaceDerivatives& near_d,
                         const nurbs::SurfaceDerivatives& far_d, int dir, double& a,
                         double& b) noexcept {
  const Vec3 near = dir == 0 ? near_d.s_u : near_d.s_v, far = dir == 0 ? far_d.s_u : far_d.s_v;
  const Vec3 along = dir == 0 ? near_d.s_v : near_d.s_u;
  const double nn = dot(near, near), na = dot(near, along), aa = dot(along, along);
  const double det = nn * aa - na * na;
  if (!(det > 0)) return false;
  const double nf = dot(near, far), af = dot(along, far);
  a = (aa * nf - na * af) / det, b = (nn * af - na * nf) / det;
  return std::isfinite(a) && std::isfinite(b) && a > 0;
}

/// The surface metric at the node (u,v) with derivatives d, corrected for the knot lines its
/// stencil straddles (see the top of this file). u9, v9: the node's 3x3 stencil stored [a + 3 b]
/// (elliptic_residual.h's NodeStencil layout), absolute or relative to the centre (only
/// differences from index 4 are used). `eval(u, v)` returns the surface derivatives at any
/// parameter (wrapping seams as the caller's sampler does). c0: C0 lines (with the stencil
/// already unfolded across them): the far side's Beltramians are converted to the node's side's
/// parameters. On C1 and C0 lines alike, the rate at which the share grows as the node moves
/// towards the line goes to beltrami_stiffness (the lagged Beltramians leave it out of the Newton
/// step: fuselage_bare face 5 with t200 tanh sides diverged under SOR's omega 1.85 without it
/// across its C0 line; faces 1-2, C1 line u = 1 between nose and cylinder, grew 1.5x per cycle).
template <class Eval>
SurfaceMetric surface_metric_in_cell(const nurbs::SurfaceDerivatives& d, double u, double v,
                                     const double* u9, const double* v9, const KnotLines& knots,
                                     Eval&& eval, const KnotLines& c0 = KnotLines{}) {
  SurfaceMetric m = surface_metric(d);
  if ((knots.empty() && c0.empty()) || !(m.surface_jacobian > 0)) return m;
  const double u_xi = 0.5 * (u9[5] - u9[3]), u_eta = 0.5 * (u9[7] - u9[1]);
  const double v_xi = 0.5 * (v9[5] - v9[3]), v_eta = 0.5 * (v9[7] - v9[1]);
  // Grid metric (3.18) of the node.
  const double a = m.surface_g11, b = m.surface_g12, c = m.surface_g22;
  const double g11 = a * u_xi * u_xi + 2 * b * u_xi * v_xi + c * v_xi * v_xi;
  const double g12 = a * u_xi * u_eta + b * (u_xi * v_eta + u_eta * v_xi) + c * v_xi * v_eta;
  const double g22 = a * u_eta * u_eta + 2 * b * u_eta * v_eta + c * v_eta * v_eta;
  const double width = 1e-9;
  for (int dir = 0; dir < 2; ++dir) {
    const std::vector<double>& lines = dir == 0 ? knots.u : knots.v;
    const double* x9 = dir == 0 ? u9 : v9;
    const double x0 = dir == 0 ? u : v;
    const double x_xi = dir == 0 ? u_xi : v_xi, x_eta = dir == 0 ? u_eta : v_eta;
    const double dm_xi = x9[3] - x9[4], dp_xi = x9[5] - x9[4];
    const double dm_eta = x9[1] - x9[4], dp_eta = x9[7] - x9[4];
    const double lo = std::min({dm_xi, dp_xi, dm_eta, dp_eta, 0.0});
    const double hi = std::max({dm_xi, dp_xi, dm_eta, dp_eta, 0.0});
    const std::vector<double>& c0_lines = dir == 0 ? c0.u : c0.v;
    for (size_t n = 0; n < lines.size() + c0_lines.size(); ++n) {
      const bool is_c0 = n >= lines.size();
      const double line = is_c0 ? c0_lines[n - lines.size()] : lines[n];
      const double k = line - x0;
      if (!(k > lo && k < hi)) continue; // the stencil does not reach the line
      // The one-sided limits of the Beltramians on the line, at the node's other parameter.
      const double eps = width * std::max(1.0, std::fabs(line));
      const nurbs::SurfaceDerivatives d_below =
          dir == 0 ? eval(line - eps, v) : eval(u, line - eps);
      const nurbs::SurfaceDerivatives d_above =
          dir == 0 ? eval(line + eps, v) : eval(u, line + eps);
      SurfaceMetric below = surface_metric(d_below), above = surface_metric(d_above);
      // Which side the node's own (pointwise) value belongs to: the sign of k, but for a node on
      // the line (or within rounding of it) the evaluator's span choice, which may be either.
      const double to_below =
          std::fabs(m.beltrami_u - below.beltrami_u) + std::fabs(m.beltrami_v - below.beltrami_v);
      const double to_above =
          std::fabs(m.beltrami_u - above.beltrami_u) + std::fabs(m.beltrami_v - above.beltrami_v);
      const bool node_below = std::fabs(k) > 1e-6 * (hi - lo) ? k > 0 : to_below <= to_above;
      if (is_c0 &&
          !own_span_resolved(dir == 0 ? c0.ends_u : c0.ends_v, line, x0, node_below, lo, hi))
        continue;
      const SurfaceMetric& near_m = node_below ? below : above;
      SurfaceMetric far_m = node_below ? above : below;
      // Across a C0 line the far side's Beltramians are in its own parameters: in those of the
      // node's side (x' = k + a (x - k), y' = y + b (x - k), unfold_across_c0_lines) they are
      // B_x / a and (B_y + b B_x) / a^2 (J̄_near^2 Δx', J̄_near^2 Δy', with J̄_far = a J̄_near).
      if (is_c0) {
        double a, b;
        if (!c0_unfolding(node_below ? d_below : d_above, node_below ? d_above : d_below, dir, a,
                          b))
          continue;
        double& bx = dir == 0 ? far_m.beltrami_u : far_m.beltrami_v;
        double& by = dir == 0 ? far_m.beltrami_v : far_m.beltrami_u;
        const double nx = bx / a, ny = (by + b * bx) / (a * a);
        bx = nx, by = ny;
      }
      // The neighbours beyond the line: on the far side, per index direction.
      auto far_weight = [&](double dm, double dp) {
        const double d = node_below ? std::max(dm, dp) : std::min(dm, dp);
        return (node_below ? d > 0 : d < 0) ? beyond_weight(k, d) : 0.0;
      };
      const double w_xi = far_weight(dm_xi, dp_xi), w_eta = far_weight(dm_eta, dp_eta);
      if (w_xi == 0 && w_eta == 0) continue;
      // The jump of the second derivatives across the line x = line is a n n^T with n the
      // line's normal in index space, (x_xi, x_eta): its share in the discrete operator
      // g22 (.)_xixi - 2 g12 (.)_xieta + g11 (.)_etaeta relative to the pointwise one.
      const double full = g22 * x_xi * x_xi - 2 * g12 * x_xi * x_eta + g11 * x_eta * x_eta;
      if (!(std::fabs(full) > 0)) continue;
      const double share = (g22 * x_xi * x_xi * w_xi + g11 * x_eta * x_eta * w_eta -
                            2 * g12 * x_xi * x_eta * 0.5 * (w_xi + w_eta)) /
                           full;
      const double jump_u = far_m.beltrami_u - near_m.beltrami_u;
      const double jump_v = far_m.beltrami_v - near_m.beltrami_v;
      if (!std::isfinite(jump_u) || !std::isfinite(jump_v)) continue;
      m.beltrami_u += share * jump_u;
      m.beltrami_v += share * jump_v;
      // d(hat weight beyond)/dx0 = (1 - t)^2 / d per direction (t = k / d, both move with x0).
      auto weight_rate = [&](double dm, double dp) {
        const double dd = node_below ? std::max(dm, dp) : std::min(dm, dp);
        if (node_below ? !(dd > 0) : !(dd < 0)) return 0.0;
        const double w = beyond_weight(k, dd);
        return w > 0 ? 2.0 * w / dd : 0.0;
      };
      const double r_xi = weight_rate(dm_xi, dp_xi), r_eta = weight_rate(dm_eta, dp_eta);
      const double rate = (g22 * x_xi * x_xi * r_xi + g11 * x_eta * x_eta * r_eta -
                           2 * g12 * x_xi * x_eta * 0.5 * (r_xi + r_eta)) /
                          full;
      const double stiff = rate * (dir == 0 ? jump_u : jump_v);
      if (std::isfinite(stiff)) m.beltrami_stiffness += std::fabs(stiff);
    }
  }
  return m;
}

/// C0 knot lines (knot_lines_of_continuity with c0 = true): S_u jumps across a line u = k (S_v
/// across v = k), so a central difference that straddles it mixes two parametrizations: the exact
/// map of a smooth 3D grid has a kink there, and the Beltramians a line of delta functions that no
/// pointwise value holds. unfold_across_c0_lines re-expresses each stencil neighbour beyond such a
/// line in the parametrization of the node's own side, keeping its 3D offset to first order: the
/// part beyond the line, (x_nb - k) S_x(far), becomes (x_nb - k)(a S_x(near) + b S_y) (S_y, along
/// the line, is continuous across it; a, b by least squares in the near side's metric), i.e.
/// dx += (a - 1)(x_nb - k), dy += b (x_nb - k). The discrete operator then sees the surface's own
/// (smooth) 3D spacing at the line, and it stays continuous as a node crosses the line (the
/// roles of near and far swap, the 3D offsets are the same). Exact for a surface that is
/// piecewise linear in the parameters on either side. u9, v9 as for surface_metric_in_cell; d:
/// the derivatives at the node (which side a node on the line belongs to). Cost: 2 evaluations
/// per straddled line, only at nodes beside C0 lines.
template <class Eval>
void unfold_across_c0_lines(const nurbs::SurfaceDerivatives& d, double u, double v, double* u9,
                            double* v9, const KnotLines& c0, Eval&& eval) {
  for (int dir = 0; dir < 2; ++dir) {
    const std::vector<double>& lines = dir == 0 ? c0.u : c0.v;
    double* x9 = dir == 0 ? u9 : v9; // across the line
    double* y9 = dir == 0 ? v9 : u9; // along it
    const double x0 = dir == 0 ? u : v;
    double lo = 0, hi = 0;
    for (int e = 0; e < 9; ++e) lo = std::min(lo, x9[e] - x9[4]), hi = std::max(hi, x9[e] - x9[4]);
    for (double line : lines) {
      const double k = line - x0;
      if (!(k >= lo && k <= hi) || lo == hi) continue; // the stencil does not reach the line
      const double eps = 1e-9 * std::max(1.0, std::fabs(line));
      const nurbs::SurfaceDerivatives below = dir == 0 ? eval(line - eps, v) : eval(u, line - eps);
      const nurbs::SurfaceDerivatives above = dir == 0 ? eval(line + eps, v) : eval(u, line + eps);
      const Vec3 across_node = dir == 0 ? d.s_u : d.s_v;
      const Vec3 across_below = dir == 0 ? below.s_u : below.s_v;
      const Vec3 across_above = dir == 0 ? above.s_u : above.s_v;
      // The node's side: the sign of k, but for a node on the line (within rounding) the side
      // the evaluator took its derivatives from.
      const bool node_below =
          std::fabs(k) > 1e-9 * (hi - lo)
              ? k > 0
              : norm(across_node - across_below) <= norm(across_node - across_above);
      if (!own_span_resolved(dir == 0 ? c0.ends_u : c0.ends_v, line, x0, node_below, lo, hi))
        continue;
      double a, b;
      if (!c0_unfolding(node_below ? below : above, node_below ? above : below, dir, a, b))
        continue;
      for (int e = 0; e < 9; ++e) {
        if (e == 4) continue;
        const double beyond = (x9[e] - x9[4]) - k; // signed offset of the neighbour past the line
        if (node_below ? !(beyond > 0) : !(beyond < 0)) continue;
        x9[e] += (a - 1.0) * beyond;
        y9[e] += b * beyond;
      }
    }
  }
}

} // namespace sg::smooth
