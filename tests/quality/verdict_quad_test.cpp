// verdict_quad: each Verdict metric by hand on a unit, scaled, sheared, trapezoidal, warped and
// non-convex (folded) quad. The expected values are worked out from the definitions in
// verdict_quad.h, independently of the code.
#include "surfgrid/quality/verdict_quad.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sg;
using namespace sg::quality;

namespace {
QuadCorners quad(Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  return {a, b, c, d};
}
} // namespace

TEST_CASE("verdict_quad unit square is ideal", "[quality]") {
  const auto q = quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0});
  CHECK(quad_jacobian(q) == Approx(1));
  CHECK(quad_scaled_jacobian(q) == Approx(1));
  CHECK(quad_skew(q) == Approx(0).margin(1e-15));
  CHECK(quad_aspect_ratio(q) == Approx(1));
  CHECK(quad_taper(q) == Approx(0).margin(1e-15));
  CHECK(quad_warpage(q) == Approx(1));
  CHECK(quad_stretch(q) == Approx(1));
  CHECK(quad_condition(q) == Approx(1));
  CHECK(quad_area(q) == Approx(1));
  CHECK(quad_equiangle_skew(q) == Approx(0).margin(1e-12));
  const auto [lo, hi] = quad_min_max_angle(q);
  CHECK(lo == Approx(90));
  CHECK(hi == Approx(90));
}

TEST_CASE("verdict_quad scaling: size metrics scale, shape metrics do not", "[quality]") {
  for (double s : {1e-6, 3.0, 1e6}) {
    const auto q = quad({0, 0, 0}, {s, 0, 0}, {1.5 * s, s, 0}, {0.5 * s, s, 0});
    CHECK(quad_jacobian(q) == Approx(s * s));
    CHECK(quad_area(q) == Approx(s * s));
    CHECK(quad_scaled_jacobian(q) == Approx(1 / std::sqrt(1.25)));
    CHECK(quad_condition(q) == Approx((1 + 1.25) / 2 / 1.0));
  }
}

TEST_CASE("verdict_quad sheared parallelogram at 45 degrees", "[quality]") {
  const auto q = quad({0, 0, 0}, {1, 0, 0}, {2, 1, 0}, {1, 1, 0});
  const double r2 = std::sqrt(2.0);
  CHECK(quad_jacobian(q) == Approx(1));
  CHECK(quad_scaled_jacobian(q) == Approx(1 / r2));
  CHECK(quad_skew(q) == Approx(1 / r2));
  CHECK(quad_aspect_ratio(q) == Approx((r2 + 2) / 2));
  CHECK(quad_taper(q) == Approx(0).margin(1e-15));
  CHECK(quad_warpage(q) == Approx(1));
  CHECK(quad_stretch(q) == Approx(r2 * std::sqrt(1.0 / 5.0)));
  CHECK(quad_condition(q) == Approx(1.5));
  CHECK(quad_area(q) == Approx(1));
  CHECK(quad_equiangle_skew(q) == Approx(0.5));
}

TEST_CASE("verdict_quad isosceles trapezoid", "[quality]") {
  const auto q = quad({0, 0, 0}, {2, 0, 0}, {1.5, 1, 0}, {0.5, 1, 0});
  const double leg = std::sqrt(1.25);
  const auto a = quad_signed_corner_areas(q);
  CHECK(a[0] == Approx(2));
  CHECK(a[1] == Approx(2));
  CHECK(a[2] == Approx(1));
  CHECK(a[3] == Approx(1));
  CHECK(quad_jacobian(q) == Approx(1));
  CHECK(quad_scaled_jacobian(q) == Approx(1 / leg));
  CHECK(quad_skew(q) == Approx(0).margin(1e-15));
  CHECK(quad_aspect_ratio(q) == Approx(0.5 * 2 * (3 + 2 * leg) / 3));
  CHECK(quad_taper(q) == Approx(0.5));
  CHECK(quad_stretch(q) == Approx(std::sqrt(2.0) / std::sqrt(3.25)));
  CHECK(quad_condition(q) == Approx(5.25 / 2 / 2));
  CHECK(quad_area(q) == Approx(1.5));
  const double small = std::atan(2.0) * 180 / M_PI;
  CHECK(quad_equiangle_skew(q) == Approx((90 - small) / 90));
}

TEST_CASE("verdict_quad warped quad: warpage (1+h^2)^-3", "[quality]") {
  for (double h : {0.0, 0.1, 0.3, 1.0}) {
    const auto q = quad({0, 0, 0}, {1, 0, 0}, {1, 1, h}, {0, 1, 0});
    CHECK(quad_warpage(q) == Approx(std::pow(1 + h * h, -3)));
    // Warping leaves the plane metrics of the projected square almost alone: the principal axes
    // stay orthogonal in projection but tilt, so skew = |X1.X2|/(|X1||X2|) = h^2/(4+h^2).
    CHECK(quad_skew(q) == Approx(h * h / (4 + h * h)).margin(1e-15));
  }
}

TEST_CASE("verdict_quad non-convex (folded) quad has a negative Jacobian", "[quality]") {
  const auto q = quad({0, 0, 0}, {1, 0, 0}, {0.3, 0.3, 0}, {0, 1, 0});
  const auto a = quad_signed_corner_areas(q);
  CHECK(a[0] == Approx(1));
  CHECK(a[1] == Approx(0.3));
  CHECK(a[2] == Approx(-0.4));
  CHECK(a[3] == Approx(0.3));
  CHECK(quad_jacobian(q) == Approx(-0.4));
  CHECK(quad_scaled_jacobian(q) == Approx(-0.4 / 0.58));
  CHECK(quad_area(q) == Approx(0.3));       // the shoelace area
  CHECK(quad_condition(q) == Approx(5e29)); // a negative corner area (VTK 9.1's value)
  const auto [lo, hi] = quad_min_max_angle(q);
  CHECK(hi > 180); // the reflex corner at p2
  CHECK(quad_equiangle_skew(q) > 1);
}

TEST_CASE("verdict_quad degenerate: zero edge and collapsed corner", "[quality]") {
  // p3 == p2: Verdict's collapsed quad, evaluated as the triangle p0 p1 p2.
  const auto t = quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 0});
  CHECK(quad_jacobian(t) == Approx(1)); // twice the triangle's area
  CHECK(quad_scaled_jacobian(t) == Approx(2 / std::sqrt(3.0) / std::sqrt(2.0)));
  CHECK(quad_condition(t) == Approx((1 + 1 - 0) / std::sqrt(3.0)));
  CHECK(quad_aspect_ratio(t) == Approx(0.5 * std::sqrt(2.0) * (2 + std::sqrt(2.0)) / 1));
  CHECK(quad_equiangle_skew(t) == 1);
  // Everything at one point.
  const auto z = quad({1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1});
  CHECK(quad_aspect_ratio(z) == 1e30);
  CHECK(quad_taper(z) == 1e30);
  CHECK(quad_skew(z) == 0);
  CHECK(quad_warpage(z) == 1e-30);
}
