// surface_metric: analytic Beltramians against closed forms and against finite differences of
// the definitions (3.14)-(3.15).
#include "smooth_test_support.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/smooth/grid_metric.h"
#include "surfgrid/smooth/surface_metric.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sg;
using namespace sg::smooth;

TEST_CASE("surface_metric: a cylinder gives beltrami_u = -H^2 theta''/theta', beltrami_v = 0",
          "[smooth]") {
  const double height = 2.0; // z = height v: J̄ = height theta', ḡ22 = height^2
  const nurbs::BSplineSurface s = test::distorted_cylinder(height, 3.0);
  auto theta = [&](double u) {
    const Vec3 p = nurbs::surface_point(s, u, 0.5);
    return std::atan2(p.y, p.x);
  };
  for (double u : {0.1, 0.3, 0.5, 0.8}) {
    const double h = 1e-4;
    const double t1 = (theta(u + h) - theta(u - h)) / (2 * h);
    const double t2 = (theta(u + h) - 2 * theta(u) + theta(u - h)) / (h * h);
    const SurfaceMetric m = surface_metric(nurbs::evaluate_surface(s, u, 0.5));
    CHECK(m.surface_jacobian == Approx(height * t1).epsilon(1e-7));
    CHECK(m.beltrami_u == Approx(-height * height * t2 / t1).epsilon(1e-5));
    CHECK(std::fabs(m.beltrami_v) < 1e-12);
  }
}

TEST_CASE("surface_metric: Beltramians match finite differences of (3.14)-(3.15)", "[smooth]") {
  const nurbs::BSplineSurface surfaces[] = {test::distorted_plane(),
                                            test::sphere_zone(0.2, 1.1, 1.4, 2.0)};
  for (const nurbs::BSplineSurface& s : surfaces) {
    auto ratios = [&](double u, double v) {
      const SurfaceMetric m = surface_metric(nurbs::evaluate_surface(s, u, v));
      struct R {
        double a, b, c, jac;
      };
      return R{m.surface_g22 / m.surface_jacobian, m.surface_g12 / m.surface_jacobian,
               m.surface_g11 / m.surface_jacobian, m.surface_jacobian};
    };
    for (double u : {0.2, 0.45, 0.7})
      for (double v : {0.25, 0.6, 0.85}) {
        const double h = 1e-5;
        const auto up = ratios(u + h, v), um = ratios(u - h, v);
        const auto vp = ratios(u, v + h), vm = ratios(u, v - h);
        const SurfaceMetric m = surface_metric(nurbs::evaluate_surface(s, u, v));
        const double bu = m.surface_jacobian * ((up.a - um.a) - (vp.b - vm.b)) / (2 * h);
        const double bv = m.surface_jacobian * ((vp.c - vm.c) - (up.b - um.b)) / (2 * h);
        const double scale = std::fabs(bu) + std::fabs(bv) + m.surface_g11 + m.surface_g22;
        CHECK(std::fabs(m.beltrami_u - bu) < 1e-6 * scale);
        CHECK(std::fabs(m.beltrami_v - bv) < 1e-6 * scale);
      }
  }
}

TEST_CASE("grid_metric: (3.18) equals the dot products of s_xi and s_eta", "[smooth]") {
  const nurbs::BSplineSurface s = test::sphere_zone(0.2, 1.1, 1.4, 2.0);
  const nurbs::SurfaceDerivatives d = nurbs::evaluate_surface(s, 0.3, 0.6);
  const SurfaceMetric m = surface_metric(d);
  const double u_xi = 0.02, u_eta = -0.005, v_xi = 0.004, v_eta = 0.03;
  const GridMetric g = grid_metric(m, u_xi, u_eta, v_xi, v_eta);
  const Vec3 s_xi = u_xi * d.s_u + v_xi * d.s_v, s_eta = u_eta * d.s_u + v_eta * d.s_v;
  CHECK(g.grid_g11 == Approx(dot(s_xi, s_xi)).epsilon(1e-13));
  CHECK(g.grid_g12 == Approx(dot(s_xi, s_eta)).epsilon(1e-13));
  CHECK(g.grid_g22 == Approx(dot(s_eta, s_eta)).epsilon(1e-13));
  CHECK(g.param_jacobian == Approx(u_xi * v_eta - u_eta * v_xi).epsilon(1e-15));
  // Lagrange's identity: g11 g22 - g12^2 = (J̄ J)^2.
  CHECK(g.grid_g11 * g.grid_g22 - g.grid_g12 * g.grid_g12 ==
        Approx(std::pow(m.surface_jacobian * g.param_jacobian, 2)).epsilon(1e-10));
}

TEST_CASE("knot lines: a C0 knot (speed jump) is not a C1 knot line; a rational circle's is",
          "[smooth]") {
  // A plane, cubic in u with a triple knot at u = 1 where |S_u| halves (the fuselage_bare.stp
  // faces 1-4 case), linear in v: the knot-line correction (for jumps of the second
  // derivatives) must not apply there.
  nurbs::BSplineSurface s;
  s.degree_u = 3, s.degree_v = 1;
  s.knots_u = {0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2};
  s.knots_v = {0, 0, 1, 1};
  s.poles_u = 7, s.poles_v = 2;
  const double x[7] = {0, 1, 2, 3, 3.5, 4, 4.5}; // speed 3 before u = 1, 1.5 after
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 7; ++i) s.poles.push_back({x[i], double(j), 0.0});
  CHECK_FALSE(first_derivatives_continuous(s, 1.0, true, 0.0, 1.0));
  CHECK(c1_knot_lines(s, 0, 2, 0, 1, false, false).u.empty());
  CHECK(knot_lines_of_continuity(s, 0, 2, 0, 1, true).u == std::vector<double>{1.0});
  // The same knot with equal speeds either side (x = 0..6 evenly): C1, a knot line.
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 7; ++i) s.pole(i, j).x = double(i);
  CHECK(first_derivatives_continuous(s, 1.0, true, 0.0, 1.0));
  CHECK(c1_knot_lines(s, 0, 2, 0, 1, false, false).u == std::vector<double>{1.0});
  // A full rational circle (double knots every quarter turn, multiplicity = degree): C1 there.
  const nurbs::BSplineSurface c = test::full_cylinder(1.0);
  const KnotLines k =
      c1_knot_lines(c, c.u_first(), c.u_last(), c.v_first(), c.v_last(), false, false);
  CHECK(k.u.size() + k.v.size() == 3); // the three inner quarter knots
}
