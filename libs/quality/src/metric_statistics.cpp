#include "surfgrid/quality/metric_statistics.h"

#include "surfgrid/quality/verdict_quad.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sg::quality {

// Verdict's stand-ins for infinity (1e30, and VTK 9.1's halved 5e29 for condition) count as
// non-finite so that one degenerate cell does not turn the mean into 1e27.
bool is_usable_value(double x) {
  return std::isfinite(x) && std::fabs(x) < 0.5 * kVerdictHuge;
}

double percentile_of_sorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return MetricStatistics::nan;
  const double rank = p / 100.0 * double(sorted.size() - 1);
  const size_t lo = size_t(std::floor(rank));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double w = rank - double(lo);
  return sorted[lo] + w * (sorted[hi] - sorted[lo]);
}

MetricStatistics metric_statistics(const std::vector<double>& values, const MetricInfo& metric,
                                   int row_length, int worst_count) {
  MetricStatistics s;
  s.name = metric.name;
  std::vector<double> finite;
  finite.reserve(values.size());
  for (double x : values)
    if (is_usable_value(x)) finite.push_back(x);
  s.count = finite.size();
  s.non_finite = values.size() - finite.size();
  if (!finite.empty()) {
    // Fixed-order sum: the mean does not depend on anything but the values.
    s.mean = std::accumulate(finite.begin(), finite.end(), 0.0) / double(finite.size());
    std::sort(finite.begin(), finite.end());
    s.min = finite.front();
    s.max = finite.back();
    s.p1 = percentile_of_sorted(finite, 1);
    s.p5 = percentile_of_sorted(finite, 5);
    s.p50 = percentile_of_sorted(finite, 50);
    s.p95 = percentile_of_sorted(finite, 95);
    s.p99 = percentile_of_sorted(finite, 99);
  }
  // Worst cells: non-finite first, then by badness; stable so ties keep storage order.
  std::vector<size_t> order(values.size());
  std::iota(order.begin(), order.end(), size_t(0));
  auto rank = [&](size_t k) {
    const double x = values[k];
    return is_usable_value(x) ? badness(metric, x) : std::numeric_limits<double>::infinity();
  };
  const size_t keep = std::min(order.size(), size_t(std::max(worst_count, 0)));
  std::partial_sort(order.begin(), order.begin() + keep, order.end(), [&](size_t a, size_t b) {
    const double ra = rank(a), rb = rank(b);
    return ra > rb || (ra == rb && a < b);
  });
  for (size_t n = 0; n < keep; ++n) {
    const size_t k = order[n];
    s.worst.push_back({int(k % size_t(row_length)), int(k / size_t(row_length)), values[k]});
  }
  return s;
}

} // namespace sg::quality
