// Cuts inside one face move as interior lines (smooth/model_smooth.h, issue 15): one grid of a
// distorted plane split by a cut into two blocks and smoothed by smooth_model comes out as the
// grid smoothed in one piece; with the cut held it does not (the test's negative control).
#include "smooth_test_support.h"

#include "surfgrid/smooth/elliptic_smooth.h"
#include "surfgrid/smooth/model_smooth.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sg;

namespace {

// Columns [first, last] of a grid as a grid of its own.
io::Grid columns(const io::Grid& g, int first, int last) {
  io::Grid c = g;
  c.resize(last - first + 1, g.nj);
  for (int j = 0; j < g.nj; ++j)
    for (int i = first; i <= last; ++i) {
      const size_t from = size_t(g.index(i, j)), to = size_t(c.index(i - first, j));
      c.u[to] = g.u[from], c.v[to] = g.v[from];
      c.x[to] = g.x[from], c.y[to] = g.y[from], c.z[to] = g.z[from];
    }
  return c;
}

// How block 2's indices sit against the whole grid's.
enum class Turn { none, half, quarter };

struct SplitFace {
  io::PatchFile patches;
  io::BlocksFile blocks;
  io::Grid whole;
  std::vector<io::Grid> grids;
  Turn turn;
  int nj;
  // The cut at column `at`: block 1 is columns [0, at], block 2 [at, ni - 1], its indices as the
  // whole's (the interface pairs imax with imin), turned by 180 degrees (imax with imax,
  // reversed) or by 90 degrees (imax with jmin, reversed: i and j swap roles).
  SplitFace(int ni, int nj_, int at, Turn turn_) : turn(turn_), nj(nj_) {
    io::Patch patch = smooth::test::make_patch(smooth::test::distorted_plane());
    patch.id = 1;
    patches.patches.push_back(patch);
    whole = smooth::test::grid_from_uv(patch, ni, nj, [&](int i, int j) {
      return smooth::test::UV{double(i) / (ni - 1), double(j) / (nj - 1)};
    });
    const io::Grid a = columns(whole, 0, at), c = columns(whole, at, ni - 1);
    io::Grid b = c;
    if (turn == Turn::quarter) b.resize(nj, c.ni);
    for (int j = 0; j < b.nj; ++j)
      for (int i = 0; i < b.ni; ++i) {
        const std::array<int, 2> w = turn == Turn::none ? std::array<int, 2>{i, j}
                                     : turn == Turn::half
                                         ? std::array<int, 2>{c.ni - 1 - i, nj - 1 - j}
                                         : std::array<int, 2>{j, nj - 1 - i};
        const size_t to = size_t(b.index(i, j)), from = size_t(c.index(w[0], w[1]));
        b.u[to] = c.u[from], b.v[to] = c.v[from];
        b.x[to] = c.x[from], b.y[to] = c.y[from], b.z[to] = c.z[from];
      }
    io::BlockEdge cut;
    cut.id = 100, cut.cut = true, cut.cut_patch = 1;
    for (int k = 0; k < nj; ++k) cut.t.push_back(double(k) / (nj - 1));
    blocks.edges.push_back(cut);
    for (const io::Grid* g : {&a, static_cast<const io::Grid*>(&b)}) {
      io::Block blk;
      blk.id = int(blocks.blocks.size()) + 1, blk.patch = 1, blk.ni = g->ni, blk.nj = g->nj;
      blocks.blocks.push_back(blk);
    }
    const io::Side b_side = turn == Turn::none   ? io::Side::imin
                            : turn == Turn::half ? io::Side::imax
                                                 : io::Side::jmin;
    const bool reversed = turn != Turn::none;
    io::BlockInterface f;
    f.block = 1, f.side = int(io::Side::imax), f.begin = 0, f.end = nj - 1, f.donor = 2;
    f.donor_side = int(b_side);
    f.donor_begin = reversed ? nj - 1 : 0, f.donor_end = reversed ? 0 : nj - 1;
    f.reversed = reversed, f.edge = 100;
    blocks.interfaces.push_back(f);
    grids = {a, b};
    grids[0].sides[size_t(io::Side::imax)].shared = {{0, nj - 1}};
    grids[1].sides[size_t(b_side)].shared = {{0, nj - 1}};
  }
  // Block 2's node on the cut at the whole grid's row j.
  Vec3 b_cut_node(const io::Grid& b, int j) const {
    return turn == Turn::none   ? b.point(0, j)
           : turn == Turn::half ? b.point(b.ni - 1, nj - 1 - j)
                                : b.point(nj - 1 - j, 0);
  }
  // The largest distance between a node of the result's block 1 and of the whole grid.
  double largest_gap(const std::vector<io::Grid>& result, const io::Grid& reference) const {
    double gap = 0;
    const io::Grid& a = result[0];
    for (int j = 0; j < a.nj; ++j)
      for (int i = 0; i < a.ni; ++i)
        gap = std::max(gap, norm(a.point(i, j) - reference.point(i, j)));
    return gap;
  }
};

// floating: the cut moves (sg-smooth --bc shared=floating); else it is held.
smooth::ModelSmoothOptions options(bool floating) {
  smooth::ModelSmoothOptions opt;
  opt.elliptic.control = smooth::ControlMode::none;
  opt.elliptic.tolerance = 1e-10;
  opt.floating = floating;
  opt.move_tolerance = 1e-8;
  return opt;
}

} // namespace

TEST_CASE("smooth_model: a face split by a cut smooths as one grid", "[smooth][cuts]") {
  for (Turn turn : {Turn::none, Turn::half, Turn::quarter}) {
    SplitFace face(25, 15, 10, turn);
    smooth::EllipticOptions whole_opt = options(true).elliptic;
    const smooth::EllipticResult whole =
        smooth::elliptic_smooth(face.patches.patches[0], face.whole, whole_opt);
    REQUIRE(whole.ok());
    const double start_gap = face.largest_gap(face.grids, whole.grid);
    std::vector<const io::Block*> of = {&face.blocks.blocks[0], &face.blocks.blocks[1]};
    const smooth::ModelSmoothResult moved =
        smooth::smooth_model(face.patches, face.blocks, of, face.grids, options(true));
    INFO("turn " << int(turn) << ": outer iterations " << moved.outer_iterations);
    REQUIRE(moved.ok());
    CHECK(moved.moving_cuts == 1);
    const smooth::ModelSmoothResult held =
        smooth::smooth_model(face.patches, face.blocks, of, face.grids, options(false));
    REQUIRE(held.ok());
    const double gap_moved = face.largest_gap(moved.grids, whole.grid);
    const double gap_held = face.largest_gap(held.grids, whole.grid);
    INFO("start " << start_gap << ", moved " << gap_moved << ", held " << gap_held);
    CHECK(gap_held > 0.01 * start_gap);
    CHECK(gap_moved < 1e-6 * start_gap);
    // The cut's nodes are the same in both blocks, to the bit.
    const io::Grid &a = moved.grids[0], &b = moved.grids[1];
    for (int j = 0; j < a.nj; ++j) {
      const Vec3 p = a.point(a.ni - 1, j), q = face.b_cut_node(b, j);
      CHECK((p.x == q.x && p.y == q.y && p.z == q.z));
    }
  }
}
