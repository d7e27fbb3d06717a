// report_text: the terminal table of sg-quality (its default output).
//
// In: a QualityReport. Out, on `out`: per grid a header line (nodes, cells, units, folded and
// degenerate counts with the first cells' (i,j), F of (2.3)), then one row per metric: min, p1,
// p5, p50, p95, p99, max, mean (4 significant digits) and the worst cell; with several grids a
// comparison table of each metric's worse-side statistic (min for "low is worse" metrics, max
// otherwise; |.|max for conformality_angle) per grid and its difference to the first grid;
// then the gates with PASS/FAIL. noexcept apart from the stream. Cost: O(metrics x grids).
// See also: quality_report.h, report_json.h.
#pragma once

#include "surfgrid/quality/quality_report.h"

#include <ostream>

namespace sg::quality {

void write_text_report(const QualityReport& report, std::ostream& out);

/// sg-quality --summary: a header, then one line per grid (what a Makefile run prints): nodes,
/// folded and degenerate cell counts, min scaled Jacobian, max equiangle skewness, mean and max
/// orthogonality deviation (deg), max area ratio (i or j); then the gates that failed.
void write_summary_report(const QualityReport& report, std::ostream& out);

/// The statistic the comparison shows for a metric: "min" for low-is-worse, else "max".
const char* worse_side_statistic(const MetricInfo& metric);

} // namespace sg::quality
