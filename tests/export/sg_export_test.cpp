// sg-export end to end: grid files in, every format out, read back by VTK (check_readers.py) and
// by our Plot3D reader; --quality cell fields equal quality::cell_metric_fields; usage, input and
// output errors give the documented exit codes and one line naming the problem.
#include "cgns_connectivity_check.h"
#include "export_test_grids.h"
#include "surfgrid/core/vec3.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/io/plot3d.h"
#ifdef SG_HAVE_QUALITY
#include "surfgrid/quality/cell_metric_fields.h"
#endif
#include "test_support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iostream>

using namespace sg;
using nlohmann::json;

namespace {

struct Inputs {
  test::TempDir dir;
  std::vector<io::Grid> grids = {test::wavy_grid(12, 7), test::wavy_grid(6, 9, 30.0, 4.0)};
  std::vector<std::string> paths = {dir.file("wing.sgrid"), dir.file("flap.tfi.sgrid")};
  Inputs() {
    for (size_t b = 0; b < grids.size(); ++b) io::write_grid(grids[b], paths[b]);
  }
  std::string all() const { return paths[0] + " " + paths[1]; }
};

test::ToolRun sg_export(const std::string& arguments) {
  return test::run_command(test::tool_path("sg-export") + " " + arguments);
}

// Finite values for JSON: nlohmann writes NaN/inf as null, so such cells are left out.
json values_json(const std::vector<double>& values) {
  json out = json::array();
  for (double v : values) out.push_back(std::isfinite(v) ? json(v) : json(nullptr));
  return out;
}

json block_json(const io::Grid& g, bool quality) {
  json out = {{"ni", g.ni}, {"nj", g.nj}, {"x", g.x}, {"y", g.y},
              {"z", g.z},   {"u", g.u},   {"v", g.v}};
  out["cells"] = json::object();
#ifdef SG_HAVE_QUALITY
  if (quality)
    for (const auto& [name, values] : quality::cell_metric_fields(g))
      out["cells"][name] = values_json(values);
#else
  (void)quality;
#endif
  return out;
}

} // namespace

TEST_CASE("sg-export writes every format, read back by VTK", "[export][cli]") {
  const Inputs in;
  struct Run {
    std::string label, reader, arguments, file, precision;
    bool quality, fields;
  };
  const std::string d = in.dir.path() + "/";
  std::vector<Run> runs = {
      {"cli plot3d binary big markers", "plot3d",
       "--format plot3d --byte-order big --record-markers", d + "a.xyz", "double", false, false},
      {"cli plot3d ascii single", "plot3d", "--format plot3d --ascii --precision single",
       d + "b.xyz", "single", false, false},
      {"cli vtm raw", "vtm", "--format vtm", d + "c.vtm", "double", false, true},
      {"cli vtm base64 big single", "vtm",
       "--format vtm --base64 --byte-order big --precision single", d + "e.vtm", "single", false,
       true},
      {"cli cgns", "cgns", "--format cgns", d + "f.cgns", "double", false, true},
  };
#ifdef SG_HAVE_QUALITY
  runs.push_back({"cli vtm ascii --quality", "vtm", "--format vtm --ascii --quality", d + "g.vtm",
                  "double", true, true});
  runs.push_back({"cli cgns single --quality", "cgns", "--format cgns --precision single --quality",
                  d + "h.cgns", "single", true, true});
#endif
  json cases = json::array();
  for (const Run& run : runs) {
    const test::ToolRun result = sg_export(in.all() + " " + run.arguments + " -o " + run.file);
    INFO(run.label << ": " << result.err);
    REQUIRE(result.exit_code == 0);
    CHECK(result.err.empty());
    json c = {{"label", run.label},
              {"reader", run.reader},
              {"file", run.file},
              {"precision", run.precision},
              {"fields", run.fields}};
    c["blocks"] = json::array();
    for (const io::Grid& g : in.grids) c["blocks"].push_back(block_json(g, run.quality));
    if (run.reader == "plot3d") {
      const bool binary = run.arguments.find("--ascii") == std::string::npos;
      c.update({{"binary", binary},
                {"multi", true},
                {"markers", run.arguments.find("--record-markers") != std::string::npos},
                {"iblank", false},
                {"byte_order", run.arguments.find("big") != std::string::npos ? "big" : "little"}});
    }
    cases.push_back(c);
  }
  // The single grid as .vts (block names from the file name: flap.tfi.sgrid -> "flap.tfi").
  REQUIRE(sg_export(in.paths[1] + " --format vts -o " + d + "one.vts").exit_code == 0);
  json c = {{"label", "cli vts"},
            {"reader", "vts"},
            {"file", d + "one.vts"},
            {"precision", "double"},
            {"fields", true}};
  c["blocks"] = json::array({block_json(in.grids[1], false)});
  cases.push_back(c);

  const std::string manifest = in.dir.file("manifest.json");
  std::ofstream(manifest) << cases.dump();
  const test::ToolRun check = test::run_command("/usr/bin/python3 " + std::string(SG_SOURCE_DIR) +
                                                "/tests/export/check_readers.py " + manifest);
  std::cout << check.out;
  INFO(check.out << check.err);
  REQUIRE(check.exit_code == 0);
}

TEST_CASE("sg-export Plot3D round-trips through read_plot3d", "[export][cli]") {
  const Inputs in;
  const std::string out = in.dir.file("g.xyz");
  REQUIRE(
      sg_export(in.all() + " --format plot3d --precision single --iblank -o " + out).exit_code ==
      0);
  const io::Plot3dFile file = io::read_plot3d(out);
  CHECK(file.layout.precision == io::Precision::single_precision);
  CHECK(file.layout.iblank);
  REQUIRE(file.blocks.size() == 2);
  for (size_t b = 0; b < 2; ++b)
    for (size_t n = 0; n < in.grids[b].node_count(); ++n)
      REQUIRE(file.blocks[b].z[n] == double(float(in.grids[b].z[n])));
  // One grid: the single-block form unless --multi-block.
  REQUIRE(sg_export(in.paths[0] + " --format plot3d -o " + out).exit_code == 0);
  CHECK(io::read_plot3d(out).layout.blocks == io::Plot3dBlocks::single);
  REQUIRE(sg_export(in.paths[0] + " --format plot3d --multi-block -o " + out).exit_code == 0);
  CHECK(io::read_plot3d(out).layout.blocks == io::Plot3dBlocks::multiple);
}

TEST_CASE("sg-export refuses bad requests with the documented exit codes", "[export][cli]") {
  const Inputs in;
  const std::string out = in.dir.file("out");
  const struct {
    std::string arguments;
    int exit_code;
    std::string message;
  } cases[] = {
      {in.all() + " --format vts -o " + out, 1, "use --format vtm"},
      {in.all() + " --format stl -o " + out, 1, "unknown format 'stl'"},
      {in.paths[0] + " --format vts --record-markers -o " + out, 1, "--record-markers"},
      {in.paths[0] + " --format plot3d --ascii --byte-order big -o " + out, 1, "--byte-order"},
      {in.paths[0] + " --format plot3d --ascii --binary -o " + out, 1, "exclude each other"},
      {in.paths[0] + " --format cgns --ascii -o " + out, 1, "CGNS files are binary"},
      {in.paths[0] + " --format plot3d --quality -o " + out, 1, "no place for cell fields"},
      {in.paths[0] + " --format plot3d --precision half -o " + out, 1, "--precision"},
      {in.paths[0] + " --format plot3d", 1, "output"},
      {in.dir.file("missing.sgrid") + " --format plot3d -o " + out, 2, "missing.sgrid"},
      {in.paths[0] + " --format plot3d -o " + in.dir.file("no/such/dir/x.xyz"), 5, "x.xyz"},
  };
  for (const auto& c : cases) {
    const test::ToolRun run = sg_export(c.arguments);
    INFO(c.arguments << "\n" << run.err);
    CHECK(run.exit_code == c.exit_code);
    CHECK(run.err.find(c.message) != std::string::npos);
    CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1); // one line
    CHECK_FALSE(test::file_exists(out));
  }
  // A patch file is recognised by content and pointed to STEP/IGES.
  std::ofstream(in.dir.file("patches.json"))
      << "{\"format\": \"surfgrid-nurbs\", \"version\": 1}\n";
  const test::ToolRun patch = sg_export(in.dir.file("patches.json") + " --format vtm -o " + out);
  CHECK(patch.exit_code == 2);
  CHECK(patch.err.find("patch file") != std::string::npos);
}

TEST_CASE("sg-export hands a patch file to STEP/IGES export", "[export][cli]") {
  test::TempDir dir;
  // One bilinear patch over [0,10] x [0,5] mm, untrimmed.
  io::PatchFile patches;
  io::Patch patch;
  patch.id = 1;
  patch.name = "plate";
  patch.source_type = "bspline";
  nurbs::BSplineSurface& s = patch.surface;
  s.degree_u = s.degree_v = 1;
  s.poles_u = s.poles_v = 2;
  s.knots_u = s.knots_v = {0, 0, 1, 1};
  s.poles = {{0, 0, 0}, {10, 0, 0}, {0, 5, 1}, {10, 5, 1}};
  patch.u_min = patch.v_min = 0;
  patch.u_max = patch.v_max = 1;
  patches.patches.push_back(patch);
  const std::string input = dir.file("plate.nurbs.json");
  io::write_patch_file(patches, input);

  const test::ToolRun step = sg_export(input + " --format step -o " + dir.file("plate.step"));
  if (step.exit_code == 1 && step.err.find("no STEP/IGES export") != std::string::npos) {
    test::skip(
        "this build of sg-export has no STEP/IGES export (libs/cad without export_step_iges)");
    return;
  }
  INFO(step.err);
  REQUIRE(step.exit_code == 0);
  std::ifstream step_file(dir.file("plate.step"));
  std::string first;
  std::getline(step_file, first);
  CHECK(first.rfind("ISO-10303-21;", 0) == 0);

  const test::ToolRun iges = sg_export(input + " --format iges -o " + dir.file("plate.igs"));
  INFO(iges.err);
  REQUIRE(iges.exit_code == 0);
  std::ifstream iges_file(dir.file("plate.igs"));
  std::getline(iges_file, first);
  REQUIRE(first.size() >= 73);
  CHECK(first[72] == 'S'); // IGES: the first line is in the Start section

  // Two patch files, or a grid file for STEP, are refused.
  CHECK(sg_export(input + " " + input + " --format step -o " + dir.file("x.step")).exit_code == 1);
}

TEST_CASE("sg-export --blocks: the sewn sample rocket as one model, CGNS and Plot3D",
          "[export][cli][cgns]") {
  // sg-sample rocket (nose, body and skirt sewn) through sg-import, sg-block, sg-tfi --blocks
  // and sg-smooth: every interface the CGNS file declares, read back through libcgns and mapped
  // through its Transform, lands on its donor's nodes bit for bit; in the Plot3D file the two
  // cells beside every interface node have normals on the same side.
  if (!test::have_tools({"sg-sample", "sg-import", "sg-block", "sg-tfi", "sg-smooth"})) return;
  test::TempDir dir;
  const std::string step = dir.file("r.step"), patches = dir.file("r.nurbs.json"),
                    blocks = dir.file("r.blocks.json");
  auto run = [](const std::string& command) {
    const test::ToolRun r = test::run_command(command);
    INFO(command << "\n" << r.err);
    REQUIRE(r.exit_code == 0);
  };
  run(test::tool_path("sg-sample") + " rocket -o " + step);
  run(test::tool_path("sg-import") + " " + step + " -o " + patches);
  run(test::tool_path("sg-block") + " " + patches + " --spacing 6 -o " + blocks);
  run(test::tool_path("sg-tfi") + " " + patches + " --blocks " + blocks + " --all -o " +
      dir.path());
  std::string grids;
  for (int b = 1; b <= 3; ++b) {
    const std::string tfi = dir.file("block-" + std::to_string(b) + ".tfi.sgrid");
    const std::string ell = dir.file("block-" + std::to_string(b) + ".ell.sgrid");
    run(test::tool_path("sg-smooth") + " " + patches + " " + tfi + " --bc all=orthogonal -o " +
        ell);
    grids += " " + ell;
  }
  const std::string cgns = dir.file("r.cgns");
  run(test::tool_path("sg-export") + " --blocks " + blocks + grids + " --format cgns -o " + cgns);
  const auto summary = test::check_cgns_connectivity(cgns);
  INFO(summary.first_unmatched);
  CHECK(summary.interfaces == 2 * 2 + 3 * 2); // nose-body, body-skirt both ways; three seams
  CHECK(summary.unmatched_nodes == 0);
  CHECK(summary.boundaries == 1 + 1); // the skirt's free end, the nose's pole
  const test::ToolRun check = test::run_command("cgnscheck -w 2 " + cgns + " 2>&1");
  INFO(check.out);
  CHECK(check.out.find("ERROR") == std::string::npos);
  CHECK(check.out.find("WARNING") == std::string::npos);

  const std::string xyz = dir.file("r.xyz");
  run(test::tool_path("sg-export") + " --blocks " + blocks + grids + " --format plot3d -o " + xyz);
  const auto p3d = io::plot3d_surface_grids(io::read_plot3d(xyz), xyz, "mm");
  REQUIRE(p3d.size() == 3);
  // Nose (block 1) and body (block 2) meet on a circle: the cells on both sides of it, found by
  // position, must have normals on the same side (both out of the rocket).
  auto outward = [](const io::Grid& g) {
    int out = 0, in = 0;
    for (int j = 0; j + 1 < g.nj; ++j)
      for (int i = 0; i + 1 < g.ni; ++i) {
        const Vec3 p0 = g.point(i, j),
                   n = cross(g.point(i + 1, j + 1) - p0, g.point(i, j + 1) - g.point(i + 1, j));
        const Vec3 radial{p0.x, p0.y, 0};
        const double d = dot(n, radial);
        if (d > 0) ++out;
        if (d < 0) ++in;
      }
    return std::pair{out, in};
  };
  for (const io::Grid& g : p3d) {
    const auto [out, in] = outward(g);
    CHECK(out > 0);
    CHECK(in == 0);
  }
}

TEST_CASE("sg-export --blocks: a whole real model as CGNS zones with 1-to-1 connectivity",
          "[export][cli][cgns]") {
  // exhaust.stp through sg-import, sg-block and sg-tfi --blocks: every interface that the CGNS
  // file declares, read back through libcgns and mapped through its Transform, lands on its
  // donor's nodes bit for bit; cgnscheck finds no error.
  if (!test::have_tools({"sg-import", "sg-block", "sg-tfi"}) ||
      !test::have_shared({"cad/exhaust.stp"}))
    return;
  test::TempDir dir;
  const std::string patches = dir.file("ex.nurbs.json"), blocks = dir.file("ex.blocks.json");
  auto run = [](const std::string& command) {
    const test::ToolRun r = test::run_command(command);
    INFO(command << "\n" << r.err);
    REQUIRE(r.exit_code == 0);
  };
  run(test::tool_path("sg-import") + " " + test::shared_path("cad/exhaust.stp") + " -o " + patches);
  run(test::tool_path("sg-block") + " " + patches + " --spacing 8 --skip-unsupported -o " + blocks);
  run(test::tool_path("sg-tfi") + " " + patches + " --blocks " + blocks + " --all -o " +
      dir.path());
  const std::string cgns = dir.file("ex.cgns");
  run(test::tool_path("sg-export") + " --blocks " + blocks + " " + dir.path() +
      "/*.sgrid --format cgns -o " + cgns);
  const auto summary = test::check_cgns_connectivity(cgns);
  CHECK(summary.interfaces > 80);
  CHECK(summary.boundaries == 0); // the exhaust is closed: every face covered, every edge shared
  INFO(summary.first_unmatched);
  CHECK(summary.unmatched_nodes == 0);
  CHECK(summary.matched_nodes > 0);
  const test::ToolRun check = test::run_command("cgnscheck -w 1 " + cgns + " 2>&1");
  INFO(check.out);
  CHECK(check.out.find("ERROR") == std::string::npos);

  // A grid of another blocking is refused with exit 2, naming it; nothing is written.
  const std::string other = dir.file("other.blocks.json");
  run(test::tool_path("sg-block") + " " + patches + " --spacing 20 --skip-unsupported -o " + other);
  const test::ToolRun refused =
      sg_export("--blocks " + other + " " + dir.path() + "/block-1.tfi.sgrid --format cgns -o " +
                dir.file("x.cgns"));
  CHECK(refused.exit_code == 2);
  CHECK(refused.err.find("another blocks file") != std::string::npos);
  CHECK_FALSE(test::file_exists(dir.file("x.cgns")));
}
