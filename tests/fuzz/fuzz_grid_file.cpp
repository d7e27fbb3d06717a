// Fuzz io::parse_grid (grid files, docs/formats.md): an accepted grid has ni, nj >= 2, five
// fields of ni*nj values, all finite (the reader refuses NaN/Inf), and small ones go through the
// quality metrics (grid_quality) without a crash or a sanitizer report.
#include "fuzz_common.h"

#include "surfgrid/io/grid.h"
#include "surfgrid/quality/quality_report.h"

#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  sg::io::Grid grid;
  try {
    grid = sg::io::parse_grid(bytes, "fuzz.sgrid");
  } catch (const sg::Error& e) {
    sg::fuzz::check_refusal(e, "fuzz.sgrid");
    return 0;
  }
  sg::fuzz::check(grid.ni >= 2 && grid.nj >= 2, "accepted a grid smaller than 2x2");
  const size_t n = grid.node_count();
  for (const auto* field : {&grid.u, &grid.v, &grid.x, &grid.y, &grid.z}) {
    sg::fuzz::check(field->size() == n, "a field's length is not ni*nj");
    for (double value : *field)
      sg::fuzz::check(std::isfinite(value), "accepted a non-finite value");
  }
  if (n <= 4096) (void)sg::quality::grid_quality(grid, "fuzz.sgrid", nullptr, 5);
  return 0;
}
