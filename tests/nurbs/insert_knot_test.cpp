// insert_knot / insert_knot_u / insert_knot_v (insert_knot.h): the shape is unchanged (points and
// derivatives at random parameters to 1e-12 relative), periodic shapes stay periodic, and bad
// insertions are refused.
#include "nurbs_test_shapes.h"
#include "surfgrid/core/error.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/insert_knot.h"

#include <catch2/catch.hpp>

using namespace sg;
using namespace sg::nurbs;
using sg::test::KnotKind;

namespace {

double surface_difference(const BSplineSurface& a, const BSplineSurface& b, std::mt19937& rng) {
  const double size = bounding_box_diagonal(a.poles);
  std::uniform_real_distribution<double> U(a.u_first(), a.u_last()), V(a.v_first(), a.v_last());
  double e = 0, d1 = 0, d2 = 0;
  std::vector<std::pair<SurfaceDerivatives, SurfaceDerivatives>> pairs;
  for (int k = 0; k < 500; ++k) {
    const double u = U(rng), v = V(rng);
    pairs.push_back({evaluate_surface(a, u, v), evaluate_surface(b, u, v)});
    d1 = std::max({d1, norm(pairs.back().first.s_u), norm(pairs.back().first.s_v)});
    d2 = std::max({d2, norm(pairs.back().first.s_uu), norm(pairs.back().first.s_uv),
                   norm(pairs.back().first.s_vv)});
  }
  for (const auto& [x, y] : pairs) {
    e = std::max(e, norm(x.s - y.s) / size);
    e = std::max({e, norm(x.s_u - y.s_u) / d1, norm(x.s_v - y.s_v) / d1});
    e = std::max(
        {e, norm(x.s_uu - y.s_uu) / d2, norm(x.s_uv - y.s_uv) / d2, norm(x.s_vv - y.s_vv) / d2});
  }
  return e;
}

} // namespace

TEST_CASE("insert_knot keeps curves unchanged", "[nurbs]") {
  std::mt19937 rng(41);
  for (auto kind : {KnotKind::Clamped, KnotKind::Unclamped, KnotKind::Periodic}) {
    for (int p : {1, 2, 3, 5}) {
      for (bool rational : {false, true}) {
        test::CurveSpec spec;
        spec.degree = p, spec.poles = p + 6, spec.kind = kind, spec.rational = rational;
        const BSplineCurve c = test::random_curve(rng, spec);
        const double size = bounding_box_diagonal(c.poles);
        std::uniform_real_distribution<double> T(c.first_parameter(), c.last_parameter());
        BSplineCurve d = c;
        const int times = std::max(1, p - 1);
        d = insert_knot(d, T(rng), times);
        d = insert_knot(d, T(rng));
        REQUIRE_NOTHROW(validate(d));
        CHECK(d.pole_count() == c.pole_count() + times + 1);
        CHECK(d.periodic == c.periodic);
        CHECK(d.first_parameter() == c.first_parameter());
        CHECK(d.last_parameter() == c.last_parameter());
        if (c.periodic) { // the unwrapped form keeps its repeated poles
          const int N = d.pole_count() - p;
          for (int i = 0; i < p; ++i) CHECK(norm(d.poles[i + N] - d.poles[i]) <= 1e-15 * size);
        }
        double e = 0, s1 = 0, s2 = 0;
        std::vector<double> ts;
        for (int k = 0; k < 500; ++k) ts.push_back(T(rng));
        if (c.periodic)
          for (int k = 0; k < 50; ++k) ts.push_back(T(rng) + 1.0);
        for (double t : ts) {
          const CurveDerivatives a = evaluate_curve(c, t);
          s1 = std::max(s1, norm(a.c_t)), s2 = std::max(s2, norm(a.c_tt));
        }
        for (double t : ts) {
          const CurveDerivatives a = evaluate_curve(c, t), b = evaluate_curve(d, t);
          e = std::max({e, norm(a.c - b.c) / size, norm(a.c_t - b.c_t) / s1});
          if (p >= 2 + times) e = std::max(e, norm(a.c_tt - b.c_tt) / s2);
        }
        INFO("degree " << p << " rational " << rational << " kind " << int(kind) << " error " << e);
        CHECK(e <= 1e-12);
      }
    }
  }
}

TEST_CASE("insert_knot_u and insert_knot_v keep surfaces unchanged", "[nurbs]") {
  std::mt19937 rng(43);
  std::vector<test::ShapeSpec> specs(4);
  specs[1].rational = true, specs[1].degree_u = 2, specs[1].kind_v = KnotKind::Unclamped;
  specs[2].kind_u = KnotKind::Periodic, specs[2].poles_u = 9, specs[2].rational = true;
  specs[3].degree_u = 7, specs[3].degree_v = 2, specs[3].poles_u = 10, specs[3].poles_v = 5;
  for (const test::ShapeSpec& spec : specs) {
    const BSplineSurface s = test::random_surface(rng, spec);
    std::uniform_real_distribution<double> U(s.u_first(), s.u_last()), V(s.v_first(), s.v_last());
    const BSplineSurface a = insert_knot_v(insert_knot_u(s, U(rng), 2), V(rng));
    REQUIRE_NOTHROW(validate(a));
    CHECK(a.poles_u == s.poles_u + 2);
    CHECK(a.poles_v == s.poles_v + 1);
    CHECK(a.periodic_u == s.periodic_u);
    // Derivatives up to 2 are continuous across the new knots when degree - 2 >= multiplicity.
    CHECK(surface_difference(s, a, rng) <= 1e-12);
  }
}

TEST_CASE("insert_knot refuses knots outside the domain and excess multiplicity", "[nurbs]") {
  BSplineCurve c;
  c.degree = 2;
  c.knots = {0, 0, 0, 0.5, 1, 1, 1};
  c.poles = {{0, 0, 0}, {1, 1, 0}, {2, 0, 0}, {3, 1, 0}};
  using Catch::Matchers::Contains;
  auto reason = [&](double t, int times) {
    try {
      insert_knot(c, t, times);
    } catch (const Error& e) {
      CHECK(e.kind() == ErrorKind::BadInput);
      return e.reason();
    }
    return std::string();
  };
  CHECK_THAT(reason(1.0, 1), Contains("outside the open domain"));
  CHECK_THAT(reason(-0.1, 1), Contains("outside the open domain"));
  CHECK_THAT(reason(0.5, 2), Contains("above the degree 2"));
  CHECK_THAT(reason(0.25, 3), Contains("above the degree 2"));
  CHECK_THAT(reason(0.25, 0), Contains("< 1"));
  CHECK(reason(0.5, 1).empty());
  CHECK(reason(0.25, 2).empty());
}
