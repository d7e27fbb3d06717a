// report_html: the --html output of sg-quality: one self-contained page (inline CSS and SVG, no
// script, no network access) a grid engineer reads before the grid goes to a solver.
//
// In: a QualityReport, the metric to colour the grid view by (a metric_table() name).
// Out on `out`: for each grid, side by side: a summary (nodes, cells, folded and degenerate
// counts, gates), a projected 3D view of the grid (orthographic, painter's order, azimuth -35 deg
// and elevation 30 deg unless that sees the grid nearly edge-on: then the first of a fixed list
// of views that sees it well) with every cell filled by colour_by on a
// blue (good) to red (bad) scale shared by all grids (p1..p99 of their values) and the worst cells
// of colour_by and every folded cell circled, and histograms (24 bins between p0 and p100 of the
// finite values) of the main metrics (scaled_jacobian, skew, equiangle_skew, orthogonality,
// aspect_ratio, area_ratio_i, area_ratio_j, conformality_angle, conformality_length and surface
// distances when present); then the statistics table of every metric, and with several grids a
// comparison table with the difference of each grid to the first. Grids with more than 40 000 cells
// are drawn with a stride (every k-th cell line) so the page stays small; statistics always use all
// cells. Errors: unknown colour_by -> sg::Error(Usage). Cost: O(cells drawn x log) for the depth
// sort. See also: quality_report.h, report_text.h.
#pragma once

#include "surfgrid/quality/quality_report.h"

#include <ostream>
#include <string>

namespace sg::quality {

void write_html_report(const QualityReport& report, const std::string& color_by, std::ostream& out);

} // namespace sg::quality
