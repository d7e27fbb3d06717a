// bench_smooth: iterations, seconds and seconds per node of the elliptic smoother on a curved
// surface (a sphere zone with a Mobius-distorted meridian, a rational biquadratic NURBS), from a
// (u,v) TFI grid, P = Q = 0, Dirichlet sides, to relative residual 1e-10.
// Starts: `arclength` (default): boundary nodes uniform in arc length (longitude, latitude), as
// sg-tfi makes them; the harmonic grid is not separable, so the TFI is O(1) away from it.
// `exact`: boundary nodes uniform in longitude and Mercator ordinate, whose harmonic grid is
// separable in (u,v) and which the TFI reproduces up to the truncation error: ||R_0|| ~ h^5 and
// the 1e-10 relative target lies below the rounding floor from 129^2 on (reported as such).
// `--case blade`: a real CAD face, blade_pygeo_fixed.igs face 1 from ../shared/cad (a curved
// B-spline face), imported as sg-import does and started from sg-tfi's grid (uniform arc length
// on the boundary), Dirichlet sides.
// Usage: bench_smooth [--sizes 65,129,...] [--sor-max N] [--threads N] [--history]
//                     [--start arclength|exact] [--case zone|cap|sliding|blade] [--point]
#include "smooth_test_support.h"
#include "surfgrid/cad/import_step_iges.h"
#include "surfgrid/grid/tfi_grid.h"
#include "surfgrid/smooth/elliptic_smooth.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

using namespace sg;
using namespace sg::smooth;

namespace {
// FNV-1a over the result's (u,v) bytes: equal for bit-identical grids (before/after a speed-up,
// any --threads).
unsigned long long grid_hash(const io::Grid& g) {
  unsigned long long h = 1469598103934665603ull;
  for (const std::vector<double>* a : {&g.u, &g.v})
    for (double x : *a) {
      unsigned char b[sizeof x];
      std::memcpy(b, &x, sizeof x);
      for (unsigned char c : b) h = (h ^ c) * 1099511628211ull;
    }
  return h;
}
} // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {65, 129, 257, 513, 1025};
  int sor_max_size = 257, threads = 1;
  bool history = false, exact_start = false, point = false;
  std::string which = "zone"; // zone | cap (a pole) | sliding (zone, all sides orthogonal)
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--sizes") && a + 1 < argc) {
      sizes.clear();
      std::stringstream ss(argv[++a]);
      std::string item;
      while (std::getline(ss, item, ',')) sizes.push_back(std::stoi(item));
    } else if (!std::strcmp(argv[a], "--sor-max") && a + 1 < argc) {
      sor_max_size = std::atoi(argv[++a]);
    } else if (!std::strcmp(argv[a], "--threads") && a + 1 < argc) {
      threads = std::atoi(argv[++a]);
    } else if (!std::strcmp(argv[a], "--start") && a + 1 < argc) {
      exact_start = !std::strcmp(argv[++a], "exact");
    } else if (!std::strcmp(argv[a], "--case") && a + 1 < argc) {
      which = argv[++a];
    } else if (!std::strcmp(argv[a], "--point")) {
      point = true;
    } else if (!std::strcmp(argv[a], "--history")) {
      history = true;
    }
  }
  const bool blade = which == "blade";
  const io::PatchFile blade_file =
      blade
          ? cad::import_step_iges(std::string(SG_SHARED_DIR) + "/cad/blade_pygeo_fixed.igs").patches
          : io::PatchFile{};
  const io::Patch patch = blade            ? blade_file.patches.at(0)
                          : which == "cap" ? test::cap_patch()
                                           : test::zone_patch();
  std::printf("case %s, start %s, %s smoother\n", which.c_str(),
              which == "cap" ? "cap" : (blade || !exact_start ? "arclength" : "exact"),
              point ? "point" : "line");
  std::printf("%-10s %8s %6s %10s %8s %12s %10s %9s %-16s %s\n", "solver", "nodes", "iters",
              "seconds", "cpu-s", "s/node", "rel.res", "floor", "grid-hash", "stop");
  for (SolverKind solver : {SolverKind::multigrid, SolverKind::sor}) {
    for (int n : sizes) {
      if (solver == SolverKind::sor && n > sor_max_size) continue;
      EllipticOptions o;
      o.control = ControlMode::none; // the figures of bench/smooth/README.md
      grid::TfiOptions tfi;
      tfi.ni = tfi.nj = n;
      io::Grid g = blade            ? grid::tfi_grid(blade_file, patch, tfi)
                   : which == "cap" ? test::cap_start(patch, n)
                                    : test::zone_start(patch, n, exact_start);
      if (which == "sliding") {
        for (auto& side : g.sides) side.kind = io::SideKind::line;
        o.boundary = parse_boundary_conditions("all=orthogonal");
      }
      o.solver = solver;
      o.threads = threads;
      o.line_relaxation = !point;
      if (history)
        o.on_iteration = [](const IterationRecord& r) {
          std::printf("  %4d %.3e (floor %.1e) %.3f\n", r.iteration, r.relative_residual,
                      r.rounding_floor, r.seconds);
        };
      // Wall time, and the process's CPU time (all threads): on the shared machine the wall time
      // varies by 30% or more with the others' load, the CPU time by a few percent.
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      const EllipticResult r = elliptic_smooth(patch, g, o);
      const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%-10s %5dx%-4d %6d %10.3f %8.3f %12.3e %10.2e %9.1e %016llx %s%s%s\n",
                  solver == SolverKind::sor ? "sor" : "multigrid", n, n, r.iterations, sec, cpu,
                  sec / (double(n) * n), r.relative_residual, r.rounding_floor, grid_hash(r.grid),
                  stop_reason_name(r.stop), r.at_rounding_floor ? " at-rounding-floor" : "",
                  r.sor_fallback ? " (sor-fallback)" : "");
      std::fflush(stdout);
    }
  }
  return 0;
}
