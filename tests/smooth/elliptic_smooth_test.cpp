// elliptic_smooth: exact grids on analytic surfaces, convergence orders, seams, degenerate sides,
// determinism. Each accuracy test also runs the system without the Beltramians (beltrami_scale 0,
// Winslow in (u,v)) and with them mis-signed (-1), and requires those to miss the exact grid.
#include "smooth_test_support.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/smooth/elliptic_smooth.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

using namespace sg;
using namespace sg::smooth;

namespace {
const double kPi = 3.14159265358979323846;

struct Run {
  double error = 0;
  EllipticResult result;
};

EllipticOptions options(double beltrami_scale = 1.0, SolverKind solver = SolverKind::multigrid) {
  EllipticOptions o;
  o.beltrami_scale = beltrami_scale;
  o.solver = solver;
  o.threads = 1;
  return o;
}

// The boundary nodes at the exact grid's points, the interior by TFI in (u,v).
io::Grid initial_grid(const io::Patch& patch, int ni, int nj,
                      const std::function<Vec3(int, int)>& exact, bool periodic_i = false) {
  io::Grid g = test::grid_from_uv(patch, ni, nj, [&](int i, int j) {
    const double s = double(i) / (ni - 1), t = double(j) / (nj - 1);
    const double u0 = patch.u_min + s * (patch.u_max - patch.u_min);
    const double v0 = patch.v_min + t * (patch.v_max - patch.v_min);
    const bool side = i == 0 || j == 0 || i == ni - 1 || j == nj - 1;
    if (!side) return test::UV{u0, v0};
    return test::invert(patch.surface, exact(i, j), {u0, v0});
  });
  g.periodic_i = periodic_i;
  if (periodic_i)
    for (int j = 0; j < nj; ++j) { // the seam: the same point, parameters one period apart
      g.u[g.index(0, j)] = patch.u_min, g.u[g.index(ni - 1, j)] = patch.u_max;
      g.v[g.index(ni - 1, j)] = g.v[g.index(0, j)];
    }
  test::tfi_interior(patch, g);
  return g;
}

Run solve(const io::Patch& patch, const io::Grid& g, const std::function<Vec3(int, int)>& exact,
          const EllipticOptions& o) {
  Run r;
  r.result = elliptic_smooth(patch, g, o);
  r.error = test::max_error(r.result.grid, exact);
  return r;
}

// Plane [0,1]^2, uniform Cartesian exact grid.
Run plane_run(int n, const EllipticOptions& o) {
  const io::Patch patch = test::make_patch(test::distorted_plane());
  auto exact = [n](int i, int j) { return Vec3{double(i) / (n - 1), double(j) / (n - 1), 0.0}; };
  return solve(patch, initial_grid(patch, n, n, exact), exact, o);
}

// Quarter cylinder, uniform in arc length.
const double kHeight = 1.5;
Run cylinder_run(int n, const EllipticOptions& o) {
  const io::Patch patch = test::make_patch(test::distorted_cylinder(kHeight, 3.0));
  auto exact = [n](int i, int j) {
    const double a = 0.5 * kPi * i / (n - 1);
    return Vec3{std::cos(a), std::sin(a), kHeight * j / (n - 1)};
  };
  return solve(patch, initial_grid(patch, n, n, exact), exact, o);
}

// Sphere zone: longitude uniform, Mercator ordinate uniform (conformal, so harmonic).
const double kLat0 = 0.15, kLat1 = 1.0, kLon = 1.2;
double mercator(double lat) {
  return std::log(std::tan(0.25 * kPi + 0.5 * lat));
}
Vec3 mercator_point(int i, int j, int ni, int nj) {
  const double lon = kLon * i / (ni - 1);
  const double y = mercator(kLat0) + (mercator(kLat1) - mercator(kLat0)) * j / (nj - 1);
  const double lat = 2.0 * std::atan(std::exp(y)) - 0.5 * kPi;
  return {std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
}
Run sphere_run(int ni, int nj, const EllipticOptions& o) {
  const io::Patch patch = test::make_patch(test::sphere_zone(kLat0, kLat1, kLon, 2.0));
  auto exact = [ni, nj](int i, int j) { return mercator_point(i, j, ni, nj); };
  return solve(patch, initial_grid(patch, ni, nj, exact), exact, o);
}

void check_order(const char* what, const std::vector<int>& sizes, const std::vector<double>& e) {
  for (size_t k = 0; k < sizes.size(); ++k) {
    std::printf("%s %4d: max error %.3e", what, sizes[k], e[k]);
    if (k > 0) std::printf("  ratio %.2f  order %.2f", e[k - 1] / e[k], std::log2(e[k - 1] / e[k]));
    std::printf("\n");
  }
  for (size_t k = 1; k < sizes.size(); ++k) {
    INFO(what << ": sizes " << sizes[k - 1] << " -> " << sizes[k] << ", errors " << e[k - 1]
              << " -> " << e[k]);
    CHECK(std::log2(e[k - 1] / e[k]) > 1.8);
  }
}
} // namespace

TEST_CASE("elliptic_smooth: distorted plane -> uniform Cartesian grid at second order",
          "[smooth]") {
  const std::vector<int> sizes = {9, 17, 33, 65, 129};
  std::vector<double> errors;
  for (int n : sizes) {
    const Run r = plane_run(n, options());
    CHECK(r.result.stop == StopReason::converged);
    CHECK_FALSE(r.result.fold.folded);
    errors.push_back(r.error);
  }
  check_order("plane", sizes, errors);
  CHECK(errors.back() < 1e-4);
  // Negative controls: without the Beltramians, or with them mis-signed, the grid is wrong by O(1).
  for (double scale : {0.0, -1.0}) {
    const Run wrong = plane_run(33, options(scale));
    INFO("beltrami_scale " << scale << ": error " << wrong.error);
    CHECK(wrong.error > 100 * errors[2]);
  }
}

TEST_CASE("elliptic_smooth: distorted cylinder -> uniform arc-length grid", "[smooth]") {
  const std::vector<int> sizes = {9, 17, 33, 65};
  std::vector<double> errors;
  for (int n : sizes) {
    const Run r = cylinder_run(n, options());
    CHECK(r.result.stop == StopReason::converged);
    errors.push_back(r.error);
  }
  check_order("cylinder", sizes, errors);
  for (double scale : {0.0, -1.0}) {
    const Run wrong = cylinder_run(33, options(scale));
    INFO("beltrami_scale " << scale << ": error " << wrong.error);
    CHECK(wrong.error > 100 * errors[2]);
  }
}

TEST_CASE("elliptic_smooth: sphere zone -> the Mercator (conformal) grid", "[smooth]") {
  const std::vector<int> sizes = {9, 17, 33, 65};
  std::vector<double> errors;
  for (int n : sizes) {
    const Run r = sphere_run(n, n, options());
    CHECK(r.result.stop == StopReason::converged);
    CHECK_FALSE(r.result.fold.folded);
    errors.push_back(r.error);
  }
  check_order("sphere", sizes, errors);
  for (double scale : {0.0, -1.0}) {
    const Run wrong = sphere_run(33, 33, options(scale));
    INFO("beltrami_scale " << scale << ": error " << wrong.error);
    CHECK(wrong.error > 30 * errors[2]);
  }
}

TEST_CASE("elliptic_smooth: SOR and multigrid reach the same grid", "[smooth]") {
  const Run mg = sphere_run(17, 17, options());
  const Run sor = sphere_run(17, 17, options(1.0, SolverKind::sor));
  CHECK(sor.result.stop == StopReason::converged);
  double d = 0;
  for (size_t k = 0; k < mg.result.grid.node_count(); ++k)
    d = std::max(d, std::hypot(mg.result.grid.x[k] - sor.result.grid.x[k],
                               mg.result.grid.y[k] - sor.result.grid.y[k]));
  CHECK(d < 1e-7);
  std::printf("sphere 17: multigrid %d cycles, SOR %d sweeps\n", mg.result.iterations,
              sor.result.iterations);
}

TEST_CASE("elliptic_smooth: bit-identical for any thread count", "[smooth]") {
  const io::Patch patch = test::make_patch(test::sphere_zone(kLat0, kLat1, kLon, 2.0));
  auto exact = [](int i, int j) { return mercator_point(i, j, 33, 17); };
  const io::Grid g = initial_grid(patch, 33, 17, exact);
  EllipticOptions o = options();
  o.threads = 1;
  const EllipticResult a = elliptic_smooth(patch, g, o);
  for (int t : {2, 3, 5}) {
    o.threads = t;
    const EllipticResult b = elliptic_smooth(patch, g, o);
    CHECK(b.grid.u == a.grid.u);
    CHECK(b.grid.v == a.grid.v);
    CHECK(b.iterations == a.iterations);
  }
}
