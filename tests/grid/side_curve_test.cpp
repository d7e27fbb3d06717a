#include "surfgrid/core/error.h"
#include "surfgrid/grid/side_curve.h"
#include "surfgrid/grid/tfi_grid.h"
#include "surfgrid/nurbs/evaluate.h"

#include "grid_test_shapes.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace sg;
using namespace sg::grid;

TEST_CASE("SideCurve line sides: at() runs between the end nodes, project() inverts it", "[grid]") {
  io::PatchFile f;
  f.patches.push_back(test::rectangle_patch(test::cubic_plane()));
  TfiOptions o;
  o.ni = 9, o.nj = 5;
  const io::Grid g = tfi_grid(f, f.patches[0], o);
  const SideCurve jmin(f.patches[0], g, io::Side::jmin);
  REQUIRE(jmin.slidable());
  const SideCurve::Point a = jmin.at(0), b = jmin.at(1), m = jmin.at(0.25);
  CHECK(a.u == 0.0);
  CHECK(b.u == 1.0);
  CHECK(m.u == Approx(0.25));
  CHECK(m.u_s == Approx(1.0));
  CHECK(m.v_s == Approx(0.0).margin(1e-15));
  // Nearest in the 3D metric: (0.6, 0.2) is above x = 0.216 on the bottom side, at s = 0.6.
  CHECK(jmin.project(0.6, 0.2, 0.9) == Approx(0.6).epsilon(1e-10));
  const SideCurve imax(f.patches[0], g, io::Side::imax);
  CHECK(imax.at(0.5).u == 1.0);
  CHECK(imax.at(0.5).v == Approx(0.5));
}

TEST_CASE("SideCurve curves sides follow the pcurves; periodic and degenerate are fixed",
          "[grid]") {
  // A cone face: base, seam, apex (degenerate edge), seam.
  const io::PatchFile f = test::face_file(test::cone(1.0, 2.0), {{{1, 0, 0, 1, 0},
                                                                  {2, 1, 0, 1, 1, true},
                                                                  {3, 1, 1, 0, 1, false, true},
                                                                  {2, 0, 1, 0, 0, true}}});
  TfiOptions o;
  o.ni = 17, o.nj = 6;
  const io::Grid g = tfi_grid(f, f.patches[0], o);
  REQUIRE(g.sides[int(io::Side::jmin)].kind == io::SideKind::curves);
  const SideCurve base(f.patches[0], g, io::Side::jmin);
  REQUIRE(base.slidable());
  const SideCurve::Point p = base.at(0.3);
  CHECK(p.u == Approx(0.3).epsilon(1e-12));
  CHECK(p.v == 0.0);
  CHECK(base.project(0.7, 0.1, 0.6) == Approx(0.7).epsilon(1e-9));
  const SideCurve seam(f.patches[0], g, io::Side::imin);
  CHECK_FALSE(seam.slidable());
  const SideCurve apex(f.patches[0], g, io::Side::jmax);
  CHECK_FALSE(apex.slidable());
  CHECK(apex.at(0.5).v == g.v[g.index(0, g.nj - 1)]);
}

TEST_CASE("SideCurve polyline sides pass through the side's own nodes", "[grid]") {
  io::PatchFile f;
  f.patches.push_back(test::rectangle_patch(test::cylinder(1.0, 1.0)));
  TfiOptions o;
  o.ni = 9, o.nj = 4;
  io::Grid g = tfi_grid(f, f.patches[0], o);
  g.sides[int(io::Side::jmax)].kind = io::SideKind::polyline;
  const SideCurve top(f.patches[0], g, io::Side::jmax);
  CHECK(top.at(0).u == g.u[g.index(0, 3)]);
  CHECK(top.at(1).u == g.u[g.index(8, 3)]);
  // Nodes are at equal 3D arc length on the circle, so equal chord: s = k/8 at node k.
  CHECK(top.at(3.0 / 8).u == Approx(g.u[g.index(3, 3)]).epsilon(1e-9));
  CHECK(top.project(g.u[g.index(5, 3)], 0.3, 0.6) == Approx(5.0 / 8).epsilon(1e-9));
}

TEST_CASE("SideCurve refuses segments the patch lacks", "[grid]") {
  io::PatchFile f;
  f.patches.push_back(test::rectangle_patch(test::cubic_plane()));
  TfiOptions o;
  o.ni = o.nj = 3;
  io::Grid g = tfi_grid(f, f.patches[0], o);
  g.sides[0].kind = io::SideKind::curves;
  g.sides[0].segments = {{2, 0, 0, 1}};
  CHECK_THROWS_AS(SideCurve(f.patches[0], g, io::Side::imin), Error);
}
