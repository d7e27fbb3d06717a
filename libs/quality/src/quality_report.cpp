#include "surfgrid/quality/quality_report.h"

#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/read_bytes.h"
#include "surfgrid/core/sha256.h"
#include "surfgrid/io/block_grids.h"
#include "surfgrid/io/grid_patch.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/quality/metric_table.h"
#include "surfgrid/quality/quality_gate.h"
#include "surfgrid/quality/report_csv.h"
#include "surfgrid/quality/report_html.h"
#include "surfgrid/quality/report_json.h"
#include "surfgrid/quality/report_text.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

namespace sg::quality {

const MetricStatistics* GridQuality::find(const std::string& metric) const {
  if (metric == "node_orthogonality") return &node_orthogonality;
  for (const auto& s : metrics)
    if (s.name == metric) return &s;
  return nullptr;
}

GridQuality grid_quality(const io::Grid& grid, const std::string& name,
                         const nurbs::BSplineSurface* surface, int worst_count) {
  GridQuality q;
  q.name = name;
  q.ni = grid.ni;
  q.nj = grid.nj;
  q.periodic_i = grid.periodic_i;
  q.periodic_j = grid.periodic_j;
  q.units = grid.units;
  q.grid = grid;
  CellMetricsOptions options;
  options.surface = surface;
  try {
    q.cells = cell_metrics(grid, options);
  } catch (const Error& e) {
    throw Error(e.kind(), name, e.place(), e.reason());
  }
  for (const auto& info : metric_table()) {
    const auto& values = q.cells.*info.field;
    if (!values.empty())
      q.metrics.push_back(metric_statistics(values, info, q.cells.cells_i, worst_count));
  }
  static const MetricInfo node_info = {"node_orthogonality",
                                       "deg",
                                       Worse::high,
                                       "cfd",
                                       "|angle between grid lines - 90| at each node",
                                       nullptr};
  q.node_orthogonality =
      metric_statistics(q.cells.node_orthogonality, node_info, grid.ni, worst_count);
  return q;
}

namespace {

// Raises a grid's per-cell growth_ratio to its growth across the model's interfaces (across[c]),
// and its statistics with it, so that every report and max.growth_ratio gate sees both.
void include_interface_growth(GridQuality& q, const std::vector<double>& across, int worst) {
  std::vector<double>& growth = q.cells.growth_ratio;
  for (size_t c = 0; c < growth.size(); ++c) growth[c] = std::max(growth[c], across[c]);
  for (MetricStatistics& s : q.metrics)
    if (s.name == "growth_ratio")
      s = metric_statistics(growth, *find_metric("growth_ratio"), q.cells.cells_i, worst);
}

ModelQuality model_of(QualityReport& report, const std::string& blocks_path, int worst) {
  const std::string bytes = read_file_bytes(blocks_path);
  const io::BlocksFile blocks = io::parse_blocks_file(bytes, blocks_path);
  std::vector<const io::Grid*> grids;
  std::vector<std::string> names;
  for (const GridQuality& q : report.grids) grids.push_back(&q.grid), names.push_back(q.name);
  const auto of = io::blocks_of_grids(blocks, blocks_path, sha256_hex(bytes), grids, names);
  const auto across = interface_growth(blocks, of, grids);
  std::vector<double> growth;
  for (size_t k = 0; k < report.grids.size(); ++k) {
    include_interface_growth(report.grids[k], across[k], worst);
    const MetricStatistics* s = report.grids[k].find("growth_ratio");
    growth.push_back(s ? s->max : NAN);
  }
  ModelQuality model = model_quality(blocks, of, grids, growth);
  model.blocks_file = blocks_path;
  return model;
}

} // namespace

QualityReport run_quality_report(const QualityOptions& options, std::ostream& out) {
  if (options.grid_paths.empty()) throw_usage("no grid file given");
  if (options.worst < 0) throw_usage("--worst must be >= 0");
  if (!find_metric(options.color_by))
    throw_usage("--color-by '" + options.color_by +
                "': unknown metric (see docs/quality-report.md)");
  std::vector<Gate> gates;
  for (const auto& text : options.require) gates.push_back(parse_gate(text));

  io::PatchFile patches;
  if (!options.surface_path.empty()) patches = io::read_patch_file(options.surface_path);

  QualityReport report;
  for (const auto& path : options.grid_paths) {
    const io::Grid grid = io::read_grid(path);
    const nurbs::BSplineSurface* surface = nullptr;
    if (!options.surface_path.empty())
      surface = &io::patch_of_grid(patches, grid, path, options.surface_path).surface;
    report.grids.push_back(grid_quality(grid, path, surface, options.worst));
  }
  if (!options.blocks_path.empty()) {
    report.model = model_of(report, options.blocks_path, options.worst);
    report.has_model = true;
  }
  for (const auto& gate : gates) {
    if (gate.stat != "model") continue;
    if (!report.has_model)
      throw_usage("--require '" + gate.text + "': model gates need --blocks MODEL.blocks.json");
    report.gates.push_back(evaluate_model_gate(gate, report.model));
  }
  for (const auto& grid : report.grids)
    for (const auto& gate : gates)
      if (gate.stat != "model") report.gates.push_back(evaluate_gate(gate, grid));

  if (!options.csv_path.empty())
    write_file_atomically(
        options.csv_path, [&](std::ostream& s) { write_csv_report(report, s); }, false);
  if (!options.html_path.empty())
    write_file_atomically(
        options.html_path, [&](std::ostream& s) { write_html_report(report, options.color_by, s); },
        false);
  if (!options.json_path.empty() && options.json_path != "-")
    write_file_atomically(
        options.json_path, [&](std::ostream& s) { s << json_report(report); }, false);
  if (options.json_path == "-")
    out << json_report(report);
  else if (options.summary)
    write_summary_report(report, out);
  else
    write_text_report(report, out);
  out.flush();

  std::ostringstream failed;
  int failures = 0;
  for (const auto& r : report.gates) {
    if (r.passed) continue;
    if (failures++) failed << "; ";
    failed << "'" << r.gate.text << "' on " << r.grid << ": ";
    if (std::isnan(r.value)) {
      failed << r.note;
    } else {
      failed.precision(6);
      failed << r.gate.stat << (r.gate.stat == "count" ? "_" : ".") << r.gate.metric << " = "
             << r.value << ", missed by " << r.margin;
    }
  }
  if (failures)
    throw Error(ErrorKind::GateFailed, "", "",
                std::to_string(failures) + " gate" + (failures > 1 ? "s" : "") +
                    " failed: " + failed.str());
  return report;
}

} // namespace sg::quality
