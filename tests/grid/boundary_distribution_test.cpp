#include "surfgrid/core/error.h"
#include "surfgrid/grid/boundary_distribution.h"
#include "surfgrid/nurbs/evaluate.h"

#include "grid_test_shapes.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace sg;
using namespace sg::grid;

namespace {

// The angle of a point on a circle about the z axis, unwrapped to [0, 2 pi).
double angle_of(Vec3 p) {
  const double a = std::atan2(p.y, p.x);
  return a < 0 ? a + 2 * std::acos(-1.0) : a;
}

} // namespace

TEST_CASE("distribution_fractions one-sided tanh meets the first spacing", "[grid]") {
  for (int n : {3, 11, 101}) {
    for (double first : {1e-4, 0.01, 0.5 / (n - 1), 2.0 / (n - 1)}) {
      if (first * (n - 1) >= 0.999 * (n - 1) || first >= 0.9) continue;
      Distribution d;
      d.kind = Distribution::Kind::tanh;
      d.first = first * 7.0; // model units on a side 7 long
      const std::vector<double> f = distribution_fractions(d, n, 7.0);
      REQUIRE(f.size() == size_t(n));
      CHECK(f.front() == 0.0);
      CHECK(f.back() == 1.0);
      CHECK(f[1] == Approx(first).epsilon(1e-10));
      for (int k = 1; k < n; ++k) CHECK(f[k] > f[k - 1]);
    }
  }
}

TEST_CASE("distribution_fractions one-sided at the end meets the last spacing", "[grid]") {
  Distribution d = parse_distribution("tanh:last=0.002");
  const std::vector<double> f = distribution_fractions(d, 41, 2.0);
  CHECK((f[40] - f[39]) * 2.0 == Approx(0.002).epsilon(1e-10));
  for (int k = 1; k < 41; ++k) CHECK(f[k] > f[k - 1]);
}

TEST_CASE("distribution_fractions two-sided Vinokur meets both spacings", "[grid]") {
  struct Case {
    int n;
    double first, last;
  };
  for (Case c :
       {Case{51, 0.001, 0.01}, Case{51, 0.01, 0.001}, Case{21, 0.01, 0.01}, Case{101, 1e-5, 0.02},
        Case{11, 0.15, 0.05}, Case{11, 0.12, 0.12}, Case{31, 0.033, 0.034}}) {
    Distribution d;
    d.kind = Distribution::Kind::tanh;
    d.first = c.first * 3.0;
    d.last = c.last * 3.0;
    const std::vector<double> f = distribution_fractions(d, c.n, 3.0);
    INFO("n " << c.n << " first " << c.first << " last " << c.last);
    CHECK(f[1] == Approx(c.first).epsilon(1e-9));
    CHECK(1.0 - f[c.n - 2] == Approx(c.last).epsilon(1e-9));
    for (int k = 1; k < c.n; ++k) CHECK(f[k] > f[k - 1]);
  }
}

TEST_CASE("distribution_fractions two-sided down to 1e-8 of the side (no cancellation)", "[grid]") {
  // 1 + tanh(a)/tanh(b) written as a ratio of sinh and cosh: the spacings are met to about
  // 1e-16 absolute on f (what a double near 1 holds), where the old form was refused below 1e-6.
  struct Case {
    int n;
    double first, last;
  };
  for (Case c : {Case{81, 1e-5, 1e-5}, Case{81, 1e-7, 1e-7}, Case{81, 1e-8, 1e-6},
                 Case{41, 1e-6, 1e-8}, Case{201, 2e-8, 2e-8}}) {
    Distribution d;
    d.kind = Distribution::Kind::tanh;
    d.first = c.first, d.last = c.last;
    const std::vector<double> f = distribution_fractions(d, c.n, 1.0);
    INFO("n " << c.n << " first " << c.first << " last " << c.last);
    CHECK(f[1] == Approx(c.first).epsilon(1e-9));
    CHECK(1.0 - f[c.n - 2] == Approx(c.last).margin(4e-16));
    for (int k = 1; k < c.n; ++k) CHECK(f[k] > f[k - 1]);
  }
}

TEST_CASE("distribution_fractions refuses spacings that do not fit", "[grid]") {
  CHECK_THROWS_WITH(parse_distribution("tanh:first=0.1,first=0.2"),
                    Catch::Contains("first is given twice"));
  CHECK_THROWS_AS(distribution_fractions(parse_distribution("tanh:first=0.6,last=0.5"), 11, 1.0),
                  Error);
  CHECK_THROWS_AS(distribution_fractions(parse_distribution("tanh:first=2"), 11, 1.0), Error);
  CHECK_THROWS_AS(parse_distribution("tanh:first=-1"), Error);
  CHECK_THROWS_AS(parse_distribution("tanh:middle=1"), Error);
  CHECK_THROWS_AS(parse_distribution("cosine"), Error);
  CHECK(parse_distribution("param").kind == Distribution::Kind::parameter);
  CHECK(parse_distribution("arc").kind == Distribution::Kind::arc_length);
  CHECK(to_string(parse_distribution("tanh:first=0.25,last=0.5")) == "tanh:first=0.25,last=0.5");
}

TEST_CASE("boundary_distribution arc length is uniform on a rational circle", "[grid]") {
  // The quadratic rational circle is far from arc-length parametrized (speed varies by ~40%).
  const nurbs::BSplineSurface cyl = test::cylinder(2.0, 1.0);
  const SidePath path = SidePath::line(cyl, {0, 0}, {1, 0});
  CHECK(path.length() == Approx(4 * std::acos(-1.0)).epsilon(1e-12));
  const int n = 37;
  const std::vector<double> s = boundary_distribution(path, n, Distribution{});
  const double step = 2 * std::acos(-1.0) / (n - 1);
  double worst = 0;
  for (int k = 1; k < n - 1; ++k) {
    const double a = angle_of(path.point(s[k])), a0 = k == 1 ? 0 : angle_of(path.point(s[k - 1]));
    worst = std::max(worst, std::abs((a - a0) - step) / step);
  }
  CHECK(worst < 1e-6);
  // And it is not the parameter distribution.
  const std::vector<double> p = boundary_distribution(path, n, parse_distribution("param"));
  CHECK(std::abs(angle_of(path.point(p[3])) - 3 * step) > 1e-3);
}

TEST_CASE("boundary_distribution stretched spacing on a curved side, in model units", "[grid]") {
  const double radius = 2.0;
  const nurbs::BSplineSurface cyl = test::cylinder(radius, 1.0);
  const SidePath path = SidePath::line(cyl, {0, 0}, {0.5, 0}); // half circle, length 2 pi
  const std::vector<double> s =
      boundary_distribution(path, 41, parse_distribution("tanh:first=0.01,last=0.2"));
  CHECK(radius * angle_of(path.point(s[1])) == Approx(0.01).epsilon(1e-6));
  const double last = radius * (std::acos(-1.0) - angle_of(path.point(s[39])));
  CHECK(last == Approx(0.2).epsilon(1e-6));
}

TEST_CASE("boundary_distribution on a collapsed side is uniform in the parameter", "[grid]") {
  const nurbs::BSplineSurface c = test::cone(1.0, 2.0);
  const SidePath apex = SidePath::line(c, {0, 1}, {1, 1});
  CHECK(apex.length() < 1e-14);
  const std::vector<double> s = boundary_distribution(apex, 5, Distribution{});
  for (int k = 0; k < 5; ++k) CHECK(s[k] == Approx(k / 4.0));
}
