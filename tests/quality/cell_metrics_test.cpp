// cell_metrics: the per-cell and per-node metrics of whole grids against exact answers, and
// folded / degenerate cells located.
#include "surfgrid/quality/cell_metric_fields.h"
#include "surfgrid/quality/cell_metrics.h"
#include "surfgrid/quality/verdict_quad.h"

#include "grid_fixtures.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

using namespace sg;
using namespace sg::quality;

TEST_CASE("cell_metrics uniform rectangle grid: exact values everywhere", "[quality]") {
  // 5 x 4 nodes over 8 x 3: cells 2 x 1, s_xi = (2,0), s_eta = (0,1).
  auto g = test::make_grid(5, 4, [](double s, double t) { return Vec3{8 * s, 3 * t, 0}; });
  const auto m = cell_metrics(g);
  REQUIRE(m.cells_i == 4);
  REQUIRE(m.cells_j == 3);
  for (size_t c = 0; c < m.cell_count(); ++c) {
    CHECK(m.jacobian[c] == Approx(2));
    CHECK(m.scaled_jacobian[c] == Approx(1));
    CHECK(m.area[c] == Approx(2));
    CHECK(m.aspect_ratio[c] == Approx(0.5 * 2 * 6 / 4)); // Verdict's: 1.5 for a 2:1 rectangle
    CHECK(m.orthogonality[c] == Approx(0).margin(1e-12));
    CHECK(m.equiangle_skew[c] == Approx(0).margin(1e-12));
    CHECK(m.area_ratio_i[c] == Approx(1));
    CHECK(m.area_ratio_j[c] == Approx(1));
    CHECK(m.length_ratio[c] == Approx(2));
    CHECK(m.conformality_angle[c] == Approx(0).margin(1e-15));
    CHECK(m.conformality_length[c] == Approx(0).margin(1e-15)); // F = 1/2 exactly
    CHECK(m.param_jacobian[c] == Approx(1.0 / 4 / 3));
  }
  CHECK(m.mean_aspect_ratio == Approx(0.5));
  for (double d : m.node_orthogonality) CHECK(d == Approx(0).margin(1e-12));
  CHECK(m.folded_cells.empty());
  CHECK(m.degenerate_cells.empty());
  CHECK(m.surface_distance_centre.empty());
}

TEST_CASE("cell_metrics sheared grid: orthogonality, conformality and boundary angles",
          "[quality]") {
  // x = s + t tan(30deg), y = t: every corner 60 or 120 degrees; the eta lines lean 30 degrees
  // from the normal of the jmin/jmax boundaries, and the xi lines lean 30 degrees from the normal
  // of the imin/imax boundaries.
  const double k = std::tan(M_PI / 6);
  auto g = test::make_grid(4, 4, [k](double s, double t) { return Vec3{s + k * t, t, 0}; });
  const auto m = cell_metrics(g);
  const double cos60 = 0.5;
  for (size_t c = 0; c < m.cell_count(); ++c) {
    CHECK(m.orthogonality[c] == Approx(30));
    CHECK(m.equiangle_skew[c] == Approx(30.0 / 90));
    CHECK(m.conformality_angle[c] == Approx(k / std::sqrt(1 + k * k))); // cos 60 deg
    CHECK(m.conformality_angle[c] == Approx(cos60));
    CHECK(m.scaled_jacobian[c] == Approx(std::sin(M_PI / 3)));
  }
  for (double d : m.node_orthogonality) CHECK(d == Approx(30));
}

TEST_CASE("cell_metrics area ratios on a geometric stretching", "[quality]") {
  // Column widths 1, 2, 4, 8: each cell's area ratio to an i neighbour is 2; none in j.
  std::vector<double> xs = {0, 1, 3, 7, 15};
  auto g = test::make_grid(5, 3, [&](double s, double t) {
    return Vec3{xs[size_t(std::lround(s * 4))], 2 * t, 0};
  });
  const auto m = cell_metrics(g);
  for (int j = 0; j < m.cells_j; ++j)
    for (int i = 0; i < m.cells_i; ++i) {
      const int c = m.cell_index(i, j);
      CHECK(m.area_ratio_i[c] == Approx(2));
      CHECK(m.area_ratio_j[c] == Approx(1));
      CHECK(m.length_ratio[c] == Approx((xs[i + 1] - xs[i]) / 1.0));
    }
  // F = mean |s_eta|/|s_xi| = (1 + 1/2 + 1/4 + 1/8)/4; deviation of cell 0: |F*1 - 1|/1.
  const double f = (1 + 0.5 + 0.25 + 0.125) / 4;
  CHECK(m.mean_aspect_ratio == Approx(f));
  CHECK(m.conformality_length[m.cell_index(0, 0)] == Approx(std::fabs(f - 1)));
  CHECK(m.conformality_length[m.cell_index(3, 1)] == Approx(std::fabs(8 * f - 1)));
}

TEST_CASE("cell_metrics growth ratio: size ratio along each grid line", "[quality]") {
  // Column widths 1, 2, 4 (ratio 2 in i); one row of cells first, then rows of heights 1, 3.
  std::vector<double> xs = {0, 1, 3, 7};
  auto one_row = test::make_grid(4, 2, [&](double s, double t) {
    return Vec3{xs[size_t(std::lround(s * 3))], 5 * t, 0};
  });
  const auto m = cell_metrics(one_row);
  for (size_t c = 0; c < m.cell_count(); ++c) CHECK(m.growth_ratio[c] == Approx(2));

  std::vector<double> ys = {0, 1, 4};
  auto two_rows = test::make_grid(4, 3, [&](double s, double t) {
    return Vec3{xs[size_t(std::lround(s * 3))], ys[size_t(std::lround(t * 2))], 0};
  });
  const auto m2 = cell_metrics(two_rows);
  for (size_t c = 0; c < m2.cell_count(); ++c) CHECK(m2.growth_ratio[c] == Approx(3));

  // Uniform in j and in i: 1 everywhere, whatever the aspect ratio.
  auto uniform = test::make_grid(5, 4, [](double s, double t) { return Vec3{8 * s, 3 * t, 0}; });
  const auto m3 = cell_metrics(uniform);
  for (double r : m3.growth_ratio) CHECK(r == Approx(1));
}

TEST_CASE("cell_metrics periodic grid wraps area ratios across the seam", "[quality]") {
  // A cylinder with unequal angular steps: the seam cells (0 and last) are neighbours.
  const int ni = 9;
  auto g = test::make_grid(ni, 3, [](double s, double t) {
    const double a = 2 * M_PI * (s + 0.05 * std::sin(2 * M_PI * s));
    return Vec3{std::cos(a), std::sin(a), t};
  });
  g.periodic_i = true;
  const auto m = cell_metrics(g);
  const double a0 = std::fabs(m.area[m.cell_index(0, 0)]);
  const double a_last = std::fabs(m.area[m.cell_index(ni - 2, 0)]);
  const double a1 = std::fabs(m.area[m.cell_index(1, 0)]);
  const double expected = std::max({a0 / a_last, a_last / a0, a0 / a1, a1 / a0});
  CHECK(m.area_ratio_i[m.cell_index(0, 0)] == Approx(expected));
  g.periodic_i = false;
  const auto open = cell_metrics(g);
  CHECK(open.area_ratio_i[open.cell_index(0, 0)] == Approx(std::max(a0 / a1, a1 / a0)));
}

TEST_CASE("cell_metrics folded grid: flipped and non-convex cells are located", "[quality]") {
  // 4 x 4 nodes on the unit square; node (1,1) is dragged past node (2,2). The oracle is the
  // 2D geometry: a cell is folded if one of its corner cross products (z) is negative.
  auto g = test::make_grid(4, 4, [](double s, double t) { return Vec3{3 * s, 3 * t, 0}; });
  test::set_point(g, 1, 1, {2.4, 2.5, 0});
  const auto m = cell_metrics(g);
  std::set<std::pair<int, int>> expected, found;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const QuadCorners p = {g.point(i, j), g.point(i + 1, j), g.point(i + 1, j + 1),
                             g.point(i, j + 1)};
      for (int k = 0; k < 4; ++k)
        if (cross(p[(k + 1) % 4] - p[k], p[(k + 3) % 4] - p[k]).z < 0) expected.insert({i, j});
    }
  for (const auto& c : m.folded_cells) found.insert({c.i, c.j});
  REQUIRE(!expected.empty());
  CHECK(found == expected);
  // The cell (1,1) with the dragged corner flipped over entirely (all four corners clockwise):
  // Verdict's Jacobian alone does not see that (it is relative to the cell's own normal), the
  // neighbour and (u,v) checks do.
  CHECK(found.count({1, 1}) == 1);
  CHECK(m.param_jacobian[m.cell_index(0, 0)] > 0);
}

TEST_CASE("cell_metrics degenerate side: a cone apex", "[quality]") {
  auto g = test::make_grid(7, 4, [](double s, double t) {
    const double a = M_PI * s, r = 1 - t;
    return Vec3{r * std::cos(a), r * std::sin(a), t};
  });
  const auto m = cell_metrics(g);
  REQUIRE(m.degenerate_cells.size() == 6);
  for (const auto& c : m.degenerate_cells) CHECK(c.j == 2);
  CHECK(m.folded_cells.empty());
  // Their Jacobian and angle metrics are rounding beside the collapsed edge: left out (NaN), so
  // that min.scaled_jacobian speaks of the real cells; the other metrics stay finite.
  for (int i = 0; i < 6; ++i) {
    const int c = m.cell_index(i, 2);
    CHECK(std::isnan(m.scaled_jacobian[c]));
    CHECK(std::isnan(m.jacobian[c]));
    CHECK(std::isnan(m.equiangle_skew[c]));
    CHECK(std::isfinite(m.area[c]));
  }
  for (int i = 0; i < 6; ++i) CHECK(m.scaled_jacobian[m.cell_index(i, 0)] > 0.5);
}

TEST_CASE("cell_metrics pole whose nodes differ by rounding: degenerate, not folded", "[quality]") {
  // A sphere cap gridded to its pole, the pole's nodes 1e-15 apart (what evaluating a patch at a
  // collapsed edge gives): the pole cells' corner areas there have random signs of 1e-30.
  auto g = test::make_grid(9, 6, [](double s, double t) {
    const double a = 2 * M_PI * s, polar = 0.5 * (1 - t);
    return Vec3{std::sin(polar) * std::cos(a), std::sin(polar) * std::sin(a), std::cos(polar)};
  });
  for (int i = 0; i < 9; ++i)
    test::set_point(g, i, 5, {1e-15 * std::cos(7.0 * i), 1e-15 * std::sin(3.0 * i), 1.0});
  const auto m = cell_metrics(g);
  CHECK(m.folded_cells.empty());
  CHECK(m.degenerate_cells.size() == 8);
  double smallest = 1;
  for (double v : m.scaled_jacobian)
    if (std::isfinite(v)) smallest = std::min(smallest, v);
  CHECK(smallest > 0.3);
}

TEST_CASE("cell_metrics rejects malformed grids", "[quality]") {
  auto g = test::make_grid(3, 3, [](double s, double t) { return Vec3{s, t, 0}; });
  g.x[4] = std::nan("");
  CHECK_THROWS_WITH(cell_metrics(g), Catch::Contains("node (1,1)"));
  g.x.pop_back();
  CHECK_THROWS(cell_metrics(g));
  io::Grid line = test::make_grid(2, 2, [](double s, double t) { return Vec3{s, t, 0}; });
  line.nj = 1;
  CHECK_THROWS(cell_metrics(line));
}

TEST_CASE("cell_metric_fields names every metric and flags folds", "[quality]") {
  auto g = test::curved_grid(6, 5);
  const Vec3 a = g.point(2, 2), b = g.point(3, 2);
  test::set_point(g, 2, 2, b); // swapping two nodes along i flips the cells between them
  test::set_point(g, 3, 2, a);
  const auto fields = cell_metric_fields(g);
  const auto m = cell_metrics(g);
  std::set<std::string> names;
  for (const auto& [name, values] : fields) {
    names.insert(name);
    CHECK(values.size() == 5u * 4u);
  }
  for (const char* name :
       {"jacobian", "scaled_jacobian", "skew", "aspect_ratio", "taper", "warpage", "stretch",
        "condition", "area", "equiangle_skew", "orthogonality", "area_ratio_i", "area_ratio_j",
        "length_ratio", "conformality_angle", "conformality_length", "param_jacobian", "folded",
        "degenerate"})
    CHECK(names.count(name) == 1);
  const auto& folded = std::find_if(fields.begin(), fields.end(), [](const auto& f) {
                         return f.first == "folded";
                       })->second;
  double flagged = 0;
  for (double f : folded) flagged += f;
  CHECK(flagged == double(m.folded_cells.size()));
  CHECK(flagged > 0);
}

TEST_CASE("cell_metrics node_orthogonality at a boundary: grid line vs boundary normal",
          "[quality]") {
  // Rows j = 0, 1, 2 at y = 0, 1, 2; the nodes of row 1 shifted by d in x. At a jmin node the
  // line to row 1 is (d, 1) and the boundary normal (0, 1): deviation atan(d) exactly. The
  // interior nodes of row 1 see s_xi = (2,0), s_eta = (0,2): orthogonal.
  const double d = 0.3;
  auto g = test::make_grid(5, 3, [&](double s, double t) {
    const int j = int(std::lround(2 * t));
    return Vec3{4 * s + (j == 1 ? d : 0.0), 2 * t, 0};
  });
  const auto m = cell_metrics(g);
  const double lean = std::atan(d) * 180 / M_PI;
  for (int i = 1; i < 4; ++i) {
    CHECK(m.node_orthogonality[g.index(i, 0)] == Approx(lean));
    CHECK(m.node_orthogonality[g.index(i, 2)] == Approx(lean));
    CHECK(m.node_orthogonality[g.index(i, 1)] == Approx(0).margin(1e-12));
  }
  // Corner (0,0): both differences one-sided, (1,0) and (d,1): again atan(d) from normal.
  CHECK(m.node_orthogonality[g.index(0, 0)] == Approx(lean));
  // The cells: corner angles 90 -+ lean.
  CHECK(m.orthogonality[m.cell_index(1, 0)] == Approx(lean));
}
