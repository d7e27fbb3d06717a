#include "surfgrid/nurbs/basis.h"

#include <algorithm>
#include <cmath>

namespace sg::nurbs {

int find_span(int degree, const std::vector<double>& knots, int pole_count, double t) noexcept {
  const int n = pole_count - 1;
  if (t >= knots[n + 1]) {
    // The last non-empty span, so that t = last parameter evaluates the end of the curve.
    int s = n;
    while (s > degree && knots[s] >= knots[n + 1]) --s;
    return s;
  }
  if (t <= knots[degree]) {
    int s = degree;
    while (s < n && knots[s + 1] <= knots[degree]) ++s;
    return s;
  }
  // Binary search for knots[s] <= t < knots[s+1].
  auto it = std::upper_bound(knots.begin() + degree, knots.begin() + n + 1, t);
  return int(it - knots.begin()) - 1;
}

namespace {

// Orders 0..2 (every evaluator's case): the Cox-de Boor triangle of P&T A2.2, keeping the values of
// degrees p-1 and p-2, then the derivative recurrence of P&T Eq. (2.9) applied once and twice.
// All denominators are knot differences that span the non-empty span, so they are positive.
// Measured ~2.5x faster than the general A2.3 below for a cubic with order 2.
// P_ > 0 fixes the degree at compile time (fully unrolled: ~2x fewer instructions for a cubic
// by callgrind), P_ = 0 uses the runtime degree.
template <int P_>
void basis_up_to_second(int runtime_p, const double* U, int span, double t, int order,
                        double* ders) noexcept {
  const int p = P_ > 0 ? P_ : runtime_p;
  double left[kMaxDegree + 1], right[kMaxDegree + 1];
  double N[kMaxDegree + 1], N1[kMaxDegree + 1], N2[kMaxDegree + 1];
  N[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    if (j == p - 1)
      for (int r = 0; r < j; ++r) N2[r] = N[r]; // degree p-2
    if (j == p)
      for (int r = 0; r < j; ++r) N1[r] = N[r]; // degree p-1
    left[j] = t - U[span + 1 - j];
    right[j] = U[span + j] - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = N[r] / (right[r + 1] + left[j - r]);
      N[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    N[j] = saved;
  }
  const int n = p + 1;
  for (int r = 0; r <= p; ++r) ders[r] = N[r];
  if (order < 1) return;
  // First derivatives: N'_r = p (a_r - a_{r+1}), a_r = N1[r-1] / (U[span+r] - U[span-p+r]).
  double inv[kMaxDegree + 2];
  for (int r = 1; r <= p; ++r) inv[r] = 1.0 / (U[span + r] - U[span - p + r]);
  {
    double a_prev = 0.0; // a_0
    for (int r = 0; r <= p; ++r) {
      const double a_next = r < p ? N1[r] * inv[r + 1] : 0.0; // a_{r+1}
      ders[n + r] = p * (a_prev - a_next);
      a_prev = a_next;
    }
  }
  if (order < 2) return;
  if (p < 2) {
    for (int r = 0; r <= p; ++r) ders[2 * n + r] = 0.0;
    return;
  }
  // Derivatives of the degree p-1 functions from degree p-2:
  // D1[r] = (p-1) (c_r - c_{r+1}), c_r = N2[r-1] / (U[span+r] - U[span-p+1+r]).
  double D1[kMaxDegree + 1];
  {
    double c_prev = 0.0;
    for (int r = 0; r < p; ++r) {
      const double c_next = r < p - 1 ? N2[r] / (U[span + r + 1] - U[span - p + 2 + r]) : 0.0;
      D1[r] = (p - 1) * (c_prev - c_next);
      c_prev = c_next;
    }
  }
  // Second derivatives: N''_r = p (b_r - b_{r+1}), b_r = D1[r-1] / (U[span+r] - U[span-p+r]).
  double b_prev = 0.0;
  for (int r = 0; r <= p; ++r) {
    const double b_next = r < p ? D1[r] * inv[r + 1] : 0.0;
    ders[2 * n + r] = p * (b_prev - b_next);
    b_prev = b_next;
  }
}

} // namespace

void basis_derivatives(int p, const std::vector<double>& U, int span, double t, int order,
                       double* ders) noexcept {
  if (order <= 2) {
    switch (p) {
    case 1:
      return basis_up_to_second<1>(p, U.data(), span, t, order, ders);
    case 2:
      return basis_up_to_second<2>(p, U.data(), span, t, order, ders);
    case 3:
      return basis_up_to_second<3>(p, U.data(), span, t, order, ders);
    default:
      return basis_up_to_second<0>(p, U.data(), span, t, order, ders);
    }
  }
  // Piegl & Tiller A2.3: ndu holds the basis functions (upper triangle) and knot differences.
  double ndu[kMaxDegree + 1][kMaxDegree + 1];
  double left[kMaxDegree + 1], right[kMaxDegree + 1];
  double a[2][kMaxDegree + 1];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = t - U[span + 1 - j];
    right[j] = U[span + j] - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int r = 0; r <= p; ++r) ders[r] = ndu[r][p];
  for (int k = 1; k <= order; ++k)
    for (int r = 0; r <= p; ++r) ders[k * (p + 1) + r] = 0.0;
  const int top = std::min(order, p);
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= top; ++k) {
      double d = 0.0;
      int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      int j1 = rk >= -1 ? 1 : -rk;
      int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      ders[k * (p + 1) + r] = d;
      std::swap(s1, s2);
    }
  }
  double factor = p;
  for (int k = 1; k <= top; ++k) {
    for (int r = 0; r <= p; ++r) ders[k * (p + 1) + r] *= factor;
    factor *= (p - k);
  }
}

double wrap_parameter(double t, double first, double last, bool periodic) noexcept {
  if (!periodic) return std::clamp(t, first, last);
  const double period = last - first;
  if (t >= first && t < last) return t;
  double w = first + std::fmod(t - first, period);
  if (w < first) w += period;
  if (w >= last) w = first;
  return w;
}

} // namespace sg::nurbs
