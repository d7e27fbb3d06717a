// metric_statistics: the summary of one metric over a grid's cells (or nodes): min, max, mean,
// the 1/5/50/95/99 percentiles and the worst cells with their (i,j).
//
// In: values (cells_i x cells_j, i fastest; for node metrics ni x nj), the metric's entry of
// metric_table() (which direction is worse), the row length cells_i, how many worst cells.
// Out: MetricStatistics. Only finite values enter min..p99 and mean; NaN, +-inf and Verdict's
// stand-ins for infinity (|x| >= 5e29, see verdict_quad.h) are counted in non_finite and rank worst
// of all in the worst list (value reported as is). Percentile p: linear interpolation between order
// statistics at rank p/100 (count-1) (numpy's default "linear" method). With no finite value every
// statistic is NaN. Worst cells: ranked by badness() (metric_table.h), ties by storage order.
// noexcept except allocation. Cost: O(n log n) (one sort of a copy).
// See also: metric_table.h, quality_report.h.
#pragma once

#include "surfgrid/quality/metric_table.h"

#include <limits>
#include <string>
#include <vector>

namespace sg::quality {

struct WorstCell {
  int i = 0, j = 0; // cell (or node) index
  double value = 0; // the metric there
};

struct MetricStatistics {
  std::string name;      // metric_table() name
  size_t count = 0;      // finite values
  size_t non_finite = 0; // NaN or infinite values
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double min = nan, max = nan, mean = nan;
  double p1 = nan, p5 = nan, p50 = nan, p95 = nan, p99 = nan;
  std::vector<WorstCell> worst; // worst first
};

/// False for NaN, +-inf and Verdict's "infinite" values (|x| >= 5e29).
bool is_usable_value(double x);

/// Percentile p in [0,100] of sorted finite values (linear interpolation); NaN if empty.
double percentile_of_sorted(const std::vector<double>& sorted, double p);

MetricStatistics metric_statistics(const std::vector<double>& values, const MetricInfo& metric,
                                   int row_length, int worst_count);

} // namespace sg::quality
