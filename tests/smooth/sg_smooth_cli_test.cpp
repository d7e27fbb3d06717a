// sg-smooth end to end: exit codes (hash mismatch 2, fold 4, --keep-failed), --history, thread
// independence of the output file, and orthogonal sides on a real B-spline face (sg-import ->
// sg-tfi -> sg-smooth; skipped with a warning when those tools are not built).
#include "smooth_test_support.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <cstdio>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace sg;

namespace {
const double kPi = 3.14159265358979323846;

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A patch file with the distorted plane, and a TFI grid on it (with the right patch hash).
struct PlaneFiles {
  sg::test::TempDir dir;
  std::string patches, grid;
  io::Patch patch;
  io::Grid g;
  PlaneFiles() {
    patch = smooth::test::make_patch(smooth::test::distorted_plane());
    io::PatchFile file;
    file.patches.push_back(patch);
    patches = dir.file("plane.nurbs.json");
    io::write_patch_file(file, patches);
    const int n = 17;
    g = smooth::test::grid_from_uv(patch, n, n, [n](int i, int j) {
      return smooth::test::UV{double(i) / (n - 1), double(j) / (n - 1)};
    });
    g.patch_id = patch.id;
    g.patch_hash = io::patch_hash(patch);
    grid = dir.file("plane.sgrid");
    io::write_grid(g, grid);
  }
};
} // namespace

TEST_CASE("sg-smooth: smooths, writes --history, same bytes for any --threads", "[smooth][cli]") {
  PlaneFiles f;
  const std::string tool = sg::test::tool_path("sg-smooth");
  const auto a =
      sg::test::run_command(tool + " " + f.patches + " " + f.grid + " -o " + f.dir.file("a.sgrid") +
                            " --threads 1 --history " + f.dir.file("h.csv"));
  REQUIRE(a.exit_code == 0);
  const auto b = sg::test::run_command(tool + " " + f.patches + " " + f.grid + " -o " +
                                       f.dir.file("b.sgrid") + " --threads 2");
  REQUIRE(b.exit_code == 0);
  CHECK(read_all(f.dir.file("a.sgrid")) == read_all(f.dir.file("b.sgrid")));
  const std::string history = read_all(f.dir.file("h.csv"));
  CHECK(history.rfind("iteration,relative_residual,rounding_floor,seconds\n1,", 0) == 0);
  // The first record: its rounding floor is positive and far below its residual.
  double residual = 0, floor = 0;
  REQUIRE(std::sscanf(history.c_str() + history.find('\n') + 1, "1,%lf,%lf,", &residual, &floor) ==
          2);
  CHECK(floor > 0);
  CHECK(floor < 1e-6 * residual);
  const io::Grid out = io::read_grid(f.dir.file("a.sgrid"));
  CHECK(out.patch_hash == f.g.patch_hash);
  CHECK(out.u != f.g.u);
}

TEST_CASE("sg-smooth: refuses a grid made on another patch (exit 2)", "[smooth][cli]") {
  PlaneFiles f;
  io::Grid g = f.g;
  g.patch_hash = std::string(64, '0');
  io::write_grid(g, f.dir.file("wrong.sgrid"));
  const auto r = sg::test::run_command(sg::test::tool_path("sg-smooth") + " " + f.patches + " " +
                                       f.dir.file("wrong.sgrid") + " -o " + f.dir.file("o.sgrid"));
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("hash") != std::string::npos);
  CHECK_FALSE(sg::test::file_exists(f.dir.file("o.sgrid")));
}

TEST_CASE("sg-smooth: a folded result exits 4 and writes nothing unless --keep-failed",
          "[smooth][cli]") {
  PlaneFiles f;
  // Reverse the jmax side: no untangled grid has these boundaries.
  io::Grid g = f.g;
  const int n = g.ni, top = n - 1;
  for (int i = 0; i < n; ++i) g.u[g.index(i, top)] = f.g.u[f.g.index(n - 1 - i, top)];
  smooth::test::evaluate_points(f.patch, g);
  io::write_grid(g, f.dir.file("tangled.sgrid"));
  const std::string base = sg::test::tool_path("sg-smooth") + " " + f.patches + " " +
                           f.dir.file("tangled.sgrid") + " -o " + f.dir.file("o.sgrid");
  const auto r = sg::test::run_command(base + " --max-iterations 20");
  CHECK(r.exit_code == 4);
  CHECK(r.err.find("cell (") != std::string::npos);
  CHECK_FALSE(sg::test::file_exists(f.dir.file("o.sgrid")));
  const auto k = sg::test::run_command(base + " --max-iterations 20 --keep-failed");
  CHECK(k.exit_code == 4);
  CHECK(sg::test::file_exists(f.dir.file("o.sgrid")));
}

TEST_CASE("sg-smooth: orthogonal sides on a real B-spline face (blade)", "[smooth][cli]") {
  const std::string import = sg::test::tool_path("sg-import"), tfi = sg::test::tool_path("sg-tfi");
  if (!sg::test::file_exists(import) || !sg::test::file_exists(tfi)) {
    sg::test::skip("sg-import or sg-tfi not built");
    return;
  }
  sg::test::TempDir dir;
  const std::string patches = dir.file("blade.nurbs.json");
  REQUIRE(sg::test::run_command(import + " " + sg::test::shared_path("cad/blade_pygeo_fixed.igs") +
                                " -o " + patches)
              .exit_code == 0);
  REQUIRE(sg::test::run_command(tfi + " " + patches + " --patch 1 --size 65x33 -o " +
                                dir.file("t.sgrid"))
              .exit_code == 0);
  const auto r = sg::test::run_command(sg::test::tool_path("sg-smooth") + " " + patches + " " +
                                       dir.file("t.sgrid") + " -o " + dir.file("o.sgrid") +
                                       " --control none --bc all=orthogonal --max-iterations "
                                       "2000 --keep-failed");
  INFO(r.err);
  // Before issue 17 the cycles stalled at 1.8e-2 (exit 4 after 2000 iterations): the side nodes
  // slid apart from their lines. With them unknowns of the line solve it converges (170 cycles).
  REQUIRE(r.exit_code == 0);
  const io::Grid q = io::read_grid(dir.file("o.sgrid"));
  const int ni = q.ni, nj = q.nj;
  auto deviation = [](Vec3 along, Vec3 across) {
    const double c = std::fabs(dot(along, across)) / (norm(along) * norm(across));
    return std::fabs(90.0 - std::acos(std::min(1.0, c)) * 180.0 / kPi);
  };
  double sum = 0;
  int count = 0;
  for (int k = 1; k + 1 < nj; ++k, count += 2)
    sum += deviation(q.point(0, k + 1) - q.point(0, k - 1), q.point(1, k) - q.point(0, k)) +
           deviation(q.point(ni - 1, k + 1) - q.point(ni - 1, k - 1),
                     q.point(ni - 2, k) - q.point(ni - 1, k));
  for (int k = 1; k + 1 < ni; ++k, count += 2)
    sum += deviation(q.point(k + 1, 0) - q.point(k - 1, 0), q.point(k, 1) - q.point(k, 0)) +
           deviation(q.point(k + 1, nj - 1) - q.point(k - 1, nj - 1),
                     q.point(k, nj - 2) - q.point(k, nj - 1));
  WARN(sg::test::formatted(
      "blade face 1, 65x33, all=orthogonal: mean boundary angle deviation %.3f deg", sum / count));
  CHECK(sum / count < 1.0);
}
