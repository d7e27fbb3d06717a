// Private to libs/smooth: the storage type of the solver's unknowns (u,v), a double-double.
// In double, the nearest representable (u,v) to the discrete solution puts a floor of ~eps |u|
// (g11 + g22) per node under the residual, which grows as 1/h^2 under refinement; stencils are
// gathered as differences from the centre, so the kernel itself works in double
// (docs/method.md "Unknowns in extended precision").
#pragma once

#include <cmath>

namespace sg::smooth::detail {

/// An unevaluated sum hi + lo of two doubles (|lo| <= ulp(hi)/2, ~106 bits) with only the
/// operations the solver needs: + a double (a node's step: Knuth's two-sum), the difference of
/// two values and the conversion to double (hi). The two-sum relies on IEEE rounding: SSE2
/// arithmetic (no excess precision) and no -ffast-math are assumed.
struct DoubleDouble {
  double hi = 0, lo = 0;
  DoubleDouble() = default;
  DoubleDouble(double x) noexcept : hi(x) {} // NOLINT: implicit, a double is exact in it
  explicit operator double() const noexcept { return hi; }
};
/// a + b exactly rounded to a double-double (two-sum, then renormalised).
inline DoubleDouble operator+(const DoubleDouble& a, double b) noexcept {
  const double s = a.hi + b, bb = s - a.hi;
  const double err = (a.hi - (s - bb)) + (b - bb) + a.lo;
  DoubleDouble r;
  r.hi = s + err;
  r.lo = err - (r.hi - s);
  return r;
}
inline DoubleDouble operator-(const DoubleDouble& a, const DoubleDouble& b) noexcept {
  const double s = a.hi - b.hi, bb = s - a.hi;
  const double err = (a.hi - (s - bb)) - (b.hi + bb) + (a.lo - b.lo);
  DoubleDouble r;
  r.hi = s + err;
  r.lo = err - (r.hi - s);
  return r;
}
inline bool operator==(const DoubleDouble& a, const DoubleDouble& b) noexcept {
  return a.hi == b.hi && a.lo == b.lo;
}
/// (a - b) rounded to double: the stencil differences. Nearby values: the difference of the hi
/// parts is exact (Sterbenz) or rounded to eps x itself, plus that of the lo parts.
inline double difference(const DoubleDouble& a, const DoubleDouble& b) noexcept {
  return (a.hi - b.hi) + (a.lo - b.lo);
}
inline bool finite(const DoubleDouble& a) noexcept {
  return std::isfinite(a.hi) && std::isfinite(a.lo);
}

} // namespace sg::smooth::detail
