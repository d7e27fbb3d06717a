// Regression tests of the smoother beside a degenerate side (pole, apex), and with sliding sides
// on the rocket body, on the project's own samples (sg::sample), gridded in memory by the TFI of
// libs/grid as sg-tfi does.
#include "surfgrid/grid/tfi_grid.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/sample/sample_geometry.h"
#include "surfgrid/smooth/elliptic_smooth.h"

#include "test_support.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

using namespace sg;
using namespace sg::smooth;

namespace {

struct Sampled {
  io::PatchFile file;
  io::Grid grid;
  const io::Patch& patch() const { return *file.find_patch(grid.patch_id); }
};

Sampled sample_grid(const std::string& name, int patch_id, int ni, int nj) {
  Sampled s{sample::make_sample(name), {}};
  grid::TfiOptions t;
  t.ni = ni, t.nj = nj;
  const io::Patch* p = s.file.find_patch(patch_id);
  REQUIRE(p);
  s.grid = grid::tfi_grid(s.file, *p, t);
  s.grid.patch_id = patch_id;
  return s;
}

bool all_finite(const io::Grid& g) {
  for (size_t k = 0; k < g.node_count(); ++k)
    if (!std::isfinite(g.u[k]) || !std::isfinite(g.v[k]) || !std::isfinite(g.x[k]) ||
        !std::isfinite(g.y[k]) || !std::isfinite(g.z[k]))
      return false;
  return true;
}

EllipticOptions orthogonal_options(int max_iterations) {
  EllipticOptions o;
  o.control = ControlMode::none;
  for (SideBoundary& b : o.boundary) b.condition = SideCondition::orthogonal;
  o.max_iterations = max_iterations;
  o.threads = 2;
  return o;
}

// The side (0..3) collapsed to a point, -1 if none.
int pole_side(const io::Grid& g) {
  for (int s = 0; s < 4; ++s)
    if (g.sides[s].kind == io::SideKind::degenerate) return s;
  for (int s = 0; s < 4; ++s) {
    const bool along_i = s >= 2;
    const int n = along_i ? g.ni : g.nj, f = s == 0 || s == 2 ? 0 : (along_i ? g.nj : g.ni) - 1;
    double d = 0;
    for (int k = 0; k < n; ++k)
      d = std::max(d, distance(along_i ? g.point(k, f) : g.point(f, k),
                               along_i ? g.point(0, f) : g.point(f, 0)));
    if (d < 1e-9) return s;
  }
  return -1;
}

} // namespace

TEST_CASE("elliptic_smooth: rocket nose (periodic, apex) never produces a NaN", "[smooth]") {
  // Was: iteration 5, a node clamped onto the apex line v = v_max where J̄ = 0, Beltramians NaN,
  // then "param_jacobian = -nan" reported as a fold.
  const Sampled s = sample_grid("rocket", 1, 61, 41);
  REQUIRE(pole_side(s.grid) >= 0);
  const EllipticResult r = elliptic_smooth(s.patch(), s.grid, orthogonal_options(0));
  INFO(stop_reason_name(r.stop) << " after " << r.iterations << ", residual " << r.relative_residual
                                << "; " << r.fold.describe());
  CHECK(all_finite(r.grid));
  for (const IterationRecord& h : r.history) CHECK(std::isfinite(h.relative_residual));
  CHECK(r.stop != StopReason::diverged);
  CHECK_FALSE(r.fold.folded);
  CHECK(r.relative_residual < 1e-6);
}

TEST_CASE("elliptic_smooth: sphere octant with a pole stays put beside it, no false fold",
          "[smooth]") {
  // Was: all rows drifted into the pole (a harmonic index cannot take a value at a point), the
  // row beside it reached v = 2e-8, and the fold test saw the zero surface Jacobian at the pole.
  const Sampled s = sample_grid("singular", 1, 61, 41);
  const int ps = pole_side(s.grid);
  REQUIRE(ps >= 0);
  const EllipticResult r = elliptic_smooth(s.patch(), s.grid, orthogonal_options(3000));
  INFO(stop_reason_name(r.stop) << " after " << r.iterations << "; " << r.fold.describe());
  CHECK(all_finite(r.grid));
  CHECK(r.stop != StopReason::diverged);
  CHECK_FALSE(r.fold.folded);
  // No row collapses onto the pole: the smallest distance of a node of the second row from the
  // pole stays within a factor 2 of the initial grid's (before the fix: 1/70 after 3000 sweeps).
  // The middle row moves towards the pole (rows space geometrically towards the held ring) but
  // stays well away from it.
  const bool along_i = ps >= 2;
  const int depth_n = along_i ? s.grid.nj : s.grid.ni, n = along_i ? s.grid.ni : s.grid.nj;
  auto node = [&](int k, int depth) {
    const int d = ps == 0 || ps == 2 ? depth : depth_n - 1 - depth;
    return along_i ? std::make_pair(k, d) : std::make_pair(d, k);
  };
  auto row_distance = [&](const io::Grid& g, int depth) {
    const auto [i0, j0] = node(0, 0);
    double m = HUGE_VAL;
    for (int k = 1; k + 1 < n; ++k) {
      const auto [i, j] = node(k, depth);
      m = std::min(m, distance(g.point(i, j), g.point(i0, j0)));
    }
    return m;
  };
  for (int depth : {2, depth_n / 2}) {
    const double before = row_distance(s.grid, depth), after = row_distance(r.grid, depth);
    INFO("depth " << depth << ": " << before << " -> " << after);
    CHECK(after > (depth == 2 ? 0.5 : 0.25) * before);
  }
}

TEST_CASE("find_folded_cell: a valid tiny cell at a pole is no fold; a NaN is not_finite",
          "[smooth]") {
  Sampled s = sample_grid("singular", 1, 21, 11);
  const int ps = pole_side(s.grid);
  REQUIRE(ps >= 0);
  io::Grid g = s.grid;
  REQUIRE_FALSE(find_folded_cell(s.patch().surface, g).folded);
  // Move the row beside the pole to 1e-7 of the way from the pole in (u,v): still a valid grid
  // (cells of ~1e-6 mm at the pole; the old test compared the pole edge with 1e-8 of the cell).
  const bool along_i = ps >= 2;
  const int n = along_i ? g.ni : g.nj, depth_n = along_i ? g.nj : g.ni;
  for (int k = 1; k + 1 < n; ++k) {
    const int d0 = ps == 0 || ps == 2 ? 0 : depth_n - 1, d1 = ps == 0 || ps == 2 ? 1 : depth_n - 2;
    const int kp = along_i ? g.index(k, d0) : g.index(d0, k);
    const int kr = along_i ? g.index(k, d1) : g.index(d1, k);
    g.u[kr] = g.u[kp] + 1e-7 * (g.u[kr] - g.u[kp]);
    g.v[kr] = g.v[kp] + 1e-7 * (g.v[kr] - g.v[kp]);
    const Vec3 p = nurbs::surface_point(s.patch().surface, g.u[kr], g.v[kr]);
    g.x[kr] = p.x, g.y[kr] = p.y, g.z[kr] = p.z;
  }
  const FoldReport tiny = find_folded_cell(s.patch().surface, g);
  INFO(tiny.describe());
  CHECK_FALSE(tiny.folded);
  g.u[g.index(5, 5)] = std::numeric_limits<double>::quiet_NaN();
  const FoldReport nan = find_folded_cell(s.patch().surface, g);
  CHECK(nan.folded);
  CHECK(nan.jacobian == "not_finite");
  CHECK(nan.describe().find("not finite") != std::string::npos);
}

namespace {
// Mean over the non-corner nodes of all four sides of the angle (degrees) between the side and
// the grid line leaving it, and the mean first spacing (model units).
std::pair<double, double> boundary_orthogonality(const io::Grid& g) {
  double angle = 0, spacing = 0;
  int count = 0;
  for (int s = 0; s < 4; ++s) {
    const bool along_i = s >= 2;
    const int n = along_i ? g.ni : g.nj, last = (along_i ? g.nj : g.ni) - 1;
    const int d0 = s == 0 || s == 2 ? 0 : last, d1 = s == 0 || s == 2 ? 1 : last - 1;
    auto at = [&](int k, int d) { return along_i ? g.point(k, d) : g.point(d, k); };
    for (int k = 1; k + 1 < n; ++k) {
      const Vec3 t = at(k + 1, d0) - at(k - 1, d0), c = at(k, d1) - at(k, d0);
      const double cosine = std::fabs(dot(t, c)) / (norm(t) * norm(c));
      angle += std::asin(std::min(1.0, cosine)) * 180.0 / 3.14159265358979323846;
      spacing += norm(c);
      ++count;
    }
  }
  return {angle / count, spacing / count};
}
} // namespace

TEST_CASE("elliptic_smooth: dirichlet-orthogonal converges unfolded, nearer its targets",
          "[smooth]") {
  // Was: the boundary controls oscillated (residual x1000) and the grid folded in (u,v) at
  // iteration 3006. The sample's TFI first spacing is ~1.9 mm; the target is 1.0 mm.
  const Sampled s = sample_grid("concave-convex", 1, 61, 41);
  EllipticOptions o;
  o.control = ControlMode::boundary;
  o.threads = 2;
  const EllipticResult plain = elliptic_smooth(s.patch(), s.grid, o);
  for (SideBoundary& b : o.boundary) b = {SideCondition::dirichlet_orthogonal, 1.0};
  const EllipticResult r = elliptic_smooth(s.patch(), s.grid, o);
  INFO(stop_reason_name(r.stop) << " after " << r.iterations << ", residual " << r.relative_residual
                                << "; " << r.fold.describe());
  REQUIRE(plain.ok());
  CHECK(r.stop == StopReason::converged);
  CHECK_FALSE(r.fold.folded);
  const auto [angle_plain, spacing_plain] = boundary_orthogonality(plain.grid);
  const auto [angle, spacing] = boundary_orthogonality(r.grid);
  WARN(sg::test::formatted(
      "concave-convex 61x41: dirichlet mean angle deviation %.2f deg, first spacing %.3f; "
      "dirichlet-orthogonal:1.0 %.2f deg, %.3f",
      angle_plain, spacing_plain, angle, spacing));
  CHECK(angle < 0.8 * angle_plain);
  CHECK(std::fabs(spacing - 1.0) < 0.2);
  CHECK(std::fabs(spacing_plain - 1.0) > 0.5); // the target is not met by chance
}

TEST_CASE("elliptic_smooth: rocket body all=orthogonal goes on from a slow sliding stagnation",
          "[smooth]") {
  // The sliding cycles slow to ~0.96 per cycle and stop on the halving rule. Restarting from
  // where the sides started sliding, as after an oscillation, took 9460 iterations (cycles, then
  // SOR) to stagnate at 1.6e-6; going on from the stagnated grid converges in ~270 cycles.
  const Sampled s = sample_grid("rocket", 2, 61, 41);
  const EllipticResult r = elliptic_smooth(s.patch(), s.grid, orthogonal_options(0));
  INFO(stop_reason_name(r.stop) << " after " << r.iterations << ", residual " << r.relative_residual
                                << (r.sor_fallback ? ", SOR fallback" : ""));
  CHECK(r.stop == StopReason::converged);
  CHECK(r.iterations < 1000);
  CHECK_FALSE(r.fold.folded);
}
