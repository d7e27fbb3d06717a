#include "surfgrid/core/error.h"
#include "surfgrid/core/parallel.h"
#include "surfgrid/grid/tfi_grid.h"
#include "surfgrid/io/grid_folds.h"
#include "surfgrid/nurbs/evaluate.h"

#include "grid_checks.h"
#include "grid_test_shapes.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

using namespace sg;
using namespace sg::grid;

namespace {

const double kPi = std::acos(-1.0);

io::Grid grid_on(const nurbs::BSplineSurface& s, int ni, int nj, io::PatchFile* keep = nullptr,
                 const std::vector<std::pair<io::Side, std::string>>& dists = {}) {
  io::PatchFile f;
  f.units = "m";
  f.patches.push_back(test::rectangle_patch(s, 3));
  TfiOptions o;
  o.ni = ni, o.nj = nj;
  for (const auto& [side, text] : dists) o.dist[int(side)] = parse_distribution(text);
  io::Grid g = tfi_grid(f, f.patches[0], o);
  if (keep) *keep = f;
  return g;
}

double angle_of(Vec3 p) {
  const double a = std::atan2(p.y, p.x);
  return a < -1e-12 ? a + 2 * kPi : std::max(a, 0.0);
}

} // namespace

TEST_CASE("tfi_grid on the plane x = u^3, y = v^2 is the uniform grid", "[grid]") {
  io::PatchFile f;
  const io::Grid g = grid_on(test::cubic_plane(3.0, 2.0), 13, 9, &f);
  REQUIRE(g.ni == 13);
  REQUIRE(g.nj == 9);
  double worst = 0;
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 13; ++i) {
      worst = std::max(worst, std::abs(g.x[g.index(i, j)] - 3.0 * i / 12));
      worst = std::max(worst, std::abs(g.y[g.index(i, j)] - 2.0 * j / 8));
      CHECK(g.z[g.index(i, j)] == 0.0);
    }
  CHECK(worst < 1e-13);
  // The grid file fields.
  CHECK(g.patch_id == 3);
  CHECK(g.patch_hash == io::patch_hash(f.patches[0]));
  CHECK(g.units == "m");
  CHECK_FALSE(g.periodic_i);
  for (const io::GridSide& s : g.sides) CHECK(s.kind == io::SideKind::line);
  CHECK(g.u[g.index(12, 0)] == 1.0);
  CHECK(test::min_cell_orientation(g) > 0);
}

TEST_CASE("tfi_grid with the parameter distribution gives the parametric grid", "[grid]") {
  const io::Grid g = grid_on(test::cubic_plane(), 5, 4, nullptr,
                             {{io::Side::imin, "param"},
                              {io::Side::imax, "param"},
                              {io::Side::jmin, "param"},
                              {io::Side::jmax, "param"}});
  CHECK(g.u[g.index(2, 1)] == Approx(0.5));
  CHECK(g.x[g.index(2, 1)] == Approx(0.125));
  CHECK(g.y[g.index(2, 1)] == Approx(1.0 / 9));
}

TEST_CASE("tfi_grid stretched sides meet their first and last spacing", "[grid]") {
  // Straight sides: the 3D arc length between nodes is the node distance.
  const io::Grid g = grid_on(test::cubic_plane(3.0, 2.0), 31, 21, nullptr,
                             {{io::Side::jmin, "tanh:first=0.01,last=0.05"},
                              {io::Side::jmax, "tanh:first=0.2"},
                              {io::Side::imin, "tanh:last=0.003"},
                              {io::Side::imax, "tanh:first=0.001,last=0.001"}});
  auto gap = [&](int i0, int j0, int i1, int j1) {
    return distance(g.point(i0, j0), g.point(i1, j1));
  };
  CHECK(gap(0, 0, 1, 0) == Approx(0.01).epsilon(1e-6));
  CHECK(gap(29, 0, 30, 0) == Approx(0.05).epsilon(1e-6));
  CHECK(gap(0, 20, 1, 20) == Approx(0.2).epsilon(1e-6));
  CHECK(gap(0, 19, 0, 20) == Approx(0.003).epsilon(1e-6));
  CHECK(gap(30, 0, 30, 1) == Approx(0.001).epsilon(1e-6));
  CHECK(gap(30, 19, 30, 20) == Approx(0.001).epsilon(1e-6));
  CHECK(test::min_cell_orientation(g) > 0);
}

TEST_CASE("tfi_grid reproduces a bilinear patch", "[grid]") {
  const Vec3 p00{0, 0, 0}, p10{2, 0, 0.3}, p01{0.2, 1, 0}, p11{2.5, 1.5, 1.0};
  const io::Grid g = grid_on(test::bilinear(p00, p10, p01, p11, 1.0, 3.0, -1.0, 0.5), 11, 7);
  double worst = 0;
  for (int j = 0; j < 7; ++j)
    for (int i = 0; i < 11; ++i) {
      const double a = i / 10.0, b = j / 6.0;
      const Vec3 want =
          (1 - a) * (1 - b) * p00 + a * (1 - b) * p10 + (1 - a) * b * p01 + a * b * p11;
      worst = std::max(worst, distance(g.point(i, j), want));
    }
  CHECK(worst < 1e-13);
}

TEST_CASE("tfi_grid on a cylinder is periodic in i with arc-length uniform circles", "[grid]") {
  const nurbs::BSplineSurface s = test::cylinder(1.5, 2.0);
  const io::Grid g = grid_on(s, 25, 5);
  CHECK(g.periodic_i);
  CHECK_FALSE(g.periodic_j);
  CHECK(g.sides[int(io::Side::imin)].kind == io::SideKind::periodic);
  CHECK(g.sides[int(io::Side::imax)].kind == io::SideKind::periodic);
  CHECK(g.sides[int(io::Side::jmin)].kind == io::SideKind::line);
  CHECK(test::seam_gap_i(g) < 1e-12);
  double worst = 0;
  for (int j : {0, 4})
    for (int i = 1; i < 24; ++i) {
      const double step = angle_of(g.point(i, j)) - angle_of(g.point(i - 1, j));
      worst = std::max(worst, std::abs(step - 2 * kPi / 24) / (2 * kPi / 24));
    }
  CHECK(worst < 1e-6);
  CHECK(test::max_surface_distance(g, s) < 1e-10);
}

TEST_CASE("tfi_grid on a cone: the apex is a collapsed side", "[grid]") {
  const nurbs::BSplineSurface s = test::cone(1.0, 3.0);
  const io::Grid g = grid_on(s, 21, 9);
  CHECK(g.periodic_i);
  CHECK(g.sides[int(io::Side::jmax)].kind == io::SideKind::degenerate);
  CHECK(g.sides[int(io::Side::jmin)].kind == io::SideKind::line);
  CHECK(test::row_spread(g, 8) < 1e-14);
  CHECK(distance(g.point(5, 8), {0, 0, 3}) < 1e-14);
  CHECK(test::seam_gap_i(g) < 1e-12);
  // Generators are straight: uniform arc length along them is uniform in height.
  for (int j = 0; j < 9; ++j) CHECK(g.z[g.index(0, j)] == Approx(3.0 * j / 8).margin(1e-12));
  CHECK(test::max_surface_distance(g, s) < 1e-10);
  CHECK(test::min_cell_orientation(g) > 0);
}

TEST_CASE("tfi_grid on half a cone: degenerate, not periodic", "[grid]") {
  io::PatchFile f;
  f.patches.push_back(test::rectangle_patch(test::cone(1.0, 1.0)));
  f.patches[0].u_max = 0.5;
  TfiOptions o;
  o.ni = 11, o.nj = 6;
  const io::Grid g = tfi_grid(f, f.patches[0], o);
  CHECK_FALSE(g.periodic_i);
  CHECK(g.sides[int(io::Side::jmax)].kind == io::SideKind::degenerate);
  CHECK(g.sides[int(io::Side::imin)].kind == io::SideKind::line);
  CHECK(g.y[g.index(10, 0)] == Approx(0.0).margin(1e-14));
  CHECK(g.x[g.index(10, 0)] == Approx(-1.0));
  CHECK(g.x[g.index(5, 0)] == Approx(0.0).margin(1e-12)); // arc-length midpoint at 90 degrees
}

TEST_CASE("tfi_grid on a hemisphere: the pole is a collapsed side", "[grid]") {
  const double radius = 2.0;
  const nurbs::BSplineSurface s = test::hemisphere(radius);
  const io::Grid g = grid_on(s, 17, 11);
  CHECK(g.periodic_i);
  CHECK(g.sides[int(io::Side::jmax)].kind == io::SideKind::degenerate);
  CHECK(test::row_spread(g, 10) < 1e-14);
  CHECK(distance(g.point(3, 10), {0, 0, radius}) < 1e-14);
  // Meridians at uniform latitude steps (arc length), the equator at uniform longitude.
  for (int j = 0; j < 11; ++j)
    CHECK(std::asin(std::clamp(g.z[g.index(4, j)] / radius, -1.0, 1.0)) ==
          Approx(0.5 * kPi * j / 10).margin(1e-7));
  for (int j = 0; j < 11; ++j)
    for (int i = 0; i < 17; ++i) CHECK(norm(g.point(i, j)) == Approx(radius).epsilon(1e-13));
  CHECK(test::seam_gap_i(g) < 1e-12);
  CHECK(test::max_surface_distance(g, s) < 1e-10);
}

TEST_CASE("tfi_grid on a torus is periodic in i and j", "[grid]") {
  const nurbs::BSplineSurface s = test::torus(3.0, 1.0);
  const io::Grid g = grid_on(s, 33, 17);
  CHECK(g.periodic_i);
  CHECK(g.periodic_j);
  for (const io::GridSide& side : g.sides) CHECK(side.kind == io::SideKind::periodic);
  CHECK(test::seam_gap_i(g) < 1e-12);
  CHECK(test::seam_gap_j(g) < 1e-12);
  CHECK(test::max_surface_distance(g, s) < 1e-10);
  CHECK(test::min_cell_orientation(g) > 0);
}

TEST_CASE("tfi_grid on a surface closed in v only runs i along v", "[grid]") {
  // The cylinder with u and v swapped: closed in v.
  const nurbs::BSplineSurface c = test::cylinder(1.0, 1.0);
  nurbs::BSplineSurface t = c;
  std::swap(t.degree_u, t.degree_v);
  std::swap(t.poles_u, t.poles_v);
  std::swap(t.knots_u, t.knots_v);
  for (int j = 0; j < c.poles_v; ++j)
    for (int i = 0; i < c.poles_u; ++i) {
      t.poles[j + t.poles_u * i] = c.poles[i + c.poles_u * j];
      t.weights[j + t.poles_u * i] = c.weights[i + c.poles_u * j];
    }
  const io::Grid g = grid_on(t, 13, 4);
  CHECK(g.periodic_i);
  CHECK(test::seam_gap_i(g) < 1e-12);
  CHECK(g.v[g.index(6, 0)] == Approx(0.5).margin(1e-9)); // i along v
  CHECK(g.u[g.index(0, 3)] == 0.0);                      // j along -u
  CHECK(test::min_cell_orientation(g) > 0);
  CHECK(test::max_surface_distance(g, t) < 1e-10);
}

TEST_CASE("tfi_grid refuses a size below 2", "[grid]") {
  io::PatchFile f;
  f.patches.push_back(test::rectangle_patch(test::cubic_plane()));
  TfiOptions o;
  o.ni = 1, o.nj = 5;
  CHECK_THROWS_AS(tfi_grid(f, f.patches[0], o), Error);
}

TEST_CASE("tfi_grid results scale with the model (1e-6 and 1e6)", "[grid]") {
  for (double scale : {1e-6, 1.0, 1e6}) {
    INFO("scale " << scale);
    std::ostringstream spec;
    spec.precision(17);
    spec << "tanh:first=" << 0.01 * scale;
    const io::Grid g = grid_on(test::cubic_plane(3.0 * scale, 2.0 * scale), 21, 11, nullptr,
                               {{io::Side::jmin, spec.str()}, {io::Side::jmax, spec.str()}});
    CHECK(distance(g.point(0, 0), g.point(1, 0)) / scale == Approx(0.01).epsilon(1e-6));
    double worst = 0;
    for (int j = 0; j < 11; ++j)
      for (int i = 0; i < 21; ++i)
        worst = std::max(worst, std::abs(g.y[g.index(i, j)] / scale - 2.0 * j / 10));
    CHECK(worst < 1e-13);
    // The straight lines joining equal distributions are x = const: the columns stay straight.
    for (int j = 1; j < 11; ++j)
      CHECK(g.x[g.index(7, j)] == Approx(g.x[g.index(7, 0)]).epsilon(1e-13));
  }
}

TEST_CASE("grid_folds finds cells turned over in (u,v) against the rest", "[grid]") {
  io::Grid g = grid_on(test::cubic_plane(), 6, 5);
  CHECK(io::grid_folds(g).folded.empty());
  CHECK(io::describe_folds(io::grid_folds(g), g).empty());
  // Swap two interior nodes' (u,v): the cells around them turn over against the others.
  std::swap(g.u[g.index(2, 2)], g.u[g.index(3, 2)]);
  const auto folds = io::grid_folds(g);
  CHECK(folds.folded.size() >= 2);
  CHECK(folds.folded.size() <= 4);
  CHECK(io::describe_folds(folds, g).find("of 20 cells folded") != std::string::npos);
  // Mirrored in u, every cell alike: consistently oriented, not folded.
  io::Grid m = grid_on(test::cubic_plane(), 6, 5);
  for (double& u : m.u) u = 1.0 - u;
  CHECK(io::grid_folds(m).folded.empty());
}

TEST_CASE("grid_folds gives the same lists however its rows are run", "[grid]") {
  // 60x50 nodes: folds and a degenerate cell in different rows.
  io::Grid g = grid_on(test::cubic_plane(), 60, 50);
  for (int j : {3, 20, 37, 47}) std::swap(g.u[g.index(10 + j / 2, j)], g.u[g.index(11 + j / 2, j)]);
  const int a = g.index(30, 25), b = g.index(31, 25);
  g.x[b] = g.x[a], g.y[b] = g.y[a], g.z[b] = g.z[a]; // merged nodes: degenerate cells
  const io::GridFolds one = io::grid_folds(g);
  REQUIRE(one.folded.size() >= 4); // at least one cell per swap
  REQUIRE(!one.degenerate.empty());
  // Chunks of 7 rows from the last one back, and chunks of 3 rows on 3 threads.
  const io::RowRunner backwards = [](int rows, const std::function<void(int, int)>& f) {
    for (int e = rows; e > 0; e -= 7) f(std::max(0, e - 7), e);
  };
  const io::RowRunner threads = [](int rows, const std::function<void(int, int)>& f) {
    parallel_blocks(size_t(rows), 3, 3, [&](size_t, size_t jb, size_t je) { f(int(jb), int(je)); });
  };
  for (const io::RowRunner& run : {backwards, threads}) {
    const io::GridFolds many = io::grid_folds(g, io::kDegenerateTolerance, run);
    REQUIRE(many.folded.size() == one.folded.size());
    REQUIRE(many.degenerate.size() == one.degenerate.size());
    for (size_t k = 0; k < one.folded.size(); ++k) {
      CHECK(many.folded[k].i == one.folded[k].i);
      CHECK(many.folded[k].j == one.folded[k].j);
    }
    CHECK(many.is_degenerate == one.is_degenerate);
  }
}
