#include "surfgrid/core/error.h"
#include "surfgrid/fit/plane_parameters.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace sg;
using namespace sg::fit;

TEST_CASE("plane_parameters of a tilted, rotated rectangle fill the unit square", "[fit]") {
  // A 3 x 1 rectangle rotated by 30 degrees in a plane tilted about x; random points inside.
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(0, 1);
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6), tilt = 0.3;
  std::vector<Vec3> points;
  std::vector<std::pair<double, double>> local;
  for (int k = 0; k < 2000; ++k) {
    double a = 3 * uniform(random), b = uniform(random);
    if (k < 4) a = 3.0 * (k & 1), b = double(k >> 1); // the corners
    const double x = c * a - s * b, y = s * a + c * b;
    points.push_back({x + 100, y * std::cos(tilt) - 50, y * std::sin(tilt) + 7});
    local.emplace_back(a, b);
  }
  PlaneParameters pp = plane_parameters(points);
  CHECK(pp.frame.extent_u == Approx(3).epsilon(1e-9));
  CHECK(pp.frame.extent_v == Approx(1).epsilon(1e-9));
  CHECK(pp.frame.thickness < 1e-9);
  CHECK(pp.frame.normal.z > 0);
  // u, v are the rectangle's own coordinates (up to the side chosen as u).
  for (size_t k = 0; k < points.size(); ++k) {
    CHECK(pp.parameters.u[k] == Approx(local[k].first / 3).margin(1e-9));
    CHECK(pp.parameters.v[k] == Approx(local[k].second).margin(1e-9));
  }
}

TEST_CASE("plane_parameters rejects coincident and collinear points", "[fit]") {
  std::vector<Vec3> same(10, Vec3{1, 2, 3});
  CHECK_THROWS_AS(plane_parameters(same), Error);
  std::vector<Vec3> line;
  for (int k = 0; k < 10; ++k) line.push_back({double(k), 2.0 * k, -1.0 * k});
  try {
    plane_parameters(line, "line.xyz");
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::BadInput);
    CHECK(std::string(e.what()).find("collinear") != std::string::npos);
  }
  CHECK_THROWS_AS(plane_parameters({{0, 0, 0}, {1, 1, 1}}), Error);
}
