// metric_table: the catalogue of per-cell metrics: the name used in JSON, CSV, gates and
// --color-by, the unit, which direction is worse, and where CellMetrics keeps the values.
//
// Out: the table in report order (Verdict, CFD, paper, parametric/surface). A metric whose
// CellMetrics field is empty for a grid (param_jacobian without u,v; distances without
// --surface) is absent from that grid's report. The definitions are in cell_metrics.h and
// docs/quality-report.md. noexcept after first use; no cost.
// See also: cell_metrics.h, metric_statistics.h.
#pragma once

#include "surfgrid/quality/cell_metrics.h"

#include <string>
#include <vector>

namespace sg::quality {

/// Which values are bad: small ones, large ones, far from 0 either way, far from 1 (by |log|).
enum class Worse { low, high, far_from_zero, far_from_one };

struct MetricInfo {
  std::string name; // e.g. "scaled_jacobian"
  std::string unit; // "", "deg", "length^2", "length", "param^2"
  Worse worse = Worse::high;
  std::string group;       // "verdict", "cfd", "paper", "surface"
  std::string description; // one line
  std::vector<double> CellMetrics::*field = nullptr;
};

const std::vector<MetricInfo>& metric_table();
/// The entry named `name`, or nullptr.
const MetricInfo* find_metric(const std::string& name);
/// How bad a value is, larger = worse, for ranking worst cells (NaN stays NaN).
double badness(const MetricInfo& metric, double value);
/// "worse when low" etc., for the documentation and the reports.
const char* worse_name(Worse worse);

} // namespace sg::quality
