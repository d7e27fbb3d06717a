// quality_gate: the --require expressions of sg-quality and their evaluation on a grid.
//
// Grammar (whitespace allowed between tokens; docs/quality-report.md "Gates"):
//   gate   := term op number
//   term   := stat "." metric        e.g. min.scaled_jacobian, p95.orthogonality
//           | "model." figure        e.g. model.unmatched (model_quality.h model_figure names)
//           | count                  count_folded, count_degenerate, count_cells,
//                                    count_nonfinite.METRIC
//   stat   := min | max | mean | p1 | p5 | p50 | p95 | p99
//   metric := a name of metric_table() or node_orthogonality
//   op     := >= | <= | > | < | == | !=
//   number := a decimal floating-point literal (1, 0.3, -2e-3)
// Out: parse_gate() -> Gate; evaluate_gate(gate, grid) -> GateResult with the value, passed and
// the margin: how far the value is on the wrong side (0 when passed; for == the distance, for
// != 0). A metric absent from a grid (surface distances without --surface) fails the gate with
// value NaN and says so. A statistic that is NaN (no finite value) fails.
// Errors: parse_gate throws sg::Error(Usage) naming the expression and the offending token.
// noexcept evaluation. Cost: negligible.
// See also: quality_report.h, metric_table.h.
#pragma once

#include <string>

namespace sg::quality {

struct GridQuality;  // quality_report.h
struct ModelQuality; // model_quality.h

enum class GateOp { ge, le, gt, lt, eq, ne };

struct Gate {
  std::string text;   // as given
  std::string stat;   // "min", ..., "count" or "model"
  std::string metric; // metric name, or "folded", "degenerate", "cells", "nonfinite.METRIC"
  GateOp op = GateOp::ge;
  double threshold = 0;
};

struct GateResult {
  Gate gate;
  std::string grid; // GridQuality::name
  double value = 0; // the statistic's value on that grid (NaN if absent)
  bool passed = false;
  double margin = 0; // by how much it failed, >= 0
  std::string note;  // why it failed when the value is missing
};

Gate parse_gate(const std::string& text);
GateResult evaluate_gate(const Gate& gate, const GridQuality& grid);
/// A gate whose stat is "model", on the model section; its grid is named "model".
GateResult evaluate_model_gate(const Gate& gate, const ModelQuality& model);
const char* gate_op_text(GateOp op);

} // namespace sg::quality
