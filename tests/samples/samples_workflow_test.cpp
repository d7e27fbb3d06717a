// Runs samples/Makefile end to end at small sizes into a temporary directory and checks what a
// user relies on: every output exists, a second make has nothing to do, no elliptic grid folds,
// and on the badly parametrized sample the elliptic grid is far less skewed and far more
// orthogonal than the algebraic one (the paper's main argument).
#include "test_support.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

using sg::test::file_exists;
using sg::test::run_command;

namespace {

const nlohmann::json& grid_report(const nlohmann::json& report, const std::string& suffix) {
  for (const auto& g : report["grids"]) {
    const std::string name = g["name"];
    if (name.size() >= suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      return g;
  }
  FAIL("no grid named *" << suffix << " in the quality report");
  throw std::logic_error("unreachable");
}

} // namespace

TEST_CASE("samples Makefile runs the whole chain and the elliptic grids win", "[samples][slow]") {
  sg::test::TempDir dir;
  const std::string make = "make -C " + std::string(SG_SOURCE_DIR) +
                           "/samples BIN=" + std::string(SG_TOOL_DIR) + " OUT=" + dir.path() +
                           " SIZE=33x25 -j2";
  const auto run = run_command(make);
  INFO(run.out << run.err);
  REQUIRE(run.exit_code == 0);

  const std::vector<std::string> grids = {
      "singular-1",           "rocket-1", "rocket-2", "rocket-3", "concave-convex-1", "periodic-1",
      "badly-parametrized-1", "cloud-1"};
  for (const auto& g : grids) {
    CHECK(file_exists(dir.file(g + ".tfi.sgrid")));
    CHECK(file_exists(dir.file(g + ".ell.sgrid")));
    CHECK(file_exists(dir.file(g + ".ell.vts")));
  }
  CHECK(file_exists(dir.file("report.html")));
  CHECK(file_exists(dir.file("samples.cgns")));
  CHECK(file_exists(dir.file("cloud.nurbs.json")));

  // A second make has nothing left to do: it would run no tool (only print the summary).
  const auto again = run_command(make + " -n");
  CHECK(again.exit_code == 0);
  CHECK(again.out.find("/sg-") == std::string::npos);

  std::ifstream in(dir.file("quality.json"));
  const nlohmann::json report = nlohmann::json::parse(in);
  for (const auto& g : grids) {
    INFO(g);
    CHECK(grid_report(report, g + ".ell.sgrid")["folded"]["count"] == 0);
  }
  const auto& tfi = grid_report(report, "badly-parametrized-1.tfi.sgrid")["metrics"];
  const auto& ell = grid_report(report, "badly-parametrized-1.ell.sgrid")["metrics"];
  const double tfi_skew = tfi["skew"]["max"], ell_skew = ell["skew"]["max"];
  const double tfi_orth = tfi["orthogonality"]["max"], ell_orth = ell["orthogonality"]["max"];
  WARN("badly-parametrized max skew: TFI " << tfi_skew << ", elliptic " << ell_skew
                                           << "; max orthogonality deviation: TFI " << tfi_orth
                                           << " deg, elliptic " << ell_orth << " deg");
  CHECK(ell_skew < 0.2 * tfi_skew);
  CHECK(ell_orth < 0.2 * tfi_orth);
}

TEST_CASE("make model: the sewn rocket and two real models as watertight multi-block CGNS",
          "[samples][model]") {
  // The Makefile gates each model on model.unmatched==0, no undeclared hole and no fold before it
  // writes the CGNS; the test then reads each model's quality JSON and checks what it says.
  if (!sg::test::have_shared({"cad/exhaust.stp", "cad/cone_sphere_catia.stp"})) return;
  sg::test::TempDir dir;
  const std::string make = "make -C " + std::string(SG_SOURCE_DIR) +
                           "/samples model BIN=" + std::string(SG_TOOL_DIR) + " OUT=" + dir.path() +
                           " SHARED=" + std::string(SG_SHARED_DIR) + " -j2";
  const auto run = run_command(make);
  INFO(run.out << run.err);
  REQUIRE(run.exit_code == 0);
  // The rocket's blocks in one run, their shared circles floating (FLOATING=1).
  CHECK(run.out.find("--bc shared=floating -o " + dir.file("model/rocket/floating")) !=
        std::string::npos);
  for (const std::string model : {"rocket", "exhaust", "cone_sphere_catia"}) {
    INFO(model);
    const std::string d = dir.file("model/" + model + "/");
    CHECK(file_exists(d + model + ".cgns"));
    CHECK(file_exists(d + model + ".xyz"));
    std::ifstream in(d + "quality.json");
    const nlohmann::json q = nlohmann::json::parse(in);
    CHECK(q["model"]["unmatched"] == 0);
    CHECK(q["model"]["undeclared_free_edges"] == 0);
    CHECK(q["model"]["interface_nodes"].get<int>() > 100);
    for (const auto& g : q["grids"]) CHECK(g["folded"]["count"] == 0);
  }
  // A second make has nothing to do.
  const auto again = run_command(make + " -n");
  CHECK(again.out.find("/sg-") == std::string::npos);
}
