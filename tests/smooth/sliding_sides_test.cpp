// Sliding (orthogonal) sides on a real face where orthogonality cannot be reached by sliding:
// exhaust.stp face 4 at 61x41 (cells ~66x longer across the short sides than along them, grid
// lines at 30-49 deg to them). Before: the perpendiculars from the interior fell beyond the short
// sides' ends, each slide took 80% of the remaining gap, 40 nodes of side jmin merged after 20000
// sweeps (fold check: exit 4). Now the short sides are held with a warning naming them, the long
// sides slide, and no gap between side nodes shrinks below 1/4 of its initial size.
#include "smooth_test_support.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/bspline.h"
#include "surfgrid/smooth/elliptic_smooth.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace sg;
using namespace sg::smooth;

namespace {

const double kPi = 3.14159265358979323846;

// Mean deviation from 90 deg of the first grid line into the interior at the inner nodes of side
// i = i0 (step +1 or -1 into the grid).
double mean_deviation_i(const io::Grid& q, int i0, int step) {
  double sum = 0;
  for (int k = 1; k + 1 < q.nj; ++k) {
    const Vec3 along = q.point(i0, k + 1) - q.point(i0, k - 1);
    const Vec3 across = q.point(i0 + step, k) - q.point(i0, k);
    const double c = std::fabs(dot(along, across)) / (norm(along) * norm(across));
    sum += std::fabs(90.0 - std::acos(std::min(1.0, c)) * 180.0 / kPi);
  }
  return sum / (q.nj - 2);
}

// The smallest ratio, over the gaps between consecutive nodes of side i = i0, of the gap in q to
// the gap in the initial grid g (3D distances).
double smallest_gap_ratio_i(const io::Grid& q, const io::Grid& g, int i0) {
  double worst = HUGE_VAL;
  for (int k = 0; k + 1 < q.nj; ++k)
    worst = std::min(worst, distance(q.point(i0, k + 1), q.point(i0, k)) /
                                distance(g.point(i0, k + 1), g.point(i0, k)));
  return worst;
}

// Face `face` of ../shared/cad/`cad` as sg-import and sg-tfi (`size`) make it, in `dir`; false
// (reported skipped) when the tools or the file are missing.
bool real_face(const sg::test::TempDir& dir, const std::string& cad, int face,
               const std::string& size, io::PatchFile& patches, io::Grid& grid) {
  const std::string import = sg::test::tool_path("sg-import"), tfi = sg::test::tool_path("sg-tfi");
  if (!sg::test::file_exists(import) || !sg::test::file_exists(tfi)) {
    sg::test::skip("sg-import or sg-tfi not built");
    return false;
  }
  const std::string cad_path = "cad/" + cad;
  if (!sg::test::have_shared({cad_path.c_str()})) return false;
  const std::string patch_file = dir.file("model.nurbs.json"), grid_file = dir.file("t.sgrid");
  REQUIRE(
      sg::test::run_command(import + " " + sg::test::shared_path(cad_path) + " -o " + patch_file)
          .exit_code == 0);
  REQUIRE(sg::test::run_command(tfi + " " + patch_file + " --patch " + std::to_string(face) +
                                " --size " + size + " -o " + grid_file)
              .exit_code == 0);
  patches = io::read_patch_file(patch_file);
  grid = io::read_grid(grid_file);
  return true;
}

} // namespace

TEST_CASE("sliding: a side whose orthogonality cannot be reached is held, with a warning",
          "[smooth]") {
  sg::test::TempDir dir;
  io::PatchFile file;
  io::Grid g;
  if (!real_face(dir, "exhaust.stp", 4, "61x41", file, g)) return;
  const io::Patch* patch = file.find_patch(4);
  REQUIRE(patch != nullptr);
  EllipticOptions o;
  o.control = ControlMode::none;
  o.threads = 2;
  o.boundary = parse_boundary_conditions("all=orthogonal");
  o.max_iterations = 60; // converged in 15 cycles (19 before translate_lines); no SOR fallback
  const EllipticResult r = elliptic_smooth(*patch, g, o);
  for (const std::string& w : r.warnings)
    WARN(sg::test::formatted("exhaust face 4: warning: %s", w.c_str()));
  WARN(sg::test::formatted(
      "exhaust face 4, 61x41, all=orthogonal: %s after %d cycles, residual %.2e",
      stop_reason_name(r.stop), r.iterations, r.relative_residual));
  // Before issue 17 this ran the 60 cycles unconverged (20000 iterations: stagnated at 3.8e-3):
  // the long sides' nodes are now unknowns of the lines across the strip, and the lines
  // translate along them as a whole (translate_lines).
  CHECK(r.ok());
  REQUIRE(r.warnings.size() == 2);
  CHECK(r.warnings[0].find("side jmin") != std::string::npos);
  CHECK(r.warnings[1].find("side jmax") != std::string::npos);
  CHECK_FALSE(r.fold.folded);
  const io::Grid& q = r.grid;
  // The held sides did not move.
  for (int i = 0; i < q.ni; ++i)
    for (int j : {0, q.nj - 1}) {
      CHECK(q.u[q.index(i, j)] == g.u[g.index(i, j)]);
      CHECK(q.v[q.index(i, j)] == g.v[g.index(i, j)]);
    }
  // The long sides slid towards right angles (TFI: 48 deg at the corners, ~10 on average) and
  // kept their gaps.
  const double before = mean_deviation_i(g, 0, 1) + mean_deviation_i(g, g.ni - 1, -1);
  const double after = mean_deviation_i(q, 0, 1) + mean_deviation_i(q, q.ni - 1, -1);
  const double gaps = std::min(smallest_gap_ratio_i(q, g, 0), smallest_gap_ratio_i(q, g, q.ni - 1));
  WARN(sg::test::formatted(
      "long sides: mean angle deviation %.2f -> %.2f deg (sum of both), smallest gap "
      "%.3f of the initial one",
      before, after, gaps));
  CHECK(after < 0.5 * before);
  CHECK(gaps >= 0.25 * (1 - 1e-6));
}

TEST_CASE("sliding: the lines across a long strip between two sliding sides converge", "[smooth]") {
  // turbine.stp face 30 at 41x31: a strip ~40 long and 1-4 wide, cells ~50x longer along the
  // sliding long sides (imin, imax) than across them, the TFI's lines at up to 79 deg off a right
  // angle at imax; side jmin is held as unreachable (the documented rule, with its warning). The
  // lines across the strip translate along the long sides restrained only by the weak coupling
  // between them: before translate_lines the cycles fell at ~0.98 and the run stagnated at
  // 3.0e-2 after 1085 iterations (exit 4); now ~190 cycles.
  sg::test::TempDir dir;
  io::PatchFile file;
  io::Grid g;
  if (!real_face(dir, "turbine.stp", 30, "41x31", file, g)) return;
  const io::Patch* patch = file.find_patch(30);
  REQUIRE(patch != nullptr);
  EllipticOptions o; // sg-smooth's defaults
  o.threads = 2;
  o.boundary = parse_boundary_conditions("all=orthogonal");
  o.max_iterations = 600;
  const EllipticResult r = elliptic_smooth(*patch, g, o);
  const double before = mean_deviation_i(g, 0, 1) + mean_deviation_i(g, g.ni - 1, -1);
  const double after = mean_deviation_i(r.grid, 0, 1) + mean_deviation_i(r.grid, g.ni - 1, -1);
  WARN(sg::test::formatted("turbine face 30, 41x31, all=orthogonal: %s after %d cycles, residual "
                           "%.2e, %zu warnings; long sides' mean angle deviation %.2f -> %.2f deg",
                           stop_reason_name(r.stop), r.iterations, r.relative_residual,
                           r.warnings.size(), before, after));
  CHECK(r.stop == StopReason::converged);
  CHECK(r.ok());
  CHECK_FALSE(r.sor_fallback);
  CHECK(r.iterations <= 400);
  CHECK_FALSE(r.fold.folded);
  REQUIRE(r.warnings.size() == 1);
  CHECK(r.warnings[0].find("side jmin") != std::string::npos);
  CHECK(after < 0.1 * before);
}

TEST_CASE("sliding: on a 45 deg parallelogram the sides slide and no gap collapses", "[smooth]") {
  // A plane parallelogram (bilinear: (u + v, v), 45 deg corners), 17x17 uniform in (u,v), all
  // sides sliding: the feet of the perpendiculars fall beyond the side's end only beside the
  // acute corners (fewer than a tenth of the nodes), so every side slides, towards the acute
  // corners, where the gaps shrink. Without the gap bound (kMinGap = 0) the nodes beside the
  // acute corners merged (gap 0, "nodes merged" at cell (15,0)); with it: 1.16 deg mean deviation
  // on imin (TFI 45), smallest gap 1/4 of the initial one, converged in 40 cycles.
  nurbs::BSplineSurface s;
  s.degree_u = s.degree_v = 1;
  s.poles_u = s.poles_v = 2;
  s.knots_u = s.knots_v = {0, 0, 1, 1};
  s.poles = {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{2, 1, 0}};
  const io::Patch patch = smooth::test::make_patch(s);
  const int n = 17;
  io::Grid g = smooth::test::grid_from_uv(patch, n, n, [&](int i, int j) {
    const double u = double(i) / (n - 1), v = double(j) / (n - 1);
    // The interior bent (an already harmonic start would be "solved" before any slide).
    const double bump = 0.2 * std::sin(kPi * u) * std::sin(kPi * v);
    return smooth::test::UV{u + bump * (1 - u), v};
  });
  for (auto& side : g.sides) side.kind = io::SideKind::line;
  EllipticOptions o;
  o.control = ControlMode::none;
  o.threads = 2;
  o.boundary = parse_boundary_conditions("all=orthogonal");
  o.max_iterations = 400;
  const EllipticResult r = elliptic_smooth(patch, g, o);
  const io::Grid& q = r.grid;
  double smallest = HUGE_VAL;
  for (int k = 0; k + 1 < n; ++k) {
    smallest = std::min(smallest, distance(q.point(k + 1, 0), q.point(k, 0)) /
                                      distance(g.point(k + 1, 0), g.point(k, 0)));
    smallest = std::min(smallest, smallest_gap_ratio_i(q, g, 0));
  }
  const double before = mean_deviation_i(g, 0, 1), after = mean_deviation_i(q, 0, 1);
  WARN(sg::test::formatted(
      "parallelogram 17^2, all=orthogonal: %s after %d, residual %.2e, %zu warnings; "
      "side imin mean angle deviation %.2f -> %.2f deg; smallest side gap %.3f of the "
      "initial one; %s",
      stop_reason_name(r.stop), r.iterations, r.relative_residual, r.warnings.size(), before, after,
      smallest, r.fold.describe().c_str()));
  CHECK(r.warnings.empty());
  CHECK_FALSE(r.fold.folded);
  CHECK(smallest >= 0.25 * (1 - 1e-6));
  CHECK(after < 0.5 * before);
  // The uniform (u,v) grid is harmonic already: it used to be "solved" before any slide and came
  // back 45 deg off. Now the sides slide first and the solve goes on.
  const io::Grid uniform = smooth::test::grid_from_uv(patch, n, n, [&](int i, int j) {
    return smooth::test::UV{double(i) / (n - 1), double(j) / (n - 1)};
  });
  const EllipticResult h = elliptic_smooth(patch, uniform, o);
  const double h_after = mean_deviation_i(h.grid, 0, 1);
  WARN(sg::test::formatted(
      "parallelogram, harmonic start: %s after %d, imin mean angle deviation %.2f deg",
      stop_reason_name(h.stop), h.iterations, h_after));
  CHECK_FALSE(h.fold.folded);
  CHECK(h.iterations > 0);
  CHECK(h_after < 0.5 * mean_deviation_i(uniform, 0, 1));
}

TEST_CASE("sliding: a 1:60 strip with sliding long sides converges to its exact grid", "[smooth]") {
  // A plane strip 1 wide (u) and 60 long (v), 21x21 nodes: cells 60x longer along the sliding
  // sides (imin, imax) than across them, the lines along i crossing the strip. The start shears
  // the lines by up to 2 cells along v, side nodes included; jmin and jmax are held uniform. The
  // exact grid is the uniform one (harmonic, and its lines along i meet the long sides at right
  // angles). Sliding the side nodes apart from their lines, each cycle moved the ends by O(h/L)
  // of what they had to go (exhaust.stp face 4: 20000 iterations, stagnated at 3.8e-3); with the
  // end nodes unknowns of the line solve, 206 cycles; with the lines translated as a whole
  // (translate_lines), 45.
  nurbs::BSplineSurface s;
  s.degree_u = s.degree_v = 1;
  s.poles_u = s.poles_v = 2;
  s.knots_u = s.knots_v = {0, 0, 1, 1};
  s.poles = {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 60, 0}, Vec3{1, 60, 0}};
  const io::Patch patch = smooth::test::make_patch(s);
  const int n = 21;
  io::Grid g = smooth::test::grid_from_uv(patch, n, n, [&](int i, int j) {
    const double u = double(i) / (n - 1), v = double(j) / (n - 1);
    return smooth::test::UV{u, v + 2.0 / (n - 1) * std::sin(kPi * v) * (0.3 + 0.7 * u)};
  });
  for (auto& side : g.sides) side.kind = io::SideKind::line;
  EllipticOptions o;
  o.control = ControlMode::none;
  o.threads = 2;
  o.boundary = parse_boundary_conditions("imin=orthogonal,imax=orthogonal");
  const EllipticResult r = elliptic_smooth(patch, g, o);
  double worst = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int k = r.grid.index(i, j);
      worst = std::max({worst, std::fabs(r.grid.u[k] - double(i) / (n - 1)),
                        std::fabs(r.grid.v[k] - double(j) / (n - 1))});
    }
  WARN(sg::test::formatted(
      "strip 1:60, 21x21, imin/imax orthogonal: %s after %d iterations, residual %.2e, "
      "%zu warnings; max |(u,v) - exact| = %.2e of the domain (a cell: %.2e)",
      stop_reason_name(r.stop), r.iterations, r.relative_residual, r.warnings.size(), worst,
      1.0 / (n - 1)));
  CHECK(r.ok());
  CHECK(r.warnings.empty());
  CHECK_FALSE(r.sor_fallback);
  CHECK(r.iterations <= 100);
  CHECK(worst < 1e-6 / (n - 1));
}
