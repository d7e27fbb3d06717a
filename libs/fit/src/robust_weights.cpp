#include "surfgrid/fit/robust_weights.h"

#include <algorithm>
#include <cmath>

namespace sg::fit {

RobustWeights robust_weights(const std::vector<double>& residuals, RobustLoss loss) {
  RobustWeights out;
  const size_t m = residuals.size();
  out.weights.assign(m, 1.0);
  if (m == 0 || loss == RobustLoss::None) return out;
  std::vector<double> a(m);
  for (size_t k = 0; k < m; ++k) a[k] = std::abs(residuals[k]);
  std::nth_element(a.begin(), a.begin() + m / 2, a.end());
  out.scale = 1.4826 * a[m / 2];
  if (!(out.scale > 0)) return out;
  const double floor = 1e-6;
  if (loss == RobustLoss::Huber) {
    const double c = 1.345 * out.scale;
    for (size_t k = 0; k < m; ++k) {
      const double r = std::abs(residuals[k]);
      out.weights[k] = std::max(floor, r <= c ? 1.0 : c / r);
    }
  } else {
    const double c = 4.685 * out.scale;
    for (size_t k = 0; k < m; ++k) {
      const double t = residuals[k] / c;
      out.weights[k] = std::max(floor, std::abs(t) < 1 ? (1 - t * t) * (1 - t * t) : 0.0);
    }
  }
  return out;
}

} // namespace sg::fit
