// evaluate_surface / evaluate_curve against OpenCASCADE's Geom_BSplineSurface::D2 and
// Geom_BSplineCurve::D2 (evaluate.h): >= 1000 random parameters per shape, agreement to 1e-12
// relative to the shape's size (points: bounding-box diagonal of the poles; each derivative: its
// largest magnitude over the sample, i.e. the size of that derivative field).
#include "nurbs_test_shapes.h"
#include "occt_convert.h"
#include "surfgrid/nurbs/evaluate.h"

#include <catch2/catch.hpp>

#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <algorithm>
#include <utility>

using namespace sg;
using namespace sg::nurbs;
using sg::test::KnotKind;

namespace {

constexpr double kTol = 1e-12;

Vec3 vec(const gp_Pnt& p) {
  return {p.X(), p.Y(), p.Z()};
}
Vec3 vec(const gp_Vec& p) {
  return {p.X(), p.Y(), p.Z()};
}

// Knots where the second derivative is continuous (multiplicity <= degree - 2): evaluating
// exactly there must agree whichever side a kernel picks.
std::vector<double> smooth_knots(const std::vector<double>& knots, int p, double lo, double hi) {
  std::vector<double> out;
  for (size_t k = 0; k < knots.size();) {
    size_t m = 1;
    while (k + m < knots.size() && knots[k + m] == knots[k]) ++m;
    if (knots[k] > lo && knots[k] < hi && int(m) <= p - 2) out.push_back(knots[k]);
    k += m;
  }
  return out;
}

std::vector<double> parameters_1d(std::mt19937& rng, const std::vector<double>& knots, int p,
                                  double lo, double hi, bool periodic, int random_count) {
  std::uniform_real_distribution<double> T(lo, hi);
  std::vector<double> t;
  for (int k = 0; k < random_count; ++k) t.push_back(T(rng));
  t.push_back(lo), t.push_back(hi);
  for (double k : smooth_knots(knots, p, lo, hi)) t.push_back(k);
  if (periodic) { // outside the period: both kernels wrap
    for (int k = 0; k < 20; ++k) t.push_back(T(rng) + (k % 2 ? 1 : -2) * (hi - lo));
  }
  return t;
}

struct Errors {
  double point = 0, d1 = 0, d2 = 0; // largest relative error
};

Errors compare_surface(const BSplineSurface& s, const Handle(Geom_BSplineSurface) & g,
                       std::mt19937& rng) {
  REQUIRE_NOTHROW(validate(s));
  double u0, u1, v0, v1;
  g->Bounds(u0, u1, v0, v1);
  REQUIRE(u0 == s.u_first());
  REQUIRE(u1 == s.u_last());
  REQUIRE(v0 == s.v_first());
  REQUIRE(v1 == s.v_last());
  std::vector<std::pair<double, double>> uv;
  std::uniform_real_distribution<double> U(u0, u1), V(v0, v1);
  for (int k = 0; k < 1000; ++k) uv.push_back({U(rng), V(rng)});
  for (double u : parameters_1d(rng, s.knots_u, s.degree_u, u0, u1, s.periodic_u, 0))
    for (double v : parameters_1d(rng, s.knots_v, s.degree_v, v0, v1, s.periodic_v, 3))
      uv.push_back({u, v});
  if (s.periodic_u || s.periodic_v)
    for (int k = 0; k < 50; ++k)
      uv.push_back({U(rng) + (s.periodic_u ? 3 * (u1 - u0) : 0),
                    V(rng) - (s.periodic_v ? 2 * (v1 - v0) : 0)});

  struct Ref {
    Vec3 d[6];
  };
  std::vector<Ref> ref(uv.size());
  double scale[6] = {bounding_box_diagonal(s.poles), 0, 0, 0, 0, 0};
  for (size_t k = 0; k < uv.size(); ++k) {
    gp_Pnt P;
    gp_Vec Du, Dv, Duu, Dvv, Duv;
    g->D2(uv[k].first, uv[k].second, P, Du, Dv, Duu, Dvv, Duv);
    ref[k] = {{vec(P), vec(Du), vec(Dv), vec(Duu), vec(Duv), vec(Dvv)}};
    for (int q = 1; q < 6; ++q) scale[q] = std::max(scale[q], norm(ref[k].d[q]));
  }
  Errors e;
  for (size_t k = 0; k < uv.size(); ++k) {
    const SurfaceDerivatives d = evaluate_surface(s, uv[k].first, uv[k].second);
    const Vec3 ours[6] = {d.s, d.s_u, d.s_v, d.s_uu, d.s_uv, d.s_vv};
    e.point = std::max(e.point, norm(ours[0] - ref[k].d[0]) / scale[0]);
    for (int q = 1; q <= 2; ++q) e.d1 = std::max(e.d1, norm(ours[q] - ref[k].d[q]) / scale[q]);
    for (int q = 3; q <= 5; ++q) e.d2 = std::max(e.d2, norm(ours[q] - ref[k].d[q]) / scale[q]);
  }
  INFO("points " << uv.size() << " errors: point " << e.point << " d1 " << e.d1 << " d2 " << e.d2);
  CHECK(uv.size() >= 1000);
  CHECK(e.point <= kTol);
  CHECK(e.d1 <= kTol);
  CHECK(e.d2 <= kTol);
  return e;
}

Errors compare_curve(const BSplineCurve& c, const Handle(Geom_BSplineCurve) & g,
                     std::mt19937& rng) {
  REQUIRE_NOTHROW(validate(c));
  const double t0 = g->FirstParameter(), t1 = g->LastParameter();
  REQUIRE(t0 == c.first_parameter());
  REQUIRE(t1 == c.last_parameter());
  const std::vector<double> ts = parameters_1d(rng, c.knots, c.degree, t0, t1, c.periodic, 1000);
  std::vector<Vec3> ref(3 * ts.size());
  double scale[3] = {bounding_box_diagonal(c.poles), 0, 0};
  for (size_t k = 0; k < ts.size(); ++k) {
    gp_Pnt P;
    gp_Vec D1, D2;
    g->D2(ts[k], P, D1, D2);
    ref[3 * k] = vec(P), ref[3 * k + 1] = vec(D1), ref[3 * k + 2] = vec(D2);
    scale[1] = std::max(scale[1], norm(vec(D1)));
    scale[2] = std::max(scale[2], norm(vec(D2)));
  }
  Errors e;
  for (size_t k = 0; k < ts.size(); ++k) {
    const CurveDerivatives d = evaluate_curve(c, ts[k]);
    e.point = std::max(e.point, norm(d.c - ref[3 * k]) / scale[0]);
    e.d1 = std::max(e.d1, norm(d.c_t - ref[3 * k + 1]) / scale[1]);
    e.d2 = std::max(e.d2, norm(d.c_tt - ref[3 * k + 2]) / scale[2]);
  }
  INFO("params " << ts.size() << " errors: point " << e.point << " d1 " << e.d1 << " d2 " << e.d2);
  CHECK(ts.size() >= 1000);
  CHECK(e.point <= kTol);
  CHECK(e.d1 <= kTol);
  CHECK(e.d2 <= kTol);
  return e;
}

// An OCCT periodic B-spline direction: distinct knots on [0, period] and multiplicities in
// 1..max_mult with the first equal to the last (OCCT's rule for periodic knots).
void periodic_knots(std::mt19937& rng, int spans, int max_mult, TColStd_Array1OfReal& k,
                    TColStd_Array1OfInteger& m, double period) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  k.Resize(1, spans + 1, false);
  m.Resize(1, spans + 1, false);
  k(1) = 0;
  for (int i = 2; i <= spans + 1; ++i) k(i) = k(i - 1) + 0.5 + unit(rng);
  const double last = k(spans + 1);
  for (int i = 1; i <= spans + 1; ++i) {
    k(i) *= period / last;
    m(i) = 1 + int(unit(rng) * max_mult);
  }
  m(spans + 1) = m(1);
}

} // namespace

TEST_CASE("evaluate_surface matches Geom_BSplineSurface::D2", "[nurbs][occt]") {
  std::mt19937 rng(2024);
  struct Case {
    const char* name;
    test::ShapeSpec spec;
  };
  std::vector<Case> cases;
  {
    test::ShapeSpec s; // random non-rational bicubic, clamped, 8x8
    cases.push_back({"non-rational bicubic clamped", s});
    s.max_mult = 2;
    s.poles_u = s.poles_v = 11;
    cases.push_back({"non-rational bicubic, double knots", s});
    s.max_mult = 3;
    cases.push_back({"non-rational bicubic, C0 knots", s});
  }
  {
    test::ShapeSpec s;
    s.degree_u = s.degree_v = 2, s.poles_u = 7, s.poles_v = 6, s.rational = true;
    cases.push_back({"rational biquadratic clamped", s});
    s.kind_u = s.kind_v = KnotKind::Unclamped;
    cases.push_back({"rational biquadratic unclamped", s});
  }
  {
    test::ShapeSpec s;
    s.kind_u = s.kind_v = KnotKind::Unclamped;
    cases.push_back({"non-rational bicubic unclamped", s});
  }
  {
    test::ShapeSpec s;
    s.degree_u = 1, s.degree_v = 5, s.poles_u = 5, s.poles_v = 9;
    cases.push_back({"degrees (1,5) clamped", s});
    s.rational = true, s.kind_v = KnotKind::Unclamped;
    cases.push_back({"degrees (1,5) rational, unclamped v", s});
  }
  {
    test::ShapeSpec s;
    s.degree_u = 7, s.degree_v = 2, s.poles_u = 12, s.poles_v = 6;
    cases.push_back({"degrees (7,2) clamped", s});
    s.rational = true, s.kind_u = KnotKind::Unclamped, s.max_mult = 2;
    cases.push_back({"degrees (7,2) rational, unclamped u", s});
  }
  {
    test::ShapeSpec s;
    s.size = 1e4, s.length = 1e-3, s.rational = true;
    cases.push_back({"rational bicubic, size 1e4, domain 1e-3", s});
  }
  for (const Case& c : cases) {
    SECTION(c.name) {
      const BSplineSurface s = test::random_surface(rng, c.spec);
      compare_surface(s, test::to_occt(s), rng);
    }
  }
}

TEST_CASE("evaluate_surface matches OCCT on periodic surfaces", "[nurbs][occt]") {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (bool rational : {false, true}) {
    for (bool both : {false, true}) {
      const int p = 3, q = both ? 2 : 3;
      TColStd_Array1OfReal ku(1, 2), kv(1, 2);
      TColStd_Array1OfInteger mu(1, 2), mv(1, 2);
      periodic_knots(rng, 6, 2, ku, mu, 2.0); // multiplicities up to 2, first = last
      int nu = 0;
      for (int i = 1; i < mu.Upper(); ++i) nu += mu(i);
      int nv;
      if (both) {
        periodic_knots(rng, 5, 1, kv, mv, 1.5);
        nv = 0;
        for (int i = 1; i < mv.Upper(); ++i) nv += mv(i);
      } else {
        nv = 6;
        test::DistinctKnots d = test::distinct_knots({0, 0, 0, 0, 0.3, 0.7, 1, 1, 1, 1});
        test::fill(d, kv, mv);
      }
      TColgp_Array2OfPnt poles(1, nu, 1, nv);
      TColStd_Array2OfReal weights(1, nu, 1, nv);
      const double pi = 3.14159265358979323846;
      for (int i = 1; i <= nu; ++i)
        for (int j = 1; j <= nv; ++j) {
          const double a = 2 * pi * (i - 1) / nu, b = 2 * pi * (j - 1) / nv;
          const double r = 1 + 0.2 * unit(rng);
          poles(i, j) = both ? gp_Pnt((3 + r * std::cos(b)) * std::cos(a),
                                      (3 + r * std::cos(b)) * std::sin(a), r * std::sin(b))
                             : gp_Pnt(r * std::cos(a), r * std::sin(a), (j - 1) * 0.5);
          weights(i, j) = 0.5 + unit(rng);
        }
      Handle(Geom_BSplineSurface) g =
          rational ? new Geom_BSplineSurface(poles, weights, ku, kv, mu, mv, p, q, true, both)
                   : new Geom_BSplineSurface(poles, ku, kv, mu, mv, p, q, true, both);
      REQUIRE(g->IsUPeriodic());
      REQUIRE(g->IsVPeriodic() == both);
      const BSplineSurface s = test::from_occt(g);
      CHECK(s.periodic_u);
      CHECK(s.periodic_v == both);
      compare_surface(s, g, rng);
    }
  }
}

TEST_CASE("evaluate_curve matches Geom_BSplineCurve::D2", "[nurbs][occt]") {
  std::mt19937 rng(77);
  struct Case {
    const char* name;
    test::CurveSpec spec;
  };
  std::vector<Case> cases;
  auto add = [&](const char* n, int p, int poles, KnotKind kind, bool rational, int mult = 1) {
    test::CurveSpec s;
    s.degree = p, s.poles = poles, s.kind = kind, s.rational = rational, s.max_mult = mult;
    cases.push_back({n, s});
  };
  add("cubic clamped", 3, 9, KnotKind::Clamped, false);
  add("cubic clamped, C0 knots", 3, 14, KnotKind::Clamped, false, 3);
  add("cubic unclamped", 3, 9, KnotKind::Unclamped, false);
  add("rational quadratic clamped", 2, 7, KnotKind::Clamped, true, 2);
  add("rational quadratic unclamped", 2, 7, KnotKind::Unclamped, true);
  add("degree 1", 1, 6, KnotKind::Clamped, false);
  add("degree 5 rational", 5, 10, KnotKind::Clamped, true, 2);
  add("degree 7 unclamped", 7, 12, KnotKind::Unclamped, false);
  // Degree kMaxDegree is checked in evaluate_test.cpp against long double de Boor instead: OCCT's
  // D2 goes through a power-basis span cache that loses ~1e-11 there (measured against
  // __float128: OCCT D2 1.3e-11, evaluate_curve 4e-16).
  for (const Case& c : cases) {
    SECTION(c.name) {
      const BSplineCurve curve = test::random_curve(rng, c.spec);
      compare_curve(curve, test::to_occt(curve), rng);
    }
  }
  SECTION("periodic, OCCT periodic constructor") {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int p : {2, 3, 5}) {
      for (bool rational : {false, true}) {
        TColStd_Array1OfReal k(1, 2);
        TColStd_Array1OfInteger m(1, 2);
        periodic_knots(rng, 7, p - 1, k, m, 3.0);
        int n = 0;
        for (int i = 1; i < m.Upper(); ++i) n += m(i);
        TColgp_Array1OfPnt poles(1, n);
        TColStd_Array1OfReal w(1, n);
        for (int i = 1; i <= n; ++i) {
          const double a = 2 * 3.14159265358979323846 * (i - 1) / n;
          poles(i) = gp_Pnt((1 + 0.3 * unit(rng)) * std::cos(a), std::sin(a), 0.2 * unit(rng));
          w(i) = 0.5 + unit(rng);
        }
        Handle(Geom_BSplineCurve) g = rational ? new Geom_BSplineCurve(poles, w, k, m, p, true)
                                               : new Geom_BSplineCurve(poles, k, m, p, true);
        REQUIRE(g->IsPeriodic());
        const BSplineCurve c = test::from_occt(g);
        CHECK(c.periodic);
        compare_curve(c, g, rng);
      }
    }
  }
}
