// validate() (bspline.h): each rejection reason, and the shapes it must accept; find_span and
// wrap_parameter at the edges of the domain (basis.h).
#include "nurbs_test_shapes.h"
#include "surfgrid/core/error.h"
#include "surfgrid/nurbs/basis.h"
#include "surfgrid/nurbs/bspline.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace sg;
using namespace sg::nurbs;

namespace {

BSplineCurve good_curve() {
  BSplineCurve c;
  c.degree = 2;
  c.knots = {0, 0, 0, 0.5, 1, 1, 1};
  c.poles = {{0, 0, 0}, {1, 1, 0}, {2, 0, 0}, {3, 1, 0}};
  return c;
}

BSplineSurface good_surface() {
  BSplineSurface s;
  s.degree_u = 2, s.degree_v = 1, s.poles_u = 3, s.poles_v = 2;
  s.knots_u = {0, 0, 0, 1, 1, 1};
  s.knots_v = {0, 0, 1, 1};
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) s.poles.push_back({double(i), double(j), 0});
  return s;
}

// The reason of the BadInput error validate() throws, or "" when it accepts.
template <class Shape> std::string rejection(const Shape& shape) {
  try {
    validate(shape, "patch 7");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::BadInput);
    CHECK(e.place() == "patch 7");
    CHECK(std::string(e.what()).find("patch 7") != std::string::npos);
    return e.reason();
  }
  return "";
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

} // namespace

TEST_CASE("validate accepts clamped, unclamped, periodic and rational shapes", "[nurbs]") {
  CHECK(rejection(good_curve()).empty());
  BSplineCurve c = good_curve();
  c.knots = {-2, -1, 0, 0.5, 1, 2, 3}; // unclamped
  CHECK(rejection(c).empty());
  c.weights = {1, 0.5, 2, 1};
  CHECK(rejection(c).empty());
  c = good_curve();
  c.knots = {0, 0, 0, 0.5, 0.5, 1, 1, 1}; // interior multiplicity = degree (C0)
  c.poles.push_back({4, 0, 0});
  CHECK(rejection(c).empty());
  CHECK(rejection(good_surface()).empty());
}

TEST_CASE("validate rejects each problem with its reason", "[nurbs]") {
  auto curve_reason = [](auto edit) {
    BSplineCurve c = good_curve();
    edit(c);
    return rejection(c);
  };
  using Catch::Matchers::Contains;
  CHECK_THAT(curve_reason([](BSplineCurve& c) { c.degree = 0; }), Contains("degree 0"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) { c.degree = kMaxDegree + 1; }),
             Contains("outside 1.."));
  CHECK_THAT(curve_reason([](BSplineCurve& c) {
               c.degree = 4;
               c.knots = {0, 0, 0, 0, 0, 1, 1, 1, 1};
             }),
             Contains("fewer than degree + 1"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) { c.knots.pop_back(); }),
             Contains("6 knots, expected poles + degree + 1 = 7"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) { c.knots[3] = kNaN; }),
             Contains("knot 3 is not finite"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) { c.knots[4] = kInf; }),
             Contains("knot 4 is not finite"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) { c.knots = {0, 0, 0, 1.5, 1, 1, 1}; }),
             Contains("knots decrease at index 4"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) {
               c.knots = {0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1};
               c.poles.resize(6, {5, 5, 5});
             }),
             Contains("multiplicity 3, above the degree 2"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) { c.knots = {0, 0, 0, 0, 1, 1, 1}; }),
             Contains("multiplicity 4"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) {
               c.knots = {0, 0, 1, 1, 2, 2};
               c.poles.pop_back();
             }),
             Contains("empty parameter domain"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) {
               c.weights = {1, 1, 1};
             }),
             Contains("3 weights for 4 poles"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) {
               c.weights = {1, 0, 1, 1};
             }),
             Contains("weight 1 is not finite and positive"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) {
               c.weights = {1, 1, -2, 1};
             }),
             Contains("weight 2 is not finite and positive"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) {
               c.weights = {1, 1, 1, kNaN};
             }),
             Contains("weight 3 is not finite and positive"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) { c.poles[2].y = kInf; }),
             Contains("pole 2 is not finite"));
  CHECK_THAT(curve_reason([](BSplineCurve& c) { c.poles[0].z = kNaN; }),
             Contains("pole 0 is not finite"));

  auto surface_reason = [](auto edit) {
    BSplineSurface s = good_surface();
    edit(s);
    return rejection(s);
  };
  CHECK_THAT(surface_reason([](BSplineSurface& s) { s.poles.pop_back(); }),
             Contains("5 poles, expected poles_u * poles_v = 6"));
  CHECK_THAT(surface_reason([](BSplineSurface& s) { s.knots_v.push_back(1); }),
             Contains("5 knots in v, expected poles + degree + 1 = 4"));
  CHECK_THAT(surface_reason([](BSplineSurface& s) { s.knots_u[4] = 0.5; }),
             Contains("knots in u decrease at index 4"));
  CHECK_THAT(surface_reason([](BSplineSurface& s) { s.degree_v = 0; }), Contains("degree in v 0"));
  CHECK_THAT(surface_reason([](BSplineSurface& s) { s.weights = {1, 1, 1, 1, 1, 0}; }),
             Contains("weight 5"));
  CHECK_THAT(surface_reason([](BSplineSurface& s) { s.poles[4].x = kNaN; }),
             Contains("pole 4 is not finite"));
}

TEST_CASE("find_span at the ends and at repeated knots", "[nurbs]") {
  const std::vector<double> k = {0, 0, 0, 1, 1, 2, 3, 3, 3}; // degree 2, 6 poles
  CHECK(find_span(2, k, 6, 0.0) == 2);
  CHECK(find_span(2, k, 6, -1.0) == 2);
  CHECK(find_span(2, k, 6, 0.5) == 2);
  CHECK(find_span(2, k, 6, 1.0) == 4); // knots[4] <= 1 < knots[5]
  CHECK(find_span(2, k, 6, 2.5) == 5);
  CHECK(find_span(2, k, 6, 3.0) == 5); // last parameter: last non-empty span
  CHECK(find_span(2, k, 6, 7.0) == 5);
  // Partition of unity in every span, at the span ends too.
  double ders[3 * 3];
  for (double t : {0.0, 0.25, 1.0, 1.5, 2.0, 2.999, 3.0}) {
    const int s = find_span(2, k, 6, t);
    basis_derivatives(2, k, s, t, 2, ders);
    CHECK(ders[0] + ders[1] + ders[2] == Approx(1.0).epsilon(1e-15));
    CHECK(ders[3] + ders[4] + ders[5] == Approx(0.0).margin(1e-13));
    CHECK(ders[6] + ders[7] + ders[8] == Approx(0.0).margin(1e-12));
  }
}

TEST_CASE("wrap_parameter wraps periodic and clamps open directions", "[nurbs]") {
  CHECK(wrap_parameter(2.5, 0, 2, true) == Approx(0.5));
  CHECK(wrap_parameter(-0.5, 0, 2, true) == Approx(1.5));
  CHECK(wrap_parameter(2.0, 0, 2, true) == 0.0);
  CHECK(wrap_parameter(-4.0, 0, 2, true) == 0.0);
  CHECK(wrap_parameter(2.5, 0, 2, false) == 2.0);
  CHECK(wrap_parameter(-0.5, 0, 2, false) == 0.0);
  for (double t = -10; t < 10; t += 0.37) {
    const double w = wrap_parameter(t, 1, 3, true);
    CHECK(w >= 1);
    CHECK(w < 3);
  }
}

TEST_CASE("basis_derivatives: the order <= 2 path agrees with P&T A2.3", "[nurbs]") {
  // Orders 0..2 take a dedicated recurrence; order 3 runs the general A2.3. Their common rows
  // must agree, on clamped knots with multiplicities up to the degree and on unclamped knots.
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0;
  for (int p = 1; p <= 9; ++p)
    for (auto kind : {test::KnotKind::Clamped, test::KnotKind::Unclamped}) {
      const int n = p + 9;
      const std::vector<double> k = test::random_knots(rng, p, n, kind, 1.0, p);
      double a[4 * (kMaxDegree + 1)], b[3 * (kMaxDegree + 1)];
      for (int trial = 0; trial < 200; ++trial) {
        const double t = trial == 0 ? k[p] : trial == 1 ? k[n] : k[p] + (k[n] - k[p]) * unit(rng);
        const int span = find_span(p, k, n, t);
        basis_derivatives(p, k, span, t, 3, a);
        for (int order = 0; order <= 2; ++order) {
          basis_derivatives(p, k, span, t, order, b);
          for (int row = 0; row <= order; ++row) {
            double scale = 0;
            for (int r = 0; r <= p; ++r) scale = std::max(scale, std::abs(a[row * (p + 1) + r]));
            for (int r = 0; r <= p; ++r)
              worst = std::max(worst, std::abs(a[row * (p + 1) + r] - b[row * (p + 1) + r]) /
                                          std::max(scale, 1e-300));
          }
        }
      }
    }
  CHECK(worst <= 1e-13);
}
