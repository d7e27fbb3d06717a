#include "surfgrid/grid/side_path.h"
#include "surfgrid/nurbs/evaluate.h"

#include "grid_test_shapes.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace sg;
using namespace sg::grid;

TEST_CASE("SidePath length on x = u^3 is the chord, and s_at_length inverts length_at", "[grid]") {
  const nurbs::BSplineSurface plane = test::cubic_plane(2.0, 1.0);
  const SidePath path = SidePath::line(plane, {0, 0.5}, {1, 0.5});
  CHECK(path.length() == Approx(2.0).epsilon(1e-13));
  for (double x : {0.001, 0.3, 1.0, 1.999}) {
    const double s = path.s_at_length(x);
    CHECK(path.point(s).x == Approx(x).epsilon(1e-12));
    CHECK(std::cbrt(x / 2.0) == Approx(s).epsilon(1e-12));
  }
}

TEST_CASE("SidePath chains pcurves with shares proportional to 3D length", "[grid]") {
  const io::PatchFile f =
      test::face_file(test::cubic_plane(), {{{1, 0, 0, 0.5, 0}, {2, 0.5, 0, 1, 0}}});
  const io::Patch& p = f.patches[0];
  const SidePath path = SidePath::curves(p, {{0, 0, 0, 1}, {0, 1, 0, 1}});
  // 3D lengths: 0.125 and 0.875.
  CHECK(path.length() == Approx(1.0).epsilon(1e-13));
  const SidePath::Point q = path.at(0.125);
  CHECK(q.u == Approx(0.5).epsilon(1e-14));
  // Inside the second piece s is linear in its pcurve parameter: u = 0.5 + 0.5 (s - 0.125) / 0.875.
  CHECK(path.point(0.5).x == Approx(std::pow(0.5 + 0.5 * (0.375 / 0.875), 3)).epsilon(1e-12));
  CHECK(path.nearest(nurbs::surface_point(p.surface, 0.8, 0.0), 0.5) ==
        Approx(0.125 + 0.875 * 0.6).epsilon(1e-10));
}
