// write_sample_step: sample surfaces to STEP and back.
#include "surfgrid/cad/import_step_iges.h"
#include "surfgrid/cad/list_faces.h"
#include "surfgrid/cad/write_sample_step.h"
#include "surfgrid/core/error.h"
#include "surfgrid/nurbs/evaluate.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sg;

TEST_CASE("write_sample_step writes surfaces that re-import at the same (u,v)", "[cad]") {
  // A bicubic free-form patch and a full rational torus (periodic in u and v, unwrapped).
  nurbs::BSplineSurface free;
  free.degree_u = free.degree_v = 3;
  free.poles_u = 5;
  free.poles_v = 4;
  free.knots_u = {0, 0, 0, 0, 0.4, 1, 1, 1, 1};
  free.knots_v = {0, 0, 0, 0, 2, 2, 2, 2};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 5; ++i)
      free.poles.push_back({10.0 * i, 7.0 * j, 3.0 * std::sin(i + 2.0 * j)});

  // Torus: circle of 9 poles (quadratic, weights 1, r2/2, ...) swept around a circle.
  const double s = std::sqrt(0.5);
  const double cx[] = {1, 1, 0, -1, -1, -1, 0, 1, 1}, cy[] = {0, 1, 1, 1, 0, -1, -1, -1, 0};
  const double cw[] = {1, s, 1, s, 1, s, 1, s, 1};
  nurbs::BSplineSurface torus;
  torus.degree_u = torus.degree_v = 2;
  torus.poles_u = torus.poles_v = 9;
  torus.knots_u = torus.knots_v = {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1};
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 9; ++i) {
      const double r = 20 + 5 * cx[j];
      torus.poles.push_back({r * cx[i], r * cy[i], 5 * cy[j]});
      torus.weights.push_back(cw[i] * cw[j]);
    }

  test::TempDir dir;
  const std::string path = dir.file("samples.step");
  cad::write_sample_step({free, torus}, {"free-form", "torus"}, path);
  const auto back = cad::import_step_iges(path);
  REQUIRE(back.patches.patches.size() == 2);
  const nurbs::BSplineSurface* ours[] = {&free, &torus};
  for (int k = 0; k < 2; ++k) {
    const auto& p = back.patches.patches[size_t(k)];
    double gap = 0;
    for (int j = 0; j <= 8; ++j)
      for (int i = 0; i <= 8; ++i) {
        const double u = ours[k]->u_first() + (ours[k]->u_last() - ours[k]->u_first()) * i / 8;
        const double v = ours[k]->v_first() + (ours[k]->v_last() - ours[k]->v_first()) * j / 8;
        gap = std::max(gap, distance(nurbs::surface_point(p.surface, u, v),
                                     nurbs::surface_point(*ours[k], u, v)));
      }
    CHECK(gap <= 1e-9 * 50);
    CHECK(p.u_min == Approx(ours[k]->u_first()).margin(1e-12));
    CHECK(p.v_max == Approx(ours[k]->v_last()).margin(1e-12));
  }
  CHECK_THROWS_AS(cad::write_sample_step({free}, {"a", "b"}, dir.file("x.step")), Error);
}

TEST_CASE("sg-import --list areas are exact on rational faces", "[cad]") {
  // A full cylinder R = 2, H = 3 (9-pole rational quadratic circle x line, 4 spans): area
  // 2 pi R H = 12 pi; a half of it: 6 pi; and the full spheres r = 1 of a real file: 4 pi.
  const double w = std::sqrt(0.5), R = 2, H = 3;
  const double cx[] = {1, 1, 0, -1, -1, -1, 0, 1, 1}, cy[] = {0, 1, 1, 1, 0, -1, -1, -1, 0};
  const double cw[] = {1, w, 1, w, 1, w, 1, w, 1};
  auto cylinder = [&](int poles) {
    nurbs::BSplineSurface c;
    c.degree_u = 2;
    c.degree_v = 1;
    c.poles_u = poles;
    c.poles_v = 2;
    c.knots_u = {0, 0, 0};
    for (int k = 1; k < (poles - 1) / 2; ++k)
      c.knots_u.insert(c.knots_u.end(), {double(k), double(k)});
    c.knots_u.insert(c.knots_u.end(), 3, double((poles - 1) / 2));
    c.knots_v = {0, 0, 1, 1};
    for (double z : {0.0, H})
      for (int i = 0; i < poles; ++i) {
        c.poles.push_back({R * cx[i], R * cy[i], z});
        c.weights.push_back(cw[i]);
      }
    return c;
  };
  test::TempDir dir;
  const std::string path = dir.file("cylinders.step");
  cad::write_sample_step({cylinder(9), cylinder(5)}, {}, path);
  const cad::FaceList list = cad::list_faces(path);
  REQUIRE(list.faces.size() == 2);
  INFO("full " << list.faces[0].area << " half " << list.faces[1].area);
  CHECK(std::abs(list.faces[0].area - 12 * M_PI) <= 1e-8 * 12 * M_PI);
  CHECK(std::abs(list.faces[1].area - 6 * M_PI) <= 1e-8 * 6 * M_PI);

  const cad::FaceList spheres = cad::list_faces(test::shared_path("cad/spheres_unbound.stp"));
  REQUIRE(spheres.faces.size() == 2);
  for (const auto& f : spheres.faces) CHECK(std::abs(f.area - 4 * M_PI) <= 1e-8 * 4 * M_PI);
}
