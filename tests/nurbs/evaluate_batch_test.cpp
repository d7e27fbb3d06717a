// SurfaceGridEvaluator (evaluate_batch.h): grid, scattered and hinted evaluation agree with
// evaluate_surface to 1e-12 relative (points: pole bounding-box diagonal; derivatives: their
// largest magnitude over the sample).
#include "nurbs_test_shapes.h"
#include "surfgrid/nurbs/evaluate_batch.h"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace sg;
using namespace sg::nurbs;
using sg::test::KnotKind;

namespace {

std::vector<test::ShapeSpec> specs() {
  std::vector<test::ShapeSpec> out;
  test::ShapeSpec s;
  out.push_back(s); // bicubic 8x8 clamped
  s.rational = true, s.max_mult = 2, s.poles_u = 10;
  out.push_back(s);
  s = {};
  s.degree_u = s.degree_v = 2, s.rational = true, s.kind_u = KnotKind::Unclamped;
  out.push_back(s);
  s = {};
  s.degree_u = 1, s.degree_v = 5, s.poles_u = 4, s.poles_v = 9;
  out.push_back(s);
  s = {};
  s.degree_u = 7, s.degree_v = 2, s.poles_u = 11, s.poles_v = 5, s.rational = true;
  out.push_back(s);
  s = {};
  s.kind_u = KnotKind::Periodic, s.poles_u = 10, s.rational = true;
  out.push_back(s);
  s = {};
  s.kind_u = s.kind_v = KnotKind::Periodic, s.poles_u = 10, s.poles_v = 9;
  out.push_back(s);
  return out;
}

struct Scale {
  double q[6];
};

Scale scales(const BSplineSurface& s, const std::vector<SurfaceDerivatives>& ref) {
  Scale sc{{bounding_box_diagonal(s.poles), 0, 0, 0, 0, 0}};
  for (const SurfaceDerivatives& d : ref) {
    const Vec3 v[6] = {d.s, d.s_u, d.s_v, d.s_uu, d.s_uv, d.s_vv};
    for (int k = 1; k < 6; ++k) sc.q[k] = std::max(sc.q[k], norm(v[k]));
  }
  for (int k = 1; k < 6; ++k) sc.q[k] = std::max(sc.q[k], 1e-300);
  return sc;
}

double max_error(const SurfaceDerivatives& a, const SurfaceDerivatives& b, const Scale& sc,
                 int order) {
  const Vec3 va[6] = {a.s, a.s_u, a.s_v, a.s_uu, a.s_uv, a.s_vv};
  const Vec3 vb[6] = {b.s, b.s_u, b.s_v, b.s_uu, b.s_uv, b.s_vv};
  const int count = order == 0 ? 1 : order == 1 ? 3 : 6;
  double e = 0;
  for (int k = 0; k < count; ++k) e = std::max(e, norm(va[k] - vb[k]) / sc.q[k]);
  return e;
}

} // namespace

TEST_CASE("SurfaceGridEvaluator::evaluate_grid matches evaluate_surface", "[nurbs]") {
  std::mt19937 rng(31);
  int shape = 0;
  for (const test::ShapeSpec& spec : specs()) {
    const BSplineSurface s = test::random_surface(rng, spec);
    validate(s);
    const SurfaceGridEvaluator eval(s);
    CHECK(eval.rational() == s.rational());
    // u: sorted with the domain ends and knots, then a few out of the domain, unsorted; v random.
    std::vector<double> u, v;
    const double du = s.u_last() - s.u_first(), dv = s.v_last() - s.v_first();
    for (int i = 0; i < 37; ++i) u.push_back(s.u_first() + du * i / 36.0);
    for (double k : s.knots_u) u.push_back(k);
    u.push_back(s.u_first() - 0.3 * du), u.push_back(s.u_last() + 1.7 * du);
    std::uniform_real_distribution<double> V(s.v_first() - 0.1 * dv, s.v_last() + 0.1 * dv);
    for (int j = 0; j < 29; ++j) v.push_back(V(rng));
    v.push_back(s.v_last()), v.push_back(s.v_first());
    std::vector<SurfaceDerivatives> ref;
    for (double vj : v)
      for (double ui : u) ref.push_back(evaluate_surface(s, ui, vj));
    const Scale sc = scales(s, ref);
    for (int order : {2, 1, 0}) {
      SurfaceDerivativeArrays out(u.size() * v.size(), order);
      eval.evaluate_grid(u, v, out.buffers());
      double e = 0;
      for (std::size_t k = 0; k < ref.size(); ++k)
        e = std::max(e, max_error(out.at(k), ref[k], sc, order));
      INFO("shape " << shape << " order " << order << " max relative error " << e);
      CHECK(e <= 1e-12);
    }
    // A wide grid (rows longer than the internal staging block of 64 nodes).
    {
      std::vector<double> wide;
      for (int i = 0; i < 150; ++i) wide.push_back(s.u_first() + du * i / 149.0);
      SurfaceDerivativeArrays w(wide.size() * 3);
      eval.evaluate_grid(wide, {v[0], v[1], v[2]}, w.buffers());
      double e = 0;
      for (int j = 0; j < 3; ++j)
        for (std::size_t i = 0; i < wide.size(); ++i)
          e = std::max(
              e, max_error(w.at(i + wide.size() * j), evaluate_surface(s, wide[i], v[j]), sc, 2));
      CHECK(e <= 1e-12);
    }
    // A single column or row, and only some outputs requested (null pointers are skipped).
    std::vector<double> z_only(v.size());
    SurfaceDerivativeBuffers b;
    b.z = z_only.data();
    eval.evaluate_grid(&u[5], 1, v.data(), int(v.size()), b);
    for (std::size_t j = 0; j < v.size(); ++j)
      CHECK(std::abs(z_only[j] - ref[5 + u.size() * j].s.z) <= 1e-12 * sc.q[0]);
    ++shape;
  }
}

TEST_CASE("SurfaceGridEvaluator::evaluate_points and evaluate(hint) match evaluate_surface",
          "[nurbs]") {
  std::mt19937 rng(37);
  for (const test::ShapeSpec& spec : specs()) {
    const BSplineSurface s = test::random_surface(rng, spec);
    const SurfaceGridEvaluator eval(s);
    const double du = s.u_last() - s.u_first(), dv = s.v_last() - s.v_first();
    std::uniform_real_distribution<double> U(s.u_first() - 0.2 * du, s.u_last() + 0.2 * du);
    std::uniform_real_distribution<double> V(s.v_first() - 0.2 * dv, s.v_last() + 0.2 * dv);
    std::vector<double> u, v;
    for (int k = 0; k < 1500; ++k) u.push_back(U(rng)), v.push_back(V(rng));
    // Sorted stretch with repeated parameters (the basis-reuse path).
    for (int k = 0; k < 300; ++k)
      u.push_back(s.u_first() + du * (k / 10) / 29.0),
          v.push_back(s.v_first() + dv * (k % 10) / 9.0);
    std::vector<SurfaceDerivatives> ref;
    for (std::size_t k = 0; k < u.size(); ++k) ref.push_back(evaluate_surface(s, u[k], v[k]));
    const Scale sc = scales(s, ref);
    SurfaceDerivativeArrays out(u.size());
    eval.evaluate_points(u.data(), v.data(), u.size(), out.buffers());
    double e = 0, eh = 0;
    SpanHint hint;
    for (std::size_t k = 0; k < ref.size(); ++k) {
      e = std::max(e, max_error(out.at(k), ref[k], sc, 2));
      eh = std::max(eh, max_error(eval.evaluate(u[k], v[k], hint), ref[k], sc, 2));
    }
    CHECK(e <= 1e-12);
    CHECK(eh <= 1e-12);
  }
}

TEST_CASE("SurfaceGridEvaluator::evaluate_first_order is evaluate's S, S_u, S_v to the bit",
          "[nurbs]") {
  std::mt19937 rng(41);
  for (const test::ShapeSpec& spec : specs()) {
    const BSplineSurface s = test::random_surface(rng, spec);
    const SurfaceGridEvaluator eval(s);
    const double du = s.u_last() - s.u_first(), dv = s.v_last() - s.v_first();
    std::uniform_real_distribution<double> U(s.u_first() - 0.1 * du, s.u_last() + 0.1 * du);
    std::uniform_real_distribution<double> V(s.v_first() - 0.1 * dv, s.v_last() + 0.1 * dv);
    SpanHint full_hint, first_hint;
    int differing = 0;
    for (int k = 0; k < 2000; ++k) {
      const double u = U(rng), v = V(rng);
      const SurfaceDerivatives a = eval.evaluate(u, v, full_hint);
      const SurfaceDerivatives b = eval.evaluate_first_order(u, v, first_hint);
      for (const auto& [x, y] : {std::pair{a.s, b.s}, {a.s_u, b.s_u}, {a.s_v, b.s_v}})
        differing += !(x.x == y.x && x.y == y.y && x.z == y.z);
    }
    CHECK(differing == 0);
  }
}

TEST_CASE("evaluate_curve_batch matches evaluate_curve", "[nurbs]") {
  std::mt19937 rng(39);
  for (auto kind : {KnotKind::Clamped, KnotKind::Unclamped, KnotKind::Periodic})
    for (bool rational : {false, true})
      for (int p : {1, 2, 3, 6}) {
        test::CurveSpec spec;
        spec.degree = p, spec.poles = p + 7, spec.kind = kind, spec.rational = rational;
        const BSplineCurve c = test::random_curve(rng, spec);
        const double w = c.last_parameter() - c.first_parameter();
        std::uniform_real_distribution<double> T(c.first_parameter() - 0.3 * w,
                                                 c.last_parameter() + 0.3 * w);
        std::vector<double> t;
        for (int k = 0; k < 300; ++k) t.push_back(T(rng));
        std::sort(t.begin() + 150, t.end()); // a sorted half: the span-hint path
        t.push_back(c.last_parameter()), t.push_back(c.first_parameter());
        std::vector<CurveDerivatives> out(t.size());
        evaluate_curve_batch(c, t.data(), t.size(), out.data());
        double s1 = 0, s2 = 0;
        std::vector<CurveDerivatives> ref;
        for (double x : t) {
          ref.push_back(evaluate_curve(c, x));
          s1 = std::max(s1, norm(ref.back().c_t)), s2 = std::max(s2, norm(ref.back().c_tt));
        }
        const double size = bounding_box_diagonal(c.poles);
        double e = 0;
        for (std::size_t k = 0; k < t.size(); ++k)
          e = std::max({e, norm(out[k].c - ref[k].c) / size, norm(out[k].c_t - ref[k].c_t) / s1,
                        norm(out[k].c_tt - ref[k].c_tt) / std::max(s2, 1e-300)});
        CHECK(e <= 1e-12);
      }
}
