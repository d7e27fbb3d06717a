// SpanFinder: nurbs::find_span for one knot vector, O(1) when the knots are uniform (every default
// fit: the assembly, the projections and the cell order look up two spans per point, and the
// binary search was a tenth of a fit's time at 10^6 points).
//
// In: degree p, the clamped knot vector, the pole count. operator()(t) returns the same span as
// nurbs::find_span (knots[s] <= t < knots[s+1], clamped to the non-empty spans at the ends): the
// uniform guess is corrected by comparing with the neighbouring knots. noexcept, no allocation.
// SpanBasis: the p+1 basis functions of each span as polynomials in t - knot[span] (their Taylor
// coefficients at the span start, from nurbs::basis_derivatives up to order p), so that the
// basis at a point of a known span is p+1 Horner evaluations (no divisions): the assembly's
// basis values and the projection's power form (point_distances.cpp) use it.
// See also: nurbs/basis.h.
#pragma once

#include "surfgrid/nurbs/basis.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sg::fit {

class SpanFinder {
public:
  SpanFinder(int degree, const std::vector<double>& knots, int poles)
      : p_(degree), n_(poles), knots_(knots) {
    const double lo = knots[size_t(p_)], hi = knots[size_t(n_)];
    const int spans = n_ - p_;
    uniform_ = hi > lo;
    for (int i = 0; i <= spans && uniform_; ++i)
      uniform_ =
          std::abs(knots[size_t(p_ + i)] - (lo + (hi - lo) * i / spans)) <= 1e-12 * (hi - lo);
    lo_ = lo, scale_ = uniform_ ? spans / (hi - lo) : 0;
  }

  int operator()(double t) const noexcept {
    if (!uniform_ || !(t > knots_[size_t(p_)]) || !(t < knots_[size_t(n_)]))
      return nurbs::find_span(p_, knots_, n_, t);
    int s = p_ + std::clamp(int((t - lo_) * scale_), 0, n_ - p_ - 1);
    while (s > p_ && t < knots_[size_t(s)]) --s;
    while (s < n_ - 1 && t >= knots_[size_t(s) + 1]) ++s;
    return s;
  }

private:
  int p_, n_;
  const std::vector<double>& knots_;
  bool uniform_ = false;
  double lo_ = 0, scale_ = 0;
};

class SpanBasis {
public:
  SpanBasis(int degree, const std::vector<double>& knots, int poles)
      : p_(degree), knots_(knots), coef_(size_t(poles - degree) * (degree + 1) * (degree + 1)) {
    double ders[(nurbs::kMaxDegree + 1) * (nurbs::kMaxDegree + 1)];
    for (int i = 0; i < poles - p_; ++i) {
      nurbs::basis_derivatives(p_, knots, i + p_, knots[size_t(i + p_)], p_, ders);
      double factorial = 1;
      for (int a = 0; a <= p_; ++a) {
        if (a > 0) factorial *= a;
        for (int r = 0; r <= p_; ++r) coefficient(i, r, a) = ders[a * (p_ + 1) + r] / factorial;
      }
    }
  }

  /// d^a/dt^a N_{span+r}(knot[span + p]) / a!, span = 0..spans-1 counted from the first.
  double& coefficient(int span, int r, int a) {
    return coef_[(size_t(span) * (p_ + 1) + r) * (p_ + 1) + a];
  }
  double coefficient(int span, int r, int a) const {
    return coef_[(size_t(span) * (p_ + 1) + r) * (p_ + 1) + a];
  }

  /// The p+1 basis values at t in span `span` (counted from the first non-empty one).
  void values(int span, double t, double* out) const noexcept {
    const double x = t - knots_[size_t(span + p_)];
    const double* c = coef_.data() + size_t(span) * (p_ + 1) * (p_ + 1);
    for (int r = 0; r <= p_; ++r, c += p_ + 1) {
      double f = c[p_];
      for (int a = p_ - 1; a >= 0; --a) f = f * x + c[a];
      out[r] = f;
    }
  }

private:
  int p_;
  const std::vector<double>& knots_;
  std::vector<double> coef_;
};

} // namespace sg::fit
