#include "surfgrid/fit/fit_knots.h"

#include <algorithm>

namespace sg::fit {

std::vector<double> uniform_knots(int p, int n) {
  std::vector<double> k(size_t(n + p + 1));
  const int spans = n - p;
  for (int i = 0; i <= p; ++i) k[i] = 0.0, k[n + i] = 1.0;
  for (int i = 1; i < spans; ++i) k[p + i] = double(i) / spans;
  return k;
}

std::vector<double> data_knots(int p, int n, std::vector<double> t) {
  std::vector<double> k = uniform_knots(p, n);
  const int spans = n - p;
  if (t.size() < size_t(spans) || spans < 2) return k;
  std::sort(t.begin(), t.end());
  const double m = double(t.size());
  for (int i = 1; i < spans; ++i) {
    const double pos = i * m / spans; // Eq. (9.69): d = m/(n-p), knot between t[j-1] and t[j]
    const size_t j = std::min(size_t(pos), t.size() - 1);
    const double alpha = pos - double(j);
    k[p + i] = (1 - alpha) * t[j > 0 ? j - 1 : 0] + alpha * t[j];
  }
  // Widen spans that are too narrow: blend with the uniform vector until all are >= min_span.
  const double min_span = 1.0 / (20.0 * spans);
  const std::vector<double> u = uniform_knots(p, n);
  for (double beta = 0.0; beta <= 1.0; beta += 0.125) {
    std::vector<double> b(k.size());
    for (size_t i = 0; i < k.size(); ++i) b[i] = (1 - beta) * k[i] + beta * u[i];
    bool ok = true;
    for (int i = p; i < n && ok; ++i) ok = b[i + 1] - b[i] >= min_span * (1 - 1e-12);
    if (ok || beta >= 1.0) return b;
  }
  return u;
}

void insert_knot(std::vector<double>& knots, double t) {
  knots.insert(std::upper_bound(knots.begin(), knots.end(), t), t);
}

} // namespace sg::fit
