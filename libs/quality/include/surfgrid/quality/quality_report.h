// quality_report: the entry point of sg-quality. Reads grids (and optionally their patch file),
// computes every metric of every cell, summarizes them, writes the requested reports and checks
// the gates.
//
// In: QualityOptions (the tool's flags, one field each). Grids are .sgrid files (io/grid.h);
// with `surface` the patch file (io/patch.h) whose patch matches each grid's patch_id (and
// patch_hash, when the grid records one) gives the surface distances of cell_metrics.h.
// Out: QualityReport, one GridQuality per grid in command-line order, each with its CellMetrics,
// the statistics of every metric (metric_statistics.h) and of node_orthogonality; a terminal
// table on `out` unless JSON goes to stdout ("-"); JSON (docs/quality-report.md, stable schema,
// "format": "surfgrid-quality", "version": 1), CSV (one row per cell), HTML (report_html.h).
// Gates (quality_gate.h) are parsed before any work (a malformed one is a usage error, exit 1)
// and evaluated on every grid after the reports are written; if any fails, run_quality_report
// throws sg::Error(GateFailed, exit 3) naming each failed gate, the grid, the value and by how
// much it missed.
// With blocks_path, the grids are blocks of one model (sg-tfi --blocks): the report adds the
// model section (model_quality.h) and `model.NAME` gates are evaluated once, on it.
// Errors: unreadable or invalid grid/patch file, no matching patch, hash mismatch -> BadInput
// (exit 2); unknown --color-by metric, bad --worst -> Usage (exit 1); output files -> Output (5).
// Cost: cell_metrics() per grid plus one sort per metric; with a surface, projections dominate.
// See also: cell_metrics.h, metric_statistics.h, quality_gate.h, report_text.h, report_json.h,
// report_csv.h, report_html.h; docs/tools/sg-quality.md.
#pragma once

#include "surfgrid/io/grid.h"
#include "surfgrid/nurbs/bspline.h"
#include "surfgrid/quality/cell_metrics.h"
#include "surfgrid/quality/metric_statistics.h"
#include "surfgrid/quality/model_quality.h"
#include "surfgrid/quality/quality_gate.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace sg::quality {

struct QualityOptions {
  std::vector<std::string> grid_paths;      // GRID.sgrid ..., at least one
  std::string surface_path;                 // --surface PATCHES.nurbs.json, empty: none
  std::string json_path;                    // --json FILE, "-" = stdout, empty: none
  std::string csv_path;                     // --csv FILE, empty: none
  std::string html_path;                    // --html FILE, empty: none
  std::vector<std::string> require;         // --require EXPR ..., gate expressions
  std::string color_by = "scaled_jacobian"; // --color-by METRIC for the HTML view
  int worst = 5;                            // --worst N: worst cells listed per metric
  bool summary = false;                     // --summary: one line per grid, not the tables
  std::string blocks_path; // --blocks MODEL.blocks.json: the grids are blocks of one model
};

struct GridQuality {
  std::string name;   // the file as given on the command line
  int ni = 0, nj = 0; // nodes
  bool periodic_i = false, periodic_j = false;
  std::string units;
  io::Grid grid;                         // the nodes (for the HTML view and CSV)
  CellMetrics cells;                     // every metric of every cell
  std::vector<MetricStatistics> metrics; // metric_table() order, present metrics only
  MetricStatistics node_orthogonality;   // over the ni*nj nodes
  const MetricStatistics* find(const std::string& metric) const;
};

struct QualityReport {
  std::vector<GridQuality> grids;
  bool has_model = false; // with --blocks: the model section (model_quality.h)
  ModelQuality model;
  std::vector<GateResult> gates; // filled by run_quality_report; model gates on grid "model"
};

/// Metrics and statistics of one in-memory grid (no I/O). surface may be null.
GridQuality grid_quality(const io::Grid& grid, const std::string& name,
                         const nurbs::BSplineSurface* surface, int worst_count = 5);

/// The whole tool: read, compute, write reports, check gates (see above).
QualityReport run_quality_report(const QualityOptions& options, std::ostream& out);

} // namespace sg::quality
