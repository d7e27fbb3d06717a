// Internal to libs/nurbs: the parameter an evaluator uses for a requested t.
#pragma once

#include "surfgrid/nurbs/basis.h"

namespace sg::nurbs::detail {

// Parameters inside [first, last] are used as they are, so t = last takes the last span in a
// periodic direction too (the left-hand limit, as for open shapes and as OpenCASCADE does; the
// second derivative jumps there when the seam knot has multiplicity above degree - 2). Outside,
// periodic parameters wrap into [first, last) and open ones clamp.
inline double domain_parameter(double t, double first, double last, bool periodic) noexcept {
  if (t >= first && t <= last) return t;
  return wrap_parameter(t, first, last, periodic);
}

// find_span with a hint (the previous span): reused when t still lies in it, so sorted or
// clustered parameters skip the binary search. Same result as find_span.
inline int find_span_hinted(int degree, const std::vector<double>& knots, int pole_count, double t,
                            int hint) noexcept {
  if (hint >= degree && hint < pole_count && knots[hint] <= t && t < knots[hint + 1]) return hint;
  return find_span(degree, knots, pole_count, t);
}

} // namespace sg::nurbs::detail
