// sg-tfi on real CAD faces: sg-import turns ../shared/cad models into patch files, sg-tfi grids
// them, and the grids are checked against the patch file independently (closest-point projection
// onto the surface by OpenCASCADE, onto the edges' 3D curves by libs/nurbs). Skipped with a WARN if
// sg-import is not built.
#include "surfgrid/grid/face_region.h"
#include "surfgrid/grid/tfi_grid.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/grid_folds.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/project.h"
#include "surfgrid/quality/verdict_quad.h"

#include "grid_checks.h"
#include "occt_distance.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

using namespace sg;

namespace {

// The patch file of a model, imported once per test run; empty if sg-import is not built.
std::string imported(const std::string& model) {
  static std::unique_ptr<test::TempDir> dir;
  static std::map<std::string, std::string> done;
  if (done.count(model)) return done[model];
  if (!test::file_exists(test::tool_path("sg-import"))) {
    test::skip("sg-import is not built: the real-data sg-tfi checks on " + model);
    return done[model] = "";
  }
  if (!test::have_shared({("cad/" + model).c_str()})) return done[model] = "";
  if (!dir) dir = std::make_unique<test::TempDir>();
  const std::string out = dir->file(model + ".nurbs.json");
  const test::ToolRun run = test::run_command(test::tool_path("sg-import") + " " +
                                              test::shared_path("cad/" + model) + " -o " + out);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  return done[model] = out;
}

std::string tfi_command(const std::string& patches, const std::string& args) {
  return test::tool_path("sg-tfi") + " " + patches + " " + args;
}

// Boundary nodes of curve sides lie on the 3D curves of their edges (within the CAD tolerance).
double boundary_gap_to_edges(const io::Grid& g, const io::PatchFile& f, const io::Patch& p,
                             double& allowed) {
  double worst = 0;
  allowed = 0;
  for (int side = 0; side < 4; ++side) {
    const io::GridSide& gs = g.sides[side];
    if (gs.kind != io::SideKind::curves) continue;
    std::vector<const io::Edge*> edges;
    for (const io::SideSegment& s : gs.segments) {
      const io::Edge* e = f.find_edge(p.loops[s.loop].edges[s.use].edge_id);
      if (e && e->curve) edges.push_back(e), allowed = std::max(allowed, e->tolerance);
    }
    if (edges.empty()) continue;
    const bool along_i = side >= 2;
    const int count = along_i ? g.ni : g.nj;
    for (int k = 0; k < count; ++k) {
      const int i = along_i ? k : (side == 0 ? 0 : g.ni - 1);
      const int j = along_i ? (side == 2 ? 0 : g.nj - 1) : k;
      double best = 1e300;
      for (const io::Edge* e : edges)
        best = std::min(best, nurbs::project_point(*e->curve, g.point(i, j)).distance);
      worst = std::max(worst, best);
    }
  }
  return worst;
}

struct FaceCase {
  std::string model;
  int patch;
  std::string expect; // what kind of region it is, for the message
};

} // namespace

TEST_CASE("sg-tfi grids real CAD faces: on the surface, on the edges, seams closed",
          "[grid][cli]") {
  const std::vector<FaceCase> cases = {
      {"exhaust.stp", 1, "four edges"},
      {"exhaust.stp", 23, "periodic (seam)"},
      {"exhaust.stp", 24, "disc of one edge"},
      {"k1_alias_nurbs.stp", 2, "four corners from many edges"},
      {"k1_alias_nurbs.stp", 11, "four corners from five edges"},
      {"blade_pygeo_fixed.igs", 1, "untrimmed B-spline"},
      {"blade_pygeo_fixed.igs", 3, "untrimmed B-spline"},
      {"fuselage_bare.stp", 1, "collapsed edge (nose pole)"},
      {"fuselage_bare.stp", 5, "bare B-spline"},
      {"cone_bspline.igs", 1, "periodic with collapsed ends"},
  };
  int checked = 0;
  for (const FaceCase& c : cases) {
    const std::string patches = imported(c.model);
    if (patches.empty()) return;
    INFO(c.model << " patch " << c.patch << " (" << c.expect << ")");
    test::TempDir out;
    const std::string grid_path = out.file("g.sgrid");
    const test::ToolRun run = test::run_command(tfi_command(
        patches, "--patch " + std::to_string(c.patch) + " --size 33x17 -o " + grid_path));
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    const io::Grid g = io::read_grid(grid_path);
    const io::PatchFile f = io::read_patch_file(patches);
    const io::Patch* p = f.find_patch(c.patch);
    REQUIRE(p);
    CHECK(g.ni == 33);
    CHECK(g.nj == 17);
    CHECK(g.patch_id == c.patch);
    CHECK(g.patch_hash == io::patch_hash(*p));
    CHECK(g.units == f.units);
    const double size = nurbs::bounding_box_diagonal(p->surface.poles);
    std::vector<Vec3> nodes;
    for (int j = 0; j < g.nj; ++j)
      for (int i = 0; i < g.ni; ++i) nodes.push_back(g.point(i, j));
    const double on_surface = test::occt_max_gap(p->surface, g.u, g.v, nodes) / size;
    double allowed = 0;
    const double on_edges = boundary_gap_to_edges(g, f, *p, allowed);
    INFO("|S_occt(u,v) - xyz|/size " << on_surface << ", edge gap " << on_edges << " (tolerance "
                                     << allowed << ")");
    CHECK(on_surface < 1e-10);
    CHECK(on_edges <= std::max(10 * allowed, 1e-7 * size));
    if (g.periodic_i) {
      CHECK(test::seam_gap_i(g) < 1e-9 * size);
      CHECK(g.sides[0].kind == io::SideKind::periodic);
    }
    for (int side = 0; side < 4; ++side)
      if (g.sides[side].kind == io::SideKind::degenerate && side >= 2)
        CHECK(test::row_spread(g, side == 2 ? 0 : g.nj - 1) <= std::max(10 * allowed, 1e-7 * size));
    ++checked;
  }
  CHECK(checked == int(cases.size()));
}

TEST_CASE("sg-tfi real faces: the expected region kinds", "[grid][cli]") {
  const std::string exhaust = imported("exhaust.stp"), cone = imported("cone_bspline.igs"),
                    fuselage = imported("fuselage_bare.stp");
  if (exhaust.empty() || cone.empty() || fuselage.empty()) return;
  test::TempDir out;
  auto grid_of = [&](const std::string& patches, int id) {
    const test::ToolRun run = test::run_command(tfi_command(
        patches, "--patch " + std::to_string(id) + " --size 21x11 -o " + out.file("g")));
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    return io::read_grid(out.file("g"));
  };
  const io::Grid seam = grid_of(exhaust, 23);
  CHECK(seam.periodic_i);
  CHECK(seam.sides[int(io::Side::jmin)].kind == io::SideKind::curves);
  const io::Grid spindle = grid_of(cone, 1);
  CHECK(spindle.periodic_i);
  CHECK(spindle.sides[int(io::Side::jmin)].kind == io::SideKind::degenerate);
  CHECK(spindle.sides[int(io::Side::jmax)].kind == io::SideKind::degenerate);
  const io::Grid nose = grid_of(fuselage, 1);
  int degenerate = 0;
  for (const io::GridSide& s : nose.sides) degenerate += s.kind == io::SideKind::degenerate;
  CHECK(degenerate == 1);
  CHECK(test::min_cell_orientation(nose) > 0);
}

TEST_CASE("sg-tfi stretched spacing on a real face, in model units", "[grid][cli]") {
  const std::string blade = imported("blade_pygeo_fixed.igs");
  if (blade.empty()) return;
  test::TempDir out;
  const test::ToolRun run = test::run_command(tfi_command(
      blade, "--patch 2 --size 41x31 --dist j=tanh:first=0.002,last=0.01 -o " + out.file("g")));
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const io::Grid g = io::read_grid(out.file("g"));
  // Along imin the first and last intervals; the chord of an interval this short equals its arc
  // length to far better than 1e-6 relative.
  CHECK(distance(g.point(0, 0), g.point(0, 1)) == Approx(0.002).epsilon(1e-6));
  CHECK(distance(g.point(0, 29), g.point(0, 30)) == Approx(0.01).epsilon(1e-6));
  CHECK(distance(g.point(40, 0), g.point(40, 1)) == Approx(0.002).epsilon(1e-6));
}

TEST_CASE("sg-tfi --all on exhaust.stp reports every face, gridded or skipped with a reason",
          "[grid][cli]") {
  const std::string exhaust = imported("exhaust.stp");
  if (exhaust.empty()) return;
  const io::PatchFile f = io::read_patch_file(exhaust);
  test::TempDir out;
  const std::string dir = out.file("grids");
  const test::ToolRun run =
      test::run_command(tfi_command(exhaust, "--all --size 25x13 --threads 2 -o " + dir));
  INFO(run.out << run.err);
  REQUIRE(run.exit_code == 0);
  std::set<int> gridded, skipped, holes_reported;
  std::istringstream lines(run.out);
  std::string line;
  const std::regex ok(R"(^patch (\d+): gridded 25x13 \((.+)\) -> (.+)$)");
  const std::regex skip(R"(^patch (\d+): skipped: (.+)$)");
  std::smatch m;
  while (std::getline(lines, line)) {
    if (std::regex_match(line, m, ok)) {
      gridded.insert(std::stoi(m[1]));
      CHECK(test::file_exists(m[3]));
    } else if (std::regex_match(line, m, skip)) {
      skipped.insert(std::stoi(m[1]));
      if (std::string(m[2]).find("hole") != std::string::npos)
        holes_reported.insert(std::stoi(m[1]));
    }
  }
  std::set<int> with_holes;
  for (const io::Patch& p : f.patches)
    if (p.loops.size() > 1) with_holes.insert(p.id);
  CHECK(gridded.size() + skipped.size() == f.patches.size());
  CHECK(holes_reported == with_holes);
  CHECK(!with_holes.empty());
  CHECK(gridded.size() >= f.patches.size() / 2);
  CHECK(run.out.find("gridded " + std::to_string(gridded.size()) + " of " +
                     std::to_string(f.patches.size())) != std::string::npos);
  for (int id : gridded) {
    const io::Grid g = io::read_grid(dir + "/patch-" + std::to_string(id) + ".sgrid");
    CHECK(g.patch_id == id);
  }
  // The same run on one thread writes the same grids, bit for bit.
  const std::string dir1 = out.file("grids1");
  REQUIRE(test::run_command(tfi_command(exhaust, "--all --size 25x13 --threads 1 -o " + dir1))
              .exit_code == 0);
  for (int id : gridded) {
    const io::Grid a = io::read_grid(dir + "/patch-" + std::to_string(id) + ".sgrid");
    const io::Grid b = io::read_grid(dir1 + "/patch-" + std::to_string(id) + ".sgrid");
    CHECK(a.x == b.x);
    CHECK(a.u == b.u);
  }
}

TEST_CASE("sg-tfi exit codes: holes 2, missing patch 2, usage 1", "[grid][cli]") {
  const std::string exhaust = imported("exhaust.stp");
  if (exhaust.empty()) return;
  const io::PatchFile f = io::read_patch_file(exhaust);
  int holed = 0;
  for (const io::Patch& p : f.patches)
    if (p.loops.size() > 1) holed = p.id;
  REQUIRE(holed > 0);
  test::TempDir out;
  const std::string o = " -o " + out.file("g.sgrid");
  test::ToolRun run = test::run_command(
      tfi_command(exhaust, "--patch " + std::to_string(holed) + " --size 9x9" + o));
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("hole") != std::string::npos);
  CHECK(run.err.find(exhaust) != std::string::npos);
  CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
  CHECK_FALSE(test::file_exists(out.file("g.sgrid")));
  CHECK(test::run_command(tfi_command(exhaust, "--patch 999 --size 9x9" + o)).exit_code == 2);
  CHECK(test::run_command(tfi_command(exhaust, "--patch 1 --size 9" + o)).exit_code == 1);
  CHECK(test::run_command(tfi_command(exhaust, "--patch 1 --all --size 9x9" + o)).exit_code == 1);
  CHECK(
      test::run_command(tfi_command(exhaust, "--patch 1 --size 9x9 --dist cosine" + o)).exit_code ==
      1);
  CHECK(test::run_command(tfi_command(exhaust, "--patch 1 --size 9x9 --dist tanh:first=1e9" + o))
            .exit_code == 1);
  CHECK(test::run_command(tfi_command(out.file("missing.json"), "--patch 1 --size 9x9" + o))
            .exit_code == 2);
}

TEST_CASE("sg-tfi judges folds as sg-quality does: in space and in (u,v)", "[grid][cli]") {
  // panel_catia.igs patch 1 with 60-degree corners folds in space (364 cells by sg-quality's
  // count), where the old (u,v)-only check saw 38; the warning now gives the same count and the
  // first cell, and the grid is still written.
  const std::string panel = imported("panel_catia.igs");
  if (panel.empty()) return;
  test::TempDir dir;
  const std::string out = dir.file("p.sgrid");
  const test::ToolRun run =
      test::run_command(test::tool_path("sg-tfi") + " " + panel +
                        " --patch 1 --size 61x41 --corner-angle 60 -o " + out);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const io::Grid g = io::read_grid(out);
  const io::GridFolds folds = io::grid_folds(g);
  CHECK(folds.folded.size() > 300);
  CHECK(run.err.find(std::to_string(folds.folded.size()) + " of 2400 cells folded") !=
        std::string::npos);
  CHECK(run.err.find("the first at cell") != std::string::npos);
}

TEST_CASE("sg-tfi takes other corners where the default ones fold (s1_revolutions)",
          "[grid][cli]") {
  // Face 113: four edges, so by default its four junctions are the corners; one turns by -90
  // degrees (a reflex corner, interior angle 270), and the corner cell there folds (7 cells, scaled
  // Jacobian -1 at cell (0,0)). The convex three, collapsed at the one between edges 1 and 2, give
  // an unfolded grid. Face 130 (12 edges): the four junctions that turn most by |turn| include two
  // reflex ones (-90, -90): 108 folded cells, and with tanh sides of 1/200 of the mean edge 494;
  // the four convex corners of its U shape do not fold.
  const std::string s1 = imported("s1_revolutions.stp");
  if (s1.empty()) return;
  test::TempDir out;
  auto grid_with = [&](int patch, const std::string& args) {
    const test::ToolRun run =
        test::run_command(tfi_command(s1, "--patch " + std::to_string(patch) + " --size 41x31 " +
                                              args + " -v -o " + out.file("g.sgrid")));
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    return std::pair{io::read_grid(out.file("g.sgrid")), run.err};
  };
  const auto [old113, old113_err] = grid_with(113, "--corners 0,1,2,3");
  CHECK(io::grid_folds(old113).folded.size() == 7);
  const auto [g113, g113_err] = grid_with(113, "");
  CHECK(io::grid_folds(g113).folded.empty());
  CHECK(g113_err.find("the default corners fold 7 of 1200 cells: took --corners") !=
        std::string::npos);
  CHECK(g113_err.find("warning") == std::string::npos);
  int degenerate = 0;
  for (const io::GridSide& s : g113.sides) degenerate += s.kind == io::SideKind::degenerate;
  CHECK(degenerate == 1);

  // t200 as bench/smooth/real_cad_sweep makes it: first = last = 1/200 of the mean cell edge of
  // the face's arc-length grid, all four sides.
  const double h = io::mean_edge_length(grid_with(130, "").first) / 200;
  const std::string t200 = test::formatted("--dist tanh:first=%.6g,last=%.6g", h, h);
  CHECK(io::grid_folds(grid_with(130, t200 + " --corners 11,0,1,2").first).folded.size() > 100);
  const auto [g130, g130_err] = grid_with(130, t200);
  CHECK(io::grid_folds(g130).folded.empty());
  // The four convex corners, in the orientation whose grid is the better.
  const std::smatch taken = [&] {
    std::smatch m;
    std::regex_search(g130_err, m, std::regex(R"(took --corners (\d+),(\d+),(\d+),(\d+))"));
    return m;
  }();
  REQUIRE(taken.size() == 5);
  std::set<int> corners;
  for (int k = 1; k <= 4; ++k) corners.insert(std::stoi(taken[k]));
  CHECK(corners == std::set<int>{2, 3, 10, 11});
}

TEST_CASE("sg-tfi keeps the default corners where they do not fold", "[grid][cli]") {
  // Faces with other corner choices whose default grid is not folded: the search must not touch
  // them, bit for bit against the library's grid without it.
  const std::string k1 = imported("k1_alias_nurbs.stp"), s1 = imported("s1_revolutions.stp");
  if (k1.empty() || s1.empty()) return;
  test::TempDir out;
  for (const auto& [patches, id] : {std::pair{k1, 11}, {k1, 2}, {s1, 131}}) {
    const io::PatchFile f = io::read_patch_file(patches);
    const io::Patch* p = f.find_patch(id);
    REQUIRE(p);
    INFO(patches << " patch " << id);
    REQUIRE_FALSE(grid::corner_alternatives(*p, {}, &f).empty());
    const test::ToolRun run = test::run_command(tfi_command(
        patches, "--patch " + std::to_string(id) + " --size 41x31 -v -o " + out.file("g.sgrid")));
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    CHECK(run.err.find("default corners fold") == std::string::npos);
    grid::TfiOptions o;
    o.ni = 41, o.nj = 31;
    o.corner_search = false;
    const io::Grid plain = grid::tfi_grid(f, *p, o);
    const io::Grid g = io::read_grid(out.file("g.sgrid"));
    CHECK(g.u == plain.u);
    CHECK(g.v == plain.v);
    CHECK(g.x == plain.x);
  }
}

TEST_CASE("sg-tfi takes kinks for corners where a smooth loop's split folds (cornetta face 3)",
          "[grid][cli]") {
  // Two junctions turn by 180 degrees, two by 17.6 (below --corner-angle 30): a smooth loop, cut
  // at arc-length midpoints, whose TFI folds 135 of its 200 cells at 21x11. The four kinks as
  // corners (those above half of --corner-angle) do not fold.
  const std::string cornetta = imported("cornetta.stp");
  if (cornetta.empty()) return;
  test::TempDir out;
  const test::ToolRun run = test::run_command(
      tfi_command(cornetta, "--patch 3 --size 21x11 -v -o " + out.file("g.sgrid")));
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(run.err.find("split at arc-length midpoints; the default corners fold 135 of 200 cells: "
                     "took --corners") != std::string::npos);
  CHECK(io::grid_folds(io::read_grid(out.file("g.sgrid"))).folded.empty());
}

TEST_CASE("sg-tfi moves a smooth loop's split points where they fold (s1_revolutions 128, "
          "k1_alias_nurbs 22)",
          "[grid][cli]") {
  // Loops with fewer than three corners are cut at arc-length midpoints. s1_revolutions 128, a
  // half disc (a 72 line and two 55.5 quarter arcs): the second midpoint lies on the line, a
  // corner of exactly 180 degrees whose corner cell folds by rounding once the sides are
  // clustered (tanh, 1/200 of the mean edge, as bench/smooth/real_cad_sweep makes it). k1_alias
  // 22, an oval of three edges: its midpoints fall on vertices where the CAD turns right by 0.04
  // degrees, more than the curvature a 1/200 first cell sees. Other split points, on the arcs,
  // give unfolded grids with convex corner cells; the arc-length grids keep the midpoints.
  const std::string k1 = imported("k1_alias_nurbs.stp"), s1 = imported("s1_revolutions.stp");
  if (k1.empty() || s1.empty()) return;
  test::TempDir out;
  for (const auto& [patches, id, expected] :
       {std::tuple{s1, 128, "0.5954,0.7977"}, {k1, 22, "0.0078,0.2578,0.5078,0.7578"}}) {
    const io::PatchFile f = io::read_patch_file(patches);
    const io::Patch* p = f.find_patch(id);
    REQUIRE(p);
    INFO(patches << " patch " << id);
    auto run_tfi = [&](const std::string& args) {
      const test::ToolRun run = test::run_command(
          tfi_command(patches, "--patch " + std::to_string(id) + " --size 41x31 " + args +
                                   " -v -o " + out.file("g.sgrid")));
      INFO(run.err);
      REQUIRE(run.exit_code == 0);
      return std::pair{io::read_grid(out.file("g.sgrid")), run.err};
    };
    const auto [arc, arc_err] = run_tfi("");
    CHECK(arc_err.find("split at arc-length midpoints) ->") != std::string::npos);
    const double h = io::mean_edge_length(arc) / 200;
    const std::string t200 = test::formatted("--dist tanh:first=%.6g,last=%.6g", h, h);
    grid::TfiOptions o;
    o.ni = 41, o.nj = 31;
    for (auto& d : o.dist)
      d = grid::parse_distribution(test::formatted("tanh:first=%.6g,last=%.6g", h, h));
    o.corner_search = false;
    CHECK(io::grid_folds(grid::tfi_grid(f, *p, o)).folded.size() == 1);
    const auto [g, err] = run_tfi(t200);
    CHECK(err.find(std::string("the default corners fold 1 of 1200 cells: took --split-at ") +
                   expected) != std::string::npos);
    CHECK(err.find("warning") == std::string::npos);
    const io::GridFolds folds = io::grid_folds(g);
    CHECK(folds.folded.empty());
    CHECK(folds.degenerate.empty());
    // The corners on the arcs turn left over the first cells: no corner cell is flat to
    // rounding (its scaled Jacobian is h over the radius, 2e-4 and 8e-5 here).
    for (const auto& [i, j] : {std::pair{0, 0}, {39, 0}, {39, 29}, {0, 29}})
      CHECK(quality::quad_scaled_jacobian({g.point(i, j), g.point(i + 1, j), g.point(i + 1, j + 1),
                                           g.point(i, j + 1)}) > 1e-5);
    // --split-at reproduces it.
    const auto [named, named_err] = run_tfi(t200 + " --split-at " + expected);
    CHECK(named.x == g.x);
    CHECK(named.u == g.u);
    CHECK(named_err.find("fold") == std::string::npos);
  }
}
