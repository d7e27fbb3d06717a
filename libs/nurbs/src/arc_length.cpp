#include "surfgrid/nurbs/arc_length.h"

#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/gauss_legendre.h"

#include <algorithm>
#include <cmath>

namespace sg::nurbs {
namespace {

// The 15-point rule, computed once (exact for degree 29: a span of a curve's speed is smooth).
const GaussLegendreRule& rule() {
  static const GaussLegendreRule g = gauss_legendre(15);
  return g;
}

double speed(const BSplineCurve& c, double t) noexcept {
  return norm(evaluate_curve(c, t).c_t);
}

double gauss(const BSplineCurve& c, double a, double b) noexcept {
  const GaussLegendreRule& g = rule();
  const double h = 0.5 * (b - a), m = 0.5 * (a + b);
  double sum = 0;
  for (size_t i = 0; i < g.x.size(); ++i) sum += g.w[i] * speed(c, m + h * g.x[i]);
  return h * sum;
}

// Adaptive: split until the two halves agree with the whole to `tolerance` (absolute).
double adaptive(const BSplineCurve& c, double a, double b, double whole, double tolerance,
                int depth) noexcept {
  const double m = 0.5 * (a + b);
  const double left = gauss(c, a, m), right = gauss(c, m, b);
  if (depth >= 30 || std::abs(left + right - whole) <= tolerance) return left + right;
  return adaptive(c, a, m, left, 0.5 * tolerance, depth + 1) +
         adaptive(c, m, b, right, 0.5 * tolerance, depth + 1);
}

// Integral of |C'| over [a, b] inside one knot span.
double piece(const BSplineCurve& c, double a, double b, double relative) noexcept {
  if (!(b > a)) return 0;
  const double whole = gauss(c, a, b);
  // The floor keeps the recursion from chasing rounding when the piece is tiny.
  return adaptive(c, a, b, whole, std::max(relative * std::abs(whole), 1e-300), 0);
}

std::vector<double> domain_breaks(const BSplineCurve& c) {
  std::vector<double> b;
  const double first = c.first_parameter(), last = c.last_parameter();
  b.push_back(first);
  for (double k : c.knots)
    if (k > b.back() && k < last) b.push_back(k);
  b.push_back(last);
  return b;
}

} // namespace

CurveArcLength::CurveArcLength(const BSplineCurve& curve, double relative_tolerance)
    : curve_(curve), tolerance_(relative_tolerance), breaks_(domain_breaks(curve)) {
  cumulative_.push_back(0);
  for (size_t k = 0; k + 1 < breaks_.size(); ++k)
    cumulative_.push_back(cumulative_.back() +
                          piece(curve_, breaks_[k], breaks_[k + 1], 0.1 * tolerance_));
}

double CurveArcLength::span_integral(int span, double a, double b) const noexcept {
  (void)span;
  return piece(curve_, a, b, 0.1 * tolerance_);
}

double CurveArcLength::length_to(double t) const noexcept {
  t = std::clamp(t, breaks_.front(), breaks_.back());
  if (t >= breaks_.back()) return cumulative_.back();
  const int k = int(std::upper_bound(breaks_.begin(), breaks_.end(), t) - breaks_.begin()) - 1;
  return cumulative_[k] + span_integral(k, breaks_[k], t);
}

ParameterAtLength CurveArcLength::parameter_at(double t0, double length) const noexcept {
  ParameterAtLength out;
  const double start = length_to(t0);
  const double target = start + length;
  const double tol = tolerance_ * std::max(std::abs(length), 1e-300);
  if (target >= cumulative_.back() || target <= 0) {
    const bool end = target >= cumulative_.back();
    out.t = end ? breaks_.back() : breaks_.front();
    out.length = (end ? cumulative_.back() : 0.0) - start;
    out.converged = std::abs(out.length - length) <= tol;
    return out;
  }
  // The span holding the target, then Newton with a bisection safeguard inside it.
  const int k =
      int(std::upper_bound(cumulative_.begin(), cumulative_.end(), target) - cumulative_.begin()) -
      1;
  double lo = breaks_[k], hi = breaks_[k + 1];
  const double base = cumulative_[k], span_length = cumulative_[k + 1] - cumulative_[k];
  double t = lo + (hi - lo) * (target - base) / span_length;
  for (int it = 0; it < 100; ++it) {
    ++out.iterations;
    const double f = base + span_integral(k, breaks_[k], t) - target;
    if (std::abs(f) <= tol) {
      out.converged = true;
      break;
    }
    if (f > 0)
      hi = t;
    else
      lo = t;
    const double v = speed(curve_, t);
    double next = v > 0 ? t - f / v : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next == t) break; // no representable progress: t is as close as doubles allow
    t = next;
  }
  out.t = t;
  out.length = length_to(t) - start;
  if (!out.converged) out.converged = std::abs(out.length - length) <= tol;
  return out;
}

double arc_length(const BSplineCurve& curve, double t0, double t1, double relative_tolerance) {
  const double first = curve.first_parameter(), last = curve.last_parameter();
  double a = std::clamp(std::min(t0, t1), first, last),
         b = std::clamp(std::max(t0, t1), first, last);
  double sum = 0;
  const std::vector<double> breaks = domain_breaks(curve);
  for (size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double lo = std::max(a, breaks[k]), hi = std::min(b, breaks[k + 1]);
    if (hi > lo) sum += piece(curve, lo, hi, 0.1 * relative_tolerance);
  }
  return t1 >= t0 ? sum : -sum;
}

ParameterAtLength parameter_at_length(const BSplineCurve& curve, double t0, double length,
                                      double relative_tolerance) {
  return CurveArcLength(curve, relative_tolerance).parameter_at(t0, length);
}

} // namespace sg::nurbs
