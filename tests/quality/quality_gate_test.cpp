// quality_gate: the --require expression form, its errors, and evaluation with margins.
#include "surfgrid/quality/quality_gate.h"

#include "surfgrid/core/error.h"
#include "surfgrid/quality/quality_report.h"

#include "grid_fixtures.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sg;
using namespace sg::quality;

TEST_CASE("quality_gate parses the documented forms", "[quality]") {
  auto g = parse_gate("min.scaled_jacobian>=0.3");
  CHECK(g.stat == "min");
  CHECK(g.metric == "scaled_jacobian");
  CHECK(g.op == GateOp::ge);
  CHECK(g.threshold == 0.3);
  g = parse_gate("  p95 . orthogonality <  12.5 ");
  CHECK(g.stat == "p95");
  CHECK(g.metric == "orthogonality");
  CHECK(g.op == GateOp::lt);
  g = parse_gate("count_folded==0");
  CHECK(g.stat == "count");
  CHECK(g.metric == "folded");
  CHECK(g.op == GateOp::eq);
  g = parse_gate("count_nonfinite.condition<=2");
  CHECK(g.metric == "nonfinite.condition");
  g = parse_gate("model.unmatched==0");
  CHECK(g.stat == "model");
  CHECK(g.metric == "unmatched");
  g = parse_gate("max.node_orthogonality!=-1e-3");
  CHECK(g.op == GateOp::ne);
  CHECK(g.threshold == -1e-3);
}

TEST_CASE("quality_gate rejects malformed expressions as usage errors", "[quality]") {
  for (const char* bad : {"min.scaled_jacobian", "min.scaled_jacobian>=", "scaled_jacobian>=0.3",
                          "median.skew<1", "min.no_such_metric>=0", "min.skew>=abc", "min.skew>=1x",
                          "count_foldd==0", "count_folded.skew==0", "min.skew=>1", ">=0.3", "",
                          "min.skew>=nan", "model.gaps==0", "model>=1"}) {
    INFO(bad);
    try {
      parse_gate(bad);
      FAIL("accepted");
    } catch (const Error& e) {
      CHECK(e.kind() == ErrorKind::Usage);
      CHECK_THAT(e.what(), Catch::Contains("--require"));
    }
  }
}

TEST_CASE("quality_gate evaluates with the margin of failure", "[quality]") {
  // Uniform 2:1 rectangle cells: scaled Jacobian 1 everywhere, skew 0, length ratio 2.
  const auto grid = test::make_grid(5, 4, [](double s, double t) { return Vec3{8 * s, 3 * t, 0}; });
  const GridQuality q = grid_quality(grid, "rect", nullptr);
  auto pass = evaluate_gate(parse_gate("min.scaled_jacobian>=0.3"), q);
  CHECK(pass.passed);
  CHECK(pass.value == Approx(1));
  CHECK(pass.margin == 0);
  auto fail = evaluate_gate(parse_gate("max.length_ratio<=1.5"), q);
  CHECK_FALSE(fail.passed);
  CHECK(fail.value == Approx(2));
  CHECK(fail.margin == Approx(0.5));
  auto cells = evaluate_gate(parse_gate("count_cells==12"), q);
  CHECK(cells.passed);
  auto folded = evaluate_gate(parse_gate("count_folded<1"), q);
  CHECK(folded.passed);
  auto strict = evaluate_gate(parse_gate("min.scaled_jacobian>1"), q);
  CHECK_FALSE(strict.passed);
  auto missing = evaluate_gate(parse_gate("max.surface_distance_centre<=0.01"), q);
  CHECK_FALSE(missing.passed);
  CHECK(std::isnan(missing.value));
  CHECK_THAT(missing.note, Catch::Contains("--surface"));
}

TEST_CASE("quality_gate evaluates model gates once, on the model", "[quality][model]") {
  ModelQuality model;
  model.unmatched = 2;
  auto r = evaluate_model_gate(parse_gate("model.unmatched==0"), model);
  CHECK(r.grid == "model");
  CHECK_FALSE(r.passed);
  CHECK(r.value == 2);
  CHECK(r.margin == 2);
  model.unmatched = 0;
  CHECK(evaluate_model_gate(parse_gate("model.unmatched==0"), model).passed);
}
