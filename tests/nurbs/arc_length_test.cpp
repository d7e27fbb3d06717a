// arc_length / parameter_at_length / CurveArcLength (arc_length.h) on shapes with exact lengths:
// a full circle as a rational quadratic (9 poles), a unit-speed-free straight line (cubic with
// unevenly spaced collinear poles).
#include "surfgrid/nurbs/arc_length.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/insert_knot.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace sg;
using namespace sg::nurbs;

namespace {

const double kPi = 3.14159265358979323846;

BSplineCurve circle(double r, Vec3 centre) {
  BSplineCurve c;
  c.degree = 2;
  c.knots = {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1};
  const double h = std::sqrt(0.5);
  const double xy[9][2] = {{1, 0},   {1, 1},  {0, 1},  {-1, 1}, {-1, 0},
                           {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
  for (int i = 0; i < 9; ++i) {
    c.poles.push_back(centre + r * Vec3{xy[i][0], xy[i][1], 0});
    c.weights.push_back(i % 2 ? h : 1.0);
  }
  return c;
}

// The angle of C(t) on the circle, unwrapped to [0, 2 pi].
double angle(const BSplineCurve& c, Vec3 centre, double t) {
  const Vec3 p = curve_point(c, t) - centre;
  double a = std::atan2(p.y, p.x);
  if (a < 0 || (a == 0 && t > 0.5)) a += 2 * kPi;
  return a;
}

} // namespace

TEST_CASE("arc_length of a circle", "[nurbs]") {
  for (double r : {1.0, 1e-3, 250.0}) {
    const Vec3 centre{3, -2, 7};
    const BSplineCurve c = circle(r, centre);
    validate(c);
    CHECK(std::abs(arc_length(c, 0, 1) - 2 * kPi * r) <= 1e-12 * 2 * kPi * r);
    const CurveArcLength table(c);
    CHECK(std::abs(table.total() - 2 * kPi * r) <= 1e-12 * 2 * kPi * r);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> T(0, 1);
    for (int k = 0; k < 50; ++k) {
      const double t0 = T(rng), t1 = T(rng);
      const double exact = r * (angle(c, centre, t1) - angle(c, centre, t0));
      CHECK(std::abs(arc_length(c, t0, t1) - exact) <= 1e-12 * 2 * kPi * r);
      CHECK(std::abs(table.length(t0, t1) - exact) <= 1e-12 * 2 * kPi * r);
    }
    // Inverse: the parameter at a given length lands at the exact angle.
    for (int k = 1; k < 40; ++k) {
      const double s = 2 * kPi * r * k / 40.0;
      const ParameterAtLength at = table.parameter_at(0, s);
      CHECK(at.converged);
      CHECK(std::abs(r * angle(c, centre, at.t) - s) <= 1e-12 * 2 * kPi * r);
      const ParameterAtLength free_fn = parameter_at_length(c, 0, s);
      CHECK(std::abs(free_fn.t - at.t) <= 1e-12);
    }
    // Backwards from t = 1, and past the end (clamped, not converged).
    const ParameterAtLength back = table.parameter_at(1, -0.5 * kPi * r);
    CHECK(back.converged);
    CHECK(std::abs(r * angle(c, centre, back.t) - 1.5 * kPi * r) <= 1e-12 * r);
    const ParameterAtLength past = table.parameter_at(0.5, 4 * kPi * r);
    CHECK_FALSE(past.converged);
    CHECK(past.t == 1.0);
  }
}

TEST_CASE("arc_length of a straight line with uneven speed", "[nurbs]") {
  // Collinear poles at uneven spacing along a direction: a line traced at varying speed, over
  // uneven knots (with a double knot: speed is only C0 there).
  BSplineCurve c;
  c.degree = 3;
  c.knots = {0, 0, 0, 0, 0.1, 0.45, 0.45, 0.8, 1, 1, 1, 1};
  const Vec3 dir = Vec3{1, 2, -2} / 3.0, origin{1, 1, 1};
  const double at[8] = {0, 0.05, 0.3, 1.2, 1.3, 2.9, 3.0, 5.0};
  for (double a : at) c.poles.push_back(origin + a * dir);
  validate(c);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> T(0, 1);
  const CurveArcLength table(c);
  CHECK(std::abs(table.total() - 5.0) <= 1e-12 * 5);
  for (int k = 0; k < 100; ++k) {
    const double t0 = T(rng), t1 = T(rng);
    const double exact = norm(curve_point(c, t1) - curve_point(c, t0)) * (t1 >= t0 ? 1 : -1);
    CHECK(std::abs(arc_length(c, t0, t1) - exact) <= 1e-12 * 5);
    const double s = 5.0 * T(rng) - norm(curve_point(c, t0) - origin);
    const ParameterAtLength p = table.parameter_at(t0, s);
    if (std::abs(s) < 1e-9) continue;
    CHECK(p.converged);
    CHECK(std::abs(dot(curve_point(c, p.t) - curve_point(c, t0), dir) - s) <= 1e-12 * 5);
  }
  // Knot insertion does not change the length.
  const BSplineCurve d = insert_knot(c, 0.3);
  CHECK(std::abs(arc_length(d, 0.05, 0.9) - arc_length(c, 0.05, 0.9)) <= 1e-13 * 5);
}
