// sg-fit end to end: exit codes, the output files, Plot3D input, the Autzen lidar data.
#include "surfgrid/core/sha256.h"
#include "surfgrid/fit/point_distances.h"
#include "surfgrid/fit/read_points.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/evaluate.h"

#include "fit_test_data.h"
#include "known_surface.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>

using namespace sg;

namespace {

std::string sg_fit() {
  return test::tool_path("sg-fit");
}

void write_xyz(const std::string& path, const std::vector<Vec3>& points) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  for (const Vec3& p : points) std::fprintf(f, "%.17g %.17g %.17g\n", p.x, p.y, p.z);
  std::fclose(f);
}

} // namespace

TEST_CASE("sg-fit exit codes", "[fit][cli]") {
  test::TempDir dir;
  {
    std::ofstream bad(dir.file("bad.xyz"));
    bad << "1 2 3\n4 5 6\n7 x 9\n";
  }
  auto run = test::run_command(sg_fit() + " " + dir.file("bad.xyz") + " -o " + dir.file("o.json"));
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("bad.xyz: line 3") != std::string::npos);
  CHECK_FALSE(test::file_exists(dir.file("o.json")));

  write_xyz(dir.file("few.xyz"), test::franke_points(100, 1));
  run = test::run_command(sg_fit() + " " + dir.file("few.xyz") + " -o " + dir.file("o.json"));
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("fewer points") != std::string::npos);

  std::vector<Vec3> holed;
  for (const Vec3& p : test::franke_points(20000, 2))
    if (std::hypot(p.x - 0.5, p.y - 0.5) > 0.25) holed.push_back(p);
  write_xyz(dir.file("hole.xyz"), holed);
  run = test::run_command(sg_fit() + " " + dir.file("hole.xyz") + " -o " + dir.file("o.json"));
  CHECK(run.exit_code == 4);
  CHECK(run.err.find("--fair") != std::string::npos);

  run = test::run_command(sg_fit() + " " + dir.file("hole.xyz") + " -o " + dir.file("o.json") +
                          " --ctrl 24");
  CHECK(run.exit_code == 1);
}

TEST_CASE("sg-fit writes a valid patch file, residuals and a JSON summary", "[fit][cli]") {
  test::TempDir dir;
  const std::vector<Vec3> points = test::franke_points(10000, 3);
  write_xyz(dir.file("franke.xyz"), points);
  auto run = test::run_command(sg_fit() + " " + dir.file("franke.xyz") + " -o " +
                               dir.file("f.nurbs.json") + " --units m --json --residuals " +
                               dir.file("r.csv"));
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const io::PatchFile file = io::read_patch_file(dir.file("f.nurbs.json"));
  CHECK(file.units == "m");
  CHECK(file.source_file == "franke.xyz");
  CHECK(file.source_sha256 == sha256_file(dir.file("franke.xyz")));
  REQUIRE(file.patches.size() == 1);
  const io::Patch& patch = file.patches[0];
  CHECK(patch.u_min == 0);
  CHECK(patch.u_max == 1);
  CHECK(patch.v_max == 1);
  CHECK(patch.loops.empty());
  CHECK(patch.surface.poles_u == 24);
  nurbs::validate(patch.surface);
  const nlohmann::json summary = nlohmann::json::parse(run.out);
  CHECK(summary["points"] == 10000);
  CHECK(summary["after"]["rms"].get<double>() < 1e-3);
  CHECK(summary["after"]["rms"].get<double>() <= summary["before"]["rms"].get<double>());
  // Residuals: one line per point, distances that match the surface.
  std::ifstream csv(dir.file("r.csv"));
  std::string line;
  std::getline(csv, line);
  CHECK(line == "index,x,y,z,u,v,distance,signed_distance,weight");
  size_t lines = 0;
  double worst = 0;
  while (std::getline(csv, line)) {
    size_t index;
    double x, y, z, u, v, d, sd, w;
    REQUIRE(std::sscanf(line.c_str(), "%zu,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &index, &x, &y, &z, &u,
                        &v, &d, &sd, &w) == 9);
    if (lines % 97 == 0) {
      const double direct = distance(nurbs::surface_point(patch.surface, u, v), Vec3{x, y, z});
      worst = std::max(worst, std::abs(direct - d));
    }
    ++lines;
    CHECK(std::abs(sd) == Approx(d));
  }
  CHECK(lines == points.size());
  CHECK(worst < 1e-12);
}

TEST_CASE("sg-fit Plot3D grid of a known B-spline refitted with its knots", "[fit][cli]") {
  test::TempDir dir;
  const nurbs::BSplineSurface known = test::known_surface();
  io::PatchFile base;
  base.units = "mm";
  io::Patch patch;
  patch.id = 1;
  patch.surface = known;
  patch.u_min = 0, patch.u_max = 2, patch.v_min = 1, patch.v_max = 3;
  base.patches.push_back(patch);
  io::write_patch_file(base, dir.file("known.nurbs.json"));
  const int ni = 31, nj = 23;
  std::vector<Vec3> grid;
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const double a = double(i) / (ni - 1), b = double(j) / (nj - 1);
      grid.push_back(nurbs::surface_point(known, 2 * a * a, 1 + 2 * std::sqrt(b)));
    }
  {
    std::FILE* f = std::fopen(dir.file("grid.p3d").c_str(), "w");
    std::fprintf(f, "%d %d 1\n", ni, nj);
    for (int c = 0; c < 3; ++c)
      for (const Vec3& p : grid) std::fprintf(f, "%.17g\n", c == 0 ? p.x : c == 1 ? p.y : p.z);
    std::fclose(f);
  }
  auto run = test::run_command(
      sg_fit() + " " + dir.file("grid.p3d") + " -o " + dir.file("fit.nurbs.json") + " --base " +
      dir.file("known.nurbs.json") + " --patch 1 --param surface --knots base --json");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const io::PatchFile fit = io::read_patch_file(dir.file("fit.nurbs.json"));
  const nurbs::BSplineSurface& s = fit.patches.at(0).surface;
  REQUIRE(s.poles.size() == known.poles.size());
  double worst = 0;
  for (size_t k = 0; k < s.poles.size(); ++k)
    worst = std::max(worst, distance(s.poles[k], known.poles[k]));
  std::cout << "Plot3D " << ni << "x" << nj << " of a known B-spline, refit with its knots: max "
            << "pole difference " << worst << "\n";
  CHECK(worst < 1e-10);
  // The same grid with chord-length parameters (the structured default).
  run = test::run_command(sg_fit() + " " + dir.file("grid.p3d") + " -o " +
                          dir.file("chord.nurbs.json") + " --ctrl 8x8 --iterations 8 --json");
  REQUIRE(run.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(run.out);
  CHECK(summary["parametrization"] == "chord");
  CHECK(summary["after"]["max_relative"].get<double>() < 5e-3); // an 8x8 net, 31x23 points
}

TEST_CASE("sg-fit --robust says what it did: outliers taken out and the fit of the rest",
          "[fit][cli]") {
  // Autzen (lidar with buildings and trees over the ground): the RMS over all points rises as
  // the fit stops chasing the non-ground points, so the tool reports the points it took as
  // outliers and the RMS of the others, which is far below the plain fit's.
  if (!test::have_shared({"points/autzen_thin_all.txt"})) return;
  test::TempDir dir;
  const auto run =
      test::run_command(sg_fit() + " " + test::shared_path("points/autzen_thin_all.txt") +
                        " --robust --ctrl 24x24 -o " + dir.file("a.nurbs.json"));
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const size_t at = run.err.find("taken as outliers); rms of the other points ");
  REQUIRE(at != std::string::npos);
  const double rest = std::stod(run.err.substr(at + 44));
  const size_t plain = run.err.find("before correction: rms ");
  REQUIRE(plain != std::string::npos);
  CHECK(rest < 0.25 * std::stod(run.err.substr(plain + 23)));
  CHECK(test::run_command(sg_fit() + " --help").out.find("Exit codes") ==
        test::run_command(sg_fit() + " --help").out.rfind("Exit codes")); // listed once
}

TEST_CASE("sg-fit --param mesh writes the same bytes in two processes and thread counts",
          "[fit][cli]") {
  // The noisy 200-degree cylinder segment (radial sigma 1% of the radius) of fit_test: a patch
  // file is a function of the input alone (CGAL used to order ties by memory address).
  test::TempDir dir;
  write_xyz(dir.file("cyl.xyz"), test::cylinder_points(4000, 1, nullptr, 0.01));
  std::string digest[2];
  for (int run = 0; run < 2; ++run) {
    const std::string out = dir.file("cyl" + std::to_string(run) + ".json");
    const auto r =
        test::run_command(sg_fit() + " " + dir.file("cyl.xyz") + " -o " + out +
                          " --param mesh --ctrl 16x16 --threads " + std::to_string(run + 1));
    REQUIRE(r.exit_code == 0);
    digest[run] = sha256_file(out);
  }
  std::cout << "sg-fit --param mesh, two processes (1 and 2 threads): " << digest[0].substr(0, 16)
            << " " << digest[1].substr(0, 16) << "\n";
  CHECK(digest[0] == digest[1]);

  // Poles without data (here forced by a net too fine for 4000 points): exit 4, one line naming
  // the file and the mesh map as the likely cause, no output.
  const std::string out = dir.file("fine.json");
  const auto r = test::run_command(sg_fit() + " " + dir.file("cyl.xyz") + " -o " + out +
                                   " --param mesh --ctrl 60x60");
  CHECK(r.exit_code == 4);
  CHECK(r.err.find("cyl.xyz: least-squares fit:") != std::string::npos);
  CHECK(r.err.find("--param mesh") != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_FALSE(test::file_exists(out));
}
