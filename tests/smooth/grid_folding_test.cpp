// find_folded_cell on merged nodes: a zero-length edge away from a collapsed side is a
// degenerate cell and must be reported (sg-smooth then exits 4), never skipped as a pole is.
#include "smooth_test_support.h"

#include "surfgrid/smooth/grid_folding.h"

#include <catch2/catch.hpp>

using namespace sg;
using namespace sg::smooth;

TEST_CASE("find_folded_cell: merged nodes on a side are a collapsed cell, not a pole", "[smooth]") {
  const io::Patch patch = test::make_patch(test::distorted_plane());
  io::Grid g = test::grid_from_uv(patch, 9, 7, [](int i, int j) {
    return test::UV{i / 8.0, j / 6.0};
  });
  REQUIRE_FALSE(find_folded_cell(patch.surface, g).folded);
  // Slide boundary node (4,0) onto (5,0), as a sliding side that bunches its nodes does: both
  // Jacobians of the cells beside it stay >= 0 at every corner with edges of nonzero length.
  g.u[g.index(4, 0)] = g.u[g.index(5, 0)];
  g.v[g.index(4, 0)] = g.v[g.index(5, 0)];
  test::evaluate_points(patch, g);
  const FoldReport f = find_folded_cell(patch.surface, g);
  INFO(f.describe());
  CHECK(f.folded);
  CHECK(f.jacobian == "edge_length");
  CHECK(f.i == 4);
  CHECK(f.j == 0);
  CHECK(f.value == 0);
  CHECK(f.describe().find("nodes merged") != std::string::npos);
}

TEST_CASE("find_folded_cell: a side declared degenerate may have zero-length edges", "[smooth]") {
  const io::Patch patch = test::make_patch(test::distorted_plane());
  // Side jmin collapsed onto its middle node in (u,v) (a pole of this grid, not of the surface).
  io::Grid g = test::grid_from_uv(patch, 9, 7, [](int i, int j) {
    const double t = j / 6.0;
    return test::UV{0.5 + (i / 8.0 - 0.5) * (0.05 + 0.95 * t), t};
  });
  for (int i = 0; i < 9; ++i) g.u[g.index(i, 0)] = 0.5;
  test::evaluate_points(patch, g);
  g.sides[size_t(io::Side::jmin)].kind = io::SideKind::degenerate;
  const FoldReport f = find_folded_cell(patch.surface, g);
  INFO(f.describe());
  CHECK_FALSE(f.folded);
}

TEST_CASE("find_folded_cell: the node normals a caller gives are the ones it judges by",
          "[smooth]") {
  const io::Patch patch = test::make_patch(test::distorted_plane());
  const io::Grid g = test::grid_from_uv(patch, 9, 7, [](int i, int j) {
    return test::UV{i / 8.0, j / 6.0};
  });
  const nurbs::SurfaceGridEvaluator surface(patch.surface);
  std::vector<Vec3> normal(g.node_count());
  nurbs::SpanHint hint;
  for (size_t k = 0; k < normal.size(); ++k)
    normal[k] = fold_node_normal(surface.evaluate(g.u[k], g.v[k], hint));
  CHECK_FALSE(find_folded_cell(patch.surface, g, &surface, 2, &normal).folded);
  // Normals against the surface's: the corners' mean overrules the centre's, and every cell's
  // surface Jacobian is negative against it.
  for (Vec3& n : normal) n = -n;
  const FoldReport f = find_folded_cell(patch.surface, g, &surface, 2, &normal);
  INFO(f.describe());
  CHECK(f.folded);
  CHECK(f.jacobian == "surface_jacobian");
  CHECK(f.i == 0);
  CHECK(f.j == 0);
}
