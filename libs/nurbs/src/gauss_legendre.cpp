#include "surfgrid/nurbs/gauss_legendre.h"

#include "surfgrid/core/numbers.h"

#include <cmath>

namespace sg::nurbs {

GaussLegendreRule gauss_legendre(int n) {
  GaussLegendreRule rule;
  rule.x.resize(size_t(n));
  rule.w.resize(size_t(n));
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z; // P_0, P_1, then the recurrence up to P_n
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-17) break;
    }
    rule.x[size_t(i)] = z, rule.w[size_t(i)] = 2 / ((1 - z * z) * dp * dp);
  }
  return rule;
}

} // namespace sg::nurbs
