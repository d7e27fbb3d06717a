#include "surfgrid/core/error.h"
#include "surfgrid/grid/face_region.h"
#include "surfgrid/grid/tfi_grid.h"
#include "surfgrid/io/grid_folds.h"

#include "grid_checks.h"
#include "grid_test_shapes.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

using namespace sg;
using namespace sg::grid;
using test::LoopEdge;

namespace {

// The plane z = 0 on [0,2] x [0,1] with (x,y) = (u,v).
nurbs::BSplineSurface flat() {
  return test::bilinear({0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {2, 1, 0}, 0, 2, 0, 1);
}

io::Grid grid_of(const io::PatchFile& f, int ni, int nj, const std::vector<int>& corners = {}) {
  TfiOptions o;
  o.ni = ni, o.nj = nj;
  o.region.corners = corners;
  return tfi_grid(f, f.patches[0], o);
}

} // namespace

TEST_CASE("face_region: five edges, four corners, one side of two edges", "[grid]") {
  const io::PatchFile f = test::face_file(
      flat(),
      {{{1, 0, 0, 1, 0}, {2, 1, 0, 2, 0}, {3, 2, 0, 2, 1}, {4, 2, 1, 0, 1}, {5, 0, 1, 0, 0}}});
  const FaceRegion r = face_region(f.patches[0], {}, &f);
  CHECK(r.sides[int(io::Side::jmin)].side.segments.size() == 2);
  for (const RegionSide& s : r.sides) CHECK(s.side.kind == io::SideKind::curves);
  const io::Grid g = grid_of(f, 9, 5);
  for (int i = 0; i < 9; ++i) {
    CHECK(g.x[g.index(i, 0)] == Approx(2.0 * i / 8).margin(1e-12));
    CHECK(g.y[g.index(i, 0)] == 0.0);
  }
  CHECK(g.x[g.index(4, 2)] == Approx(1.0).margin(1e-12));
  CHECK(g.y[g.index(4, 2)] == Approx(0.5).margin(1e-12));
  CHECK(test::min_cell_orientation(g) > 0);
}

TEST_CASE("face_region: a clockwise loop still gives a positive grid", "[grid]") {
  const io::PatchFile f = test::face_file(
      flat(), {{{1, 0, 0, 0, 1}, {2, 0, 1, 2, 1}, {3, 2, 1, 2, 0}, {4, 2, 0, 0, 0}}});
  const io::Grid g = grid_of(f, 7, 4);
  CHECK(test::min_cell_orientation(g) > 0);
  CHECK(g.x[g.index(6, 0)] == Approx(2.0)); // i along +u
  CHECK(g.y[g.index(0, 3)] == Approx(1.0));
}

TEST_CASE("face_region: a three-sided face collapses its sharpest corner", "[grid]") {
  // Right triangle (0,0), (2,0), (0,1): the sharpest corners (largest turn) are at (2,0) and (0,1);
  // (2,0) turns by 180 - 26.6 degrees, (0,1) by 180 - 63.4.
  const io::PatchFile f =
      test::face_file(flat(), {{{1, 0, 0, 2, 0}, {2, 2, 0, 0, 1}, {3, 0, 1, 0, 0}}});
  const FaceRegion r = face_region(f.patches[0], {}, &f);
  int degenerate = 0;
  for (const RegionSide& s : r.sides) degenerate += s.side.kind == io::SideKind::degenerate;
  CHECK(degenerate == 1);
  CHECK(r.sides[int(io::Side::jmax)].side.kind == io::SideKind::degenerate);
  const io::Grid g = grid_of(f, 9, 7);
  CHECK(test::row_spread(g, 6) < 1e-15);
  CHECK(distance(g.point(0, 6), {2, 0, 0}) < 1e-14);
  CHECK(test::min_cell_orientation(g) > 0);
  // Every node inside the triangle.
  for (int k = 0; k < int(g.node_count()); ++k) CHECK(g.x[k] / 2 + g.y[k] <= 1 + 1e-12);
}

TEST_CASE("tfi_grid: a reflex corner of a four-edge loop gives way to a three-sided grid",
          "[grid]") {
  // The dart (0,0), (2,0), (0.8,0.4), (0,1): four edges, so by default four corners, one of them
  // the reflex (0.8,0.4) (interior angle 198 degrees), whose corner cell folds. The other choices
  // are the convex three, each collapsed in turn; the search takes an unfolded one.
  const io::PatchFile f = test::face_file(
      flat(), {{{1, 0, 0, 2, 0}, {2, 2, 0, 0.8, 0.4}, {3, 0.8, 0.4, 0, 1}, {4, 0, 1, 0, 0}}});
  TfiOptions o;
  o.ni = 17, o.nj = 13;
  o.corner_search = false;
  const io::Grid folded = tfi_grid(f, f.patches[0], o);
  CHECK_FALSE(io::grid_folds(folded).folded.empty());
  const std::vector<std::vector<int>> choices = corner_alternatives(f.patches[0], {}, &f);
  REQUIRE(choices.size() == 3);
  for (std::vector<int> c : choices) {
    CHECK(c.size() == 3);
    std::sort(c.begin(), c.end());
    CHECK(c == std::vector<int>{0, 1, 3});
  }
  o.corner_search = true;
  std::string region;
  const io::Grid g = tfi_grid(f, f.patches[0], o, "", &region);
  INFO(region);
  CHECK(io::grid_folds(g).folded.empty());
  CHECK(g.sides[int(io::Side::jmax)].kind == io::SideKind::degenerate);
  CHECK(region.find("the default corners fold") != std::string::npos);
  CHECK(region.find("took --corners") != std::string::npos);
  // The reflex vertex lies inside a side now, not at a grid corner.
  for (const auto& [i, j] : {std::pair{0, 0}, {16, 0}, {16, 12}, {0, 12}})
    CHECK(distance(g.point(i, j), {0.8, 0.4, 0}) > 0.1);
}

TEST_CASE("tfi_grid: a face whose default corners do not fold keeps them", "[grid]") {
  // The five-edge rectangle: other corner choices exist (its three-corner subsets), but the
  // default grid is not folded, so the search leaves it alone, bit for bit.
  const io::PatchFile f = test::face_file(
      flat(),
      {{{1, 0, 0, 1, 0}, {2, 1, 0, 2, 0}, {3, 2, 0, 2, 1}, {4, 2, 1, 0, 1}, {5, 0, 1, 0, 0}}});
  CHECK_FALSE(corner_alternatives(f.patches[0], {}, &f).empty());
  TfiOptions o;
  o.ni = 9, o.nj = 5;
  const io::Grid searched = tfi_grid(f, f.patches[0], o);
  o.corner_search = false;
  const io::Grid plain = tfi_grid(f, f.patches[0], o);
  CHECK(searched.u == plain.u);
  CHECK(searched.v == plain.v);
  CHECK(searched.x == plain.x);
}

TEST_CASE("face_region refuses a face with a hole", "[grid]") {
  const io::PatchFile f = test::face_file(
      flat(), {{{1, 0, 0, 2, 0}, {2, 2, 0, 2, 1}, {3, 2, 1, 0, 1}, {4, 0, 1, 0, 0}},
               {{5, 0.5, 0.5, 0.5, 0.7}, {6, 0.5, 0.7, 0.7, 0.5}, {7, 0.7, 0.5, 0.5, 0.5}}});
  try {
    face_region(f.patches[0], {}, &f);
    FAIL("a face with a hole was accepted");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::BadInput);
    CHECK(std::string(e.what()).find("hole") != std::string::npos);
  }
}

TEST_CASE("face_region: six corners need --corners", "[grid]") {
  // An L-shape: six 90-degree corners.
  const io::PatchFile f = test::face_file(flat(), {{{1, 0, 0, 2, 0},
                                                    {2, 2, 0, 2, 0.5},
                                                    {3, 2, 0.5, 1, 0.5},
                                                    {4, 1, 0.5, 1, 1},
                                                    {5, 1, 1, 0, 1},
                                                    {6, 0, 1, 0, 0}}});
  CHECK_THROWS_WITH(face_region(f.patches[0], {}, &f), Catch::Contains("--corners"));
  // Named: (0,0) at vertex 0, then 1, 3 and 5 (the reflex corners fall inside sides).
  const io::Grid g = grid_of(f, 9, 9, {0, 1, 3, 5});
  CHECK(distance(g.point(0, 0), {0, 0, 0}) < 1e-14);
  CHECK(distance(g.point(8, 0), {2, 0, 0}) < 1e-14);
  CHECK(distance(g.point(8, 8), {1, 0.5, 0}) < 1e-14);
  CHECK(distance(g.point(0, 8), {0, 1, 0}) < 1e-14);
}

TEST_CASE("face_region: --corners moves the origin", "[grid]") {
  const io::PatchFile f = test::face_file(
      flat(), {{{1, 0, 0, 2, 0}, {2, 2, 0, 2, 1}, {3, 2, 1, 0, 1}, {4, 0, 1, 0, 0}}});
  const io::Grid g = grid_of(f, 5, 3, {2, 3, 0, 1});
  CHECK(distance(g.point(0, 0), {2, 1, 0}) < 1e-14);
  CHECK(distance(g.point(4, 0), {0, 1, 0}) < 1e-14);
  CHECK(distance(g.point(4, 2), {0, 0, 0}) < 1e-14);
  CHECK(test::min_cell_orientation(g) > 0);
  CHECK_THROWS_AS(grid_of(f, 5, 3, {0, 1, 1, 2}), Error);
  CHECK_THROWS_AS(grid_of(f, 5, 3, {0, 1, 2, 9}), Error);
}

TEST_CASE("face_region: a cylinder face with a seam is periodic in i", "[grid]") {
  const nurbs::BSplineSurface s = test::cylinder(1.0, 2.0);
  const io::PatchFile f = test::face_file(
      s, {{{1, 0, 0, 1, 0}, {2, 1, 0, 1, 1, true}, {3, 1, 1, 0, 1}, {2, 0, 1, 0, 0, true}}});
  const io::Grid g = grid_of(f, 19, 5);
  CHECK(g.periodic_i);
  CHECK(g.sides[int(io::Side::imin)].kind == io::SideKind::periodic);
  CHECK(g.sides[int(io::Side::imax)].kind == io::SideKind::periodic);
  CHECK(g.sides[int(io::Side::jmin)].kind == io::SideKind::curves);
  CHECK(g.sides[int(io::Side::jmax)].kind == io::SideKind::curves);
  CHECK(g.sides[int(io::Side::jmax)].segments.at(0).t_from == 1.0); // use 2 runs against i
  CHECK(test::seam_gap_i(g) < 1e-12);
  CHECK(g.u[g.index(0, 2)] == 0.0);
  CHECK(g.u[g.index(18, 2)] == 1.0);
  CHECK(test::max_surface_distance(g, s) < 1e-10);
  CHECK(test::min_cell_orientation(g) > 0);
}

TEST_CASE("face_region: a cone face with a degenerate apex edge", "[grid]") {
  const nurbs::BSplineSurface s = test::cone(1.0, 2.0);
  const io::PatchFile f = test::face_file(s, {{{1, 0, 0, 1, 0},
                                               {2, 1, 0, 1, 1, true},
                                               {3, 1, 1, 0, 1, false, true},
                                               {2, 0, 1, 0, 0, true}}});
  const io::Grid g = grid_of(f, 13, 6);
  CHECK(g.periodic_i);
  CHECK(g.sides[int(io::Side::jmax)].kind == io::SideKind::degenerate);
  CHECK(test::row_spread(g, 5) < 1e-14);
  CHECK(test::seam_gap_i(g) < 1e-12);
}

TEST_CASE("face_region: a sphere cap whose pole edge comes first in the loop", "[grid]") {
  // The loop starts at the pole: the collapsed chain must still go to jmax.
  const nurbs::BSplineSurface s = test::hemisphere(1.0);
  const io::PatchFile f = test::face_file(s, {{{3, 1, 1, 0, 1, false, true},
                                               {2, 0, 1, 0, 0, true},
                                               {1, 0, 0, 1, 0},
                                               {2, 1, 0, 1, 1, true}}});
  const io::Grid g = grid_of(f, 13, 6);
  CHECK(g.periodic_i);
  CHECK(g.sides[int(io::Side::jmax)].kind == io::SideKind::degenerate);
  CHECK(distance(g.point(4, 5), {0, 0, 1}) < 1e-14);
  CHECK(test::min_cell_orientation(g) > 0);
}

TEST_CASE("face_region: a full torus face with two seams", "[grid]") {
  const nurbs::BSplineSurface s = test::torus(2.0, 0.5);
  const io::PatchFile f = test::face_file(s, {{{1, 0, 0, 1, 0, true},
                                               {2, 1, 0, 1, 1, true},
                                               {1, 1, 1, 0, 1, true},
                                               {2, 0, 1, 0, 0, true}}});
  const io::Grid g = grid_of(f, 17, 9);
  CHECK(g.periodic_i);
  CHECK(g.periodic_j);
  CHECK(test::seam_gap_i(g) < 1e-12);
  CHECK(test::seam_gap_j(g) < 1e-12);
}
