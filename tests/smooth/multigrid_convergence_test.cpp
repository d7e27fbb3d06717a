// The solver of sg-smooth (issue 5, solver part): the rounding floor is reached and reported, the
// multigrid with line relaxation converges beside a pole and with sliding sides without the SOR
// fallback (and the point smoother, the negative control, does not), and line relaxation keeps
// the bits for any thread count on a closed grid with an odd period.
#include "smooth_test_support.h"
#include "surfgrid/grid/tfi_grid.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/sample/sample_geometry.h"
#include "surfgrid/smooth/elliptic_smooth.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>

using namespace sg;
using namespace sg::smooth;

namespace {

const double kPi = 3.14159265358979323846;
EllipticOptions options() {
  EllipticOptions o;
  o.control = ControlMode::none; // the harmonic grids of the cases
  o.threads = 2;
  return o;
}

} // namespace

TEST_CASE("solver: the residual falls to its true floor, and a stop there is reported",
          "[smooth]") {
  const io::Patch patch = smooth::test::zone_patch();
  // Exact start, 65^2: the residual starts at the truncation level. With (u,v) in double it
  // stagnated at 1.3e-8 of ||R_0|| (quantization of the unknowns) and the rounding estimate
  // stopped it at 1.5e-8; now the floor is ~3e-10 (a tolerance of 1e-9 is reached).
  EllipticOptions below = options();
  below.tolerance = 1e-9;
  const EllipticResult r = elliptic_smooth(patch, smooth::test::zone_start(patch, 65, true), below);
  WARN(sg::test::formatted(
      "exact start 65^2: %s after %d cycles, residual %.2e, floor estimate %.2e%s",
      stop_reason_name(r.stop), r.iterations, r.relative_residual, r.rounding_floor,
      r.at_rounding_floor ? " (at the floor)" : ""));
  CHECK(r.stop == StopReason::converged);
  CHECK(r.relative_residual < 2e-9);
  // Below the floor the stop says so, and only once the residual has stopped falling.
  EllipticOptions o = options();
  o.tolerance = 1e-15;
  const EllipticResult f = elliptic_smooth(patch, smooth::test::zone_start(patch, 33, false), o);
  WARN(sg::test::formatted("tolerance 1e-15 at 33^2: %s after %d cycles, residual %.2e, floor %.2e",
                           stop_reason_name(f.stop), f.iterations, f.relative_residual,
                           f.rounding_floor));
  CHECK(f.stop == StopReason::converged);
  CHECK(f.at_rounding_floor);
  CHECK(f.relative_residual > o.tolerance);
  CHECK(f.relative_residual < 1e-12);
  REQUIRE(f.history.size() > 4);
  const double last = f.history.back().relative_residual;
  CHECK(f.history[f.history.size() - 4].relative_residual < 2.0 * last); // it had stagnated
  // A reachable tolerance is reached without the flag.
  const EllipticResult g =
      elliptic_smooth(patch, smooth::test::zone_start(patch, 33, false), options());
  CHECK(g.stop == StopReason::converged);
  CHECK_FALSE(g.at_rounding_floor);
  CHECK(g.relative_residual <= options().tolerance);
}

TEST_CASE("solver: the cycles converge on the badly-parametrized sample with the defaults",
          "[smooth]") {
  // Its speed changes 5x across the face: the 5x5 coarsest level's correction overshot, and
  // the cycles diverged at every size (65^2: 371 iterations with the averaged-Beltrami retry and
  // SOR; 257^2: 3985, 134 s). Now the coarsest level is dropped after the first overshoot.
  const io::PatchFile file = sample::make_sample("badly-parametrized");
  const io::Patch* patch = file.find_patch(1);
  REQUIRE(patch);
  for (const int n : {65, 129}) {
    grid::TfiOptions t;
    t.ni = n, t.nj = n;
    io::Grid g = grid::tfi_grid(file, *patch, t);
    g.patch_id = 1;
    EllipticOptions o;
    o.threads = 2;
    const EllipticResult r = elliptic_smooth(*patch, g, o);
    WARN(sg::test::formatted("badly-parametrized %dx%d: %s after %d cycles, %d levels, %.2e", n, n,
                             stop_reason_name(r.stop), r.iterations, r.levels,
                             r.relative_residual));
    CHECK(r.ok());
    CHECK(r.relative_residual <= o.tolerance);
    CHECK(r.iterations <= 30);
    CHECK(r.warnings.empty()); // no retry with averaged Beltramians
    CHECK_FALSE(r.sor_fallback);
  }
}

TEST_CASE("solver: line relaxation converges beside a pole without the SOR fallback", "[smooth]") {
  const io::Patch patch = smooth::test::cap_patch();
  const io::Grid g = smooth::test::cap_start(patch, 65);
  const EllipticResult r = elliptic_smooth(patch, g, options());
  WARN(sg::test::formatted(
      "cap 65^2, line relaxation: %s after %d cycles, residual %.2e, fallback %d",
      stop_reason_name(r.stop), r.iterations, r.relative_residual, int(r.sor_fallback)));
  CHECK(r.stop == StopReason::converged);
  CHECK_FALSE(r.sor_fallback);
  CHECK(r.iterations <= 20);
  CHECK_FALSE(r.fold.folded);
  // The negative control: point Gauss-Seidel stagnates there (the SOR fallback finished it).
  EllipticOptions o = options();
  o.line_relaxation = false;
  o.max_iterations = 60; // enough to see the stagnation, then a short fallback
  const EllipticResult p = elliptic_smooth(patch, g, o);
  CHECK(p.sor_fallback);
}

TEST_CASE("solver: sliding sides converge by multigrid, at right angles", "[smooth]") {
  const io::Patch patch = smooth::test::zone_patch();
  io::Grid g = smooth::test::zone_start(patch, 65, false);
  for (auto& side : g.sides) side.kind = io::SideKind::line;
  EllipticOptions o = options();
  o.boundary = parse_boundary_conditions("all=orthogonal");
  const EllipticResult r = elliptic_smooth(patch, g, o);
  CHECK(r.stop == StopReason::converged);
  CHECK_FALSE(r.sor_fallback);
  CHECK(r.iterations <= 80);
  CHECK_FALSE(r.fold.folded);
  // The angle between the side and the first grid line into the interior, at every side node
  // but the corners' neighbours.
  const io::Grid& q = r.grid;
  const int n = q.ni;
  double sum = 0, worst = 0;
  int count = 0;
  auto angle = [&](int i, int j, int ti, int tj, int ni_, int nj_) {
    const Vec3 t = q.point(i + ti, j + tj) - q.point(i - ti, j - tj);
    const Vec3 a = q.point(i + ni_, j + nj_) - q.point(i, j);
    const double c = dot(t, a) / (norm(t) * norm(a));
    const double dev = std::fabs(std::asin(std::min(1.0, std::fabs(c)))) * 180.0 / kPi;
    sum += dev, worst = std::max(worst, dev), ++count;
  };
  for (int k = 2; k < n - 2; ++k) {
    angle(k, 0, 1, 0, 0, 1);
    angle(k, n - 1, 1, 0, 0, -1);
    angle(0, k, 0, 1, 1, 0);
    angle(n - 1, k, 0, 1, -1, 0);
  }
  WARN(sg::test::formatted(
      "sliding 65^2: %d cycles, mean boundary angle deviation %.3f deg, max %.3f", r.iterations,
      sum / count, worst));
  CHECK(sum / count < 0.5);
}

TEST_CASE("solver: line relaxation is bit-identical for any thread count on a closed grid",
          "[smooth]") {
  // Periodic in i with an odd period (ni - 1 = 33): the first and last j-lines are neighbours of
  // one colour; nj - 1 = 16 even.
  const io::Patch patch = smooth::test::make_patch(smooth::test::closed_cylinder(1.5));
  const int ni = 34, nj = 17;
  io::Grid g = smooth::test::grid_from_uv(patch, ni, nj, [&](int i, int j) {
    const double s = double(i) / (ni - 1), t = double(j) / (nj - 1);
    const double u = patch.u_min + (patch.u_max - patch.u_min) * s;
    const double v = patch.v_min + (patch.v_max - patch.v_min) * t;
    const double bump = (j == 0 || j == nj - 1) ? 0.0 : 0.03 * std::sin(kPi * t);
    return smooth::test::UV{i == ni - 1 ? u : u + bump * (0.5 + std::cos(2 * kPi * s)), v};
  });
  g.periodic_i = true;
  for (int j = 0; j < nj; ++j) {
    g.u[g.index(0, j)] = patch.u_min, g.u[g.index(ni - 1, j)] = patch.u_max;
    g.v[g.index(ni - 1, j)] = g.v[g.index(0, j)];
  }
  smooth::test::evaluate_points(patch, g);
  EllipticOptions o = options();
  o.threads = 1;
  const EllipticResult a = elliptic_smooth(patch, g, o);
  CHECK(a.stop == StopReason::converged);
  for (int t : {2, 3}) {
    o.threads = t;
    const EllipticResult b = elliptic_smooth(patch, g, o);
    CHECK(b.grid.u == a.grid.u);
    CHECK(b.grid.v == a.grid.v);
    CHECK(b.iterations == a.iterations);
  }
}

TEST_CASE("solver: dirichlet-orthogonal sides converge in multigrid cycles", "[smooth]") {
  // The cycles used to stagnate while the boundary controls moved, and SOR finished (33x33:
  // 7850 iterations). Now they go on until the controls settle (0.3 x 0.99^update < 1e-4: 797
  // updates) and converge with them.
  const io::Patch patch = smooth::test::make_patch(smooth::test::distorted_plane());
  const int n = 17;
  io::Grid g = smooth::test::grid_from_uv(patch, n, n, [&](int i, int j) {
    const double s = double(i) / (n - 1), t = double(j) / (n - 1);
    const bool side = i == 0 || j == 0 || i == n - 1 || j == n - 1;
    return side ? smooth::test::invert(patch.surface, Vec3{s, t, 0}, {s, t})
                : smooth::test::UV{s, t};
  });
  smooth::test::tfi_interior(patch, g);
  EllipticOptions o = options();
  o.boundary = parse_boundary_conditions("all=dirichlet-orthogonal:0.04");
  const EllipticResult r = elliptic_smooth(patch, g, o);
  WARN(sg::test::formatted(
      "dirichlet-orthogonal 17^2: %s after %d cycles, residual %.2e, fallback %d",
      stop_reason_name(r.stop), r.iterations, r.relative_residual, int(r.sor_fallback)));
  CHECK(r.stop == StopReason::converged);
  CHECK_FALSE(r.sor_fallback);
  CHECK(r.iterations <= 900);
  CHECK_FALSE(r.fold.folded);
}

TEST_CASE("solver: SOR sweeps too slow for the cap stop early and say how many more they needed",
          "[smooth]") {
  const io::Patch patch = smooth::test::zone_patch();
  const io::Grid start = smooth::test::zone_start(patch, 65, false);
  EllipticOptions o = options();
  o.solver = SolverKind::sor;
  o.sor_omega = 1.0; // Gauss-Seidel: ~1e4 sweeps at 65^2
  o.max_iterations = 3000;
  // Every sweep of every attempt (the first run and the retries elliptic_smooth makes after it,
  // numbered from 1 each).
  int sweeps = 0, attempts = 0;
  o.on_iteration = [&](const IterationRecord& rec) { ++sweeps, attempts += rec.iteration == 1; };
  const EllipticResult r = elliptic_smooth(patch, start, o);
  const int first = r.history.back().iteration; // the first run's, whose failure is reported
  WARN(sg::test::formatted("Gauss-Seidel 65^2, cap 3000: %s after %d sweeps at %.2e, needed %.3g; "
                           "%d attempts, %d sweeps in all",
                           stop_reason_name(r.stop), first, r.relative_residual,
                           r.iterations_needed, attempts, r.iterations));
  CHECK(r.stop == StopReason::stagnated);
  CHECK(first < 1100); // decided after the first 1000 sweeps, not at the cap
  CHECK(r.iterations_needed > 2.0 * (o.max_iterations - first));
  CHECK_FALSE(r.ok());
  // The retries failed too: the reported count is every attempt's, as the cap counted them.
  CHECK(attempts >= 2);
  CHECK(r.iterations == sweeps);
  CHECK(r.iterations <= o.max_iterations);
  o.on_iteration = nullptr;
  // Sweeps that reach the tolerance within the cap are not stopped.
  o.sor_omega = std::numeric_limits<double>::quiet_NaN();
  o.max_iterations = 0;
  const EllipticResult s = elliptic_smooth(patch, smooth::test::zone_start(patch, 33, false), o);
  CHECK(s.ok());
  CHECK(s.iterations_needed == 0);
}
