#include "surfgrid/nurbs/project.h"

#include "surfgrid/nurbs/basis.h"
#include "surfgrid/nurbs/evaluate.h"

#include <algorithm>
#include <cmath>

namespace sg::nurbs {
namespace {

constexpr int kStartCap = 8; // Newton starts on the stack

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

// Coarse sample parameters: every non-empty knot span gets `per_span` samples (its start, which is
// the knot itself, so creases are sampled, and interior points), plus the last parameter.
// per_span = max(3, degree + 1), lowered to fit max_samples but never below 2: a span is never
// skipped, however many there are (the caller's storage grows then). Few spans: a uniform spread
// of at least 8 samples is added on top.
void sample_parameters(int degree, const std::vector<double>& knots, int pole_count,
                       int max_samples, std::vector<double>& out) {
  max_samples = std::max(max_samples, 8);
  const double first = knots[degree], last = knots[pole_count];
  int spans = 0;
  for (int s = degree; s < pole_count; ++s)
    if (knots[s + 1] > knots[s]) ++spans;
  // Up to 32 samples per direction are spread over the spans: a point on the surface then has a
  // sample in its basin even where the spans are long in model units (cone_bspline.igs: 4 spans
  // of ~20000 mm around, 3 samples per span missed the basin of half of the points).
  const int target = std::min(max_samples, 32);
  int per_span = std::max({3, degree + 1, (target - 1) / std::max(spans, 1)});
  if (spans * per_span + 1 > max_samples) per_span = (max_samples - 1) / std::max(spans, 1);
  per_span = std::max(per_span, 2);
  out.clear();
  for (int s = degree; s < pole_count; ++s) {
    const double a = knots[s], b = knots[s + 1];
    if (!(b > a)) continue;
    for (int j = 0; j < per_span; ++j) out.push_back(a + (b - a) * j / per_span);
  }
  out.push_back(last);
  if (out.size() < 8) {
    for (int k = 1; k < 8; ++k) out.push_back(first + (last - first) * k / 8);
    std::sort(out.begin(), out.end());
  }
}

// The best `cap` candidates (smallest squared distance), kept sorted. Candidates at the same
// point (a collapsed edge, where a whole row of samples maps to one pole) are kept once, so the
// starts are distinct points.
struct BestStarts {
  int cap, count = 0;
  double f[kStartCap];
  double a[kStartCap], b[kStartCap];
  Vec3 q[kStartCap];
  explicit BestStarts(int c) : cap(std::clamp(c, 1, kStartCap)) {}
  void offer(double fv, double av, double bv, Vec3 qv = {}) {
    if (count == cap && fv >= f[count - 1]) return;
    for (int k = 0; k < count; ++k) {
      const Vec3 e = q[k] - qv;
      if (dot(e, e) <= 1e-20 * (f[k] + fv)) {
        if (fv < f[k]) f[k] = fv; // same point; keep the one slot
        return;
      }
    }
    int k = count < cap ? count++ : count - 1;
    while (k > 0 && f[k - 1] > fv) {
      f[k] = f[k - 1], a[k] = a[k - 1], b[k] = b[k - 1], q[k] = q[k - 1];
      --k;
    }
    f[k] = fv, a[k] = av, b[k] = bv, q[k] = qv;
  }
};

// ---- surface -------------------------------------------------------------------------------

// A crease is an interior knot of multiplicity >= degree: the surface is only C0 across it, so
// its derivatives jump and Newton's quadratic model is wrong across it. Newton therefore runs
// inside one crease-free box [lo, hi] at a time, with one-sided derivatives on its sides.
// crease_box: the box of parameter t in one direction (t on a crease: the box to its right,
// except t = last). Linear in the knot count, no allocation.
void crease_box(int degree, const std::vector<double>& knots, int pole_count, double t, double& lo,
                double& hi) noexcept {
  const double first = knots[degree], last = knots[pole_count];
  lo = first, hi = last;
  for (int i = degree + 1; i < pole_count;) {
    int m = 1;
    while (i + m < pole_count && knots[i + m] == knots[i]) ++m;
    const double k = knots[i];
    if (m >= degree && k > first && k < last) {
      if (k <= t || t >= last)
        lo = std::max(lo, k);
      else
        hi = std::min(hi, k);
    }
    i += m;
  }
  if (!(hi > lo)) lo = first, hi = last; // cannot happen for valid knots; be safe
}

// The box Newton runs in, for one direction: [lo, hi] inside the domain [first, last].
struct Box {
  double lo, hi;
  double first, last;
  bool periodic; // the whole periodic domain (no creases): wraps
  bool interior_lo() const { return lo > first; }
  bool interior_hi() const { return hi < last; }
  bool held(double t, double g) const {
    return !periodic && ((t <= lo && g > 0) || (t >= hi && g < 0));
  }
  // Parameter to evaluate at: on the upper side of an interior box, one ulp inside, so the
  // derivatives are the one-sided ones of this box (evaluate_surface takes the right span).
  double eval(double t) const { return t >= hi && interior_hi() ? std::nextafter(hi, lo) : t; }
  double put_inside(double t) const {
    return periodic ? wrap_parameter(t, first, last, true) : std::clamp(t, lo, hi);
  }
};

Box make_box(int degree, const std::vector<double>& knots, int pole_count, bool periodic,
             double t) noexcept {
  Box b;
  b.first = knots[degree], b.last = knots[pole_count];
  crease_box(degree, knots, pole_count, t, b.lo, b.hi);
  b.periodic = periodic && b.lo == b.first && b.hi == b.last;
  return b;
}

SurfaceDerivatives evaluate_in(const BSplineSurface& s, const Box& bu, const Box& bv, double u,
                               double v) noexcept {
  return evaluate_surface(s, bu.eval(u), bv.eval(v));
}

// The step of one Newton iteration for f/2 = |S - p|^2 / 2 from (u, v) in the boxes bu x bv, with
// the gradient (gu, gv) = r.(S_u, S_v); a held direction (hold_u, hold_v, not both) stays put.
// Gauss-Newton where the Hessian is not positive definite, steepest descent at a pole; no step
// (0, 0) when there is none.
void newton_step(const SurfaceDerivatives& d, Vec3 r, const Box& bu, const Box& bv, double u,
                 double v, double gu, double gv, bool hold_u, bool hold_v, double& step_u,
                 double& step_v) noexcept {
  const double guu = dot(d.s_u, d.s_u), guv = dot(d.s_u, d.s_v), gvv = dot(d.s_v, d.s_v);
  // Hessian of f/2 (P&T Eq. (6.7) with the r.S'' terms).
  const double a = guu + dot(r, d.s_uu), b = guv + dot(r, d.s_uv), c = gvv + dot(r, d.s_vv);
  step_u = 0, step_v = 0;
  if (hold_u) {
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
      // The model's minimum lies beyond one side of the box (typically a crease the foot
      // point sits on): take that side, and the model's minimum along it for the other
      // parameter, instead of a scaled-down step (which converges only linearly there).
      const bool out_u = !bu.periodic && (u + step_u > bu.hi || u + step_u < bu.lo);
      const bool out_v = !bv.periodic && (v + step_v > bv.hi || v + step_v < bv.lo);
      if (out_u && !out_v) {
        step_u = std::clamp(u + step_u, bu.lo, bu.hi) - u;
        step_v = -(gv + hb * step_u) / hc;
      } else if (out_v && !out_u) {
        step_v = std::clamp(v + step_v, bv.lo, bv.hi) - v;
        step_u = -(gu + hb * step_v) / ha;
      }
    } else if (guu + gvv > 0) { // degenerate (a pole of the surface): steepest descent
      step_u = -gu / (guu + gvv);
      step_v = -gv / (guu + gvv);
    }
  }
}

// Where the parametrisation degenerates at a side of the box (S_u -> 0 at a crease of a rational
// patch: f ~ (hi - u)^4), Newton approaches that side only linearly. When the step heads for a
// side and covers at least a third of the way, the side itself is tried first: true, with u, v,
// d, r, f moved there and the step taken in taken_u, taken_v, when it lowers f.
bool step_to_side(const BSplineSurface& s, Vec3 p, const Box& bu, const Box& bv, bool hold_u,
                  bool hold_v, double step_u, double step_v, double& u, double& v,
                  SurfaceDerivatives& d, Vec3& r, double& f, double& taken_u,
                  double& taken_v) noexcept {
  double un = u + step_u, vn = v + step_v;
  bool snapped = false;
  const auto snap = [&](const Box& b, double t, double step, double& tn) {
    if (b.periodic || step == 0) return;
    const double side = step > 0 ? b.hi : b.lo;
    const double gap = std::abs(side - t);
    if (gap > std::abs(step) && gap <= 3 * std::abs(step)) tn = side, snapped = true;
  };
  if (!hold_u) snap(bu, u, step_u, un);
  if (!hold_v) snap(bv, v, step_v, vn);
  if (!snapped) return false;
  un = bu.put_inside(un), vn = bv.put_inside(vn);
  const SurfaceDerivatives dn = evaluate_in(s, bu, bv, un, vn);
  const Vec3 rn = dn.s - p;
  const double fn = dot(rn, rn);
  if (!(fn < f)) return false;
  taken_u = un - u, taken_v = vn - v;
  u = un, v = vn, d = dn, r = rn, f = fn;
  return true;
}

// Newton inside the boxes bu x bv from (u, v) (inside them). Returns with u, v, d, r, f updated;
// `iterations` counts. Ends when the step met the tolerance, or no step lowers f, or at a corner
// held by both directions, or after max_iterations.
void newton_in_box(const BSplineSurface& s, Vec3 p, const Box& bu, const Box& bv,
                   const Direction& du_dir, const Direction& dv_dir, const ProjectOptions& o,
                   double& u, double& v, SurfaceDerivatives& d, Vec3& r, double& f,
                   int& iterations) noexcept {
  for (int it = 0; it < o.max_iterations; ++it) {
    ++iterations;
    const double gu = dot(r, d.s_u), gv = dot(r, d.s_v);
    const bool hold_u = bu.held(u, gu), hold_v = bv.held(v, gv);
    if (hold_u && hold_v) break; // a corner with the gradient pointing out of the box
    double step_u, step_v;
    newton_step(d, r, bu, bv, u, v, gu, gv, hold_u, hold_v, step_u, step_v);
    // Never jump further than half the domain in one step: far steps only come from a
    // badly conditioned matrix, and the line search would waste evaluations on them.
    const double scale = std::max(std::abs(step_u) / (0.5 * du_dir.width()),
                                  std::abs(step_v) / (0.5 * dv_dir.width()));
    if (scale > 1) step_u /= scale, step_v /= scale;

    // Backtracking line search on f (keeps the iteration monotone, so it cannot cycle).
    double taken_u = 0, taken_v = 0;
    bool accepted =
        step_to_side(s, p, bu, bv, hold_u, hold_v, step_u, step_v, u, v, d, r, f, taken_u, taken_v);
    for (int ls = 0; !accepted && ls < 40 && (step_u != 0 || step_v != 0); ++ls) {
      double un = u + step_u, vn = v + step_v;
      if (!bu.periodic) un = std::clamp(un, bu.lo, bu.hi);
      if (!bv.periodic) vn = std::clamp(vn, bv.lo, bv.hi);
      taken_u = un - u, taken_v = vn - v;
      un = bu.put_inside(un), vn = bv.put_inside(vn);
      const SurfaceDerivatives dn = evaluate_in(s, bu, bv, un, vn);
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
    if (!accepted) break;
    if (std::abs(taken_u) <= du_dir.tolerance && std::abs(taken_v) <= dv_dir.tolerance) break;
    // Where a parameter is ill-conditioned (near a collapsed edge |S_u| -> 0) rounding in the
    // gradient keeps the parameter step above the tolerance, yet the point no longer moves:
    // the step measured in model units, against the surface's extent, decides then.
    const double model_step = norm(taken_u * d.s_u + taken_v * d.s_v);
    const double extent = norm(d.s_u) * du_dir.width() + norm(d.s_v) * dv_dir.width();
    if (model_step <= o.parameter_tolerance * extent) break;
  }
}

// The first-order optimality test (P&T Eq. (6.4)): (S - p).S_u = 0 in a free direction, and in a
// direction held on a side of its box (a domain edge or a crease) the one-sided condition, i.e.
// the gradient points out of the box. Tolerance: rounding of the gradient, relative to |r| |S_u|
// and to the surface extent.
bool stationary(const SurfaceDerivatives& d, Vec3 r, const Box& bu, const Box& bv, double u,
                double v, double extent) noexcept {
  const double gu = dot(r, d.s_u), gv = dot(r, d.s_v);
  const double rr = norm(r);
  const double nu = norm(d.s_u), nv = norm(d.s_v);
  const bool ok_u = bu.held(u, gu) || std::abs(gu) <= (1e-7 * rr + 1e-12 * extent) * nu;
  const bool ok_v = bv.held(v, gv) || std::abs(gv) <= (1e-7 * rr + 1e-12 * extent) * nv;
  return ok_u && ok_v;
}

SurfaceProjection newton_surface(const BSplineSurface& s, Vec3 p, double u, double v,
                                 const ProjectOptions& o) noexcept {
  const Direction du_dir(s.u_first(), s.u_last(), s.periodic_u, o.parameter_tolerance);
  const Direction dv_dir(s.v_first(), s.v_last(), s.periodic_v, o.parameter_tolerance);
  u = du_dir.put_inside(std::isfinite(u) ? u : s.u_first());
  v = dv_dir.put_inside(std::isfinite(v) ? v : s.v_first());
  Box bu = make_box(s.degree_u, s.knots_u, s.poles_u, s.periodic_u, u);
  Box bv = make_box(s.degree_v, s.knots_v, s.poles_v, s.periodic_v, v);
  SurfaceDerivatives d = evaluate_in(s, bu, bv, u, v);
  Vec3 r = d.s - p;
  double f = dot(r, r);
  SurfaceProjection out;
  // Newton box by box: where it stops on a crease (a side of its box inside the domain, or the
  // seam of a periodic direction with creases), the one-sided derivative of the neighbouring box
  // decides: if f decreases into it, Newton continues there; if not, the point is a minimum on
  // the crease (one-sided conditions on both sides). f never grows, so this ends.
  const auto try_cross = [&](bool in_u) noexcept {
    const Box& b = in_u ? bu : bv;
    const double t = in_u ? u : v;
    if (b.periodic) return false;
    const bool periodic = in_u ? s.periodic_u : s.periodic_v;
    // Within rounding of a side counts as on it (a zero gradient across a crease leaves the
    // parameter a few ulps inside).
    const double near = 1e-9 * (b.hi - b.lo);
    const bool at_hi = t >= b.hi - near, at_lo = t <= b.lo + near;
    if (!at_hi && !at_lo) return false;
    // On a side with a vanishing gradient (S_u = 0 there, a degenerate parametrisation at a
    // crease or a collapsed edge): a spurious stationary point unless a probe inward is no lower.
    const double g_here = dot(r, in_u ? d.s_u : d.s_v);
    if (!b.held(at_hi ? b.hi : b.lo, g_here)) {
      const double inward = at_hi ? b.hi - 1e-3 * (b.hi - b.lo) : b.lo + 1e-3 * (b.hi - b.lo);
      const SurfaceDerivatives dp =
          in_u ? evaluate_in(s, b, bv, inward, v) : evaluate_in(s, bu, b, u, inward);
      const Vec3 rp = dp.s - p;
      if (dot(rp, rp) < f) {
        (in_u ? u : v) = inward;
        d = dp, r = rp, f = dot(rp, rp);
        return true;
      }
    }
    double enter;
    int dir;
    if (at_hi && (b.interior_hi() || periodic)) {
      enter = b.interior_hi() ? b.hi : b.first, dir = +1;
    } else if (at_lo && (b.interior_lo() || periodic)) {
      enter = b.interior_lo() ? b.lo : b.last, dir = -1;
    } else {
      return false;
    }
    const int degree = in_u ? s.degree_u : s.degree_v;
    const std::vector<double>& knots = in_u ? s.knots_u : s.knots_v;
    const int poles = in_u ? s.poles_u : s.poles_v;
    const Box nb = make_box(degree, knots, poles, periodic,
                            dir > 0 ? enter : std::nextafter(enter, -HUGE_VAL));
    const double nt = dir > 0 ? nb.lo : nb.hi;
    const SurfaceDerivatives dn =
        in_u ? evaluate_in(s, nb, bv, nt, v) : evaluate_in(s, bu, nb, u, nt);
    const Vec3 rn = dn.s - p;
    const double g = dot(rn, in_u ? dn.s_u : dn.s_v);
    if (dir > 0 ? g < 0 : g > 0) { // f decreases into the neighbour
      (in_u ? bu : bv) = nb;
      (in_u ? u : v) = nt;
      d = dn, r = rn, f = dot(rn, rn);
      return true;
    }
    // The one-sided derivative vanishes where the neighbour's parametrisation degenerates at
    // the crease (S_u = 0 there: rational arcs joined at a double knot). A probe a little way
    // into the neighbour decides then.
    const double probe = nt + dir * 1e-3 * (nb.hi - nb.lo);
    const SurfaceDerivatives dp =
        in_u ? evaluate_in(s, nb, bv, probe, v) : evaluate_in(s, bu, nb, u, probe);
    const Vec3 rp = dp.s - p;
    if (!(dot(rp, rp) < f)) return false;
    (in_u ? bu : bv) = nb;
    (in_u ? u : v) = probe;
    d = dp, r = rp, f = dot(rp, rp);
    return true;
  };
  const int max_hops = 8 + 2 * (s.poles_u + s.poles_v);
  for (int hop = 0; hop <= max_hops; ++hop) {
    newton_in_box(s, p, bu, bv, du_dir, dv_dir, o, u, v, d, r, f, out.iterations);
    const bool crossed_u = try_cross(true);
    const bool crossed_v = try_cross(false);
    if (!crossed_u && !crossed_v) break;
  }
  double extent = norm(d.s_u) * du_dir.width() + norm(d.s_v) * dv_dir.width();
  out.converged = stationary(d, r, bu, bv, u, v, extent);
  out.u = du_dir.put_inside(u), out.v = dv_dir.put_inside(v);
  out.point = d.s, out.distance = std::sqrt(f);
  return out;
}

// Points qs and squared distances fs to p at the samples (us[i], vs[j]), index j * nu + i, with
// the basis computed once per sample column and row (the sampling dominated the robust start's
// cost when it called evaluate_surface per sample: ~4x slower). False when the buffers cannot be
// allocated.
bool sample_distances(const BSplineSurface& s, Vec3 p, const std::vector<double>& us,
                      const std::vector<double>& vs, std::vector<double>& fs,
                      std::vector<Vec3>& qs) noexcept {
  const int nu = static_cast<int>(us.size()), nv = static_cast<int>(vs.size());
  const int p_u = s.degree_u, p_v = s.degree_v;
  std::vector<int> span_u;
  std::vector<double> basis_u;
  try {
    span_u.resize(nu), basis_u.resize(static_cast<size_t>(nu) * (kMaxDegree + 1));
  } catch (...) {
    return false;
  }
  for (int i = 0; i < nu; ++i) {
    span_u[i] = find_span(p_u, s.knots_u, s.poles_u, us[i]);
    basis_derivatives(p_u, s.knots_u, span_u[i], us[i], 0, &basis_u[i * (kMaxDegree + 1)]);
  }
  const bool rational = s.rational();
  try {
    fs.resize(static_cast<size_t>(nu) * nv), qs.resize(fs.size());
  } catch (...) {
    return false;
  }
  for (int j = 0; j < nv; ++j) {
    const int span_v = find_span(p_v, s.knots_v, s.poles_v, vs[j]);
    double basis_v[kMaxDegree + 1];
    basis_derivatives(p_v, s.knots_v, span_v, vs[j], 0, basis_v);
    for (int i = 0; i < nu; ++i) {
      Vec3 sum;
      double wsum = 0;
      const double* bu = &basis_u[i * (kMaxDegree + 1)];
      for (int b = 0; b <= p_v; ++b) {
        const int row = (span_v - p_v + b) * s.poles_u;
        for (int a = 0; a <= p_u; ++a) {
          const int k = row + span_u[i] - p_u + a;
          const double n = bu[a] * basis_v[b] * (rational ? s.weights[k] : 1.0);
          sum += n * s.poles[k];
          wsum += n;
        }
      }
      const Vec3 q = sum / wsum;
      const Vec3 r = q - p;
      fs[j * nu + i] = dot(r, r), qs[j * nu + i] = q;
    }
  }
  return true;
}

// Squared distance within which two sample points are the same point: (1e-12 of the diagonal of
// the points' bounding box)^2.
double same_point_distance2(const std::vector<Vec3>& qs) noexcept {
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const Vec3& q : qs) {
    lo[0] = std::min(lo[0], q.x), lo[1] = std::min(lo[1], q.y), lo[2] = std::min(lo[2], q.z);
    hi[0] = std::max(hi[0], q.x), hi[1] = std::max(hi[1], q.y), hi[2] = std::max(hi[2], q.z);
  }
  return 1e-24 * ((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

// Newton starts from the samples (fs, qs at (us[i], vs[j]), index j * nu + i): the local minima
// of the sampled distance (each basin of f once, so a crowd of samples near one far local
// minimum cannot hide the basin of the nearest point), best first; then, if there are fewer than
// `starts` of them, the best other samples. Never empty.
BestStarts sample_starts(const std::vector<double>& us, const std::vector<double>& vs,
                         const std::vector<double>& fs, const std::vector<Vec3>& qs, double size2,
                         int starts) noexcept {
  const int nu = static_cast<int>(us.size()), nv = static_cast<int>(vs.size());
  // A sample on a collapsed edge (its point equals a neighbour's along a sample row or column)
  // is no start: its parameter along the edge is arbitrary, and Newton from it runs down the
  // wrong direction. Neither does it count as a neighbour in the local-minimum test.
  const auto same = [&](int k, int l) {
    const Vec3 e = qs[k] - qs[l];
    return dot(e, e) <= size2;
  };
  const auto degenerate = [&](int i, int j) {
    const int k = j * nu + i;
    return (i > 0 && same(k, k - 1)) || (i + 1 < nu && same(k, k + 1)) ||
           (j > 0 && same(k, k - nu)) || (j + 1 < nv && same(k, k + nu));
  };
  BestStarts best(starts), rest(starts);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int k = j * nu + i;
      if (degenerate(i, j)) continue;
      bool minimum = true;
      for (int dj = -1; dj <= 1 && minimum; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ii = i + di, jj = j + dj;
          if ((di == 0 && dj == 0) || ii < 0 || jj < 0 || ii >= nu || jj >= nv) continue;
          if (fs[jj * nu + ii] < fs[k] && !degenerate(ii, jj)) {
            minimum = false;
            break;
          }
        }
      (minimum ? best : rest).offer(fs[k], us[i], vs[j], qs[k]);
    }
  for (int k = 0; k < rest.count && best.count < best.cap; ++k)
    best.offer(rest.f[k], rest.a[k], rest.b[k], rest.q[k]);
  if (best.count == 0) { // every sample degenerate (a surface collapsed to a curve or point)
    int k = static_cast<int>(std::min_element(fs.begin(), fs.end()) - fs.begin());
    best.offer(fs[k], us[k % nu], vs[k / nu], qs[k]);
  }
  return best;
}

// Newton from each start, the nearest result; never farther than the best start (a sample).
// `size2`: same_point_distance2 of the samples. `iterations` sums all the runs.
SurfaceProjection nearest_from_starts(const BSplineSurface& s, Vec3 p, const ProjectOptions& o,
                                      const BestStarts& best, double size2) noexcept {
  SurfaceProjection winner;
  if (best.count > 0) {
    winner.u = best.a[0], winner.v = best.b[0], winner.point = best.q[0];
    winner.distance = std::sqrt(best.f[0]);
    winner.converged = best.f[0] == 0; // exactly on a sample: (S - p) = 0
  }
  int iterations = 0;
  bool sample_only = true;
  // A start on a crease runs on both sides of it: on a sharp ridge f can decrease into both
  // faces, and only one of them holds the nearest point.
  const auto on_crease = [](const Box& b, double t) {
    return (b.interior_lo() && t == b.lo) || (b.interior_hi() && t == b.hi);
  };
  for (int k = 0; k < 4 * best.count; ++k) {
    double su = best.a[k / 4], sv = best.b[k / 4];
    if (k % 2 == 1) {
      if (!on_crease(make_box(s.degree_u, s.knots_u, s.poles_u, s.periodic_u, su), su)) continue;
      su = std::nextafter(su, -HUGE_VAL);
    }
    if ((k / 2) % 2 == 1) {
      if (!on_crease(make_box(s.degree_v, s.knots_v, s.poles_v, s.periodic_v, sv), sv)) continue;
      sv = std::nextafter(sv, -HUGE_VAL);
    }
    const SurfaceProjection trial = newton_surface(s, p, su, sv, o);
    iterations += trial.iterations;
    // (A Newton run from the best sample may end at that very point, evaluated to rounding.)
    if (trial.distance < winner.distance ||
        (sample_only &&
         trial.distance <= winner.distance * (1 + 1e-12) + 1e-3 * std::sqrt(size2))) {
      winner = trial, sample_only = false;
    } else if (trial.distance == winner.distance && trial.converged && !winner.converged) {
      winner = trial;
    }
  }
  winner.iterations = iterations;
  return winner;
}

SurfaceProjection robust_surface(const BSplineSurface& s, Vec3 p,
                                 const ProjectOptions& o) noexcept {
  // Allocation only here (never on the hinted path): surfaces with many knot spans get more
  // samples than the option's cap, since every span is sampled.
  std::vector<double> us, vs;
  try {
    us.reserve(64), vs.reserve(64);
    sample_parameters(s.degree_u, s.knots_u, s.poles_u, o.max_samples, us);
    sample_parameters(s.degree_v, s.knots_v, s.poles_v, o.max_samples, vs);
  } catch (...) {
    return newton_surface(s, p, 0.5 * (s.u_first() + s.u_last()), 0.5 * (s.v_first() + s.v_last()),
                          o);
  }
  std::vector<double> fs;
  std::vector<Vec3> qs;
  if (!sample_distances(s, p, us, vs, fs, qs)) return newton_surface(s, p, us[0], vs[0], o);
  const double size2 = same_point_distance2(qs);
  return nearest_from_starts(s, p, o, sample_starts(us, vs, fs, qs, size2, o.starts), size2);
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
  std::vector<double> ts;
  try {
    sample_parameters(c.degree, c.knots, c.pole_count(), o.max_samples, ts);
  } catch (...) {
    return newton_curve(c, p, 0.5 * (c.first_parameter() + c.last_parameter()), o);
  }
  BestStarts best(o.starts);
  for (double t : ts) {
    const Vec3 q = curve_point(c, t);
    const Vec3 r = q - p;
    best.offer(dot(r, r), t, 0, q);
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
