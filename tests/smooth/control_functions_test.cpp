// control_functions and --control initial: the exact harmonic grid needs no control; a good
// stretched grid is kept.
#include "smooth_test_support.h"
#include "surfgrid/core/error.h"
#include "surfgrid/smooth/elliptic_smooth.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

using namespace sg;
using namespace sg::smooth;

namespace {
const double kPi = 3.14159265358979323846;
const double kLat0 = smooth::test::kZoneLat0, kLat1 = smooth::test::kZoneLat1,
             kLon = smooth::test::kZoneLon;
using smooth::test::mercator;
// Every node of the grid at the exact point, inverted on the surface.
io::Grid exact_grid(const io::Patch& patch, int ni, int nj,
                    const std::function<Vec3(int, int)>& exact) {
  return smooth::test::grid_from_uv(patch, ni, nj, [&](int i, int j) {
    const double s = double(i) / (ni - 1), t = double(j) / (nj - 1);
    return smooth::test::invert(patch.surface, exact(i, j), {s, t});
  });
}
double max_move(const io::Grid& a, const io::Grid& b) {
  double d = 0;
  for (int j = 0; j < a.nj; ++j)
    for (int i = 0; i < a.ni; ++i) d = std::max(d, distance(a.point(i, j), b.point(i, j)));
  return d;
}
} // namespace

TEST_CASE("control_functions initial: the conformal (Mercator) grid needs P = Q ~ 0", "[smooth]") {
  const io::Patch patch =
      smooth::test::make_patch(smooth::test::sphere_zone(kLat0, kLat1, kLon, 2.0));
  const int n = 33;
  auto exact = [n](int i, int j) {
    const double lon = kLon * i / (n - 1);
    const double y = mercator(kLat0) + (mercator(kLat1) - mercator(kLat0)) * j / (n - 1);
    const double lat = 2.0 * std::atan(std::exp(y)) - 0.5 * kPi;
    return Vec3{std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
  };
  const io::Grid g = exact_grid(patch, n, n, exact);
  const ControlFunctions cf = control_functions(patch, g, ControlMode::initial, 1.0, 0);
  double pmax = 0;
  for (size_t k = 0; k < cf.control_p.size(); ++k)
    pmax = std::max({pmax, std::fabs(cf.control_p[k]), std::fabs(cf.control_q[k])});
  WARN(sg::test::formatted("Mercator grid %d: max |P|, |Q| = %.3e per index step", n, pmax));
  // Discretization level only (a Mobius-distorted meridian needs P ~ 0.1 without Beltramians).
  CHECK(pmax < 2e-3);
  EllipticOptions o;
  o.control = ControlMode::initial;
  o.threads = 1;
  const EllipticResult r = elliptic_smooth(patch, g, o);
  CHECK(r.stop == StopReason::converged);
  const double h = kLon / (n - 1) * std::cos(kLat1);
  CHECK(max_move(r.grid, g) < 1e-3 * h);
}

TEST_CASE("elliptic_smooth --control initial keeps a good stretched grid", "[smooth]") {
  const io::Patch patch = smooth::test::make_patch(smooth::test::distorted_plane());
  const int ni = 41, nj = 25;
  // Orthogonal, smoothly stretched: tanh clustering towards x = 0 and y = 1.
  auto exact = [&](int i, int j) {
    const double s = double(i) / (ni - 1), t = double(j) / (nj - 1);
    const double x = 1.0 + std::tanh(2.0 * (s - 1.0)) / std::tanh(2.0);
    const double y = std::tanh(1.5 * t) / std::tanh(1.5);
    return Vec3{x, y, 0.0};
  };
  const io::Grid g = exact_grid(patch, ni, nj, exact);
  EllipticOptions o;
  o.control = ControlMode::initial;
  o.threads = 1;
  const EllipticResult r = elliptic_smooth(patch, g, o);
  CHECK(r.stop == StopReason::converged);
  CHECK_FALSE(r.fold.folded);
  const double smallest = distance(g.point(0, 0), g.point(1, 0));
  WARN(sg::test::formatted("stretched plane grid: max move %.3e (smallest spacing %.3e)",
                           max_move(r.grid, g), smallest));
  CHECK(max_move(r.grid, g) < 1e-2 * smallest);
  // Without control functions the stretching would be lost.
  o.control = ControlMode::none;
  const EllipticResult harmonic = elliptic_smooth(patch, g, o);
  CHECK(max_move(harmonic.grid, g) > 10 * smallest);
}

TEST_CASE("control_functions boundary: P from the side distributions (Thomas-Middlecoff)",
          "[smooth]") {
  const io::Patch patch = smooth::test::make_patch(smooth::test::distorted_plane());
  const int n = 21;
  // Geometric spacing ratio r along i on both j sides: P = -s_xixi/s_xi = -2 (r-1)/(r+1).
  const double ratio = 1.1;
  std::vector<double> x(n, 0.0);
  for (int i = 1; i < n; ++i) x[i] = x[i - 1] + std::pow(ratio, i - 1);
  for (double& xi : x) xi /= x[n - 1];
  const io::Grid g = exact_grid(patch, n, n, [&](int i, int j) {
    return Vec3{x[i], double(j) / (n - 1), 0.0};
  });
  const ControlFunctions cf = control_functions(patch, g, ControlMode::boundary);
  const double expected = -2.0 * (ratio - 1.0) / (ratio + 1.0);
  for (int j = 1; j < n - 1; j += 5)
    for (int i = 1; i < n - 1; i += 3) {
      CHECK(cf.control_p[g.index(i, j)] == Approx(expected).epsilon(1e-6));
      CHECK(std::fabs(cf.control_q[g.index(i, j)]) < 1e-9);
    }
  CHECK(parse_control_mode("boundary") == ControlMode::boundary);
  CHECK_THROWS_AS(parse_control_mode("bogus"), sg::Error);
}
