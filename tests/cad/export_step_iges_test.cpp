// export_step_iges: import -> export STEP and IGES -> re-import gives the same surfaces.
#include "surfgrid/cad/export_step_iges.h"
#include "surfgrid/cad/import_step_iges.h"
#include "surfgrid/core/error.h"
#include "surfgrid/nurbs/evaluate.h"
#include "test_support.h"

#include <catch2/catch.hpp>

using namespace sg;

namespace {

double model_size(const io::PatchFile& f) {
  std::vector<Vec3> all;
  for (const auto& p : f.patches)
    all.insert(all.end(), p.surface.poles.begin(), p.surface.poles.end());
  return nurbs::bounding_box_diagonal(all);
}

// Max distance between the two files' surfaces at the same (u,v), 10 x 10 per patch domain.
double surface_gap(const io::PatchFile& a, const io::PatchFile& b) {
  REQUIRE(a.patches.size() == b.patches.size());
  double gap = 0;
  for (size_t k = 0; k < a.patches.size(); ++k) {
    const io::Patch& p = a.patches[k];
    const io::Patch& q = b.patches[k];
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        const double u = p.u_min + (p.u_max - p.u_min) * i / 9.0;
        const double v = p.v_min + (p.v_max - p.v_min) * j / 9.0;
        gap = std::max(gap, distance(nurbs::surface_point(p.surface, u, v),
                                     nurbs::surface_point(q.surface, u, v)));
      }
  }
  return gap;
}

void round_trip(const std::string& name, cad::CadFormat format, const std::string& unit = "mm") {
  INFO(name << (format == cad::CadFormat::step ? " step" : " iges") << " " << unit);
  test::TempDir dir;
  cad::ImportOptions options;
  options.unit = unit;
  const auto first = cad::import_step_iges(test::shared_path("cad/" + name), options);
  const std::string out = dir.file(format == cad::CadFormat::step ? "out.stp" : "out.igs");
  cad::export_step_iges(first.patches, out, format);
  const auto second = cad::import_step_iges(out, options);
  REQUIRE(second.patches.patches.size() == first.patches.patches.size());
  const double size = model_size(first.patches);
  CHECK(surface_gap(first.patches, second.patches) <= 1e-9 * size);
  size_t loops_a = 0, loops_b = 0;
  for (const auto& p : first.patches.patches) loops_a += p.loops.size();
  for (const auto& p : second.patches.patches) loops_b += p.loops.size();
  CHECK(loops_a == loops_b);
  // Shared edges stay shared through STEP (solids: the same edge count). OpenCASCADE's
  // reader may split an edge of unconnected faces (fuselage_sw_pygeo.igs: 66 -> 67).
  if (format == cad::CadFormat::step && name.find(".stp") != std::string::npos)
    CHECK(second.patches.edges.size() == first.patches.edges.size());
  CHECK(second.patches.edges.size() >= first.patches.edges.size());
}

} // namespace

TEST_CASE("export_step_iges round trip through STEP and IGES", "[cad]") {
  for (const std::string name :
       {"screw_occt.stp", "torus_face.stp", "spheres_unbound.stp", "wing_c172_pygeo.igs",
        "fuselage_sw_pygeo.igs", "torus_bspline.igs", "plate_holes.stp"}) {
    round_trip(name, cad::CadFormat::step);
    round_trip(name, cad::CadFormat::iges);
  }
  round_trip("screw_occt.stp", cad::CadFormat::step, "m");
  round_trip("screw_occt.stp", cad::CadFormat::iges, "in");
}

TEST_CASE("export_step_iges writes untrimmed patches over their domain", "[cad]") {
  test::TempDir dir;
  io::PatchFile file;
  io::Patch p;
  p.id = 1;
  nurbs::BSplineSurface& s = p.surface;
  s.degree_u = s.degree_v = 2;
  s.poles_u = s.poles_v = 3;
  s.knots_u = s.knots_v = {0, 0, 0, 1, 1, 1};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      s.poles.push_back({double(i), double(j), double((i - 1) * (j - 1))});
  p.u_min = 0.25;
  p.u_max = 1;
  p.v_min = 0;
  p.v_max = 0.5;
  file.patches.push_back(p);
  cad::export_step_iges(file, dir.file("a.stp"), cad::CadFormat::step);
  const auto back = cad::import_step_iges(dir.file("a.stp"));
  REQUIRE(back.patches.patches.size() == 1);
  const auto& q = back.patches.patches[0];
  CHECK(q.u_min == Approx(0.25).margin(1e-12));
  CHECK(q.v_max == Approx(0.5).margin(1e-12));
  CHECK(distance(nurbs::surface_point(q.surface, 0.6, 0.3), nurbs::surface_point(s, 0.6, 0.3)) <
        1e-12);
  CHECK_THROWS_AS(cad::export_step_iges(file, dir.file("missing/dir/a.stp"), cad::CadFormat::step),
                  Error);
  CHECK(!test::file_exists(dir.file("missing/dir/a.stp")));
}
