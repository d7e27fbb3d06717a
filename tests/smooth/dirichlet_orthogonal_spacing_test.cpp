// dirichlet-orthogonal:SPACING on an analytic case: the distorted-parametrization plane (the unit
// square, smooth_test_support.h) with side nodes clustered to the target at both ends and a
// first-cell target spacing of half the uniform one on every side. A plane admits an orthogonal
// grid with any first spacing, so the achieved first spacing and the angle of the first grid line
// at each side node are measured against the target directly. Measured (33x33, target 0.0156 = half
// the uniform spacing, side nodes clustered to the target at both ends): first spacing 1.015x the
// target on average, 1.042x worst; angle 0.17 deg from 90 on average, 0.62 max. Before the angle
// feedback (elliptic_smooth.cpp): spacing the same, angle 2.51 deg mean, 4.21 max, which fails
// here. With uniform side nodes (measured, not a case here) the corner cells keep the adjacent
// side's first interval (2x the target): 1.26x mean, 1.92x beside the corners, angle 0.29 deg mean.
#include "smooth_test_support.h"
#include "surfgrid/smooth/elliptic_smooth.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

using namespace sg;
using namespace sg::smooth;

namespace {
const double kPi = 3.14159265358979323846;

struct SideFigures {
  double mean_ratio = 0, worst_ratio = 1, worst_corner_ratio = 1; // first spacing / target
  double mean_angle = 0, max_angle = 0;                           // degrees from 90
};

// Over the non-corner nodes of all four sides; "corner" figures over the 3 nodes next to corners.
SideFigures side_figures(const io::Grid& g, double target) {
  SideFigures f;
  int count = 0;
  auto visit = [&](int i, int j, int di, int dj, int ti, int tj, bool near_corner) {
    const Vec3 p = g.point(i, j), q = g.point(i + di, j + dj);
    const Vec3 t = g.point(i + ti, j + tj) - g.point(i - ti, j - tj);
    const Vec3 n = q - p;
    const double ratio = norm(n) / target;
    const double angle =
        std::fabs(90.0 - std::acos(dot(n, t) / (norm(n) * norm(t))) * 180.0 / 3.14159265358979);
    f.mean_ratio += ratio, f.mean_angle += angle, ++count;
    f.max_angle = std::max(f.max_angle, angle);
    auto worse = [](double a, double b) { return std::fabs(std::log(a)) > std::fabs(std::log(b)); };
    if (worse(ratio, f.worst_ratio)) f.worst_ratio = ratio;
    if (near_corner && worse(ratio, f.worst_corner_ratio)) f.worst_corner_ratio = ratio;
  };
  for (int k = 1; k + 1 < g.ni; ++k) {
    const bool c = k <= 3 || k >= g.ni - 4;
    visit(k, 0, 0, 1, 1, 0, c), visit(k, g.nj - 1, 0, -1, 1, 0, c);
  }
  for (int k = 1; k + 1 < g.nj; ++k) {
    const bool c = k <= 3 || k >= g.nj - 4;
    visit(0, k, 1, 0, 0, 1, c), visit(g.ni - 1, k, -1, 0, 0, 1, c);
  }
  f.mean_ratio /= count, f.mean_angle /= count;
  return f;
}

} // namespace

TEST_CASE("accuracy: dirichlet-orthogonal reaches its first spacing and angle on a plane",
          "[smooth][accuracy]") {
  const int n = 33;
  const double target = 0.5 / (n - 1); // half the uniform spacing
  const io::Patch patch = smooth::test::make_patch(smooth::test::distorted_plane());
  // The side nodes clustered towards both ends, x(t) = t - a sin(2 pi t) / (2 pi) with x'(0) =
  // 1 - a: the first interval along each side is the target too. With uniform side nodes the
  // target cannot be met beside a corner: there the first cell across one side is the fixed
  // first interval along the other (2x the target here).
  const double a = 1.0 - target * (n - 1);
  auto x = [&](double t) { return t - a * std::sin(2 * kPi * t) / (2 * kPi); };
  io::Grid g = smooth::test::grid_from_uv(patch, n, n, [&](int i, int j) {
    const double s = x(double(i) / (n - 1)), t = x(double(j) / (n - 1));
    const bool side = i == 0 || j == 0 || i == n - 1 || j == n - 1;
    return side ? smooth::test::invert(patch.surface, Vec3{s, t, 0}, {s, t})
                : smooth::test::UV{s, t};
  });
  smooth::test::tfi_interior(patch, g);
  EllipticOptions o;
  o.control = ControlMode::none; // the boundary controls alone
  o.threads = 1;
  o.boundary = parse_boundary_conditions("all=dirichlet-orthogonal:" + std::to_string(target));
  const EllipticResult r = elliptic_smooth(patch, g, o);
  INFO(stop_reason_name(r.stop) << " after " << r.iterations << "; " << r.fold.describe());
  REQUIRE(r.ok());
  const SideFigures before = side_figures(g, target), after = side_figures(r.grid, target);
  WARN(sg::test::formatted(
      "dirichlet-orthogonal plane %dx%d, target %.4f: first spacing / target mean %.3f, "
      "worst %.3f, worst beside corners %.3f; angle from 90 deg mean %.2f max %.2f "
      "(TFI: mean %.3f, angle mean %.2f); %s after %d",
      n, n, target, after.mean_ratio, after.worst_ratio, after.worst_corner_ratio, after.mean_angle,
      after.max_angle, before.mean_ratio, before.mean_angle, stop_reason_name(r.stop),
      r.iterations));
  CHECK(std::fabs(after.mean_ratio - 1.0) < 0.05);
  CHECK(std::fabs(std::log(after.worst_ratio)) < std::log(1.1));
  CHECK(after.mean_angle < 0.5);
  CHECK(after.max_angle < 1.5);
  CHECK(before.mean_angle > 2.0); // the TFI start is not orthogonal: the controls did it
}
