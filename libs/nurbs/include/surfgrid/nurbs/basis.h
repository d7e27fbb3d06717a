// B-spline basis functions and their derivatives at one parameter (Piegl & Tiller A2.1, A2.3).
//
// find_span: the knot span index s with knots[s] <= t < knots[s+1], degree <= s <= n-1, clamped at
// the domain ends (t at or beyond the last parameter gives the last non-empty span).
// basis_derivatives: for the span s, fills ders[k*(degree+1) + r] = d^k/dt^k N_{s-degree+r}(t) for
// k = 0..order, r = 0..degree. `ders` must hold (order+1)*(degree+1) doubles. noexcept, no
// allocation beyond a small fixed stack buffer (degree <= kMaxDegree).
#pragma once

#include <vector>

namespace sg::nurbs {

constexpr int kMaxDegree = 15;

int find_span(int degree, const std::vector<double>& knots, int pole_count, double t) noexcept;

void basis_derivatives(int degree, const std::vector<double>& knots, int span, double t, int order,
                       double* ders) noexcept;

/// Wrap t into [first, last) for a periodic direction; returns t unchanged otherwise.
double wrap_parameter(double t, double first, double last, bool periodic) noexcept;

} // namespace sg::nurbs
