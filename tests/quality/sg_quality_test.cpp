// sg-quality end to end: grids written with io::write_grid into a temporary folder, the built
// tool run on them; its table, JSON, CSV and HTML checked against the library's numbers, gates
// and their exit codes, --surface distances against the exact sagitta of a NURBS cylinder, and
// the HTML page loaded in headless Chromium without console errors; with --blocks, the growth
// ratio across an interface of two hand-made planar blocks in every report and gate.
#include "surfgrid/core/sha256.h"
#include "surfgrid/io/blocks.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/quality/quality_report.h"

#include "grid_fixtures.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

using namespace sg;
using namespace sg::quality;

namespace {

std::string tool() {
  return test::tool_path("sg-quality");
}

std::string slurp(const std::string& path) {
  REQUIRE(test::file_exists(path));
  return test::read_file(path);
}

// A quarter cylinder of radius R and height H as an exact rational quadratic NURBS.
io::Patch cylinder_patch(double R, double H) {
  io::Patch p;
  p.id = 1;
  p.name = "quarter cylinder";
  p.source_type = "cylinder";
  auto& s = p.surface;
  s.degree_u = 2, s.degree_v = 1, s.poles_u = 3, s.poles_v = 2;
  s.knots_u = {0, 0, 0, 1, 1, 1};
  s.knots_v = {0, 0, 1, 1};
  const double w = std::sqrt(0.5);
  s.poles = {{R, 0, 0}, {R, R, 0}, {0, R, 0}, {R, 0, H}, {R, R, H}, {0, R, H}};
  s.weights = {1, w, 1, 1, w, 1};
  p.u_min = 0, p.u_max = 1, p.v_min = 0, p.v_max = 1;
  return p;
}

io::Grid grid_on(const io::Patch& patch, int ni, int nj) {
  io::Grid g = test::make_grid(ni, nj, [](double, double) { return Vec3{}; });
  for (size_t k = 0; k < g.node_count(); ++k) {
    const Vec3 p = nurbs::surface_point(patch.surface, g.u[k], g.v[k]);
    g.x[k] = p.x, g.y[k] = p.y, g.z[k] = p.z;
  }
  g.patch_id = patch.id;
  g.patch_hash = io::patch_hash(patch);
  return g;
}

// Two planar blocks side by side, 3 x 2 nodes each: A on [0,2] x [0,1] (cells 1 wide), B on
// [2,8] x [0,1] (cells 3 wide), A's imax the interface with B's imin along edge 2. Writes
// two.blocks.json and a.sgrid, b.sgrid (made from it, as sg-tfi --blocks makes them) into dir.
void write_two_blocks(const test::TempDir& dir) {
  io::BlocksFile f;
  f.patch_file = "two.nurbs.json";
  f.patch_sha256 = std::string(64, 'a');
  f.spacing = 1;
  const Vec3 corners[] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}, {8, 0, 0}, {8, 1, 0}};
  for (int k = 1; k <= 6; ++k) f.vertices.push_back({k, corners[k - 1]});
  auto edge = [](int id, int a, int b, int cells) {
    io::BlockEdge e;
    e.id = id, e.start_vertex = a, e.end_vertex = b, e.length = 1;
    for (int k = 0; k <= cells; ++k) e.t.push_back(k / double(cells));
    e.breaks = {0, cells};
    return e;
  };
  f.edges = {edge(1, 1, 2, 2), edge(2, 2, 3, 1), edge(3, 4, 3, 2), edge(4, 1, 4, 1),
             edge(5, 2, 5, 2), edge(6, 3, 6, 2), edge(7, 5, 6, 1)};
  auto seg = [](int edge, int from, int to) { return io::BlockSegment{0, 0, edge, from, to}; };
  io::Block a;
  a.id = 1, a.name = "a", a.patch = 1, a.ni = 3, a.nj = 2;
  a.sides[0].segments = {seg(4, 0, 1)};
  a.sides[1].segments = {seg(2, 0, 1)};
  a.sides[2].segments = {seg(1, 0, 2)};
  a.sides[3].segments = {seg(3, 0, 2)};
  io::Block b = a;
  b.id = 2, b.name = "b", b.patch = 2;
  b.sides[0].segments = {seg(2, 0, 1)};
  b.sides[1].segments = {seg(7, 0, 1)};
  b.sides[2].segments = {seg(5, 0, 2)};
  b.sides[3].segments = {seg(6, 0, 2)};
  f.blocks = {a, b};
  f.interfaces.push_back({1, int(io::Side::imax), 0, 1, 2, int(io::Side::imin), 0, 1, false, 2});
  f.free_sides = {{1, 0, 0, 1, 4}, {1, 2, 0, 2, 1}, {1, 3, 0, 2, 3},
                  {2, 1, 0, 1, 7}, {2, 2, 0, 2, 5}, {2, 3, 0, 2, 6}};
  const std::string text = io::format_blocks_file(f);
  test::write_file(dir.file("two.blocks.json"), text);
  for (const io::Block& block : f.blocks) {
    const double x0 = block.id == 1 ? 0 : 2, w = block.id == 1 ? 2 : 6;
    io::Grid g = test::make_grid(3, 2, [&](double s, double t) { return Vec3{x0 + w * s, t, 0}; });
    g.block_id = block.id, g.block_name = block.name;
    g.blocks_file = "two.blocks.json", g.blocks_hash = sha256_hex(text);
    io::write_grid(g, dir.file(block.name + ".sgrid"));
  }
}

} // namespace

TEST_CASE("sg-quality prints the table and agrees with the library", "[quality][cli]") {
  test::TempDir dir;
  const auto grid = test::demo_grid(21, 15, 50);
  io::write_grid(grid, dir.file("ell.sgrid"));
  const auto run = test::run_command(tool() + " " + dir.file("ell.sgrid"));
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(run.err.empty());
  CHECK_THAT(run.out, Catch::Contains("21 x 15 nodes, 280 cells"));
  CHECK_THAT(run.out, Catch::Contains("folded cells: 0"));
  for (const char* metric : {"scaled_jacobian", "warpage", "equiangle_skew", "orthogonality",
                             "conformality_length", "param_jacobian", "node_orthogonality"})
    CHECK_THAT(run.out, Catch::Contains(metric));
}

TEST_CASE("sg-quality --json: the documented schema with the library's values", "[quality][cli]") {
  test::TempDir dir;
  const auto tfi = test::demo_grid(21, 15, 0), ell = test::demo_grid(21, 15, 50);
  io::write_grid(tfi, dir.file("tfi.sgrid"));
  io::write_grid(ell, dir.file("ell.sgrid"));
  const auto run = test::run_command(tool() + " " + dir.file("tfi.sgrid") + " " +
                                     dir.file("ell.sgrid") + " --json - --worst 3");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const auto j = nlohmann::json::parse(run.out);
  CHECK(j["format"] == "surfgrid-quality");
  CHECK(j["version"] == 1);
  REQUIRE(j["grids"].size() == 2);
  const auto expected = grid_quality(ell, "ell", nullptr, 3);
  const auto& g = j["grids"][1];
  CHECK(g["ni"] == 21);
  CHECK(g["nj"] == 15);
  CHECK(g["cells"] == 280);
  CHECK(g["folded"]["count"] == expected.cells.folded_cells.size());
  for (const auto& s : expected.metrics) {
    INFO(s.name);
    const auto& m = g["metrics"][s.name];
    REQUIRE(m.is_object());
    CHECK(m["min"].get<double>() == s.min); // 17 digits: exact
    CHECK(m["p95"].get<double>() == s.p95);
    CHECK(m["mean"].get<double>() == s.mean);
    REQUIRE(m["worst"].size() == 3);
    CHECK(m["worst"][0]["i"] == s.worst[0].i);
    CHECK(m["worst"][0]["j"] == s.worst[0].j);
  }
  CHECK(g["node_metrics"]["node_orthogonality"]["max"].get<double>() ==
        expected.node_orthogonality.max);
  // The comparison holds grid 2 minus grid 1.
  const auto tfi_q = grid_quality(tfi, "tfi", nullptr, 3);
  REQUIRE(j["comparison"].size() == 1);
  CHECK(j["comparison"][0]["difference"]["scaled_jacobian"]["min"].get<double>() ==
        Approx(expected.find("scaled_jacobian")->min - tfi_q.find("scaled_jacobian")->min));
}

TEST_CASE("sg-quality gates: pass 0, fail 3 with the margin, malformed 1", "[quality][cli]") {
  test::TempDir dir;
  const auto grid = test::demo_grid(21, 15, 50);
  io::write_grid(grid, dir.file("g.sgrid"));
  const auto q = grid_quality(grid, "g", nullptr);
  const double min_sj = q.find("scaled_jacobian")->min;
  const std::string g = " " + dir.file("g.sgrid");

  auto ok = test::run_command(tool() + g + " --require 'min.scaled_jacobian>=0.3'" +
                              " --require count_folded==0");
  INFO(ok.err);
  CHECK(ok.exit_code == 0);
  CHECK_THAT(ok.out, Catch::Contains("PASS min.scaled_jacobian>=0.3"));

  auto fail = test::run_command(tool() + g + " --json " + dir.file("q.json") +
                                " --require 'min.scaled_jacobian>=1.5' --require 'max.skew<=10'");
  CHECK(fail.exit_code == 3);
  CHECK_THAT(fail.err, Catch::Contains("1 gate failed"));
  CHECK_THAT(fail.err, Catch::Contains("'min.scaled_jacobian>=1.5'"));
  std::ostringstream missed;
  missed.precision(6);
  missed << "missed by " << 1.5 - min_sj;
  CHECK_THAT(fail.err, Catch::Contains(missed.str()));
  // The reports are still written, with the gate results.
  const auto j = nlohmann::json::parse(slurp(dir.file("q.json")));
  REQUIRE(j["gates"].size() == 2);
  CHECK(j["gates"][0]["passed"] == false);
  CHECK(j["gates"][0]["margin"].get<double>() == Approx(1.5 - min_sj));
  CHECK(j["gates"][1]["passed"] == true);

  auto malformed = test::run_command(tool() + g + " --require 'min.scaled_jacobian=>0.3'");
  CHECK(malformed.exit_code == 1);
  CHECK_THAT(malformed.err, Catch::Contains("--require"));
  auto unknown = test::run_command(tool() + g + " --require 'min.jacobean>=0'");
  CHECK(unknown.exit_code == 1);
  CHECK_THAT(unknown.err, Catch::Contains("unknown metric 'jacobean'"));
  auto colour = test::run_command(tool() + g + " --color-by nothing --html " + dir.file("x.html"));
  CHECK(colour.exit_code == 1);
  CHECK_FALSE(test::file_exists(dir.file("x.html")));
  auto missing = test::run_command(tool() + " " + dir.file("absent.sgrid"));
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Catch::Contains("absent.sgrid"));
  auto none = test::run_command(tool());
  CHECK(none.exit_code == 1);
}

TEST_CASE("sg-quality folded grid: cells located, gate fails", "[quality][cli]") {
  test::TempDir dir;
  auto grid = test::demo_grid(11, 9, 20);
  const Vec3 a = grid.point(4, 4), b = grid.point(5, 4);
  test::set_point(grid, 4, 4, b);
  test::set_point(grid, 5, 4, a);
  io::write_grid(grid, dir.file("f.sgrid"));
  const auto m = cell_metrics(grid);
  REQUIRE(!m.folded_cells.empty());
  const auto run = test::run_command(tool() + " " + dir.file("f.sgrid") +
                                     " --require count_folded==0 --csv " + dir.file("f.csv"));
  CHECK(run.exit_code == 3);
  CHECK_THAT(run.out, Catch::Contains("folded cells: " + std::to_string(m.folded_cells.size()) +
                                      "  (" + std::to_string(m.folded_cells[0].i) + "," +
                                      std::to_string(m.folded_cells[0].j) + ")"));
  // CSV: one row per cell, the folded flag on exactly the listed cells.
  std::istringstream csv(slurp(dir.file("f.csv")));
  std::string line;
  std::getline(csv, line);
  CHECK(line.rfind("grid,i,j,folded,degenerate,jacobian,scaled_jacobian,", 0) == 0);
  int rows = 0, flagged = 0;
  while (std::getline(csv, line)) {
    ++rows;
    std::istringstream fields(line);
    std::string name, i, j, folded;
    std::getline(fields, name, ','), std::getline(fields, i, ','), std::getline(fields, j, ',');
    std::getline(fields, folded, ',');
    flagged += folded == "1";
  }
  CHECK(rows == 80);
  CHECK(flagged == int(m.folded_cells.size()));
}

TEST_CASE("sg-quality --summary: one line per grid with the library's values", "[quality][cli]") {
  test::TempDir dir;
  const auto good = test::demo_grid(21, 15, 50);
  auto folded = test::demo_grid(11, 9, 20);
  const Vec3 a = folded.point(4, 4), b = folded.point(5, 4);
  test::set_point(folded, 4, 4, b);
  test::set_point(folded, 5, 4, a);
  io::write_grid(good, dir.file("good.sgrid"));
  io::write_grid(folded, dir.file("folded.sgrid"));
  const auto run = test::run_command(tool() + " --summary " + dir.file("good.sgrid") + " " +
                                     dir.file("folded.sgrid") + " --require count_folded==0");
  CHECK(run.exit_code == 3);
  std::istringstream lines(run.out);
  std::vector<std::string> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(line);
  REQUIRE(rows.size() == 4); // header, two grids, the failed gate (the passed one is not shown)
  CHECK(rows[0].rfind("grid ", 0) == 0);
  const GridQuality q = grid_quality(good, "good", nullptr);
  char min_sjac[32];
  std::snprintf(min_sjac, sizeof min_sjac, " %.4g ", q.find("scaled_jacobian")->min);
  CHECK_THAT(rows[1], Catch::Contains(dir.file("good.sgrid")) && Catch::Contains("21x15") &&
                          Catch::Contains(min_sjac));
  const auto m = cell_metrics(folded);
  CHECK_THAT(rows[2], Catch::Contains("11x9      " + std::to_string(m.folded_cells.size()) + " "));
  CHECK_THAT(rows[3], Catch::StartsWith("FAIL count_folded==0 on " + dir.file("folded.sgrid")));
}

TEST_CASE("sg-quality --surface: distances are the cylinder's exact sagitta", "[quality][cli]") {
  test::TempDir dir;
  const double R = 2, H = 3;
  io::PatchFile file;
  file.patches.push_back(cylinder_patch(R, H));
  io::write_patch_file(file, dir.file("cyl.nurbs.json"));
  const io::Grid grid = grid_on(file.patches[0], 9, 4);
  io::write_grid(grid, dir.file("cyl.sgrid"));

  // In the library: every cell's centre and u-edge midpoints lie R (1 - cos(dtheta/2)) inside.
  const auto q = grid_quality(grid, "cyl", &file.patches[0].surface);
  const auto& m = q.cells;
  double largest = 0;
  for (int j = 0; j < m.cells_j; ++j)
    for (int i = 0; i < m.cells_i; ++i) {
      const Vec3 a = grid.point(i, j), b = grid.point(i + 1, j);
      const double half = 0.5 * std::acos((a.x * b.x + a.y * b.y) / (R * R));
      const double sagitta = R * (1 - std::cos(half));
      largest = std::max(largest, sagitta);
      CHECK(m.surface_distance_centre[m.cell_index(i, j)] == Approx(sagitta).epsilon(1e-9));
      CHECK(m.surface_distance_edge[m.cell_index(i, j)] == Approx(sagitta).epsilon(1e-9));
    }
  for (double jac : m.param_jacobian) CHECK(jac == Approx(1.0 / 8 / 3));

  const auto run = test::run_command(tool() + " " + dir.file("cyl.sgrid") + " --surface " +
                                     dir.file("cyl.nurbs.json") + " --json - " +
                                     "--require 'max.surface_distance_centre<=0.05'");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const auto j = nlohmann::json::parse(run.out);
  CHECK(j["grids"][0]["metrics"]["surface_distance_centre"]["max"].get<double>() ==
        Approx(largest).epsilon(1e-9));

  // A grid made on another patch is refused.
  io::Grid other = grid;
  other.patch_hash = "0000000000000000000000000000000000000000000000000000000000000000";
  io::write_grid(other, dir.file("other.sgrid"));
  const auto refused = test::run_command(tool() + " " + dir.file("other.sgrid") + " --surface " +
                                         dir.file("cyl.nurbs.json"));
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.err, Catch::Contains("hash"));
  // Without --surface a distance gate fails and says why.
  const auto needs = test::run_command(tool() + " " + dir.file("cyl.sgrid") +
                                       " --require 'max.surface_distance_centre<=1'");
  CHECK(needs.exit_code == 3);
  CHECK_THAT(needs.err, Catch::Contains("needs --surface"));
}

TEST_CASE("sg-quality --html: self-contained, loads in headless Chromium", "[quality][cli][html]") {
  test::TempDir dir;
  io::write_grid(test::demo_grid(31, 21, 0), dir.file("tfi.sgrid"));
  io::write_grid(test::demo_grid(31, 21, 100), dir.file("ell.sgrid"));
  const auto run =
      test::run_command(tool() + " " + dir.file("tfi.sgrid") + " " + dir.file("ell.sgrid") +
                        " --html " + dir.file("q.html") + " --color-by orthogonality");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const std::string html = slurp(dir.file("q.html"));
  CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK_THAT(html, Catch::Contains("<svg class=\"view\""));
  CHECK_THAT(html, Catch::Contains("<svg class=\"hist\""));
  CHECK_THAT(html, Catch::Contains("<h2>Comparison</h2>"));
  // No network access: the only URLs are the SVG namespace.
  size_t at = 0;
  while ((at = html.find("http", at)) != std::string::npos) {
    CHECK(html.compare(at, 26, "http://www.w3.org/2000/svg") == 0);
    at += 4;
  }
  CHECK(html.find("<script") == std::string::npos);
  CHECK(html.find("src=") == std::string::npos);

  if (!test::file_exists("/usr/bin/chromium")) {
    test::skip("chromium not installed: HTML not loaded in a browser (apt-get install chromium)");
    return;
  }
  const auto browser = test::run_command(
      "timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-dev-shm-usage "
      "--no-first-run --disable-extensions --user-data-dir=" +
      dir.file("profile") + " --enable-logging=stderr --v=0 --dump-dom file://" +
      dir.file("q.html"));
  INFO(browser.err);
  REQUIRE(browser.exit_code == 0);
  CHECK_THAT(browser.out, Catch::Contains("<svg class=\"view\""));
  CHECK(browser.err.find(":CONSOLE") == std::string::npos); // any console message of the page
}

TEST_CASE("sg-quality --blocks: the growth ratio across an interface in every report and gate",
          "[quality][cli]") {
  test::TempDir dir;
  write_two_blocks(dir);
  const std::string args = " --blocks " + dir.file("two.blocks.json") + " " + dir.file("a.sgrid") +
                           " " + dir.file("b.sgrid");
  // Alone, each grid is uniform: growth 1 and the gate passes.
  auto alone = test::run_command(tool() + " " + dir.file("a.sgrid") + " --json - " +
                                 "--require 'max.growth_ratio<=1.3'");
  INFO(alone.err);
  REQUIRE(alone.exit_code == 0);
  CHECK(nlohmann::json::parse(alone.out)["grids"][0]["metrics"]["growth_ratio"]["max"] == 1.0);

  auto run = test::run_command(tool() + args + " --json " + dir.file("q.json") + " --csv " +
                               dir.file("q.csv") + " --html " + dir.file("q.html") +
                               " --color-by growth_ratio --require 'max.growth_ratio<=1.3'");
  INFO(run.err);
  CHECK(run.exit_code == 3); // the cells beside the interface grow 1 -> 3
  CHECK_THAT(run.err, Catch::Contains("max.growth_ratio = 3, missed by 1.7"));
  CHECK_THAT(run.out, Catch::Contains("max growth ratio 3"));
  const auto j = nlohmann::json::parse(slurp(dir.file("q.json")));
  CHECK(j["model"]["max_growth_ratio"].get<double>() == Approx(3));
  CHECK(j["model"]["max_interface_jump"].get<double>() == Approx(3));
  for (int g = 0; g < 2; ++g) {
    const auto& m = j["grids"][g]["metrics"]["growth_ratio"];
    CHECK(m["max"].get<double>() == Approx(3));
    CHECK(m["min"].get<double>() == Approx(1));
    CHECK(m["worst"][0]["i"] == (g == 0 ? 1 : 0)); // A's last cell, B's first
    CHECK(m["worst"][0]["j"] == 0);
  }
  // CSV: one row per cell, growth_ratio 3 beside the interface, 1 away from it.
  std::istringstream csv(slurp(dir.file("q.csv")));
  std::string header, line;
  std::getline(csv, header);
  std::vector<std::string> columns;
  for (std::istringstream h(header); std::getline(h, line, ',');) columns.push_back(line);
  const size_t at =
      size_t(std::find(columns.begin(), columns.end(), "growth_ratio") - columns.begin());
  REQUIRE(at < columns.size());
  std::vector<std::pair<std::string, double>> rows; // "grid i j", growth
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    for (std::istringstream r(line); std::getline(r, header, ',');) cells.push_back(header);
    REQUIRE(cells.size() > at);
    const std::string grid = cells[0].substr(cells[0].size() - 7);
    rows.push_back({grid + " " + cells[1] + " " + cells[2], std::stod(cells[at])});
  }
  REQUIRE(rows.size() == 4);
  const std::vector<std::pair<std::string, double>> expected = {
      {"a.sgrid 0 0", 1}, {"a.sgrid 1 0", 3}, {"b.sgrid 0 0", 3}, {"b.sgrid 1 0", 1}};
  for (size_t k = 0; k < 4; ++k) {
    CHECK(rows[k].first == expected[k].first);
    CHECK(rows[k].second == Approx(expected[k].second));
  }
  CHECK(test::file_exists(dir.file("q.html")));
  // The model gate and the grid gate agree.
  auto model_gate = test::run_command(tool() + args + " --require 'model.max_growth_ratio<=3.01'" +
                                      " --require 'max.growth_ratio<=3.01'");
  INFO(model_gate.err);
  CHECK(model_gate.exit_code == 0);
}
