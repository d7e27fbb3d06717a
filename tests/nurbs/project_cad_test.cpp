// project_point on real B-spline faces with C0 creases, imported by sg-import: every node of a
// 41 x 41 parameter grid lies on the surface and must project back to itself.
// cone_bspline.igs: rational quadratic arcs joined at double knots (S_u vanishes on one side of
// each), degree 1 around; k1_alias_nurbs.stp: a degree-1 staircase of 19 spans and bicubic
// faces with collapsed edges. Skipped, with a warning, when sg-import is not built.
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/project.h"
#include "test_support.h"

#include <catch2/catch.hpp>

using namespace sg;
using namespace sg::nurbs;

namespace {

void check_file(const std::string& cad) {
  if (!test::file_exists(test::tool_path("sg-import"))) {
    test::skip("sg-import is not built in this build directory: " + cad + " not checked");
    return;
  }
  if (!test::have_shared({("cad/" + cad).c_str()})) return;
  test::TempDir dir;
  const std::string out = dir.file("p.nurbs.json");
  const test::ToolRun run = test::run_command(test::tool_path("sg-import") + " " +
                                              test::shared_path("cad/" + cad) + " -o " + out);
  REQUIRE(run.exit_code == 0);
  const io::PatchFile file = io::read_patch_file(out);
  REQUIRE(!file.patches.empty());
  for (const io::Patch& patch : file.patches) {
    const BSplineSurface& s = patch.surface;
    const double size = bounding_box_diagonal(s.poles);
    int bad = 0;
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 40; ++j) {
        const double u = s.u_first() + (s.u_last() - s.u_first()) * i / 40.0;
        const double v = s.v_first() + (s.v_last() - s.v_first()) * j / 40.0;
        const Vec3 p = surface_point(s, u, v);
        const SurfaceProjection r = project_point(s, p);
        if (!(r.converged && r.distance <= 1e-9 * size)) {
          if (++bad <= 3) {
            INFO(cad << " patch " << patch.id << " (" << u << ", " << v << ") -> (" << r.u << ", "
                     << r.v << ") distance " << r.distance << " converged " << r.converged);
            CHECK(r.converged);
            CHECK(r.distance <= 1e-9 * size);
          }
        }
      }
    INFO(cad << " patch " << patch.id);
    CHECK(bad == 0);
  }
  // The node of the report: cone patch 1 at (0.567, 0.2), on the surface, was 7200 units off.
  if (cad == "cone_bspline.igs") {
    const BSplineSurface& s = file.patches[0].surface;
    const Vec3 p = surface_point(s, 0.567, 0.2);
    const SurfaceProjection r = project_point(s, p);
    CHECK(r.converged);
    CHECK(r.distance <= 1e-9 * bounding_box_diagonal(s.poles));
  }
}

} // namespace

TEST_CASE("project_point on imported faces with creases: cone_bspline.igs", "[nurbs]") {
  check_file("cone_bspline.igs");
}

TEST_CASE("project_point on imported faces with creases: k1_alias_nurbs.stp", "[nurbs]") {
  check_file("k1_alias_nurbs.stp");
}
