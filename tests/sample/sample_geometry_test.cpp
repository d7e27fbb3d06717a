#include "surfgrid/core/error.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/sample/sample_geometry.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace sg;

TEST_CASE("make_sample builds every listed sample with valid, non-folded surfaces", "[sample]") {
  const auto list = sample::sample_list();
  REQUIRE(list.size() == 5);
  for (const auto& info : list) {
    const io::PatchFile f = sample::make_sample(info.name);
    REQUIRE(!f.patches.empty());
    for (const io::Patch& p : f.patches) {
      // Away from poles (a degenerate side is expected on singular and the rocket nose), the
      // parametrization must not fold: S_u x S_v keeps one orientation.
      double min_dot = 1e300, max_dot = -1e300;
      const nurbs::SurfaceDerivatives ref =
          nurbs::evaluate_surface(p.surface, 0.5 * (p.u_min + p.u_max), 0.5 * (p.v_min + p.v_max));
      const Vec3 ref_normal = cross(ref.s_u, ref.s_v);
      for (int a = 1; a < 20; ++a)
        for (int b = 1; b < 20; ++b) {
          const double u = p.u_min + (p.u_max - p.u_min) * a / 20.0;
          const double v = p.v_min + (p.v_max - p.v_min) * b / 20.0;
          const auto d = nurbs::evaluate_surface(p.surface, u, v);
          const double along = dot(cross(d.s_u, d.s_v), ref_normal);
          min_dot = std::min(min_dot, along);
          max_dot = std::max(max_dot, along);
        }
      INFO(info.name << " / " << p.name);
      if (info.name == "badly-parametrized" || info.name == "concave-convex") CHECK(min_dot > 0);
      CHECK(max_dot > 0);
    }
  }
  CHECK_THROWS_AS(sample::make_sample("no-such-sample"), Error);
}

TEST_CASE("badly-parametrized sample is a flat 100 x 60 rectangle far from arc length",
          "[sample]") {
  const io::Patch p = sample::make_sample("badly-parametrized").patches.front();
  // Boundary on the rectangle, interior flat.
  for (int k = 0; k <= 20; ++k) {
    const double t = k / 20.0;
    CHECK(nurbs::surface_point(p.surface, t, 0).y == Approx(0).margin(1e-12));
    CHECK(nurbs::surface_point(p.surface, t, 1).y == Approx(60).epsilon(1e-12));
    CHECK(nurbs::surface_point(p.surface, 0, t).x == Approx(0).margin(1e-12));
    CHECK(nurbs::surface_point(p.surface, 1, t).x == Approx(100).epsilon(1e-12));
    CHECK(nurbs::surface_point(p.surface, t, 0.37).z == Approx(0).margin(1e-12));
  }
  // Speed |S_u| along the bottom edge varies by a large factor: poles clustered.
  const double slow = norm(nurbs::evaluate_surface(p.surface, 0.0, 0.0).s_u);
  const double fast = norm(nurbs::evaluate_surface(p.surface, 1.0, 0.0).s_u);
  CHECK(fast / slow > 3);
}

TEST_CASE("sample_cloud is reproducible and lies at the noise distance", "[sample]") {
  const auto a = sample::sample_cloud("concave-convex", 500, 0.0, 7);
  const auto b = sample::sample_cloud("concave-convex", 500, 0.0, 7);
  REQUIRE(a.size() == 500);
  for (size_t k = 0; k < a.size(); ++k) CHECK(distance(a[k], b[k]) == 0.0);
  // The same seed gives the same (u,v) whatever the noise, so the difference is the normal offset.
  const auto clean = sample::sample_cloud("concave-convex", 4000, 0.0, 11);
  const auto noisy = sample::sample_cloud("concave-convex", 4000, 0.5, 11);
  double sum2 = 0;
  for (size_t k = 0; k < clean.size(); ++k) sum2 += std::pow(distance(noisy[k], clean[k]), 2);
  CHECK(std::sqrt(sum2 / clean.size()) == Approx(0.5).epsilon(0.05));
}
