#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/sample/construct.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace sg;

TEST_CASE("circular_arc lies on its circle and spans its angles", "[sample]") {
  for (double sweep : {0.3, M_PI / 2, 2.0, M_PI, 5.0, 2 * M_PI}) {
    const auto arc = sample::circular_arc({1, 2, 3}, {1, 0, 0}, {0, 1, 0}, 7.0, 0.25, 0.25 + sweep);
    nurbs::validate(arc);
    for (int k = 0; k <= 50; ++k) {
      const Vec3 p = nurbs::curve_point(arc, k / 50.0);
      CHECK(std::hypot(p.x - 1, p.y - 2) == Approx(7.0).epsilon(1e-14));
      CHECK(p.z == Approx(3.0));
    }
    const Vec3 end = nurbs::curve_point(arc, 1.0);
    CHECK(std::atan2(end.y - 2, end.x - 1) ==
          Approx(std::remainder(0.25 + sweep, 2 * M_PI)).margin(1e-12));
  }
}

TEST_CASE("revolve sweeps every profile point round the z axis", "[sample]") {
  const auto profile = sample::line_curve({10, 0, 0}, {20, 0, 30});
  const auto s = sample::revolve(profile, 1.5);
  nurbs::validate(s);
  for (int a = 0; a <= 10; ++a)
    for (int b = 0; b <= 10; ++b) {
      const Vec3 p = nurbs::surface_point(s, a / 10.0, b / 10.0);
      const Vec3 q = nurbs::curve_point(profile, b / 10.0);
      CHECK(std::hypot(p.x, p.y) == Approx(q.x).epsilon(1e-13));
      CHECK(p.z == Approx(q.z).epsilon(1e-13));
      const double angle = std::atan2(p.y, p.x);
      CHECK(angle >= -1e-12);
      CHECK(angle <= 1.5 + 1e-12);
    }
}
