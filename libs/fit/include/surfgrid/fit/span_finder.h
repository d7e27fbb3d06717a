// SpanFinder: nurbs::find_span for one knot vector, O(1) when the knots are uniform (every default
// fit: the assembly, the projections and the cell order look up two spans per point, and the
// binary search was a tenth of a fit's time at 10^6 points).
//
// In: degree p, the clamped knot vector, the pole count. operator()(t) returns the same span as
// nurbs::find_span (knots[s] <= t < knots[s+1], clamped to the non-empty spans at the ends): the
// uniform guess is corrected by comparing with the neighbouring knots. noexcept, no allocation.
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

} // namespace sg::fit
