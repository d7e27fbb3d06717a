// Fuzz quality::parse_gate (sg-quality --require): an expression parses to a Gate or is refused
// with sg::Error(Usage) (exit 1) quoting it; a parsed gate evaluates on a small real grid's
// statistics without a crash, and a passed gate has margin 0.
#include "fuzz_common.h"

#include "surfgrid/io/grid.h"
#include "surfgrid/quality/quality_gate.h"
#include "surfgrid/quality/quality_report.h"

#include <cstdint>

namespace {
const sg::quality::GridQuality& sample_quality() {
  static const sg::quality::GridQuality quality = [] {
    sg::io::Grid grid;
    grid.resize(4, 3);
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        const int k = grid.index(i, j);
        grid.u[k] = i / 3.0;
        grid.v[k] = j / 2.0;
        grid.x[k] = i + 0.2 * j * j;
        grid.y[k] = j;
        grid.z[k] = 0.1 * i * j;
      }
    return sg::quality::grid_quality(grid, "sample.sgrid", nullptr, 3);
  }();
  return quality;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sg::quality::Gate gate;
  try {
    gate = sg::quality::parse_gate(text);
  } catch (const sg::Error& e) {
    sg::fuzz::check(e.kind() == sg::ErrorKind::Usage,
                    std::string("parse_gate error is not a usage error: ") + e.what());
    return 0;
  }
  const sg::quality::GateResult r = sg::quality::evaluate_gate(gate, sample_quality());
  sg::fuzz::check(!r.passed || r.margin == 0, "a passed gate with a margin");
  sg::fuzz::check(r.margin >= 0 || std::isnan(r.margin), "a negative margin");
  (void)sg::quality::gate_op_text(gate.op);
  return 0;
}
