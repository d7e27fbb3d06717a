#include "surfgrid/nurbs/project.h"

#include "surfgrid/nurbs/basis.h"
#include "surfgrid/nurbs/evaluate.h"

#include <algorithm>
#include <cmath>

namespace sg::nurbs {
namespace {

constexpr int kSampleCap = 256; // samples per direction on the stack
constexpr int kStartCap = 8;    // Newton starts on the stack

// One parameter direction: its domain and whether it wraps.
struct Direction {
  double first, last;
  bool periodic;
  double tolerance; // converged when a step is below this

  Direction(double f, double l, bool p, double relative) : first(f), last(l), periodic(p) {
    // A step below one ulp of the parameter values cannot be taken, so the tolerance is never
    // tighter than a few ulps (knots near 1000 with a unit domain, for instance).
    const double ulp = std::nextafter(std::max(std::abs(f), std::abs(l)), HUGE_VAL) -
                       std::max(std::abs(f), std::abs(l));
    tolerance = std::max(relative * (l - f), 4 * ulp);
  }
  double width() const { return last - first; }
  double put_inside(double t) const { return wrap_parameter(t, first, last, periodic); }
  // A bound is active when the parameter sits on it and the gradient g of f points outward.
  bool held(double t, double g) const {
    return !periodic && ((t <= first && g > 0) || (t >= last && g < 0));
  }
};

// Coarse sample parameters: (degree + 1) per non-empty knot span plus the last parameter, or a
// uniform spread when that would exceed max_samples. Returns the count written to out.
int sample_parameters(int degree, const std::vector<double>& knots, int pole_count, int max_samples,
                      double* out) noexcept {
  max_samples = std::clamp(max_samples, 8, kSampleCap);
  const double first = knots[degree], last = knots[pole_count];
  int spans = 0;
  for (int s = degree; s < pole_count; ++s)
    if (knots[s + 1] > knots[s]) ++spans;
  int per_span = std::max(2, degree + 1);
  if (spans * per_span + 1 > max_samples) per_span = (max_samples - 1) / std::max(spans, 1);
  if (per_span < 1 || spans * per_span + 1 < 8) {
    const int n = per_span < 1 ? max_samples : 8;
    for (int k = 0; k < n; ++k) out[k] = first + (last - first) * k / (n - 1);
    return n;
  }
  int count = 0;
  for (int s = degree; s < pole_count; ++s) {
    const double a = knots[s], b = knots[s + 1];
    if (!(b > a)) continue;
    for (int j = 0; j < per_span; ++j) out[count++] = a + (b - a) * j / per_span;
  }
  out[count++] = last;
  return count;
}

// The best `cap` candidates (smallest squared distance), kept sorted.
struct BestStarts {
  int cap, count = 0;
  double f[kStartCap];
  double a[kStartCap], b[kStartCap];
  explicit BestStarts(int c) : cap(std::clamp(c, 1, kStartCap)) {}
  void offer(double fv, double av, double bv) {
    if (count == cap && fv >= f[count - 1]) return;
    int k = count < cap ? count++ : count - 1;
    while (k > 0 && f[k - 1] > fv) {
      f[k] = f[k - 1], a[k] = a[k - 1], b[k] = b[k - 1];
      --k;
    }
    f[k] = fv, a[k] = av, b[k] = bv;
  }
};

// ---- surface -------------------------------------------------------------------------------

SurfaceProjection newton_surface(const BSplineSurface& s, Vec3 p, double u, double v,
                                 const ProjectOptions& o) noexcept {
  const Direction du_dir(s.u_first(), s.u_last(), s.periodic_u, o.parameter_tolerance);
  const Direction dv_dir(s.v_first(), s.v_last(), s.periodic_v, o.parameter_tolerance);
  u = du_dir.put_inside(std::isfinite(u) ? u : s.u_first());
  v = dv_dir.put_inside(std::isfinite(v) ? v : s.v_first());
  SurfaceDerivatives d = evaluate_surface(s, u, v);
  Vec3 r = d.s - p;
  double f = dot(r, r);
  SurfaceProjection out;
  for (int it = 0; it < o.max_iterations; ++it) {
    ++out.iterations;
    const double gu = dot(r, d.s_u), gv = dot(r, d.s_v);
    const double guu = dot(d.s_u, d.s_u), guv = dot(d.s_u, d.s_v), gvv = dot(d.s_v, d.s_v);
    // Hessian of f/2 (P&T Eq. (6.7) with the r.S'' terms).
    const double a = guu + dot(r, d.s_uu), b = guv + dot(r, d.s_uv), c = gvv + dot(r, d.s_vv);
    const bool hold_u = du_dir.held(u, gu), hold_v = dv_dir.held(v, gv);
    double step_u = 0, step_v = 0;
    if (hold_u && hold_v) {
      out.converged = true; // a corner with the gradient pointing out of the domain
      break;
    } else if (hold_u) {
      const double cc = c > 0 ? c : gvv;
      if (cc > 0) step_v = -gv / cc;
    } else if (hold_v) {
      const double aa = a > 0 ? a : guu;
      if (aa > 0) step_u = -gu / aa;
    } else {
      double det = a * c - b * b;
      double ha = a, hb = b, hc = c;
      if (!(a > 0 && det > 1e-12 * a * c)) { // not positive definite: Gauss-Newton
        ha = guu, hb = guv, hc = gvv;
        det = ha * hc - hb * hb;
      }
      if (det > 0) {
        step_u = -(hc * gu - hb * gv) / det;
        step_v = -(ha * gv - hb * gu) / det;
      } else if (guu + gvv > 0) { // degenerate (a pole of the surface): steepest descent
        step_u = -gu / (guu + gvv);
        step_v = -gv / (guu + gvv);
      }
    }
    // Never jump further than half the domain in one step: far steps only come from a
    // badly conditioned matrix, and the line search would waste evaluations on them.
    const double scale = std::max(std::abs(step_u) / (0.5 * du_dir.width()),
                                  std::abs(step_v) / (0.5 * dv_dir.width()));
    if (scale > 1) step_u /= scale, step_v /= scale;

    // Backtracking line search on f (keeps the iteration monotone, so it cannot cycle).
    bool accepted = false;
    double taken_u = 0, taken_v = 0;
    for (int ls = 0; ls < 40 && (step_u != 0 || step_v != 0); ++ls) {
      double un = u + step_u, vn = v + step_v;
      if (!du_dir.periodic) un = std::clamp(un, du_dir.first, du_dir.last);
      if (!dv_dir.periodic) vn = std::clamp(vn, dv_dir.first, dv_dir.last);
      taken_u = un - u, taken_v = vn - v;
      un = du_dir.put_inside(un), vn = dv_dir.put_inside(vn);
      const SurfaceDerivatives dn = evaluate_surface(s, un, vn);
      const Vec3 rn = dn.s - p;
      const double fn = dot(rn, rn);
      // Near the minimum f is flat to rounding (a foot point error e changes f by ~e^2), so a
      // short full Newton step is taken without the decrease test.
      const bool newton_region = ls == 0 && std::abs(step_u) <= 1e-6 * du_dir.width() &&
                                 std::abs(step_v) <= 1e-6 * dv_dir.width();
      if (fn <= f || newton_region) {
        u = un, v = vn, d = dn, r = rn, f = fn;
        accepted = true;
        break;
      }
      step_u *= 0.5, step_v *= 0.5;
    }
    if (!accepted) {
      // No decrease at any step length: f is at its minimum to rounding, provided the gradient
      // (in the free directions) is small relative to |r| |S_u|.
      const double rr = std::sqrt(f);
      const bool small_u = hold_u || std::abs(gu) <= 1e-8 * rr * std::sqrt(guu);
      const bool small_v = hold_v || std::abs(gv) <= 1e-8 * rr * std::sqrt(gvv);
      out.converged = small_u && small_v;
      break;
    }
    if (std::abs(taken_u) <= du_dir.tolerance && std::abs(taken_v) <= dv_dir.tolerance) {
      out.converged = true;
      break;
    }
    // Where a parameter is ill-conditioned (near a collapsed edge |S_u| -> 0) rounding in the
    // gradient keeps the parameter step above the tolerance, yet the point no longer moves:
    // the step measured in model units, against the surface's extent, decides then.
    const double model_step = norm(taken_u * d.s_u + taken_v * d.s_v);
    const double extent = norm(d.s_u) * du_dir.width() + norm(d.s_v) * dv_dir.width();
    if (model_step <= o.parameter_tolerance * extent) {
      out.converged = true;
      break;
    }
  }
  out.u = u, out.v = v, out.point = d.s, out.distance = std::sqrt(f);
  return out;
}

SurfaceProjection robust_surface(const BSplineSurface& s, Vec3 p,
                                 const ProjectOptions& o) noexcept {
  double us[kSampleCap], vs[kSampleCap];
  const int nu = sample_parameters(s.degree_u, s.knots_u, s.poles_u, o.max_samples, us);
  const int nv = sample_parameters(s.degree_v, s.knots_v, s.poles_v, o.max_samples, vs);
  BestStarts best(o.starts);
  // Points only, with the basis computed once per sample column and row (the sampling dominated
  // the robust start's cost when it called evaluate_surface per sample: ~4x slower).
  const int p_u = s.degree_u, p_v = s.degree_v;
  int span_u[kSampleCap];
  double basis_u[kSampleCap][kMaxDegree + 1];
  for (int i = 0; i < nu; ++i) {
    span_u[i] = find_span(p_u, s.knots_u, s.poles_u, us[i]);
    basis_derivatives(p_u, s.knots_u, span_u[i], us[i], 0, basis_u[i]);
  }
  const bool rational = s.rational();
  for (int j = 0; j < nv; ++j) {
    const int span_v = find_span(p_v, s.knots_v, s.poles_v, vs[j]);
    double basis_v[kMaxDegree + 1];
    basis_derivatives(p_v, s.knots_v, span_v, vs[j], 0, basis_v);
    for (int i = 0; i < nu; ++i) {
      Vec3 sum;
      double wsum = 0;
      for (int b = 0; b <= p_v; ++b) {
        const int row = (span_v - p_v + b) * s.poles_u;
        for (int a = 0; a <= p_u; ++a) {
          const int k = row + span_u[i] - p_u + a;
          const double n = basis_u[i][a] * basis_v[b] * (rational ? s.weights[k] : 1.0);
          sum += n * s.poles[k];
          wsum += n;
        }
      }
      const Vec3 r = sum / wsum - p;
      best.offer(dot(r, r), us[i], vs[j]);
    }
  }
  SurfaceProjection winner;
  int iterations = 0;
  for (int k = 0; k < best.count; ++k) {
    const SurfaceProjection trial = newton_surface(s, p, best.a[k], best.b[k], o);
    iterations += trial.iterations;
    if (trial.distance < winner.distance ||
        (trial.distance == winner.distance && trial.converged && !winner.converged))
      winner = trial;
  }
  winner.iterations = iterations;
  return winner;
}

// ---- curve ---------------------------------------------------------------------------------

CurveProjection newton_curve(const BSplineCurve& c, Vec3 p, double t,
                             const ProjectOptions& o) noexcept {
  const Direction dir(c.first_parameter(), c.last_parameter(), c.periodic, o.parameter_tolerance);
  t = dir.put_inside(std::isfinite(t) ? t : dir.first);
  CurveDerivatives d = evaluate_curve(c, t);
  Vec3 r = d.c - p;
  double f = dot(r, r);
  CurveProjection out;
  for (int it = 0; it < o.max_iterations; ++it) {
    ++out.iterations;
    const double g = dot(r, d.c_t), gg = dot(d.c_t, d.c_t);
    const double h = gg + dot(r, d.c_tt); // P&T Eq. (6.3) Newton denominator
    if (dir.held(t, g)) {
      out.converged = true;
      break;
    }
    double step = 0;
    if (h > 0)
      step = -g / h;
    else if (gg > 0)
      step = -g / gg;
    step = std::clamp(step, -0.5 * dir.width(), 0.5 * dir.width());
    bool accepted = false;
    double taken = 0;
    for (int ls = 0; ls < 40 && step != 0; ++ls) {
      double tn = t + step;
      if (!dir.periodic) tn = std::clamp(tn, dir.first, dir.last);
      taken = tn - t;
      tn = dir.put_inside(tn);
      const CurveDerivatives dn = evaluate_curve(c, tn);
      const Vec3 rn = dn.c - p;
      const double fn = dot(rn, rn);
      if (fn <= f || (ls == 0 && std::abs(step) <= 1e-6 * dir.width())) {
        t = tn, d = dn, r = rn, f = fn;
        accepted = true;
        break;
      }
      step *= 0.5;
    }
    if (!accepted) {
      out.converged = std::abs(g) <= 1e-8 * std::sqrt(f) * std::sqrt(gg);
      break;
    }
    if (std::abs(taken) <= dir.tolerance) {
      out.converged = true;
      break;
    }
  }
  out.t = t, out.point = d.c, out.distance = std::sqrt(f);
  return out;
}

CurveProjection robust_curve(const BSplineCurve& c, Vec3 p, const ProjectOptions& o) noexcept {
  double ts[kSampleCap];
  const int n = sample_parameters(c.degree, c.knots, c.pole_count(), o.max_samples, ts);
  BestStarts best(o.starts);
  for (int i = 0; i < n; ++i) {
    const Vec3 r = curve_point(c, ts[i]) - p;
    best.offer(dot(r, r), ts[i], 0);
  }
  CurveProjection winner;
  int iterations = 0;
  for (int k = 0; k < best.count; ++k) {
    const CurveProjection trial = newton_curve(c, p, best.a[k], o);
    iterations += trial.iterations;
    if (trial.distance < winner.distance ||
        (trial.distance == winner.distance && trial.converged && !winner.converged))
      winner = trial;
  }
  winner.iterations = iterations;
  return winner;
}

} // namespace

SurfaceProjection project_point(const BSplineSurface& surface, Vec3 p,
                                const ProjectOptions& options) noexcept {
  if (!is_finite(p)) return {};
  return robust_surface(surface, p, options);
}

SurfaceProjection project_point(const BSplineSurface& surface, Vec3 p, double u0, double v0,
                                const ProjectOptions& options) noexcept {
  if (!is_finite(p)) return {};
  if (!std::isfinite(u0) || !std::isfinite(v0)) return robust_surface(surface, p, options);
  SurfaceProjection hinted = newton_surface(surface, p, u0, v0, options);
  if (hinted.converged) return hinted;
  SurfaceProjection robust = robust_surface(surface, p, options);
  robust.iterations += hinted.iterations;
  return robust.distance <= hinted.distance ? robust : hinted;
}

CurveProjection project_point(const BSplineCurve& curve, Vec3 p,
                              const ProjectOptions& options) noexcept {
  if (!is_finite(p)) return {};
  return robust_curve(curve, p, options);
}

CurveProjection project_point(const BSplineCurve& curve, Vec3 p, double t0,
                              const ProjectOptions& options) noexcept {
  if (!is_finite(p)) return {};
  if (!std::isfinite(t0)) return robust_curve(curve, p, options);
  CurveProjection hinted = newton_curve(curve, p, t0, options);
  if (hinted.converged) return hinted;
  CurveProjection robust = robust_curve(curve, p, options);
  robust.iterations += hinted.iterations;
  return robust.distance <= hinted.distance ? robust : hinted;
}

} // namespace sg::nurbs
