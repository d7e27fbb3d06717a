// evaluate_curve / evaluate_surface at the highest supported degree (kMaxDegree), against de
// Boor's algorithm (P&T A5.6-style repeated knot interpolation) in long double, and derivatives
// against central differences of that reference.
#include "nurbs_test_shapes.h"
#include "surfgrid/nurbs/basis.h"
#include "surfgrid/nurbs/evaluate.h"

#include <catch2/catch.hpp>

#include <array>

using namespace sg;
using namespace sg::nurbs;

namespace {

using LD = long double;

// Homogeneous de Boor in long double; returns the point.
void de_boor(const BSplineCurve& c, LD t, LD out[3]) {
  const int p = c.degree;
  const int k = find_span(p, c.knots, c.pole_count(), double(t));
  LD d[kMaxDegree + 1][4];
  for (int j = 0; j <= p; ++j) {
    const int i = j + k - p;
    const LD w = c.rational() ? c.weights[i] : 1.0L;
    d[j][0] = w * c.poles[i].x, d[j][1] = w * c.poles[i].y, d[j][2] = w * c.poles[i].z;
    d[j][3] = w;
  }
  for (int r = 1; r <= p; ++r)
    for (int j = p; j >= r; --j) {
      const LD a = (t - c.knots[j + k - p]) / (LD(c.knots[j + 1 + k - r]) - c.knots[j + k - p]);
      for (int q = 0; q < 4; ++q) d[j][q] = (1 - a) * d[j - 1][q] + a * d[j][q];
    }
  for (int q = 0; q < 3; ++q) out[q] = d[p][q] / d[p][3];
}

} // namespace

TEST_CASE("evaluate_curve at degree kMaxDegree matches long double de Boor", "[nurbs]") {
  std::mt19937 rng(81);
  for (bool rational : {false, true}) {
    test::CurveSpec spec;
    spec.degree = kMaxDegree, spec.poles = kMaxDegree + 6, spec.rational = rational;
    const BSplineCurve c = test::random_curve(rng, spec);
    validate(c);
    const double size = bounding_box_diagonal(c.poles);
    std::uniform_real_distribution<double> T(0.01, 0.99);
    double e0 = 0, e1 = 0, e2 = 0, s1 = 0, s2 = 0;
    std::vector<std::array<LD, 9>> ref;
    std::vector<CurveDerivatives> ours;
    for (int k = 0; k < 300; ++k) {
      const double t = T(rng);
      // Central differences of the long double reference with h = 1e-6: truncation ~h^2 |C'''|,
      // checked loosely (derivatives are the OCCT test's job at lower degrees).
      const LD h = 1e-6L;
      LD a[3], b[3], m[3];
      de_boor(c, t, m), de_boor(c, t - h, a), de_boor(c, t + h, b);
      std::array<LD, 9> r;
      for (int q = 0; q < 3; ++q)
        r[q] = m[q], r[3 + q] = (b[q] - a[q]) / (2 * h),
        r[6 + q] = (b[q] - 2 * m[q] + a[q]) / (h * h);
      ref.push_back(r);
      ours.push_back(evaluate_curve(c, t));
      s1 = std::max(s1, norm(ours.back().c_t)), s2 = std::max(s2, norm(ours.back().c_tt));
    }
    for (size_t k = 0; k < ours.size(); ++k) {
      const Vec3 v[3] = {ours[k].c, ours[k].c_t, ours[k].c_tt};
      double d[3] = {0, 0, 0};
      for (int q = 0; q < 3; ++q)
        for (int x = 0; x < 3; ++x) {
          const double comp = x == 0 ? v[q].x : x == 1 ? v[q].y : v[q].z;
          d[q] += double((comp - ref[k][3 * q + x]) * (comp - ref[k][3 * q + x]));
        }
      e0 = std::max(e0, std::sqrt(d[0]) / size);
      e1 = std::max(e1, std::sqrt(d[1]) / s1);
      e2 = std::max(e2, std::sqrt(d[2]) / s2);
    }
    INFO("rational " << rational << ": point " << e0 << " d1 " << e1 << " d2 " << e2);
    CHECK(e0 <= 1e-14);
    CHECK(e1 <= 1e-8); // the differences' truncation: ~1e-9 at h = 1e-6, ~1e-5 at h = 1e-4
    CHECK(e2 <= 1e-8);
  }
}
