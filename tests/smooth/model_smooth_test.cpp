// sg-smooth --blocks ... --bc shared=floating (smooth/model_smooth.h) on the sample rocket, sewn
// (nose, body and skirt share their circles) and run through sg-import, sg-block, sg-tfi --blocks:
// the circles' nodes float, the model stays watertight to the bit, the grid lines crossing the
// circles are nearer right angles than with the circles held, no fold; an edge whose other block
// is not in the run stays held and says so; refusals; five blocks of exhaust.stp (../shared).
// Skipped (77) without the tools or the data.
#include "surfgrid/io/block_grids.h"
#include "surfgrid/io/blocks.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/evaluate.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <map>

using namespace sg;

namespace {

struct Rocket {
  test::TempDir dir;
  std::string patches, blocks;
  std::vector<std::string> tfi; // block-1..3
  bool ok = false;
  explicit Rocket(const std::string& block_options) {
    if (!test::have_tools({"sg-sample", "sg-import", "sg-block", "sg-tfi", "sg-smooth"})) return;
    patches = dir.file("rocket.nurbs.json"), blocks = dir.file("rocket.blocks.json");
    const std::string step = dir.file("rocket.step");
    REQUIRE(test::run_command(test::tool_path("sg-sample") + " rocket -o " + step).exit_code == 0);
    REQUIRE(
        test::run_command(test::tool_path("sg-import") + " " + step + " -o " + patches).exit_code ==
        0);
    const auto b = test::run_command(test::tool_path("sg-block") + " " + patches +
                                     " --spacing 4 -o " + blocks + " " + block_options);
    INFO(b.err);
    REQUIRE(b.exit_code == 0);
    REQUIRE(test::run_command(test::tool_path("sg-tfi") + " " + patches + " --blocks " + blocks +
                              " --all -o " + dir.file("tfi"))
                .exit_code == 0);
    for (int k = 1; k <= 3; ++k)
      tfi.push_back(dir.file("tfi/block-" + std::to_string(k) + ".tfi.sgrid"));
    ok = true;
  }
  test::ToolRun smooth(const std::vector<int>& which, const std::string& out,
                       const std::string& options) const {
    std::string grids;
    for (int k : which) grids += " " + tfi[size_t(k - 1)];
    return test::run_command(test::tool_path("sg-smooth") + " " + patches + " --blocks " + blocks +
                             grids + " -o " + dir.file(out) + " " + options);
  }
  std::vector<io::Grid> read(const std::string& out) const {
    std::vector<io::Grid> g;
    for (int k = 1; k <= 3; ++k)
      g.push_back(io::read_grid(dir.file(out + "/block-" + std::to_string(k) + ".tfi.sgrid")));
    return g;
  }
};

Vec3 at(const io::Grid& g, std::array<int, 2> ij) {
  return g.point(ij[0], ij[1]);
}

// Every interface node pair of the blocks file at the same x, y, z to the bit.
int unmatched(const io::BlocksFile& bf, const std::vector<io::Grid>& g) {
  int bad = 0;
  for (const io::BlockInterface& f : bf.interfaces)
    for (int k = f.begin; k <= f.end; ++k) {
      const int d = f.donor_begin + (f.reversed ? -(k - f.begin) : k - f.begin);
      const Vec3 p =
          at(g[size_t(f.block - 1)], io::side_node(g[size_t(f.block - 1)], io::Side(f.side), k));
      const Vec3 q = at(g[size_t(f.donor - 1)],
                        io::side_node(g[size_t(f.donor - 1)], io::Side(f.donor_side), d));
      bad += !(p.x == q.x && p.y == q.y && p.z == q.z);
    }
  return bad;
}

// The same over the interfaces between the blocks given (block id -> grid).
int unmatched_among(const io::BlocksFile& bf, const std::map<int, io::Grid>& g) {
  int bad = 0, seen = 0;
  for (const io::BlockInterface& f : bf.interfaces) {
    if (!g.count(f.block) || !g.count(f.donor)) continue;
    const io::Grid &a = g.at(f.block), &b = g.at(f.donor);
    for (int k = f.begin; k <= f.end; ++k, ++seen) {
      const int d = f.donor_begin + (f.reversed ? -(k - f.begin) : k - f.begin);
      const Vec3 p = at(a, io::side_node(a, io::Side(f.side), k));
      const Vec3 q = at(b, io::side_node(b, io::Side(f.donor_side), d));
      bad += !(p.x == q.x && p.y == q.y && p.z == q.z);
    }
  }
  return seen > 0 ? bad : -1;
}

// The largest |90 - angle| (degrees) between an interface (its nodes' chord) and the grid line
// leaving it into either block, over the nodes inside the interface.
double junction_deviation(const io::BlocksFile& bf, const std::vector<io::Grid>& g) {
  double worst = 0;
  for (const io::BlockInterface& f : bf.interfaces)
    for (auto [b, s, lo, hi] : {std::array<int, 4>{f.block, f.side, f.begin, f.end},
                                {f.donor, f.donor_side, std::min(f.donor_begin, f.donor_end),
                                 std::max(f.donor_begin, f.donor_end)}}) {
      const io::Grid& grid = g[size_t(b - 1)];
      const auto in = io::side_inward(io::Side(s));
      for (int k = lo + 1; k < hi; ++k) {
        const auto ij = io::side_node(grid, io::Side(s), k);
        const Vec3 along = at(grid, io::side_node(grid, io::Side(s), k + 1)) -
                           at(grid, io::side_node(grid, io::Side(s), k - 1));
        const Vec3 across = at(grid, {ij[0] + in[0], ij[1] + in[1]}) - at(grid, ij);
        const double c = dot(along, across) / (norm(along) * norm(across));
        worst = std::max(worst, std::abs(std::asin(c)) * 180 / M_PI);
      }
    }
  return worst;
}

} // namespace

TEST_CASE("sg-smooth --bc shared=floating: the rocket's circles float, watertight, more "
          "orthogonal",
          "[smooth][cli][model]") {
  const Rocket r("");
  if (!r.ok) return;
  const io::BlocksFile bf = io::read_blocks_file(r.blocks);
  const io::PatchFile pf = io::read_patch_file(r.patches);
  const auto held = r.smooth({1, 2, 3}, "held", "-v");
  INFO(held.err);
  REQUIRE(held.exit_code == 0);
  const auto floating = r.smooth({1, 2, 3}, "floating", "--bc shared=floating -v");
  INFO(floating.err);
  REQUIRE(floating.exit_code == 0);
  CHECK_THAT(floating.err, Catch::Contains("62 floating edge nodes, 0 cuts moving: converged"));

  const std::vector<io::Grid> h = r.read("held"), f = r.read("floating");
  CHECK(unmatched(bf, h) == 0);
  CHECK(unmatched(bf, f) == 0);
  // The circles' nodes moved (else floating did nothing), along their edge: still on both faces.
  double moved = 0, off_surface = 0;
  for (const io::BlockInterface& i : bf.interfaces)
    for (int k = i.begin + 1; k < i.end; ++k)
      for (const io::Grid* g : {&h[size_t(i.block - 1)], &f[size_t(i.block - 1)]}) {
        const auto ij = io::side_node(*g, io::Side(i.side), k);
        moved = std::max(moved,
                         distance(at(f[size_t(i.block - 1)], ij), at(h[size_t(i.block - 1)], ij)));
        const int n = g->index(ij[0], ij[1]);
        const Vec3 s = nurbs::surface_point(pf.find_patch(g->patch_id)->surface, g->u[size_t(n)],
                                            g->v[size_t(n)]);
        off_surface = std::max(off_surface, distance(s, at(*g, ij)));
      }
  CHECK(moved > 1e-6);
  CHECK(off_surface < 1e-9);
  const double before = junction_deviation(bf, h), after = junction_deviation(bf, f);
  WARN(test::formatted("rocket junction angles off 90 deg: held %.3f, floating %.3f", before,
                       after));
  CHECK(after < 0.75 * before);

  if (test::have_tools({"sg-quality"})) {
    const auto q = test::run_command(
        test::tool_path("sg-quality") + " --blocks " + r.blocks + " " + r.dir.file("floating") +
        "/*.sgrid --require 'model.unmatched==0' --require 'count_folded==0' --summary");
    INFO(q.out + q.err);
    CHECK(q.exit_code == 0);
  }
}

TEST_CASE("sg-smooth --bc shared=floating: an edge whose other block is not in the run is held",
          "[smooth][cli][model]") {
  const Rocket r("");
  if (!r.ok) return;
  const auto run = r.smooth({1, 2}, "two", "--bc shared=floating -v");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.err, Catch::Contains("edge 5 is shared with block 3, which is not in the run: "
                                      "held"));
  CHECK_THAT(run.err, Catch::Contains("31 floating edge nodes"));
  // Block 2's jmax (edge 5, shared with the skirt) keeps the input's nodes to the bit.
  const io::Grid in = io::read_grid(r.tfi[1]);
  const io::Grid out = io::read_grid(r.dir.file("two/block-2.tfi.sgrid"));
  CHECK_FALSE(std::filesystem::exists(r.dir.file("two/block-3.tfi.sgrid")));
  int changed = 0;
  for (int i = 0; i < in.ni; ++i) {
    const int n = in.index(i, in.nj - 1);
    changed += in.x[size_t(n)] != out.x[size_t(n)] || in.u[size_t(n)] != out.u[size_t(n)];
  }
  CHECK(changed == 0);
}

TEST_CASE("sg-smooth --bc shared=floating: refusals, and no grid written on a failure",
          "[smooth][cli][model]") {
  // A clustered circle (tanh at the seam) takes ~150 outer iterations: 2 are not enough.
  const Rocket r("--dist 3=tanh:first=1");
  if (!r.ok) return;
  const auto capped =
      r.smooth({1, 2, 3}, "capped", "--bc shared=floating --control none --max-outer 2");
  CHECK(capped.exit_code == 4);
  CHECK_THAT(capped.err, Catch::Contains("did not settle in 2 outer iterations"));
  CHECK_FALSE(std::filesystem::exists(r.dir.file("capped")));

  const std::string tool = test::tool_path("sg-smooth");
  const auto alone = test::run_command(tool + " " + r.patches + " " + r.tfi[0] + " -o " +
                                       r.dir.file("a.sgrid") + " --bc shared=floating");
  CHECK(alone.exit_code == 1);
  CHECK_THAT(alone.err, Catch::Contains("needs --blocks"));
  const auto twice = r.smooth({1, 1}, "twice", "--bc shared=floating");
  CHECK(twice.exit_code == 1);
  const auto several =
      test::run_command(tool + " " + r.patches + " " + r.tfi[0] + " " + r.tfi[1] + " -o x");
  CHECK(several.exit_code == 1);
}

// exhaust.stp (../shared) through sg-import, sg-block --spacing 8 and sg-tfi --blocks, once for
// the test cases that use it (exhaust()).
struct Exhaust {
  test::TempDir dir;
  std::string patches, blocks;
  bool ok = false;
  Exhaust() {
    if (!test::have_shared({"cad/exhaust.stp"}) ||
        !test::have_tools({"sg-import", "sg-block", "sg-tfi", "sg-smooth", "sg-quality"}))
      return;
    patches = dir.file("ex.nurbs.json"), blocks = dir.file("ex.blocks.json");
    REQUIRE(test::run_command(test::tool_path("sg-import") + " " +
                              test::shared_path("cad/exhaust.stp") + " -o " + patches)
                .exit_code == 0);
    REQUIRE(test::run_command(test::tool_path("sg-block") + " " + patches + " --spacing 8 -o " +
                              blocks + " --skip-unsupported")
                .exit_code == 0);
    REQUIRE(test::run_command(test::tool_path("sg-tfi") + " " + patches + " --blocks " + blocks +
                              " --all -o " + dir.file("tfi"))
                .exit_code == 0);
    ok = true;
  }
  Exhaust(const Exhaust&) = delete;
  std::string grid(const std::string& where, int block) const {
    return dir.file(where + "/block-" + std::to_string(block) + ".tfi.sgrid");
  }
  test::ToolRun smooth(int first, int last, const std::string& out,
                       const std::string& options) const {
    std::string grids;
    for (int k = first; k <= last; ++k) grids += " " + grid("tfi", k);
    return test::run_command(test::tool_path("sg-smooth") + " " + patches + " --blocks " + blocks +
                             grids + " -o " + dir.file(out) + " " + options);
  }
  std::map<int, io::Grid> read(int first, int last, const std::string& where) const {
    std::map<int, io::Grid> g;
    for (int k = first; k <= last; ++k) g[k] = io::read_grid(grid(where, k));
    return g;
  }
  // The smallest scaled Jacobian and the largest equiangle skew over blocks first..last.
  std::array<double, 2> quality(int first, int last, const std::string& where) const {
    std::string grids;
    for (int k = first; k <= last; ++k) grids += " " + grid(where, k);
    const auto q = test::run_command(test::tool_path("sg-quality") + grids +
                                     " --json - --require 'count_folded==0'");
    INFO(q.err);
    REQUIRE(q.exit_code == 0);
    std::array<double, 2> worst{1, 0};
    const nlohmann::json report = nlohmann::json::parse(q.out);
    for (const nlohmann::json& g : report["grids"]) {
      worst[0] = std::min(worst[0], g["metrics"]["scaled_jacobian"]["min"].get<double>());
      worst[1] = std::max(worst[1], g["metrics"]["skew"]["max"].get<double>());
    }
    return worst;
  }
};

const Exhaust& exhaust() {
  static const Exhaust model;
  return model;
}

TEST_CASE("sg-smooth --bc shared=floating: five blocks of exhaust.stp",
          "[smooth][cli][model][data]") {
  // Blocks 47-51 (spacing 8): a chain of faces sharing edges 66, 67, 69, 71 (20 cells each); their
  // other edges lead to blocks outside the run and stay held. docs/method.md has the figures.
  const Exhaust& ex = exhaust();
  if (!ex.ok) return;
  const auto run = ex.smooth(47, 51, "out", "--bc shared=floating --move-tolerance 1e-4 -v");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.err, Catch::Contains("which is not in the run: held"));
  CHECK_THAT(run.err, Catch::Contains("cuts moving: converged"));
  CHECK_THAT(run.err, !Catch::Contains(" 0 floating edge nodes"));
  const io::BlocksFile bf = io::read_blocks_file(ex.blocks);
  const std::map<int, io::Grid> in = ex.read(47, 51, "tfi"), out = ex.read(47, 51, "out");
  CHECK(unmatched_among(bf, in) == 0);
  CHECK(unmatched_among(bf, out) == 0);
  // Shared nodes moved (the floating edges) and stayed put (the edges to blocks not in the run).
  int moved = 0;
  for (const io::BlockInterface& f : bf.interfaces) {
    if (!in.count(f.block)) continue;
    const io::Grid &a = in.at(f.block), &b = out.at(f.block);
    for (int k = f.begin + 1; k < f.end; ++k) {
      const auto ij = io::side_node(a, io::Side(f.side), k);
      const bool differs = distance(at(a, ij), at(b, ij)) > 0;
      if (!in.count(f.donor)) CHECK_FALSE(differs);
      moved += differs;
    }
  }
  CHECK(moved > 0);
  ex.quality(47, 51, "out"); // no fold
}

TEST_CASE("sg-smooth --bc shared=floating: the cuts inside exhaust.stp face 24 move",
          "[smooth][cli][model][data]") {
  // Face 24 (spacing 8) is a butterfly: blocks 32-36, a middle block and four around it, joined by
  // eight cuts of submapping; its CAD edges lead to blocks outside the run and stay held. Held,
  // the cuts keep the 45 degree corners of the algebraic grid where they meet the face's edges.
  const Exhaust& ex = exhaust();
  if (!ex.ok) return;
  const auto held = ex.smooth(32, 36, "held", "-v");
  INFO(held.err);
  REQUIRE(held.exit_code == 0);
  CHECK_THAT(held.err, Catch::Contains("(not a CAD edge): held"));
  const auto run = ex.smooth(32, 36, "out", "--bc shared=floating -v");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.err, !Catch::Contains("(not a CAD edge): held"));
  CHECK_THAT(run.err, Catch::Contains("8 cuts moving"));
  const io::BlocksFile bf = io::read_blocks_file(ex.blocks);
  const std::map<int, io::Grid> in = ex.read(32, 36, "tfi"), out = ex.read(32, 36, "out");
  CHECK(unmatched_among(bf, out) == 0);
  int cut_nodes = 0, moved = 0;
  for (const io::BlockInterface& f : bf.interfaces) {
    if (!in.count(f.block) || !in.count(f.donor)) continue;
    const io::BlockEdge* e = bf.find_edge(f.edge);
    REQUIRE(e);
    const io::Grid &a = in.at(f.block), &b = out.at(f.block);
    for (int k = f.begin + 1; k < f.end; ++k, ++cut_nodes) {
      const auto ij = io::side_node(a, io::Side(f.side), k);
      CHECK(e->cut);
      moved += distance(at(a, ij), at(b, ij)) > 1e-3 * bf.spacing;
    }
  }
  CHECK(cut_nodes > 0);
  CHECK(moved == cut_nodes);
  const std::array<double, 2> before = ex.quality(32, 36, "held"),
                              after = ex.quality(32, 36, "out");
  INFO("min scaled Jacobian " << before[0] << " -> " << after[0] << ", max skew " << before[1]
                              << " -> " << after[1]);
  CHECK(after[0] > before[0] + 0.05);
  CHECK(after[1] < before[1] - 0.05);
}
