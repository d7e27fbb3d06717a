#include "surfgrid/quality/quality_gate.h"

#include "surfgrid/core/error.h"
#include "surfgrid/quality/metric_table.h"
#include "surfgrid/quality/model_quality.h"
#include "surfgrid/quality/quality_report.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <regex>

namespace sg::quality {

namespace {

[[noreturn]] void bad_gate(const std::string& text, const std::string& why) {
  throw_usage("--require '" + text + "': " + why +
              " (expected STAT.METRIC OP NUMBER, e.g. 'min.scaled_jacobian>=0.3'; see "
              "docs/quality-report.md)");
}

bool known_metric(const std::string& name) {
  return name == "node_orthogonality" || find_metric(name) != nullptr;
}

double statistic(const MetricStatistics& s, const std::string& stat) {
  if (stat == "min") return s.min;
  if (stat == "max") return s.max;
  if (stat == "mean") return s.mean;
  if (stat == "p1") return s.p1;
  if (stat == "p5") return s.p5;
  if (stat == "p50") return s.p50;
  if (stat == "p95") return s.p95;
  if (stat == "p99") return s.p99;
  return std::numeric_limits<double>::quiet_NaN();
}

// Sets passed and margin from r.value and the gate (a NaN value fails).
void compare(GateResult& r) {
  const Gate& gate = r.gate;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double v = r.value, t = gate.threshold;
  if (std::isnan(v)) {
    r.passed = false;
    r.margin = nan;
    return;
  }
  switch (gate.op) {
  case GateOp::ge:
    r.passed = v >= t, r.margin = t - v;
    break;
  case GateOp::le:
    r.passed = v <= t, r.margin = v - t;
    break;
  case GateOp::gt:
    r.passed = v > t, r.margin = t - v;
    break;
  case GateOp::lt:
    r.passed = v < t, r.margin = v - t;
    break;
  case GateOp::eq:
    r.passed = v == t, r.margin = std::fabs(v - t);
    break;
  case GateOp::ne:
    r.passed = v != t, r.margin = 0;
    break;
  }
  if (r.passed) r.margin = 0;
}

} // namespace

const char* gate_op_text(GateOp op) {
  switch (op) {
  case GateOp::ge:
    return ">=";
  case GateOp::le:
    return "<=";
  case GateOp::gt:
    return ">";
  case GateOp::lt:
    return "<";
  case GateOp::eq:
    return "==";
  case GateOp::ne:
    return "!=";
  }
  return "?";
}

Gate parse_gate(const std::string& text) {
  static const std::regex form(
      R"(^\s*([A-Za-z_][A-Za-z0-9_]*)(?:\s*\.\s*([A-Za-z_][A-Za-z0-9_.]*))?\s*(>=|<=|==|!=|>|<)\s*(\S+)\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, form)) {
    if (text.find_first_of("<>=!") == std::string::npos) bad_gate(text, "no comparison operator");
    bad_gate(text, "not of the form STAT.METRIC OP NUMBER");
  }
  Gate gate;
  gate.text = text;
  const std::string head = m[1], tail = m[2], op = m[3], number = m[4];
  double unused = 0;
  if (head == "model") {
    if (!model_figure(ModelQuality{}, tail, unused))
      bad_gate(text, "unknown model figure '" + tail +
                         "' (unmatched, interface_nodes, max_gap, max_gap_relative, "
                         "undeclared_free_edges, open_by_omission, skipped_faces, "
                         "max_interface_jump, max_growth_ratio, blocks)");
    gate.stat = head;
    gate.metric = tail;
  } else if (head.rfind("count_", 0) == 0) {
    gate.stat = "count";
    gate.metric = head.substr(6);
    if (gate.metric == "nonfinite") {
      if (!known_metric(tail)) bad_gate(text, "unknown metric '" + tail + "'");
      gate.metric = "nonfinite." + tail;
    } else if (!tail.empty()) {
      bad_gate(text, "'" + head + "' takes no metric");
    } else if (gate.metric != "folded" && gate.metric != "degenerate" && gate.metric != "cells") {
      bad_gate(text, "unknown count '" + head +
                         "' (count_folded, count_degenerate, count_cells, count_nonfinite.METRIC)");
    }
  } else {
    static const char* stats[] = {"min", "max", "mean", "p1", "p5", "p50", "p95", "p99"};
    bool ok = false;
    for (const char* s : stats) ok = ok || head == s;
    if (!ok) bad_gate(text, "unknown statistic '" + head + "' (min max mean p1 p5 p50 p95 p99)");
    if (tail.empty()) bad_gate(text, "missing '.METRIC' after '" + head + "'");
    if (!known_metric(tail)) bad_gate(text, "unknown metric '" + tail + "'");
    gate.stat = head;
    gate.metric = tail;
  }
  gate.op = op == ">="   ? GateOp::ge
            : op == "<=" ? GateOp::le
            : op == ">"  ? GateOp::gt
            : op == "<"  ? GateOp::lt
            : op == "==" ? GateOp::eq
                         : GateOp::ne;
  char* end = nullptr;
  gate.threshold = std::strtod(number.c_str(), &end);
  if (end == number.c_str() || *end != '\0' || !std::isfinite(gate.threshold))
    bad_gate(text, "'" + number + "' is not a number");
  return gate;
}

GateResult evaluate_gate(const Gate& gate, const GridQuality& grid) {
  GateResult r;
  r.gate = gate;
  r.grid = grid.name;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.value = nan;
  if (gate.stat == "count") {
    if (gate.metric == "folded") r.value = double(grid.cells.folded_cells.size());
    if (gate.metric == "degenerate") r.value = double(grid.cells.degenerate_cells.size());
    if (gate.metric == "cells") r.value = double(grid.cells.cell_count());
    if (gate.metric.rfind("nonfinite.", 0) == 0) {
      const auto* s = grid.find(gate.metric.substr(10));
      if (s)
        r.value = double(s->non_finite);
      else
        r.note = "metric " + gate.metric.substr(10) + " not computed for this grid";
    }
  } else {
    const auto* s = grid.find(gate.metric);
    if (!s) {
      r.note = "metric " + gate.metric + " not computed for this grid" +
               (gate.metric.rfind("surface_", 0) == 0 ? " (needs --surface)" : "");
    } else {
      r.value = statistic(*s, gate.stat);
      if (std::isnan(r.value)) r.note = "no finite value of " + gate.metric;
    }
  }
  compare(r);
  return r;
}

GateResult evaluate_model_gate(const Gate& gate, const ModelQuality& model) {
  GateResult r;
  r.gate = gate;
  r.grid = "model";
  if (!model_figure(model, gate.metric, r.value)) {
    r.value = std::numeric_limits<double>::quiet_NaN();
    r.note = "no model figure " + gate.metric;
  }
  compare(r);
  return r;
}

} // namespace sg::quality
