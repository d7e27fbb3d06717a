// Bad input for every tool: each case checks the documented exit code (DESIGN.md: 1 usage,
// 2 bad input, 5 output), exactly one stderr line "tool: ..." naming the file or option, and no
// output or temporary file left in the output directory (cli_support.h expect_refusal).
// Tests run as root, so chmod 000 does not make a file unreadable; the "unreadable" case is a
// directory given where a file is expected (open succeeds, read fails with EISDIR).
#include "cli_support.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>

using namespace sg::test;
using namespace sg::test::cli;

namespace {

const std::vector<std::string> all_tools = {"sg-import", "sg-tfi", "sg-smooth", "sg-quality",
                                            "sg-export", "sg-fit", "sg-info",   "sg-sample"};

std::string base(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

// An absurd request must be refused at once: time it, and never let it run away.
void expect_quick_refusal(const std::string& tool, const std::string& args, std::set<int> codes,
                          const std::string& mention) {
  const auto start = std::chrono::steady_clock::now();
  // Address space capped (not under ASan, which maps terabytes of shadow) and a hard time
  // limit, so that a tool that does attempt the work fails instead of swapping the machine.
#if defined(__SANITIZE_ADDRESS__)
  const std::string limit = "timeout -s KILL 30 ";
#else
  const std::string limit = "ulimit -v 4000000; timeout -s KILL 30 ";
#endif
  expect_refusal(tool, args, codes, mention, limit);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(tool << " " << args << " took " << seconds << " s");
  CHECK(seconds < 5.0);
}

} // namespace

TEST_CASE("every tool: --help and --version exit 0 on stdout, bad options exit 1", "[cli]") {
  for (const auto& tool : all_tools) {
    INFO(tool);
    ToolRun help = run_command(q(tool_path(tool)) + " --help");
    CHECK(help.exit_code == 0);
    CHECK(help.out.find("Usage") != std::string::npos);
    CHECK(help.err.empty());
    ToolRun version = run_command(q(tool_path(tool)) + " --version");
    CHECK(version.exit_code == 0);
    CHECK(!version.out.empty());
    CHECK(version.err.empty());
    expect_refusal(tool, "--no-such-option -o OUT", {1}, "no-such-option");
  }
}

TEST_CASE("sg-import refuses bad models", "[cli]") {
  const Inputs& in = inputs();
  expect_refusal("sg-import", q(in.missing) + " -o OUT", {2}, base(in.missing));
  expect_refusal("sg-import", q(in.directory) + " -o OUT", {2}, base(in.directory));
  expect_refusal("sg-import", q(in.patches) + " -o OUT", {2}, base(in.patches));
  expect_refusal("sg-import", q(in.grid) + " -o OUT", {2}, base(in.grid));
  expect_refusal("sg-import", q(in.empty) + " -o OUT", {2}, base(in.empty));
  expect_refusal("sg-import", q(in.truncated_step) + " -o OUT", {2}, base(in.truncated_step));
  expect_refusal("sg-import", q(in.step) + " --unit parsec -o OUT", {1}, "parsec");
  expect_refusal("sg-import", q(in.step) + " --faces 999 -o OUT", {1, 2}, "999");
  expect_refusal("sg-import", q(in.step) + " -o OUT/x.nurbs.json", {5}, "x.nurbs.json");
  expect_refusal("sg-import", "-o OUT", {1}, "");
}

TEST_CASE("sg-tfi refuses bad patch files, sizes and options", "[cli]") {
  const Inputs& in = inputs();
  const std::string p = q(in.patches);
  const std::string rest = " --patch 1 --size 21x11 -o OUT";
  expect_refusal("sg-tfi", q(in.missing) + rest, {2}, base(in.missing));
  expect_refusal("sg-tfi", q(in.directory) + rest, {2}, base(in.directory));
  expect_refusal("sg-tfi", q(in.grid) + rest, {2}, base(in.grid));
  expect_refusal("sg-tfi", q(in.step) + rest, {2}, base(in.step));
  expect_refusal("sg-tfi", q(in.truncated_patches) + rest, {2}, base(in.truncated_patches));
  expect_refusal("sg-tfi", q(in.inf_patches) + rest, {2}, base(in.inf_patches));
  expect_refusal("sg-tfi", q(in.empty) + rest, {2}, base(in.empty));
  expect_refusal("sg-tfi", p + " --patch 999 --size 21x11 -o OUT", {1, 2}, "999");
  expect_quick_refusal("sg-tfi", p + " --patch 1 --size 1x1 -o OUT", {1}, "--size");
  expect_quick_refusal("sg-tfi", p + " --patch 1 --size 100000x100000 -o OUT", {1, 2}, "size");
  expect_refusal("sg-tfi", p + " --patch 1 --size 21xx11 -o OUT", {1}, "size");
  expect_refusal("sg-tfi", p + " --patch 1 --size 21x11 --dist bogus -o OUT", {1}, "bogus");
  expect_refusal("sg-tfi", p + " --patch 1 --size 21x11 -o OUT/x.sgrid", {5}, "x.sgrid");
  expect_refusal("sg-tfi", p + " --size 21x11 -o OUT", {1}, "patch");
}

TEST_CASE("sg-smooth refuses bad patch and grid files", "[cli]") {
  const Inputs& in = inputs();
  const std::string p = q(in.patches), g = q(in.grid);
  expect_refusal("sg-smooth", q(in.missing) + " " + g + " -o OUT", {2}, base(in.missing));
  expect_refusal("sg-smooth", p + " " + q(in.missing) + " -o OUT", {2}, base(in.missing));
  expect_refusal("sg-smooth", p + " " + q(in.directory) + " -o OUT", {2}, base(in.directory));
  expect_refusal("sg-smooth", g + " " + p + " -o OUT", {2}, base(in.grid)); // swapped
  expect_refusal("sg-smooth", p + " " + q(in.truncated_grid) + " -o OUT", {2},
                 base(in.truncated_grid));
  expect_refusal("sg-smooth", p + " " + q(in.truncated_grid_text) + " -o OUT", {2},
                 base(in.truncated_grid_text));
  expect_refusal("sg-smooth", q(in.truncated_patches) + " " + g + " -o OUT", {2},
                 base(in.truncated_patches));
  expect_refusal("sg-smooth", p + " " + q(in.nan_grid_text) + " -o OUT", {2},
                 base(in.nan_grid_text));
  expect_refusal("sg-smooth", p + " " + q(in.empty) + " -o OUT", {2}, base(in.empty));
  // The grid was made on rocket patch 1; concave-convex also has a patch 1, with another hash.
  const std::string err = expect_refusal("sg-smooth", q(in.other_patches) + " " + g + " -o OUT",
                                         {2}, base(in.other_patches));
  CHECK(err.find("hash") != std::string::npos);
  expect_refusal("sg-smooth", p + " " + g + " --bc all=bogus -o OUT", {1}, "bogus");
  expect_refusal("sg-smooth", p + " " + g + " --control bogus -o OUT", {1}, "bogus");
  expect_refusal("sg-smooth", p + " " + g + " --solver bogus -o OUT", {1}, "bogus");
  expect_refusal("sg-smooth", p + " " + g + " --control-weight 7 -o OUT", {1}, "control-weight");
  expect_refusal("sg-smooth", p + " " + q(in.grid_body) + " -o OUT/x.sgrid", {5}, "x.sgrid");
}

TEST_CASE("sg-quality refuses bad grids and gates", "[cli]") {
  const Inputs& in = inputs();
  const std::string g = q(in.grid);
  expect_refusal("sg-quality", q(in.missing) + " --json OUT", {2}, base(in.missing));
  expect_refusal("sg-quality", q(in.directory) + " --json OUT", {2}, base(in.directory));
  expect_refusal("sg-quality", q(in.patches) + " --json OUT", {2}, base(in.patches));
  expect_refusal("sg-quality", q(in.truncated_grid) + " --json OUT", {2}, base(in.truncated_grid));
  expect_refusal("sg-quality", q(in.nan_grid_text) + " --json OUT", {2}, base(in.nan_grid_text));
  expect_refusal("sg-quality", q(in.empty) + " --json OUT", {2}, base(in.empty));
  expect_refusal("sg-quality", g + " --surface " + q(in.other_patches) + " --json OUT", {2},
                 base(in.other_patches));
  expect_refusal("sg-quality", g + " --surface " + q(in.grid) + " --json OUT", {2}, base(in.grid));
  expect_refusal("sg-quality", g + " --require 'min.bogus>=0.3' --json OUT", {1}, "bogus");
  expect_refusal("sg-quality", g + " --require 'min.scaled_jacobian>=' --json OUT", {1},
                 "min.scaled_jacobian");
  expect_refusal("sg-quality", g + " --color-by bogus --html OUT", {1}, "bogus");
  expect_refusal("sg-quality", g + " --json OUT/x.json", {5}, "x.json");
  expect_refusal("sg-quality", g + " --html OUT/x.html", {5}, "x.html");
  // A failed gate: exit 3, one line naming the gate.
  ToolRun gate = run_command(q(tool_path("sg-quality")) + " " + g + " --require 'count_cells<1'");
  CHECK(gate.exit_code == 3);
  CHECK(gate.err.find("count_cells") != std::string::npos);
}

TEST_CASE("sg-export refuses bad grids, formats and outputs", "[cli]") {
  const Inputs& in = inputs();
  const std::string g = q(in.grid);
  expect_refusal("sg-export", q(in.missing) + " --format plot3d -o OUT", {2}, base(in.missing));
  expect_refusal("sg-export", q(in.directory) + " --format plot3d -o OUT", {2}, base(in.directory));
  expect_refusal("sg-export", q(in.truncated_grid) + " --format vts -o OUT", {2},
                 base(in.truncated_grid));
  expect_refusal("sg-export", q(in.nan_grid_text) + " --format plot3d -o OUT", {2},
                 base(in.nan_grid_text));
  expect_refusal("sg-export", q(in.patches) + " --format plot3d -o OUT", {1, 2}, "plot3d");
  expect_refusal("sg-export", g + " --format step -o OUT", {1, 2}, base(in.grid));
  expect_refusal("sg-export", q(in.step) + " --format vts -o OUT", {2}, base(in.step));
  expect_refusal("sg-export", g + " --format bogus -o OUT", {1}, "bogus");
  expect_refusal("sg-export", g + " --format stl -o OUT", {1}, "step, iges"); // every format named
  expect_refusal("sg-export", g + " --format cgns --ascii -o OUT", {1}, "ascii");
  expect_refusal("sg-export", g + " --format plot3d --precision half -o OUT", {1}, "half");
  expect_refusal("sg-export", g + " --format plot3d -o OUT/x.xyz", {5}, "x.xyz");
  expect_refusal("sg-export", g + " --format cgns -o OUT/x.cgns", {5}, "x.cgns");
  expect_refusal("sg-export", q(in.patches) + " --format step -o OUT/x.step", {5}, "x.step");
}

TEST_CASE("sg-fit refuses bad point files and sizes", "[cli]") {
  const Inputs& in = inputs();
  const std::string pts = q(in.points);
  expect_refusal("sg-fit", q(in.missing) + " -o OUT", {2}, base(in.missing));
  expect_refusal("sg-fit", q(in.directory) + " -o OUT", {2}, base(in.directory));
  expect_refusal("sg-fit", q(in.step) + " -o OUT", {2}, base(in.step));
  expect_refusal("sg-fit", q(in.patches) + " -o OUT", {2}, base(in.patches));
  expect_refusal("sg-fit", q(in.grid) + " -o OUT", {2}, base(in.grid));
  expect_refusal("sg-fit", q(in.nan_points) + " -o OUT", {2}, base(in.nan_points));
  expect_refusal("sg-fit", q(in.short_line_points) + " -o OUT", {2}, base(in.short_line_points));
  expect_refusal("sg-fit", q(in.empty) + " -o OUT", {2}, base(in.empty));
  expect_refusal("sg-fit", pts + " --degree 3xq -o OUT", {1}, "degree");
  expect_refusal("sg-fit", pts + " --param bogus -o OUT", {1}, "bogus");
  expect_refusal("sg-fit", pts + " --units furlong -o OUT", {1}, "furlong"); // before any work
  if (sg::test::have_shared({"points/autzen_thin_pdal.las"}))
    expect_refusal("sg-fit", q(sg::test::shared_path("points/autzen_thin_pdal.las")) + " -o OUT",
                   {2}, "is a LAS point cloud");
  expect_refusal("sg-fit", pts + " --ordered 7x7 -o OUT", {2}, base(in.points));
  expect_quick_refusal("sg-fit", pts + " --ctrl 1x1 -o OUT", {1, 2}, "ctrl");
  expect_quick_refusal("sg-fit", pts + " --ctrl 100000x100000 -o OUT", {1, 2}, "ctrl");
  expect_refusal("sg-fit", pts + " --ctrl 8x8 -o OUT/x.nurbs.json", {5}, "x.nurbs.json");
  // A 27-byte ASCII Plot3D file whose repeat count asks for 2e9 or 1e20 numbers (fuzz_plot3d
  // finding, tests/fuzz/corpus/plot3d/regress-repeat-count-*.fmt): refused, quickly.
  TempDir dir;
  const std::string huge = dir.file("huge-repeat.p3d"), overflow = dir.file("overflow.p3d");
  write_file(huge, "4 3 1\n2000000000*0.5\n");
  write_file(overflow, "4 3 1\n99999999999999999999*0.5\n");
  expect_quick_refusal("sg-fit", q(huge) + " -o OUT", {2}, "huge-repeat.p3d");
  expect_quick_refusal("sg-fit", q(overflow) + " -o OUT", {2}, "overflow.p3d");
  // The header itself claims 10^9 nodes and the repeat fills them (fuzz_plot3d, CI of session
  // 1): refused by the bytes-per-number bound, not allocated.
  const std::string claimed = dir.file("claims-1e9-nodes.p3d");
  write_file(claimed, "1000 1000 1000\n3000000000*0.5\n");
  expect_quick_refusal("sg-fit", q(claimed) + " -o OUT", {2}, "claims-1e9-nodes.p3d");
}

TEST_CASE("sg-info refuses bad files", "[cli]") {
  const Inputs& in = inputs();
  // sg-info writes no file: OUT only names an extra missing input here.
  expect_refusal("sg-info", q(in.missing), {2}, base(in.missing));
  expect_refusal("sg-info", q(in.directory), {2}, base(in.directory));
  expect_refusal("sg-info", q(in.step), {2}, base(in.step));
  expect_refusal("sg-info", q(in.truncated_patches), {2}, base(in.truncated_patches));
  expect_refusal("sg-info", q(in.truncated_grid), {2}, base(in.truncated_grid));
  expect_refusal("sg-info", q(in.nan_grid_text), {2}, base(in.nan_grid_text));
  expect_refusal("sg-info", q(in.inf_patches), {2}, base(in.inf_patches));
  expect_refusal("sg-info", q(in.empty), {2}, base(in.empty));
  expect_refusal("sg-info", "", {1}, "");
}

TEST_CASE("sg-sample refuses bad names and outputs", "[cli]") {
  expect_refusal("sg-sample", "no-such-sample -o OUT", {1, 2}, "no-such-sample");
  expect_refusal("sg-sample", "rocket -o OUT.bogus-extension", {1, 2}, "bogus-extension");
  expect_refusal("sg-sample", "cloud rocket --count 0 -o OUT.xyz", {1}, "count");
  expect_refusal("sg-sample", "cloud rocket --count -5 -o OUT.xyz", {1}, "count");
  expect_quick_refusal("sg-sample", "cloud rocket --count 100000000000 -o OUT.xyz", {1, 2},
                       "count");
  expect_refusal("sg-sample", "cloud rocket --noise -1 -o OUT.xyz", {1}, "noise");
  expect_refusal("sg-sample", "rocket -o OUT/x.step", {5}, "x.step");
  expect_refusal("sg-sample", "rocket -o OUT/x.nurbs.json", {5}, "x.nurbs.json");
  expect_refusal("sg-sample", "rocket", {1}, "");
}

TEST_CASE("reading inputs leaves no files beside them", "[cli]") {
  const Inputs& in = inputs();
  const auto before = list_dir(in.dir);
  run_command(q(tool_path("sg-quality")) + " " + q(in.grid) + " --json -");
  run_command(q(tool_path("sg-info")) + " " + q(in.patches) + " " + q(in.grid));
  CHECK(list_dir(in.dir) == before);
}

TEST_CASE("a good run of each tool on the same inputs succeeds (the refusals above are not "
          "spurious)",
          "[cli]") {
  const Inputs& in = inputs();
  TempDir out;
  auto ok = [&](const std::string& tool, const std::string& args) {
    ToolRun run = run_command(q(tool_path(tool)) + " " + args);
    INFO(tool << " " << args << "\nstderr: " << run.err);
    CHECK(run.exit_code == 0);
  };
  ok("sg-tfi", q(in.patches) + " --patch 2 --size 21x11 -o " + q(out.file("t.sgrid")));
  ok("sg-smooth", q(in.patches) + " " + q(in.grid_body) + " -o " + q(out.file("s.sgrid")));
  ok("sg-quality", q(in.grid) + " --surface " + q(in.patches) + " --json " + q(out.file("q.json")));
  ok("sg-export", q(in.grid) + " --format plot3d -o " + q(out.file("g.x")));
  ok("sg-fit", q(in.points) + " --ctrl 8x8 -o " + q(out.file("f.nurbs.json")));
  ok("sg-info", q(in.patches) + " " + q(in.grid));
  ok("sg-import", q(in.step) + " -o " + q(out.file("r.nurbs.json")));
  ok("sg-sample", "rocket -o " + q(out.file("r2.nurbs.json")));
  CHECK(list_dir(out.path()) == std::set<std::string>{"t.sgrid", "s.sgrid", "q.json", "g.x",
                                                      "f.nurbs.json", "r.nurbs.json",
                                                      "r2.nurbs.json"});
}

TEST_CASE("sg-sample says how to ask for a cloud and refuses cloud options on geometry", "[cli]") {
  expect_refusal("sg-sample", "cloud -o OUT/c.xyz", {1}, "cloud NAME");
  expect_refusal("sg-sample", "rocket --count 5 -o OUT/r.step", {1}, "sg-sample cloud rocket");
  expect_refusal("sg-sample", "rocket --noise 0.1 -o OUT/r.step", {1}, "point clouds");
}
