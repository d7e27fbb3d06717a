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

namespace {

// A regular polygon of `n` straight edges, radius 1 about (1.5, 1.5) on the plane z = 0 with
// (x,y) = (u,v) on [0,3]^2; vertex k at angle 2 pi k / n + `phase`; edge k from vertex k to k+1.
io::PatchFile polygon_face(int n, double phase = 0) {
  const double pi = std::acos(-1.0);
  const nurbs::BSplineSurface s =
      test::bilinear({0, 0, 0}, {3, 0, 0}, {0, 3, 0}, {3, 3, 0}, 0, 3, 0, 3);
  auto vertex = [&](int k) {
    const double a = 2 * pi * k / n + phase;
    return std::pair{1.5 + std::cos(a), 1.5 + std::sin(a)};
  };
  std::vector<LoopEdge> edges;
  for (int k = 0; k < n; ++k) {
    const auto [ua, va] = vertex(k);
    const auto [ub, vb] = vertex(k + 1);
    edges.push_back({k + 1, ua, va, ub, vb});
  }
  return test::face_file(s, {edges});
}

} // namespace

TEST_CASE("face_region: --split-at cuts a smooth loop where named", "[grid]") {
  // A 24-gon turns by 15 degrees at every vertex (below --corner-angle 30): no corners, so the
  // four sides start at the split points, here the midpoints of edges 0, 6, 12 and 18.
  const int n = 24;
  const io::PatchFile f = polygon_face(n);
  const double pi = std::acos(-1.0);
  std::vector<Vec3> midpoints;
  for (int k : {0, 6, 12, 18}) {
    const double a0 = 2 * pi * k / n, a1 = 2 * pi * (k + 1) / n;
    midpoints.push_back(
        {1.5 + 0.5 * (std::cos(a0) + std::cos(a1)), 1.5 + 0.5 * (std::sin(a0) + std::sin(a1)), 0});
  }
  TfiOptions o;
  o.ni = 9, o.nj = 7;
  o.region.split_at = {0.5 / n, 6.5 / n, 12.5 / n, 18.5 / n};
  const io::Grid g = tfi_grid(f, f.patches[0], o);
  for (const auto& [i, j] : {std::pair{0, 0}, {8, 0}, {8, 6}, {0, 6}}) {
    double nearest = 1e300;
    for (const Vec3& m : midpoints) nearest = std::min(nearest, distance(g.point(i, j), m));
    CHECK(nearest < 1e-12);
  }
  // Every side holds 6 edges of the loop: its middle node is the midpoint of the third.
  for (const auto& [i, j] : {std::pair{4, 0}, {8, 3}, {4, 6}, {0, 3}})
    CHECK(distance(g.point(i, j), {1.5, 1.5, 0}) == Approx(std::cos(pi / n)).epsilon(1e-12));
  CHECK(test::min_cell_orientation(g) > 0);

  auto refused = [&](const std::vector<double>& at, const std::vector<int>& corners = {}) {
    FaceRegionOptions r;
    r.split_at = at;
    r.corners = corners;
    try {
      face_region(f.patches[0], r, &f);
    } catch (const Error& e) {
      INFO(e.what());
      return e.kind() == ErrorKind::Usage;
    }
    return false;
  };
  CHECK(refused({0.1, 0.3, 0.6}));            // a loop without corners takes four
  CHECK(refused({0.1, 0.1, 0.5, 0.7}));       // two at one place
  CHECK(refused({0.1, 0.3, 0.6, 1.2}));       // not a fraction of the loop
  CHECK(refused({0.1, 0.3}, {0, 6, 12, 18})); // named corners: not a smooth loop
  const io::PatchFile square = test::face_file(
      flat(), {{{1, 0, 0, 2, 0}, {2, 2, 0, 2, 1}, {3, 2, 1, 0, 1}, {4, 0, 1, 0, 0}}});
  FaceRegionOptions four_edges;
  four_edges.split_at = {0.1, 0.3, 0.6, 0.9};
  CHECK_THROWS_AS(face_region(square.patches[0], four_edges, &square), Error);
}

TEST_CASE("face_region: split_alternatives of a smooth loop", "[grid]") {
  // No corners: four points a quarter of the loop apart, from vertex 0 and moved by 1/128 ...
  // 1/8 of the loop either way (the move of -1/8 gives the set of +1/8), fractions rounded to 4
  // decimals.
  const io::PatchFile round = polygon_face(24);
  const auto none = split_alternatives(round.patches[0], {}, &round);
  REQUIRE(none.size() == 10);
  CHECK(none[0] == std::vector<double>{0, 0.25, 0.5, 0.75});
  CHECK(none[1] == std::vector<double>{0.0078, 0.2578, 0.5078, 0.7578});
  CHECK(none[2] == std::vector<double>{0.2422, 0.4922, 0.7422, 0.9922});
  CHECK(none[7] == std::vector<double>{0.0625, 0.3125, 0.5625, 0.8125});
  CHECK(none[9] == std::vector<double>{0.125, 0.375, 0.625, 0.875});
  // A half disc (a 16-gon's half and its diameter): two corners (turning by 101.25 degrees, the
  // others by 22.5), 2 points shared 2+0, 1+1, 0+2, each with 11 moves.
  const double pi = std::acos(-1.0);
  const nurbs::BSplineSurface s =
      test::bilinear({0, 0, 0}, {3, 0, 0}, {0, 3, 0}, {3, 3, 0}, 0, 3, 0, 3);
  std::vector<LoopEdge> half = {{1, 0.5, 1.5, 2.5, 1.5}};
  for (int k = 0; k < 8; ++k)
    half.push_back({k + 2, 1.5 + std::cos(pi * k / 8), 1.5 + std::sin(pi * k / 8),
                    1.5 + std::cos(pi * (k + 1) / 8), 1.5 + std::sin(pi * (k + 1) / 8)});
  const io::PatchFile f = test::face_file(s, {half});
  const auto two = split_alternatives(f.patches[0], {}, &f);
  REQUIRE(two.size() == 33);
  const double line = 2, arc = 16 * std::sin(pi / 16); // the loop: the line, then the arc
  const double total = line + arc;
  auto rounded = [](double x) { return std::round(x * 1e4) / 1e4; };
  CHECK(two[0] == std::vector<double>{rounded(line / 3 / total), rounded(2 * line / 3 / total)});
  CHECK(two[11] ==
        std::vector<double>{rounded(line / 2 / total), rounded((line + arc / 2) / total)});
  CHECK(two[22] == std::vector<double>{rounded((line + arc / 3) / total),
                                       rounded((line + 2 * arc / 3) / total)});
  // Cut there: the corners at the diameter's ends, the points a third and two thirds along the
  // arc (on its edges 2 and 5, two thirds and a third along them; the fractions are rounded).
  TfiOptions o;
  o.ni = 9, o.nj = 7;
  o.region.split_at = two[22];
  const io::Grid g = tfi_grid(f, f.patches[0], o);
  auto on_arc = [&](int edge, double r) {
    const double a0 = pi * edge / 8, a1 = pi * (edge + 1) / 8;
    return Vec3{1.5 + (1 - r) * std::cos(a0) + r * std::cos(a1),
                1.5 + (1 - r) * std::sin(a0) + r * std::sin(a1), 0};
  };
  const std::vector<Vec3> expected = {
      {0.5, 1.5, 0}, {2.5, 1.5, 0}, on_arc(2, 2.0 / 3), on_arc(5, 1.0 / 3)};
  for (const auto& [i, j] : {std::pair{0, 0}, {8, 0}, {8, 6}, {0, 6}}) {
    double nearest = 1e300;
    for (const Vec3& e : expected) nearest = std::min(nearest, distance(g.point(i, j), e));
    CHECK(nearest < 1e-3);
  }
  CHECK(io::grid_folds(g).folded.empty());
  // Not a smooth loop, or split points named: none.
  const io::PatchFile square = test::face_file(
      flat(), {{{1, 0, 0, 2, 0}, {2, 2, 0, 2, 1}, {3, 2, 1, 0, 1}, {4, 0, 1, 0, 0}}});
  CHECK(split_alternatives(square.patches[0], {}, &square).empty());
  FaceRegionOptions named;
  named.split_at = none[1];
  CHECK(split_alternatives(round.patches[0], named, &round).empty());
}
