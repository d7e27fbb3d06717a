// Arc length of a NURBS curve and its inverse, the parameter at a given length.
//
// arc_length(curve, t0, t1): the length of C over [t0, t1] (model units), the integral of |C'(t)|
// by adaptive Gauss-Legendre quadrature (15 points per piece, each knot span integrated
// separately because |C'| is only piecewise smooth; a piece is split in two until the halves
// agree with the whole to the tolerance). Negative when t1 < t0. relative_tolerance is against
// the length of the whole interval (1e-12 by default).
// parameter_at_length(curve, t0, length): t with arc_length(t0, t) = length (length may be
// negative: backwards). Newton on L(t) - length (derivative |C'(t)|) safeguarded by bisection on a
// bracket, so it converges also where |C'| varies a lot; `converged` says whether |L(t) - length|
// <= tolerance x |length| was met. A length beyond the end returns the end parameter with
// converged = false.
// CurveArcLength: built once per curve (it keeps a copy), it caches the length of every knot span,
// so a query costs one span search plus the quadrature of one partial span (boundary point
// distributions call it hundreds of times). The free functions build one each call. Parameters:
// [t0, t1] is clamped to the domain [first, last] (periodic curves too: lengths over more than one
// period are not supported). Preconditions: validate() has passed. noexcept after construction. See
// also: evaluate.h (evaluate_curve).
#pragma once

#include "surfgrid/nurbs/bspline.h"

#include <vector>

namespace sg::nurbs {

struct ParameterAtLength {
  double t = 0;           // the parameter found
  double length = 0;      // arc_length(t0, t) at that parameter, model units
  bool converged = false; // |length - requested| <= tolerance x |requested|
  int iterations = 0;     // Newton/bisection steps
};

class CurveArcLength {
public:
  explicit CurveArcLength(const BSplineCurve& curve, double relative_tolerance = 1e-12);

  double total() const { return cumulative_.back(); }
  /// Length from the first parameter to t (t clamped to the domain).
  double length_to(double t) const noexcept;
  double length(double t0, double t1) const noexcept { return length_to(t1) - length_to(t0); }
  /// t with length(t0, t) = length.
  ParameterAtLength parameter_at(double t0, double length) const noexcept;

private:
  double span_integral(int span, double a, double b) const noexcept;

  BSplineCurve curve_; // a copy: the table does not depend on the caller keeping the curve
  double tolerance_;
  std::vector<double> breaks_;     // distinct knots in the domain, first .. last
  std::vector<double> cumulative_; // length from first to breaks_[k]
};

double arc_length(const BSplineCurve& curve, double t0, double t1,
                  double relative_tolerance = 1e-12);
ParameterAtLength parameter_at_length(const BSplineCurve& curve, double t0, double length,
                                      double relative_tolerance = 1e-12);

} // namespace sg::nurbs
