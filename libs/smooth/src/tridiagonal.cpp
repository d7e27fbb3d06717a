// The tridiagonal solves of the line relaxation (see tridiagonal.h).
#include "tridiagonal.h"

#include <algorithm>

namespace sg::smooth::detail {

void thomas(int m, const std::vector<double>& lower, const std::vector<double>& diag,
            const std::vector<double>& upper, std::vector<double>& x_u, std::vector<double>& x_v,
            std::vector<double>& w) {
  double beta = diag[0];
  x_u[0] /= beta, x_v[0] /= beta;
  for (int t = 1; t < m; ++t) {
    w[t] = upper[t - 1] / beta;
    beta = diag[t] - lower[t] * w[t];
    x_u[t] = (x_u[t] - lower[t] * x_u[t - 1]) / beta;
    x_v[t] = (x_v[t] - lower[t] * x_v[t - 1]) / beta;
  }
  for (int t = m - 2; t >= 0; --t) {
    x_u[t] -= w[t + 1] * x_u[t + 1];
    x_v[t] -= w[t + 1] * x_v[t + 1];
  }
}

void thomas_pair(int m, LineSystem& a, LineSystem& b) {
  double beta_a = a.diag[0], beta_b = b.diag[0];
  a.rhs_u[0] /= beta_a, a.rhs_v[0] /= beta_a;
  b.rhs_u[0] /= beta_b, b.rhs_v[0] /= beta_b;
  for (int t = 1; t < m; ++t) {
    a.w[t] = a.upper[t - 1] / beta_a;
    b.w[t] = b.upper[t - 1] / beta_b;
    beta_a = a.diag[t] - a.lower[t] * a.w[t];
    beta_b = b.diag[t] - b.lower[t] * b.w[t];
    a.rhs_u[t] = (a.rhs_u[t] - a.lower[t] * a.rhs_u[t - 1]) / beta_a;
    a.rhs_v[t] = (a.rhs_v[t] - a.lower[t] * a.rhs_v[t - 1]) / beta_a;
    b.rhs_u[t] = (b.rhs_u[t] - b.lower[t] * b.rhs_u[t - 1]) / beta_b;
    b.rhs_v[t] = (b.rhs_v[t] - b.lower[t] * b.rhs_v[t - 1]) / beta_b;
  }
  for (int t = m - 2; t >= 0; --t) {
    a.rhs_u[t] -= a.w[t + 1] * a.rhs_u[t + 1];
    a.rhs_v[t] -= a.w[t + 1] * a.rhs_v[t + 1];
    b.rhs_u[t] -= b.w[t + 1] * b.rhs_u[t + 1];
    b.rhs_v[t] -= b.w[t + 1] * b.rhs_v[t + 1];
  }
}

void cyclic_thomas(int m, LineSystem& b) {
  const double alpha = b.lower[0], beta = b.upper[m - 1], gamma = -b.diag[0];
  std::vector<double>& d = b.diag;
  const double d0 = d[0], dm = d[m - 1];
  d[0] = d0 - gamma, d[m - 1] = dm - alpha * beta / gamma;
  thomas(m, b.lower, d, b.upper, b.rhs_u, b.rhs_v, b.w);
  std::fill(b.z_u.begin(), b.z_u.begin() + m, 0.0);
  b.z_u[0] = gamma, b.z_u[m - 1] = beta;
  b.z_v = b.z_u;
  thomas(m, b.lower, d, b.upper, b.z_u, b.z_v, b.w);
  const double denom = 1.0 + b.z_u[0] + alpha * b.z_u[m - 1] / gamma;
  const double fu = (b.rhs_u[0] + alpha * b.rhs_u[m - 1] / gamma) / denom;
  const double fv = (b.rhs_v[0] + alpha * b.rhs_v[m - 1] / gamma) / denom;
  for (int t = 0; t < m; ++t) b.rhs_u[t] -= fu * b.z_u[t], b.rhs_v[t] -= fv * b.z_u[t];
  d[0] = d0, d[m - 1] = dm;
}

} // namespace sg::smooth::detail
