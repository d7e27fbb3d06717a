// sg-block and sg-tfi --blocks on whole models: ../shared/cad/exhaust.stp and k1_alias_nurbs.stp
// (via sg-import) and a cylinder with its caps made here with OpenCASCADE (exact radius known).
// Every check reads the grid files' coordinates: shared nodes must be bit-identical between any
// two grids whose sides hold the same CAD edge. SKIPPED (exit 77) when the shared data is missing.
#include "surfgrid/grid/boundary_distribution.h"
#include "surfgrid/io/blocks.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/grid_folds.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/evaluate.h"

#include "test_support.h"

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <Bnd_Box.hxx>
#include <STEPControl_Writer.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <gp_Ax2.hxx>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <regex>
#include <set>

using namespace sg;

namespace {

[[noreturn]] void skip(const std::string& why) {
  std::cerr << "SKIPPED: " << why << "\n";
  std::exit(77);
}

struct Model {
  std::string patches, blocks, grids, block_err;
  io::PatchFile pf;
  io::BlocksFile bf;
  std::vector<io::Grid> g; // in block order
};

test::TempDir& work() {
  static test::TempDir dir;
  return dir;
}

Model run_model(const std::string& cad, const std::string& name, double spacing,
                const std::string& extra = "") {
  if (!test::file_exists(cad)) skip(cad + " is missing");
  Model m;
  m.patches = work().file(name + ".nurbs.json");
  m.blocks = work().file(name + ".blocks.json");
  m.grids = work().file(name + "-grids");
  test::ToolRun r =
      test::run_command(test::tool_path("sg-import") + " " + cad + " -o " + m.patches);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  r = test::run_command(test::tool_path("sg-block") + " " + m.patches + " --spacing " +
                        std::to_string(spacing) + " -o " + m.blocks + " " + extra);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  m.block_err = r.err;
  r = test::run_command(test::tool_path("sg-tfi") + " " + m.patches + " --blocks " + m.blocks +
                        " --all -o " + m.grids);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  m.pf = io::read_patch_file(m.patches);
  m.bf = io::read_blocks_file(m.blocks);
  for (const io::Block& b : m.bf.blocks)
    m.g.push_back(io::read_grid(m.grids + "/" + b.name + ".tfi.sgrid"));
  return m;
}

std::set<int> edge_ids(const Model& m, const io::Grid& g) {
  const io::Patch* p = m.pf.find_patch(g.patch_id);
  std::set<int> ids;
  for (const io::GridSide& s : g.sides)
    for (const io::SideSegment& seg : s.segments)
      ids.insert(p->loops[seg.loop].edges[seg.use].edge_id);
  return ids;
}

std::vector<Vec3> boundary(const io::Grid& g) {
  std::vector<Vec3> out;
  for (int i = 0; i < g.ni; ++i) out.push_back(g.point(i, 0)), out.push_back(g.point(i, g.nj - 1));
  for (int j = 1; j + 1 < g.nj; ++j)
    out.push_back(g.point(0, j)), out.push_back(g.point(g.ni - 1, j));
  return out;
}

bool same_bits(Vec3 a, Vec3 b) {
  return std::memcmp(&a.x, &b.x, 8) == 0 && std::memcmp(&a.y, &b.y, 8) == 0 &&
         std::memcmp(&a.z, &b.z, 8) == 0;
}

// Every boundary node of a grid that lies on the boundary of a grid sharing a CAD edge with it
// (within 1e-6 of the model size) has a bit-identical node there. Returns the nodes compared.
int check_watertight(const Model& m) {
  double size = 0;
  for (const io::Grid& g : m.g)
    for (const Vec3& p : boundary(g)) size = std::max(size, norm(p));
  const double tol = 1e-6 * size;
  int compared = 0, unmatched = 0;
  for (size_t a = 0; a < m.g.size(); ++a)
    for (size_t b = 0; b < m.g.size(); ++b) {
      if (a == b) continue;
      const std::set<int> ea = edge_ids(m, m.g[a]), eb = edge_ids(m, m.g[b]);
      if (std::none_of(ea.begin(), ea.end(), [&](int e) { return eb.count(e) > 0; })) continue;
      const std::vector<Vec3> pb = boundary(m.g[b]);
      for (const Vec3& p : boundary(m.g[a])) {
        bool near = false, exact = false;
        for (const Vec3& q : pb)
          if (distance(p, q) <= tol) near = true, exact = exact || same_bits(p, q);
        compared += near;
        unmatched += near && !exact;
      }
    }
  CHECK(unmatched == 0);
  return compared;
}

// Node k of a side (0-based, in increasing grid index).
Vec3 side_node(const io::Grid& g, int side, int k) {
  switch (side) {
  case 0:
    return g.point(0, k);
  case 1:
    return g.point(g.ni - 1, k);
  case 2:
    return g.point(k, 0);
  default:
    return g.point(k, g.nj - 1);
  }
}

// Every interface of the blocks file joins its two node ranges node for node, bit for bit, and
// the grids' headers list the ranges as shared.
void check_interfaces(const Model& m) {
  std::map<int, const io::Grid*> grid_of;
  for (size_t k = 0; k < m.g.size(); ++k) grid_of[m.bf.blocks[k].id] = &m.g[k];
  for (const io::BlockInterface& f : m.bf.interfaces) {
    const io::Grid &a = *grid_of.at(f.block), &d = *grid_of.at(f.donor);
    INFO("interface of block " << f.block << " and " << f.donor << " on edge " << f.edge);
    const int step = f.reversed ? -1 : 1;
    for (int k = 0; k <= f.end - f.begin; ++k)
      CHECK(same_bits(side_node(a, f.side, f.begin + k),
                      side_node(d, f.donor_side, f.donor_begin + step * k)));
    const auto& shared = a.sides[f.side].shared;
    CHECK(std::find(shared.begin(), shared.end(), std::array<int, 2>{f.begin, f.end}) !=
          shared.end());
  }
}

// Opposite sides of every block have the cells the grid has; (u,v) and space unfolded.
void check_blocks(const Model& m, bool unfolded) {
  for (size_t k = 0; k < m.g.size(); ++k) {
    const io::Block& b = m.bf.blocks[k];
    const io::Grid& g = m.g[k];
    INFO("block " << b.id << " on patch " << b.patch);
    CHECK(g.ni == b.ni);
    CHECK(g.nj == b.nj);
    for (int s = 0; s < 4; ++s)
      if (b.sides[s].kind == io::BlockSideKind::edges)
        CHECK(b.sides[s].nodes() == (s < 2 ? b.nj : b.ni));
    CHECK(g.block_id == b.id);
    if (!unfolded) continue;
    CHECK(io::grid_folds(g).folded.empty());
    // In space: each cell's normal agrees in sign with S_u x S_v at its centre (collapsed
    // cells, with no area, are left out).
    const io::Patch& p = *m.pf.find_patch(g.patch_id);
    int positive = 0, negative = 0;
    for (int j = 0; j + 1 < g.nj; ++j)
      for (int i = 0; i + 1 < g.ni; ++i) {
        const Vec3 n =
            cross(g.point(i + 1, j + 1) - g.point(i, j), g.point(i, j + 1) - g.point(i + 1, j));
        const int c = g.index(i, j), d = g.index(i + 1, j + 1);
        const auto s =
            nurbs::evaluate_surface(p.surface, 0.5 * (g.u[c] + g.u[d]), 0.5 * (g.v[c] + g.v[d]));
        const double w = dot(n, cross(s.s_u, s.s_v));
        if (std::abs(w) <= 1e-12 * norm(n) * norm(cross(s.s_u, s.s_v))) continue;
        (w > 0 ? positive : negative)++;
      }
    CHECK(std::min(positive, negative) == 0);
  }
}

// Every edge whose target (length / H) is at least one cell gets a spacing within 2x of H,
// unless sg-block reported it or it is within a cell per piece of its target (sg-block reports a
// piece only when it is more than one cell off).
void check_spacing(const Model& m) {
  for (const io::BlockEdge& e : m.bf.edges) {
    if (e.length < m.bf.spacing) continue;
    const std::string id = std::to_string(e.id) + ":";
    if (m.block_err.find((e.cut ? "cut " : "edge ") + id) != std::string::npos) continue;
    if (std::abs(e.cells() - e.length / m.bf.spacing) <= double(e.breaks.size()) - 1) continue;
    const double h = e.length / e.cells();
    INFO("edge " << e.id << ": " << e.cells() << " cells over " << e.length);
    CHECK(h <= 2 * m.bf.spacing);
    CHECK(h >= 0.5 * m.bf.spacing);
  }
}

// The node next to side node k inside the grid (one step off the side).
Vec3 inward_node(const io::Grid& g, int side, int k) {
  switch (side) {
  case 0:
    return g.point(1, k);
  case 1:
    return g.point(g.ni - 2, k);
  case 2:
    return g.point(k, 1);
  default:
    return g.point(k, g.nj - 2);
  }
}

// The largest growth ratio, from the grids' coordinates: consecutive cell lengths along every
// grid line of every block, and the first cell lengths off both sides of every interface node
// (the growth across the interface, across the vertices at its ends too).
double max_growth(const Model& m) {
  auto ratio = [](double a, double b) { return std::max(a, b) / std::min(a, b); };
  double worst = 1;
  for (const io::Grid& g : m.g) {
    for (int j = 0; j < g.nj; ++j)
      for (int i = 0; i + 2 < g.ni; ++i)
        worst = std::max(worst, ratio(distance(g.point(i, j), g.point(i + 1, j)),
                                      distance(g.point(i + 1, j), g.point(i + 2, j))));
    for (int i = 0; i < g.ni; ++i)
      for (int j = 0; j + 2 < g.nj; ++j)
        worst = std::max(worst, ratio(distance(g.point(i, j), g.point(i, j + 1)),
                                      distance(g.point(i, j + 1), g.point(i, j + 2))));
  }
  std::map<int, const io::Grid*> grid_of;
  for (size_t k = 0; k < m.g.size(); ++k) grid_of[m.bf.blocks[k].id] = &m.g[k];
  for (const io::BlockInterface& f : m.bf.interfaces) {
    const io::Grid &a = *grid_of.at(f.block), &d = *grid_of.at(f.donor);
    const int step = f.reversed ? -1 : 1;
    for (int k = 0; k <= f.end - f.begin; ++k) {
      const int ka = f.begin + k, kd = f.donor_begin + step * k;
      worst = std::max(
          worst, ratio(distance(side_node(a, f.side, ka), inward_node(a, f.side, ka)),
                       distance(side_node(d, f.donor_side, kd), inward_node(d, f.donor_side, kd))));
    }
  }
  return worst;
}

} // namespace

TEST_CASE("sg-block: exhaust.stp, every shared node bit-identical", "[block][cli]") {
  const Model m = run_model(test::shared_path("cad/exhaust.stp"), "exhaust", 5);
  // Every face covered: 36 one block each, the two faces with a hole (34, 40) four blocks each,
  // the 8 disks (faces 2, 3, 24, 25, 26, 32, 35, 46) butterflies of five.
  CHECK(m.bf.skipped.empty());
  CHECK(m.bf.blocks.size() == 36 + 2 * 4 + 8 * 5);
  int around_holes = 0;
  for (const io::Block& b : m.bf.blocks) around_holes += b.patch == 34 || b.patch == 40;
  CHECK(around_holes == 8);
  CHECK(check_watertight(m) > 1000);
  check_interfaces(m);
  check_blocks(m, true);
  check_spacing(m);
  // No piece of a CAD edge cut by a block side is shorter than a cell: a butterfly's quarter point
  // 0.046 mm from a vertex of face 3 left one on edge 3 (11.7 mm) before it moved to the vertex.
  for (const io::BlockEdge& e : m.bf.edges) {
    if (e.cut || e.breaks.size() <= 2) continue;
    const nurbs::BSplineCurve& curve = *m.pf.find_edge(e.id)->curve;
    for (size_t k = 0; k + 1 < e.breaks.size(); ++k) {
      double length = 0;
      for (int q = e.breaks[k]; q < e.breaks[k + 1]; ++q)
        length += distance(nurbs::curve_point(curve, e.t[size_t(q)]),
                           nurbs::curve_point(curve, e.t[size_t(q + 1)]));
      INFO("edge " << e.id << " piece " << k);
      CHECK(length >= std::min(5.0, e.length / 4));
    }
  }
  // Interfaces name both sides with ranges of equal length; free sides name their edge.
  CHECK(m.bf.interfaces.size() > 40);
  for (const io::BlockFreeSide& f : m.bf.free_sides) CHECK(m.pf.find_edge(f.edge));
}

TEST_CASE("sg-block: k1_alias_nurbs.stp", "[block][cli]") {
  const Model m =
      run_model(test::shared_path("cad/k1_alias_nurbs.stp"), "k1", 5, "--skip-unsupported");
  std::set<int> covered;
  for (const io::Block& b : m.bf.blocks) covered.insert(b.patch);
  CHECK(covered.size() + m.bf.skipped.size() == m.pf.patches.size());
  CHECK(m.bf.blocks.size() > covered.size()); // some faces submapped into several blocks
  CHECK(check_watertight(m) > 100);
  check_blocks(m, false); // some TFI blocks of k1 have collapsed cells; counts still checked
  check_spacing(m);
}

// A 60 x 30 x 4 plate with round holes of radius r through it at the given (x, y); its four
// corners rounded with radius `round` if it is positive.
std::string holed_plate(const std::string& name, const std::vector<std::pair<double, double>>& at,
                        double r, double round = 0) {
  const std::string step = work().file(name + ".step");
  TopoDS_Shape plate = BRepPrimAPI_MakeBox(60, 30, 4).Shape();
  if (round > 0) {
    BRepFilletAPI_MakeFillet fillet(plate);
    for (TopExp_Explorer e(plate, TopAbs_EDGE); e.More(); e.Next()) {
      Bnd_Box box;
      BRepBndLib::Add(e.Current(), box);
      double x0, y0, z0, x1, y1, z1;
      box.Get(x0, y0, z0, x1, y1, z1);
      if (z1 - z0 > 1) fillet.Add(round, TopoDS::Edge(e.Current())); // the vertical edges
    }
    plate = fillet.Shape();
  }
  for (const auto& [x, y] : at)
    plate = BRepAlgoAPI_Cut(
                plate,
                BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, -1), gp_Dir(0, 0, 1)), r, 6).Shape())
                .Shape();
  STEPControl_Writer w;
  w.Transfer(plate, STEPControl_AsIs);
  REQUIRE(w.Write(step.c_str()) == IFSelect_RetDone);
  return step;
}

TEST_CASE("sg-block: a face it cannot block is refused, naming it", "[block][cli]") {
  // Two holes whose (u,v) boxes overlap along u and along v: no straight cut between them.
  const std::string step = holed_plate("plate-diagonal", {{24, 11}, {33, 19}}, 5);
  const std::string patches = work().file("plate-diagonal.nurbs.json");
  REQUIRE(
      test::run_command(test::tool_path("sg-import") + " " + step + " -o " + patches).exit_code ==
      0);
  const std::string out = work().file("x.blocks.json");
  const std::regex why("patch [0-9]+: .*several holes: no line of constant u or v passes between");
  const test::ToolRun r =
      test::run_command(test::tool_path("sg-block") + " " + patches + " --spacing 2 -o " + out);
  CHECK(r.exit_code == 2);
  CHECK(std::regex_search(r.err, why));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_FALSE(test::file_exists(out));
  // Left out with --skip-unsupported, and listed: the plate's top and bottom.
  const test::ToolRun s = test::run_command(test::tool_path("sg-block") + " " + patches +
                                            " --spacing 2 --skip-unsupported -o " + out);
  CHECK(s.exit_code == 0);
  CHECK(std::regex_search(s.err, std::regex("patch [0-9]+: left out: several holes")));
  CHECK(io::read_blocks_file(out).skipped.size() == 2);
}

// Every node of the holed faces' grids lies on the plate (z = 0 or 4) and outside every hole.
void check_on_plate(const Model& m, const std::vector<std::pair<double, double>>& at, double r) {
  for (const io::Grid& g : m.g) {
    if (m.pf.find_patch(g.patch_id)->loops.size() < 3) continue;
    for (size_t n = 0; n < g.node_count(); ++n) {
      CHECK((std::abs(g.z[n]) < 1e-9 || std::abs(g.z[n] - 4) < 1e-9));
      for (const auto& [x, y] : at) CHECK(std::hypot(g.x[n] - x, g.y[n] - y) >= r - 1e-6);
    }
  }
}

TEST_CASE("sg-block: plates with two and three round holes", "[block][cli]") {
  const double r = 4;
  for (const std::vector<std::pair<double, double>>& at :
       {std::vector<std::pair<double, double>>{{18, 15}, {42, 15}},
        std::vector<std::pair<double, double>>{{12, 15}, {30, 15}, {48, 15}}}) {
    const std::string name = "plate-" + std::to_string(at.size()) + "-holes";
    const Model m = run_model(holed_plate(name, at, r), name, 2);
    // Top, bottom, 4 walls, one cylinder per hole. Top and bottom: a box around each hole (four
    // blocks between it and the hole) and eight blocks around the box.
    REQUIRE(m.pf.patches.size() == 6 + at.size());
    CHECK(m.bf.skipped.empty());
    CHECK(m.bf.blocks.size() == 4 + at.size() + 2 * 12 * at.size());
    std::set<int> covered;
    for (const io::Block& b : m.bf.blocks) covered.insert(b.patch);
    CHECK(covered.size() == m.pf.patches.size());
    CHECK(check_watertight(m) > 200);
    check_interfaces(m);
    check_blocks(m, true);
    check_spacing(m);
    check_on_plate(m, at, r);
    // The boxes keep the holes' counts off the plate's long edges: none off target.
    CHECK(m.block_err.find("warning") == std::string::npos);
  }
}

TEST_CASE("sg-block: a plate with two slots, the cuts to each slot at its vertices",
          "[block][cli]") {
  // Slots 30 long, 4 wide (two lines, two half circles) at y = 9 and 21 through a 60 x 30 plate.
  const std::string step = work().file("plate-slots.step");
  {
    TopoDS_Shape plate = BRepPrimAPI_MakeBox(60, 30, 4).Shape();
    for (const double y : {9.0, 21.0}) {
      plate = BRepAlgoAPI_Cut(plate, BRepPrimAPI_MakeBox(gp_Pnt(15, y - 2, -1), 30, 4, 6).Shape())
                  .Shape();
      // Each cylinder's seam (its x direction) inside the box cut away, off the slot's outline.
      for (const auto& [x, dx] : {std::pair{15.0, 1.0}, std::pair{45.0, -1.0}})
        plate = BRepAlgoAPI_Cut(
                    plate, BRepPrimAPI_MakeCylinder(
                               gp_Ax2(gp_Pnt(x, y, -1), gp_Dir(0, 0, 1), gp_Dir(dx, 0, 0)), 2, 6)
                               .Shape())
                    .Shape();
    }
    STEPControl_Writer w;
    w.Transfer(plate, STEPControl_AsIs);
    REQUIRE(w.Write(step.c_str()) == IFSelect_RetDone);
  }
  const Model m = run_model(step, "plate-slots", 1);
  CHECK(m.bf.skipped.empty());
  std::set<int> covered;
  for (const io::Block& b : m.bf.blocks) covered.insert(b.patch);
  CHECK(covered.size() == m.pf.patches.size());
  // The slots' outlines: four edges each, and no cut ends inside one (its vertices are the
  // four blocks' corners), so none of their edges is cut into pieces.
  int slot_edges = 0;
  for (const io::Patch& p : m.pf.patches)
    for (const io::Loop& loop : p.loops) {
      if (loop.outer) continue;
      CHECK(loop.edges.size() == 4);
      for (const io::EdgeUse& u : loop.edges) {
        INFO("edge " << u.edge_id << " of a slot of patch " << p.id);
        CHECK(m.bf.find_edge(u.edge_id)->breaks.size() == 2);
        ++slot_edges;
      }
    }
  CHECK(slot_edges == 2 * 2 * 4); // top and bottom, two slots each
  CHECK(check_watertight(m) > 200);
  check_interfaces(m);
  check_blocks(m, true);
  check_spacing(m);
}

TEST_CASE("sg-block: a plate with rounded corners and two holes", "[block][cli]") {
  // The end of each box faces a rounded end of the plate: one block from its ray down to its ray
  // up there (corners at the arcs' ends), instead of three whose corner pieces would hold an arc.
  const std::vector<std::pair<double, double>> at = {{18, 15}, {42, 15}};
  const Model m = run_model(holed_plate("plate-rounded", at, 4, 5), "plate-rounded", 2);
  REQUIRE(m.pf.patches.size() == 6 + 4 + 2);
  CHECK(m.bf.skipped.empty());
  // Per hole: the box's four, below, above, one at the plate's end, three towards the other.
  CHECK(m.bf.blocks.size() == 8 + 2 + 2 * 2 * (4 + 2 + 1 + 3));
  CHECK(check_watertight(m) > 200);
  check_interfaces(m);
  check_blocks(m, true);
  check_spacing(m);
  check_on_plate(m, at, 4);
}

TEST_CASE("sg-block: holes too near the plate's edge for a box, one piece per hole",
          "[block][cli]") {
  const std::vector<std::pair<double, double>> at = {{18, 6}, {42, 6}};
  const Model m = run_model(holed_plate("plate-near-edge", at, 4), "plate-near-edge", 2);
  REQUIRE(m.pf.patches.size() == 6 + 2);
  CHECK(m.bf.skipped.empty());
  CHECK(m.bf.blocks.size() == 4 + 2 + 2 * 2 * 4);
  CHECK(check_watertight(m) > 200);
  check_interfaces(m);
  check_blocks(m, true);
  check_spacing(m);
  check_on_plate(m, at, 4);
}

TEST_CASE("sg-block: cornetta.stp's faces with two and three holes", "[block][cli]") {
  // Faces 6 and 8: three slots each (boxes on the lines between them: 9 + 6 + 9 blocks), 91 and
  // 78 two round holes (78 with rounded ends: one block at each end of its boxes).
  const Model m =
      run_model(test::shared_path("cad/cornetta.stp"), "cornetta-holes", 5, "--patches 6,8,78,91");
  std::map<int, int> blocks_of;
  for (const io::Block& b : m.bf.blocks) ++blocks_of[b.patch];
  CHECK(m.bf.skipped.empty());
  CHECK(blocks_of == std::map<int, int>{{6, 24}, {8, 24}, {78, 20}, {91, 24}});
  CHECK(check_watertight(m) > 50);
  check_interfaces(m);
  check_blocks(m, true);
  check_spacing(m);
}

TEST_CASE("sg-block: a cylinder with its caps", "[block][cli]") {
  const double R = 10, h = 30;
  const std::string step = work().file("cylinder.step");
  {
    STEPControl_Writer w;
    w.Transfer(BRepPrimAPI_MakeCylinder(R, h).Shape(), STEPControl_AsIs);
    REQUIRE(w.Write(step.c_str()) == IFSelect_RetDone);
  }
  const Model m = run_model(step, "cylinder", 2, "--make-rules " + work().file("cylinder.mk"));
  // The lateral face one periodic block, each cap a butterfly: a centre block and four around.
  REQUIRE(m.bf.blocks.size() == 1 + 2 * 5);
  CHECK(m.bf.skipped.empty());
  int periodic = 0;
  for (size_t k = 0; k < m.g.size(); ++k) {
    const io::Grid& g = m.g[k];
    periodic += g.periodic_i;
    for (size_t n = 0; n < g.node_count(); ++n) {
      const double r = std::hypot(g.x[n], g.y[n]);
      if (g.periodic_i)
        CHECK(std::abs(r - R) <= 1e-9 * R); // on the lateral face exactly
      else
        CHECK((std::abs(g.z[n]) <= 1e-9 * h || std::abs(g.z[n] - h) <= 1e-9 * h));
    }
  }
  CHECK(periodic == 1);
  CHECK(check_watertight(m) > 60);
  check_blocks(m, true);
  // The butterfly's centre block touches no CAD edge; the cap's nodes on the circle are its 4
  // outer blocks' jmax sides.
  int centres = 0;
  for (const io::Block& b : m.bf.blocks) {
    bool cad = false;
    for (const io::BlockSide& s : b.sides)
      for (const io::BlockSegment& g : s.segments) cad = cad || !m.bf.find_edge(g.edge)->cut;
    centres += !cad;
  }
  CHECK(centres == 2);
  check_spacing(m);

  // The make fragment grids the same blocks, byte for byte, and --block K equals --all.
  const std::string dir = work().file("cylinder-make");
  test::write_file(work().file("Makefile"),
                   "all:\ninclude " + work().file("cylinder.mk") + "\nall: $(SG_BLOCK_GRIDS)\n");
  const test::ToolRun r =
      test::run_command("make -s -j2 -C " + work().path() + " SG_TFI=" + test::tool_path("sg-tfi") +
                        " SG_BLOCK_DIR=" + dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  for (const io::Block& b : m.bf.blocks)
    CHECK(test::read_file(dir + "/" + b.name + ".tfi.sgrid") ==
          test::read_file(m.grids + "/" + b.name + ".tfi.sgrid"));
}

TEST_CASE("sg-block: a tanh edge is stretched the same in both faces", "[block][cli]") {
  const std::string step = work().file("cylinder2.step");
  {
    STEPControl_Writer w;
    w.Transfer(BRepPrimAPI_MakeCylinder(10, 30).Shape(), STEPControl_AsIs);
    REQUIRE(w.Write(step.c_str()) == IFSelect_RetDone);
  }
  // Find the seam edge of the lateral face first (the one line edge, 30 long).
  const Model plain = run_model(step, "cyl-plain", 2);
  int seam = 0;
  for (const io::BlockEdge& e : plain.bf.edges)
    if (std::abs(e.length - 30) < 1e-9) seam = e.id;
  REQUIRE(seam > 0);
  const Model m =
      run_model(step, "cyl-tanh", 2, "--dist " + std::to_string(seam) + "=tanh:first=0.1");
  const io::BlockEdge& e = *m.bf.find_edge(seam);
  CHECK(grid::parse_distribution(e.distribution).first == 0.1); // exact round trip
  // The periodic block holds the seam twice (imin and imax): both columns bit-identical, first
  // spacing 0.1 from the edge's t_first end.
  for (const io::Grid& g : m.g)
    if (g.periodic_i) {
      for (int j = 0; j < g.nj; ++j) CHECK(same_bits(g.point(0, j), g.point(g.ni - 1, j)));
      const double first = std::min(distance(g.point(0, 0), g.point(0, 1)),
                                    distance(g.point(0, g.nj - 1), g.point(0, g.nj - 2)));
      CHECK(first == Approx(0.1).epsilon(1e-6));
    }
  check_watertight(m);
}

TEST_CASE("sg-block: a tanh edge cut into pieces by a box's rays keeps its end spacings",
          "[block][cli]") {
  const std::string step = holed_plate("plate-tanh", {{30, 15}}, 4);
  // An edge of the plate's outline that the box around the hole cuts into pieces.
  const Model plain = run_model(step, "plate-tanh-plain", 2);
  int cut_edge = 0;
  for (const io::BlockEdge& e : plain.bf.edges)
    if (!e.cut && e.breaks.size() > 2 && std::abs(e.length - 60) < 1e-9) cut_edge = e.id;
  REQUIRE(cut_edge > 0);
  const Model m = run_model(step, "plate-tanh", 2,
                            "--dist " + std::to_string(cut_edge) + "=tanh:first=0.2,last=0.4");
  const io::BlockEdge& e = *m.bf.find_edge(cut_edge);
  REQUIRE(e.breaks.size() > 2);
  const nurbs::BSplineCurve& curve = *m.pf.find_edge(cut_edge)->curve;
  std::vector<double> h; // spacing of every cell along the edge, from its t_first end
  for (size_t k = 0; k + 1 < e.t.size(); ++k)
    h.push_back(distance(nurbs::curve_point(curve, e.t[k]), nurbs::curve_point(curve, e.t[k + 1])));
  CHECK(h.front() == Approx(0.2).epsilon(1e-6));
  CHECK(h.back() == Approx(0.4).epsilon(1e-6));
  // The pieces between are equal arc length; the end pieces meet them with their spacing.
  const size_t first = size_t(e.breaks[1]), last = size_t(e.breaks[e.breaks.size() - 2]);
  for (size_t k = first + 1; k < last; ++k) CHECK(h[k] == Approx(h[first]).epsilon(1e-6));
  CHECK(h[first - 1] == Approx(h[first]).epsilon(1e-6));
  CHECK(h[last] == Approx(h[last - 1]).epsilon(1e-6));
  CHECK(h[1] > h[0]);
  CHECK(check_watertight(m) > 200);
  check_interfaces(m);
  check_blocks(m, true);
}

TEST_CASE("sg-block: a box with filleted edges (three-sided sphere corners)", "[block][cli]") {
  const double a = 20, r = 3;
  const std::string step = work().file("fillet-box.step");
  {
    const TopoDS_Shape box = BRepPrimAPI_MakeBox(a, a, a).Shape();
    BRepFilletAPI_MakeFillet fillet(box);
    for (TopExp_Explorer e(box, TopAbs_EDGE); e.More(); e.Next())
      fillet.Add(r, TopoDS::Edge(e.Current()));
    STEPControl_Writer w;
    w.Transfer(fillet.Shape(), STEPControl_AsIs);
    REQUIRE(w.Write(step.c_str()) == IFSelect_RetDone);
  }
  const Model m = run_model(step, "fillet-box", 1);
  // 6 flat faces, 12 cylindrical fillets, 8 spherical corners: every face one block.
  CHECK(m.pf.patches.size() == 26);
  CHECK(m.bf.blocks.size() == 26);
  int collapsed = 0;
  for (const io::Block& b : m.bf.blocks) {
    bool point = false;
    for (const io::BlockSide& s : b.sides) {
      bool no_length = s.kind == io::BlockSideKind::point;
      for (const io::BlockSegment& g : s.segments) no_length = m.bf.find_edge(g.edge)->length == 0;
      point = point || no_length;
    }
    collapsed += point;
    INFO("block " << b.id << " on a " << m.pf.find_patch(b.patch)->source_type);
    CHECK(point == (m.pf.find_patch(b.patch)->source_type == "sphere"));
  }
  CHECK(collapsed == 8); // the sphere corners are three-sided: a collapsed side (pole or point)
  // Every node on a sphere corner lies on its sphere: distance r from the nearest box corner
  // pulled in by r.
  for (const io::Grid& g : m.g) {
    if (m.pf.find_patch(g.patch_id)->source_type != "sphere") continue;
    for (size_t n = 0; n < g.node_count(); ++n) {
      const Vec3 p{g.x[n], g.y[n], g.z[n]};
      const Vec3 c{p.x < a / 2 ? r : a - r, p.y < a / 2 ? r : a - r, p.z < a / 2 ? r : a - r};
      CHECK(std::abs(distance(p, c) - r) <= 1e-7 * r);
    }
  }
  CHECK(check_watertight(m) > 500);
  check_blocks(m, true);
  check_spacing(m);
}

TEST_CASE("sg-block: a 10 x 10 face beside a 0.1 wide strip, graded to the strip's spacing",
          "[block][cli]") {
  // Faces A = [0,10] x [0,10] and B = [0,10] x [-0.1,0], sewn along y = 0. At H = 1 equal arc
  // length puts 1-long cells on A's sides x = 0 and x = 10 next to B's 0.1 ones there (growth 10
  // across y = 0): the lower bound gives those two sides the cells of a growth <= 1.3 from 0.1,
  // the grading puts about 0.1 at y = 0. The other edges only meet the short ones at block
  // corners (no grid line runs from one into the other): they keep their 10 cells.
  const std::string step = work().file("strip.step");
  {
    auto rectangle = [](double y0, double y1) {
      BRepBuilderAPI_MakePolygon p(gp_Pnt(0, y0, 0), gp_Pnt(10, y0, 0), gp_Pnt(10, y1, 0),
                                   gp_Pnt(0, y1, 0), true);
      return BRepBuilderAPI_MakeFace(p.Wire()).Face();
    };
    BRepBuilderAPI_Sewing sewing;
    sewing.Add(rectangle(0, 10));
    sewing.Add(rectangle(-0.1, 0));
    sewing.Perform();
    STEPControl_Writer w;
    w.Transfer(sewing.SewedShape(), STEPControl_AsIs);
    REQUIRE(w.Write(step.c_str()) == IFSelect_RetDone);
  }
  const Model m = run_model(step, "strip", 1);
  REQUIRE(m.bf.blocks.size() == 2);
  REQUIRE(m.bf.interfaces.size() == 1); // the sewn edge y = 0
  int graded = 0;
  for (const io::BlockEdge& e : m.bf.edges)
    if (e.length > 5) {
      INFO("edge " << e.id << ": " << e.cells() << " cells, " << e.distribution);
      if (e.distribution == "arc") {
        CHECK(e.cells() == 10);
        continue;
      }
      ++graded;
      // 9 cells of 0.1 * 1.3^k cover 3.2 of 10, 7 of 1 the rest: 16, and one more.
      CHECK(e.cells() == 17);
    }
  CHECK(graded == 2);
  CHECK(max_growth(m) <= 1.3);
  CHECK(check_watertight(m) > 20);
  check_interfaces(m);
  check_blocks(m, true);
}

TEST_CASE("sg-block: a triangular prism (three-sided faces collapse a corner)", "[block][cli]") {
  const std::string step = work().file("prism.step");
  {
    BRepBuilderAPI_MakePolygon triangle(gp_Pnt(0, 0, 0), gp_Pnt(12, 0, 0), gp_Pnt(3, 9, 0), true);
    const TopoDS_Face face = BRepBuilderAPI_MakeFace(triangle.Wire());
    STEPControl_Writer w;
    w.Transfer(BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, 10)).Shape(), STEPControl_AsIs);
    REQUIRE(w.Write(step.c_str()) == IFSelect_RetDone);
  }
  const Model m = run_model(step, "prism", 1);
  REQUIRE(m.bf.blocks.size() == 5);
  int point_sides = 0;
  for (size_t k = 0; k < m.g.size(); ++k)
    for (int s = 0; s < 4; ++s)
      if (m.bf.blocks[k].sides[s].kind == io::BlockSideKind::point) {
        ++point_sides;
        // All nodes of the collapsed side at its vertex, bit for bit.
        const io::Grid& g = m.g[k];
        const Vec3 v = m.bf.find_vertex(m.bf.blocks[k].sides[s].vertex)->point;
        const int n = s < 2 ? g.nj : g.ni;
        for (int q = 0; q < n; ++q) {
          const int i = s < 2 ? (s == 0 ? 0 : g.ni - 1) : q,
                    j = s < 2 ? q : (s == 2 ? 0 : g.nj - 1);
          CHECK(same_bits(g.point(i, j), v));
        }
      }
  CHECK(point_sides == 2); // the two triangles
  // Interfaces: each of the 9 edges is shared by two faces.
  CHECK(m.bf.free_sides.empty());
  CHECK(check_watertight(m) > 100);
  check_blocks(m, true);
  check_spacing(m);
}

TEST_CASE("sg-block: an L-shaped bracket is submapped, its cut shared", "[block][cli]") {
  const std::string step = work().file("bracket.step");
  {
    BRepBuilderAPI_MakePolygon l;
    for (const auto& [x, y] :
         std::vector<std::pair<double, double>>{{0, 0}, {20, 0}, {20, 5}, {5, 5}, {5, 15}, {0, 15}})
      l.Add(gp_Pnt(x, y, 0));
    l.Close();
    const TopoDS_Face face = BRepBuilderAPI_MakeFace(l.Wire());
    STEPControl_Writer w;
    w.Transfer(BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, 10)).Shape(), STEPControl_AsIs);
    REQUIRE(w.Write(step.c_str()) == IFSelect_RetDone);
  }
  const Model m = run_model(step, "bracket", 1);
  REQUIRE(m.pf.patches.size() == 8);
  // The two L faces become two blocks each, sharing a cut; the six walls one each.
  CHECK(m.bf.blocks.size() == 10);
  int cuts = 0;
  for (const io::BlockEdge& e : m.bf.edges)
    if (e.cut) {
      ++cuts;
      int users = 0;
      for (const io::BlockInterface& f : m.bf.interfaces) users += f.edge == e.id;
      CHECK(users == 1);              // one interface: the two blocks of its face
      CHECK(e.length == Approx(5.0)); // from the reflex corner (5,5) to the opposite side
    }
  CHECK(cuts == 2);
  check_interfaces(m);
  CHECK(m.block_err.find("warning") == std::string::npos); // every edge on target
  CHECK(check_watertight(m) > 100);
  check_blocks(m, true);
  check_spacing(m);
}

TEST_CASE("sg-block: a plate with a round hole, a box around it or an O-grid", "[block][cli]") {
  const std::string step = work().file("plate.step");
  {
    const TopoDS_Shape plate = BRepPrimAPI_MakeBox(40, 40, 4).Shape();
    const TopoDS_Shape pin =
        BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(20, 20, -1), gp_Dir(0, 0, 1)), 8, 6).Shape();
    STEPControl_Writer w;
    w.Transfer(BRepAlgoAPI_Cut(plate, pin).Shape(), STEPControl_AsIs);
    REQUIRE(w.Write(step.c_str()) == IFSelect_RetDone);
  }
  // Default: a box around the hole with four blocks between them and eight around the box, on
  // each hole face (top, bottom), every cell unfolded and every edge on target.
  const Model four = run_model(step, "plate-four", 2);
  REQUIRE(four.pf.patches.size() == 7); // top, bottom, 4 walls, the hole's cylinder
  CHECK(four.bf.blocks.size() == 5 + 2 * 12);
  CHECK(four.block_err.find("warning") == std::string::npos);
  CHECK(check_watertight(four) > 200);
  check_interfaces(four);
  check_blocks(four, true);
  // Every node of the hole faces' blocks is on the plate (z = 0 or 4), outside the hole.
  for (const io::Grid& g : four.g) {
    if (four.pf.find_patch(g.patch_id)->loops.size() != 2) continue;
    for (size_t n = 0; n < g.node_count(); ++n) {
      CHECK((std::abs(g.z[n]) < 1e-9 || std::abs(g.z[n] - 4) < 1e-9));
      CHECK(std::hypot(g.x[n] - 20, g.y[n] - 20) >= 8 - 1e-6);
    }
  }
  // The O-grid: one periodic block per hole face, its branch cut shared with itself.
  const Model o = run_model(step, "plate-o", 2, "--hole-blocks o-grid");
  CHECK(o.bf.blocks.size() == 5 + 2);
  int periodic = 0;
  for (const io::Grid& g : o.g)
    if (o.pf.find_patch(g.patch_id)->loops.size() == 2) {
      periodic += g.periodic_i;
      for (int j = 0; j < g.nj; ++j) CHECK(same_bits(g.point(0, j), g.point(g.ni - 1, j)));
    }
  CHECK(periodic == 2);
  CHECK(check_watertight(o) > 200);
  check_blocks(o, false); // TFI of the O-grid folds at the plate's corners (bench/block/holes.sh)
}

TEST_CASE("sg-block: --max-turn refines curved edges, --min-cells short ones", "[block][cli]") {
  const std::string step = work().file("cylinder3.step");
  {
    STEPControl_Writer w;
    w.Transfer(BRepPrimAPI_MakeCylinder(10, 30).Shape(), STEPControl_AsIs);
    REQUIRE(w.Write(step.c_str()) == IFSelect_RetDone);
  }
  // H = 20: the circles (62.8 long) want 3 cells, the seam (30) 1.5; no cell may turn by more
  // than 5 degrees (so at least 72 per circle) and every edge has at least 4 cells.
  const Model m = run_model(step, "cyl-turn", 20, "--max-turn 5 --min-cells 4");
  for (const io::BlockEdge& e : m.bf.edges) {
    if (e.cut) continue;
    INFO("edge " << e.id << " of length " << e.length);
    CHECK(e.cells() >= 4);
    if (std::abs(e.length - 2 * M_PI * 10) < 1e-6) CHECK(e.cells() >= 72);
  }
  CHECK(check_watertight(m) > 100);
  check_blocks(m, true);
}

TEST_CASE("sg-block: --max-turn refines the cuts on a curved face too", "[block][cli]") {
  // A quarter of a cylinder (R 20, 40 high) with a radial blind hole through its curved face: the
  // four cuts from the curved face's corners to the hole are straight in (u,v), helices in space.
  const std::string step = work().file("quarter.step");
  {
    const TopoDS_Shape quarter =
        BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), 20, 40, M_PI / 2)
            .Shape();
    const TopoDS_Shape drill =
        BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(10, 10, 20), gp_Dir(1, 1, 0)), 4, 20).Shape();
    STEPControl_Writer w;
    w.Transfer(BRepAlgoAPI_Cut(quarter, drill).Shape(), STEPControl_AsIs);
    REQUIRE(w.Write(step.c_str()) == IFSelect_RetDone);
  }
  const double max_turn = 2;
  const Model m = run_model(step, "quarter", 5, "--max-turn 2");
  int curved_cuts = 0;
  for (const io::BlockEdge& e : m.bf.edges) {
    if (!e.cut) continue;
    const io::Patch& p = *m.pf.find_patch(e.cut_patch);
    // The angle between consecutive chords of the cut's nodes is the turn of about one cell.
    std::vector<Vec3> nodes;
    for (double t : e.t)
      nodes.push_back(nurbs::surface_point(p.surface,
                                           e.cut_from.x + t * (e.cut_to.x - e.cut_from.x),
                                           e.cut_from.y + t * (e.cut_to.y - e.cut_from.y)));
    double largest = 0;
    for (size_t k = 1; k + 1 < nodes.size(); ++k) {
      const Vec3 a = nodes[k] - nodes[k - 1], b = nodes[k + 1] - nodes[k];
      largest = std::max(
          largest, std::acos(std::clamp(dot(a, b) / (norm(a) * norm(b)), -1.0, 1.0)) * 180 / M_PI);
    }
    INFO("cut " << e.id << " on patch " << e.cut_patch << ": " << e.cells() << " cells");
    CHECK(largest <= max_turn * 1.05);
    curved_cuts += largest > 0.1 * max_turn;
  }
  CHECK(curved_cuts >= 4);
  CHECK(check_watertight(m) > 100);
  check_interfaces(m);
  check_blocks(m, true);
}

TEST_CASE("sg-block and sg-tfi --blocks: bad input and usage, one line, documented codes",
          "[block][cli]") {
  const std::string step = work().file("cylinder4.step");
  {
    STEPControl_Writer w;
    w.Transfer(BRepPrimAPI_MakeCylinder(10, 30).Shape(), STEPControl_AsIs);
    REQUIRE(w.Write(step.c_str()) == IFSelect_RetDone);
  }
  const Model m = run_model(step, "cyl-bad", 5);
  const std::string block = test::tool_path("sg-block") + " " + m.patches + " ";
  const std::string tfi = test::tool_path("sg-tfi") + " ";
  struct Case {
    std::string command;
    int code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {block + "-o " + work().file("b.json"), 1, "spacing"},
      {block + "--spacing 0 -o " + work().file("b.json"), 1, "--spacing must be a positive"},
      {block + "--spacing 5 --dist 999=arc -o " + work().file("b.json"), 1,
       "--dist 999=...: no block uses edge 999"},
      {block + "--spacing 5 --hole-blocks ring -o " + work().file("b.json"), 1,
       "--hole-blocks: four or o-grid"},
      {block + "--spacing 5 --patches 77 -o " + work().file("b.json"), 2, "--patches: no patch 77"},
      {tfi + m.patches + " --blocks " + m.blocks + " --block 99 -o " + work().file("g.sgrid"), 2,
       "--block 99: no such block"},
      {tfi + m.patches + " --blocks " + m.blocks + " --all --size 9x9 -o " + work().file("d"), 1,
       "--size does not apply with --blocks"},
      {tfi + m.patches + " --blocks " + m.patches + " --all -o " + work().file("d"), 2,
       "is a patch file (.nurbs.json), where a blocks file (.blocks.json) is expected"},
  };
  for (const Case& c : cases) {
    const test::ToolRun r = test::run_command(c.command);
    INFO(c.command << "\n" << r.err);
    CHECK(r.exit_code == c.code);
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  CHECK_FALSE(test::file_exists(work().file("b.json")));
  CHECK_FALSE(test::file_exists(work().file("g.sgrid")));
  // A blocks file made from another patch file is refused by sg-tfi (here: one more byte).
  const std::string other = work().file("cyl-other.nurbs.json");
  test::write_file(other, test::read_file(m.patches) + "\n");
  const test::ToolRun r =
      test::run_command(tfi + other + " --blocks " + m.blocks + " --all -o " + work().file("d2"));
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("made from another patch file") != std::string::npos);
}
