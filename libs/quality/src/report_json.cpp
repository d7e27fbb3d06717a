#include "surfgrid/quality/report_json.h"

#include "surfgrid/quality/metric_table.h"
#include "surfgrid/quality/quality_gate.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace sg::quality {

namespace {

using nlohmann::ordered_json;

ordered_json number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

ordered_json cell_list(const std::vector<CellIndex>& cells) {
  ordered_json list = ordered_json::array();
  for (const auto& c : cells) list.push_back({c.i, c.j});
  return list;
}

ordered_json statistics(const MetricStatistics& s, const MetricInfo* info) {
  ordered_json j;
  if (info) {
    j["unit"] = info->unit;
    j["worse"] = worse_name(info->worse);
    j["group"] = info->group;
  } else {
    j["unit"] = "deg";
    j["worse"] = "high";
    j["group"] = "cfd";
  }
  j["count"] = s.count;
  j["non_finite"] = s.non_finite;
  j["min"] = number(s.min);
  j["max"] = number(s.max);
  j["mean"] = number(s.mean);
  j["p1"] = number(s.p1);
  j["p5"] = number(s.p5);
  j["p50"] = number(s.p50);
  j["p95"] = number(s.p95);
  j["p99"] = number(s.p99);
  ordered_json worst = ordered_json::array();
  for (const auto& w : s.worst)
    worst.push_back({{"i", w.i}, {"j", w.j}, {"value", number(w.value)}});
  j["worst"] = worst;
  return j;
}

} // namespace

std::string json_report(const QualityReport& report) {
  ordered_json root;
  root["format"] = "surfgrid-quality";
  root["version"] = 1;
  ordered_json grids = ordered_json::array();
  for (const auto& g : report.grids) {
    ordered_json j;
    j["name"] = g.name;
    j["ni"] = g.ni;
    j["nj"] = g.nj;
    j["cells"] = g.cells.cell_count();
    j["periodic_i"] = g.periodic_i;
    j["periodic_j"] = g.periodic_j;
    j["units"] = g.units;
    j["mean_aspect_ratio"] = number(g.cells.mean_aspect_ratio);
    j["folded"] = {{"count", g.cells.folded_cells.size()},
                   {"cells", cell_list(g.cells.folded_cells)}};
    j["degenerate"] = {{"count", g.cells.degenerate_cells.size()},
                       {"cells", cell_list(g.cells.degenerate_cells)}};
    ordered_json metrics;
    for (const auto& s : g.metrics) metrics[s.name] = statistics(s, find_metric(s.name));
    j["metrics"] = metrics;
    j["node_metrics"] = {{"node_orthogonality", statistics(g.node_orthogonality, nullptr)}};
    grids.push_back(j);
  }
  root["grids"] = grids;
  ordered_json comparison = ordered_json::array();
  for (size_t k = 1; k < report.grids.size(); ++k) {
    ordered_json c;
    c["grid"] = k;
    c["against"] = 0;
    ordered_json metrics;
    for (const auto& s : report.grids[k].metrics) {
      const auto* base = report.grids[0].find(s.name);
      if (!base) continue;
      metrics[s.name] = {{"min", number(s.min - base->min)},    {"max", number(s.max - base->max)},
                         {"mean", number(s.mean - base->mean)}, {"p1", number(s.p1 - base->p1)},
                         {"p5", number(s.p5 - base->p5)},       {"p50", number(s.p50 - base->p50)},
                         {"p95", number(s.p95 - base->p95)},    {"p99", number(s.p99 - base->p99)}};
    }
    c["difference"] = metrics;
    c["folded_difference"] = long(report.grids[k].cells.folded_cells.size()) -
                             long(report.grids[0].cells.folded_cells.size());
    comparison.push_back(c);
  }
  root["comparison"] = comparison;
  if (report.has_model) {
    const ModelQuality& m = report.model;
    root["model"] = {{"blocks_file", m.blocks_file},
                     {"blocks", m.blocks},
                     {"interface_nodes", m.interface_nodes},
                     {"unmatched", m.unmatched},
                     {"max_gap", number(m.max_gap)},
                     {"model_size", number(m.model_size)},
                     {"max_gap_relative", number(m.max_gap_relative)},
                     {"undeclared_free_edges", m.undeclared_free_edges},
                     {"open_by_omission", m.open_by_omission},
                     {"skipped_faces", m.skipped_faces},
                     {"max_interface_jump", number(m.max_interface_jump)},
                     {"worst_interface", m.worst_interface},
                     {"max_growth_ratio", number(m.max_growth_ratio)}};
  }
  ordered_json gates = ordered_json::array();
  for (const auto& r : report.gates) {
    ordered_json j;
    j["expression"] = r.gate.text;
    j["grid"] = r.grid;
    j["value"] = number(r.value);
    j["passed"] = r.passed;
    j["margin"] = number(r.margin);
    if (!r.note.empty()) j["note"] = r.note;
    gates.push_back(j);
  }
  root["gates"] = gates;
  return root.dump(2) + "\n";
}

} // namespace sg::quality
