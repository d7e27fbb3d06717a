// insert_knot_u / insert_knot_v / insert_knot against OpenCASCADE's InsertUKnot, InsertVKnot and
// Geom_BSplineCurve::InsertKnot: for a given knot vector the B-spline representation is unique,
// so knots, poles and weights must agree (to rounding), periodic shapes included.
#include "nurbs_test_shapes.h"
#include "occt_convert.h"
#include "surfgrid/nurbs/insert_knot.h"

#include <catch2/catch.hpp>

using namespace sg;
using namespace sg::nurbs;
using sg::test::KnotKind;

namespace {

void check_same(const BSplineSurface& a, const BSplineSurface& b) {
  REQUIRE(a.poles_u == b.poles_u);
  REQUIRE(a.poles_v == b.poles_v);
  REQUIRE(a.knots_u.size() == b.knots_u.size());
  REQUIRE(a.knots_v.size() == b.knots_v.size());
  REQUIRE(a.rational() == b.rational());
  for (size_t k = 0; k < a.knots_u.size(); ++k)
    CHECK(a.knots_u[k] == Approx(b.knots_u[k]).margin(1e-14));
  for (size_t k = 0; k < a.knots_v.size(); ++k)
    CHECK(a.knots_v[k] == Approx(b.knots_v[k]).margin(1e-14));
  const double size = bounding_box_diagonal(a.poles);
  double e = 0, ew = 0;
  for (size_t k = 0; k < a.poles.size(); ++k) {
    e = std::max(e, norm(a.poles[k] - b.poles[k]) / size);
    if (a.rational()) ew = std::max(ew, std::abs(a.weights[k] - b.weights[k]) / b.weights[k]);
  }
  INFO("pole error " << e << " weight error " << ew);
  CHECK(e <= 1e-12);
  CHECK(ew <= 1e-12);
}

} // namespace

TEST_CASE("insert_knot_u/v match Geom_BSplineSurface::InsertUKnot/InsertVKnot", "[nurbs][occt]") {
  std::mt19937 rng(51);
  std::vector<test::ShapeSpec> specs(3);
  specs[1].rational = true, specs[1].degree_u = 2, specs[1].degree_v = 4, specs[1].max_mult = 2;
  specs[2].kind_u = specs[2].kind_v = KnotKind::Unclamped, specs[2].rational = true;
  for (const test::ShapeSpec& spec : specs) {
    const BSplineSurface s = test::random_surface(rng, spec);
    std::uniform_real_distribution<double> U(s.u_first(), s.u_last()), V(s.v_first(), s.v_last());
    const double u = U(rng), v = V(rng);
    Handle(Geom_BSplineSurface) g = test::to_occt(s);
    g->InsertUKnot(u, 2, 0.0);
    g->InsertVKnot(v, 1, 0.0);
    check_same(insert_knot_v(insert_knot_u(s, u, 2), v), test::from_occt(g));
  }
}

TEST_CASE("insert_knot_u matches OCCT on a periodic surface", "[nurbs][occt]") {
  std::mt19937 rng(53);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int p = 3, q = 2, nu = 7;
  TColStd_Array1OfReal ku(1, 8), kv(1, 3);
  TColStd_Array1OfInteger mu(1, 8), mv(1, 3);
  for (int i = 1; i <= 8; ++i)
    ku(i) = (i - 1) * 0.5 + (i > 1 && i < 8 ? 0.2 * unit(rng) : 0), mu(i) = 1;
  kv(1) = 0, kv(2) = 0.4, kv(3) = 1, mv(1) = 3, mv(2) = 1, mv(3) = 3;
  TColgp_Array2OfPnt poles(1, nu, 1, 4);
  TColStd_Array2OfReal w(1, nu, 1, 4);
  for (int i = 1; i <= nu; ++i)
    for (int j = 1; j <= 4; ++j) {
      const double a = 2 * 3.14159265358979323846 * (i - 1) / nu, r = 1 + 0.2 * unit(rng);
      poles(i, j) = gp_Pnt(r * std::cos(a), r * std::sin(a), 0.4 * j);
      w(i, j) = 0.5 + unit(rng);
    }
  for (double u : {0.3, 1.77, 3.4, 0.0 + 1e-3}) {
    Handle(Geom_BSplineSurface) g = new Geom_BSplineSurface(poles, w, ku, kv, mu, mv, p, q, true);
    const BSplineSurface s = test::from_occt(g);
    g->InsertUKnot(u, 1, 0.0);
    REQUIRE(g->IsUPeriodic());
    const BSplineSurface ours = insert_knot_u(s, u);
    CHECK(ours.periodic_u);
    check_same(ours, test::from_occt(g));
  }
}

TEST_CASE("insert_knot matches Geom_BSplineCurve::InsertKnot", "[nurbs][occt]") {
  std::mt19937 rng(57);
  for (auto kind : {KnotKind::Clamped, KnotKind::Unclamped}) {
    test::CurveSpec spec;
    spec.kind = kind, spec.rational = true, spec.degree = 4, spec.poles = 9;
    const BSplineCurve c = test::random_curve(rng, spec);
    const double t = 0.37 * c.first_parameter() + 0.63 * c.last_parameter();
    Handle(Geom_BSplineCurve) g = test::to_occt(c);
    g->InsertKnot(t, 3);
    const BSplineCurve a = insert_knot(c, t, 3), b = test::from_occt(g);
    REQUIRE(a.pole_count() == b.pole_count());
    const double size = bounding_box_diagonal(a.poles);
    for (int i = 0; i < a.pole_count(); ++i) {
      CHECK(norm(a.poles[i] - b.poles[i]) <= 1e-12 * size);
      CHECK(a.weights[i] == Approx(b.weights[i]).epsilon(1e-12));
    }
    for (size_t k = 0; k < a.knots.size(); ++k) CHECK(a.knots[k] == b.knots[k]);
  }
}
