// report_csv: the --csv output of sg-quality: one row per cell of every grid.
//
// In: a QualityReport. Out on `out`: a header "grid,i,j,folded,degenerate,<metric>..." with the
// union of the grids' metrics in metric_table() order, then one row per cell (grids in order,
// cells i fastest); a metric a grid lacks is an empty field; values in the shortest form that reads
// back bit-identically, non-finite as nan, inf, -inf; the grid name is quoted if it holds a comma
// or a quote. Cost: O(cells x metrics). See also: quality_report.h, cell_metrics.h.
#pragma once

#include "surfgrid/quality/quality_report.h"

#include <ostream>

namespace sg::quality {

void write_csv_report(const QualityReport& report, std::ostream& out);

} // namespace sg::quality
