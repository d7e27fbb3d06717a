// cell_metric_fields: the per-cell metrics of a grid as named arrays, for exporters
// (sg-export --quality writes them as VTK cell data).
//
// In: grid (ni x nj nodes, i fastest). Out: (name, values) pairs, each values has (ni-1)*(nj-1)
// entries, i fastest (cell (i,j) at i + (ni-1) j); names and definitions as metric_table.h
// ("scaled_jacobian", ...; no surface distances: there is no surface here), then "folded" and
// "degenerate" (1 for a listed cell, else 0). Degenerate cells may hold +inf or NaN in ratio
// metrics; Verdict metrics stay within +-1e30.
// Errors: sg::Error(BadInput) as cell_metrics(). Cost: that of cell_metrics() plus a copy.
// See also: cell_metrics.h, metric_table.h.
#pragma once

#include "surfgrid/io/grid.h"

#include <string>
#include <utility>
#include <vector>

namespace sg::quality {

std::vector<std::pair<std::string, std::vector<double>>> cell_metric_fields(const io::Grid& grid);

} // namespace sg::quality
