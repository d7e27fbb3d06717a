// Tests of the sg-info tool, driven as a process: text and --json output against the files'
// contents, recognition by content, and exit code 2 with one line for bad files.
#include "io_fixtures.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <sstream>

#include <algorithm>
#include <filesystem>

using Catch::Matchers::Contains;
using nlohmann::json;
using sg::test::run_command;
using sg::test::tool_path;

namespace {

std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

int line_count(const std::string& s) {
  return int(std::count(s.begin(), s.end(), '\n'));
}

} // namespace

TEST_CASE("sg-info describes a patch file", "[io][cli]") {
  sg::test::TempDir dir;
  const sg::io::PatchFile f = sg::test::sample_patch_file();
  const std::string path = dir.file("model.nurbs.json");
  sg::io::write_patch_file(f, path);

  const auto text = run_command(quoted(tool_path("sg-info")) + " " + quoted(path));
  REQUIRE(text.exit_code == 0);
  CHECK(text.err.empty());
  CHECK_THAT(text.out, Contains("patch file (surfgrid-nurbs v1), units mm, 2 patches, 5 edges"));
  CHECK_THAT(text.out, Contains("patch 1 \"face 1 (bspline)\" (bspline)"));
  CHECK_THAT(text.out, Contains("degrees 3 x 2, poles 5 x 4, rational, periodic in v"));
  CHECK_THAT(text.out, Contains("degrees 1 x 1, poles 2 x 2, non-rational, not periodic"));
  CHECK_THAT(text.out, Contains("2 loops (1 outer, 1 hole), 6 edge uses of 5 edges: 1 seam, 1 "
                                "degenerate"));
  CHECK_THAT(text.out, Contains("loop 0 outer: edges 1, 2 seam, 3 degenerate, 2 seam"));
  CHECK_THAT(text.out, Contains("untrimmed"));

  const auto js = run_command(quoted(tool_path("sg-info")) + " --json " + quoted(path));
  REQUIRE(js.exit_code == 0);
  const json j = json::parse(js.out);
  CHECK(j["kind"] == "patch");
  CHECK(j["units"] == "mm");
  CHECK(j["edge_count"] == 5);
  REQUIRE(j["patches"].size() == 2);
  const json& p = j["patches"][0];
  CHECK(p["id"] == 1);
  CHECK(p["degree_u"] == 3);
  CHECK(p["poles_v"] == 4);
  CHECK(p["rational"] == true);
  CHECK(p["periodic_v"] == true);
  CHECK(p["domain"]["v_max"].get<double>() == f.patches[0].v_max); // exact doubles in JSON
  CHECK(p["seam_edge_count"] == 1);
  CHECK(p["degenerate_edge_count"] == 1);
  CHECK(p["hash"] == sg::io::patch_hash(f.patches[0]));
  CHECK(j["patches"][1]["rational"] == false);
  CHECK(j["patches"][1]["loop_count"] == 0);
}

TEST_CASE("sg-info reads the weights, not the presence of weights", "[io][cli]") {
  sg::test::TempDir dir;
  sg::io::PatchFile f = sg::test::sample_patch_file();
  f.patches[1].surface.weights = {2, 2, 2, 2}; // equal weights: polynomial
  const std::string path = dir.file("w.nurbs.json");
  sg::io::write_patch_file(f, path);
  const auto js = run_command(quoted(tool_path("sg-info")) + " --json " + quoted(path));
  REQUIRE(js.exit_code == 0);
  CHECK(json::parse(js.out)["patches"][1]["rational"] == false);
}

TEST_CASE("sg-info describes a grid file, recognised by content", "[io][cli]") {
  sg::test::TempDir dir;
  sg::io::Grid g = sg::test::sample_grid(6, 5);
  // A misleading name: sg-info must look at the content.
  const std::string path = dir.file("grid.nurbs.json");
  sg::io::write_grid(g, path, sg::io::GridEncoding::text);
  const auto text = run_command(quoted(tool_path("sg-info")) + " " + quoted(path));
  REQUIRE(text.exit_code == 0);
  CHECK_THAT(text.out, Contains("grid file (surfgrid-grid v1, text), 6 x 5 = 30 nodes, units in"));
  CHECK_THAT(text.out, Contains("patch 1, hash " + std::string(64, 'f')));
  CHECK_THAT(text.out, Contains("periodic in i"));
  CHECK_THAT(text.out, Contains("sides: imin periodic, imax periodic, jmin curves (2 segments), "
                                "jmax degenerate"));

  const auto js = run_command(quoted(tool_path("sg-info")) + " --json " + quoted(path));
  REQUIRE(js.exit_code == 0);
  const json j = json::parse(js.out);
  CHECK(j["kind"] == "grid");
  CHECK(j["ni"] == 6);
  CHECK(j["nj"] == 5);
  CHECK(j["periodic_j"] == false);
  CHECK(j["encoding"] == "text");
  const auto [xlo, xhi] = std::minmax_element(g.x.begin(), g.x.end());
  CHECK(j["range"]["x"][0].get<double>() == *xlo);
  CHECK(j["range"]["x"][1].get<double>() == *xhi);
  const auto [vlo, vhi] = std::minmax_element(g.v.begin(), g.v.end());
  CHECK(j["range"]["v"][0].get<double>() == *vlo);
  CHECK(j["range"]["v"][1].get<double>() == *vhi);
  CHECK(j["sides"]["jmin"]["segment_count"] == 2);
}

TEST_CASE("sg-info --json over several files prints an array in order", "[io][cli]") {
  sg::test::TempDir dir;
  sg::io::write_patch_file(sg::test::sample_patch_file(), dir.file("a.nurbs.json"));
  sg::io::write_grid(sg::test::sample_grid(3, 3), dir.file("b.sgrid"));
  const auto js = run_command(quoted(tool_path("sg-info")) + " --json " +
                              quoted(dir.file("a.nurbs.json")) + " " + quoted(dir.file("b.sgrid")));
  REQUIRE(js.exit_code == 0);
  const json j = json::parse(js.out);
  REQUIRE(j.is_array());
  REQUIRE(j.size() == 2);
  CHECK(j[0]["kind"] == "patch");
  CHECK(j[1]["kind"] == "grid");
  CHECK(j[1]["encoding"] == "binary-le");
}

TEST_CASE("sg-info exits 2 with one line for bad files", "[io][cli]") {
  sg::test::TempDir dir;
  const std::string good = dir.file("good.sgrid");
  sg::io::write_grid(sg::test::sample_grid(4, 4), good);
  const std::string bytes = sg::test::read_file(good);
  const std::string truncated = dir.file("cut.sgrid");
  sg::test::write_file(truncated, bytes.substr(0, bytes.size() - 8));
  const std::string garbage = dir.file("garbage.sgrid");
  sg::test::write_file(garbage, "P3D binary\n\x01\x02\x03");
  const std::string badjson = dir.file("bad.nurbs.json");
  sg::test::write_file(badjson, "{\"format\": \"surfgrid-nurbs\", \"version\": 7}");
  for (const std::string& path : {truncated, garbage, badjson, dir.file("missing.sgrid")}) {
    CAPTURE(path);
    const auto run =
        run_command(quoted(tool_path("sg-info")) + " " + quoted(good) + " " + quoted(path));
    CHECK(run.exit_code == 2);
    CHECK(line_count(run.err) == 1);
    CHECK_THAT(run.err, Contains("sg-info: " + path + ": "));
  }
  const auto usage = run_command(quoted(tool_path("sg-info")));
  CHECK(usage.exit_code == 1);
  const auto help = run_command(quoted(tool_path("sg-info")) + " --help");
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.out, Contains("--json"));
}

TEST_CASE("sg-info reads from a pipe and names directories and empty files", "[io][cli]") {
  sg::test::TempDir dir;
  sg::io::write_grid(sg::test::sample_grid(3, 4), dir.file("g.sgrid"));
  const auto piped = run_command("cat " + quoted(dir.file("g.sgrid")) + " | " +
                                 quoted(tool_path("sg-info")) + " --json /dev/stdin");
  REQUIRE(piped.exit_code == 0);
  CHECK(json::parse(piped.out)["nj"] == 4);
  const auto directory = run_command(quoted(tool_path("sg-info")) + " " + quoted(dir.path()));
  CHECK(directory.exit_code == 2);
  CHECK_THAT(directory.err, Contains("is a directory"));
  sg::test::write_file(dir.file("empty"), "");
  const auto empty = run_command(quoted(tool_path("sg-info")) + " " + quoted(dir.file("empty")));
  CHECK(empty.exit_code == 2);
  CHECK_THAT(empty.err, Contains("empty file"));
}

TEST_CASE("sg-info --loops lists the junctions a user names with --corners", "[io][cli]") {
  // k1_alias_nurbs.stp patch 1: 20 edge uses turning by 90 degrees each way, which sg-tfi refuses
  // without --corners; the table's corner indices are the ones --corners takes.
  if (!sg::test::have_tools({"sg-import", "sg-tfi"}) ||
      !sg::test::have_shared({"cad/k1_alias_nurbs.stp"}))
    return;
  sg::test::TempDir dir;
  const std::string patches = dir.file("k1.nurbs.json");
  REQUIRE(sg::test::run_command(sg::test::tool_path("sg-import") + " " +
                                sg::test::shared_path("cad/k1_alias_nurbs.stp") + " -o " + patches)
              .exit_code == 0);
  const auto r =
      sg::test::run_command(sg::test::tool_path("sg-info") + " " + patches + " --loops --patch 1");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("patch 1 loop 0 (outer): 20 edge uses"));
  int rows = 0, convex = 0, reflex = 0;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("+90.00") != std::string::npos) ++convex, ++rows;
    if (line.find("-90.00") != std::string::npos) ++reflex, ++rows;
  }
  CHECK(rows == 20);
  CHECK(convex - reflex == 4); // a simple rectilinear loop turns once round
  // sg-tfi's refusal names the candidates, and takes the table's indices.
  const auto refused = sg::test::run_command(sg::test::tool_path("sg-tfi") + " " + patches +
                                             " --patch 1 --size 11x11 -o " + dir.file("g.sgrid"));
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.err, Contains("sharpest first: ") && Contains("sg-info --loops"));
  CHECK(sg::test::run_command(sg::test::tool_path("sg-tfi") + " " + patches +
                              " --patch 1 --corners 0,2,3,4 --size 11x11 -o " + dir.file("g.sgrid"))
            .exit_code == 0);
}
