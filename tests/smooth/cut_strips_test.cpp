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

struct SplitFace {
  io::PatchFile patches;
  io::BlocksFile blocks;
  io::Grid whole;
  std::vector<io::Grid> grids;
  // The cut at column `at`: block 1 is columns [0, at], block 2 [at, ni - 1]; `flip` turns
  // block 2 by 180 degrees in its indices, so the interface pairs imax with imax, reversed.
  SplitFace(int ni, int nj, int at, bool flip) {
    io::Patch patch = smooth::test::make_patch(smooth::test::distorted_plane());
    patch.id = 1;
    patches.patches.push_back(patch);
    whole = smooth::test::grid_from_uv(patch, ni, nj, [&](int i, int j) {
      return smooth::test::UV{double(i) / (ni - 1), double(j) / (nj - 1)};
    });
    io::Grid a = columns(whole, 0, at), b = columns(whole, at, ni - 1);
    if (flip) {
      const io::Grid c = b;
      for (int j = 0; j < b.nj; ++j)
        for (int i = 0; i < b.ni; ++i) {
          const size_t to = size_t(b.index(i, j)),
                       from = size_t(c.index(c.ni - 1 - i, c.nj - 1 - j));
          b.u[to] = c.u[from], b.v[to] = c.v[from];
          b.x[to] = c.x[from], b.y[to] = c.y[from], b.z[to] = c.z[from];
        }
    }
    io::BlockEdge cut;
    cut.id = 100, cut.cut = true, cut.cut_patch = 1;
    for (int k = 0; k < nj; ++k) cut.t.push_back(double(k) / (nj - 1));
    blocks.edges.push_back(cut);
    for (int id : {1, 2}) {
      io::Block blk;
      blk.id = id, blk.patch = 1, blk.ni = id == 1 ? a.ni : b.ni, blk.nj = nj;
      blocks.blocks.push_back(blk);
    }
    io::BlockInterface f;
    f.block = 1, f.side = int(io::Side::imax), f.begin = 0, f.end = nj - 1, f.donor = 2;
    f.donor_side = int(flip ? io::Side::imax : io::Side::imin);
    f.donor_begin = flip ? nj - 1 : 0, f.donor_end = flip ? 0 : nj - 1, f.reversed = flip;
    f.edge = 100;
    blocks.interfaces.push_back(f);
    a.sides[size_t(io::Side::imax)].shared = {{0, nj - 1}};
    b.sides[size_t(flip ? io::Side::imax : io::Side::imin)].shared = {{0, nj - 1}};
    grids = {a, b};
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
  for (bool flip : {false, true}) {
    SplitFace face(25, 15, 10, flip);
    smooth::EllipticOptions whole_opt = options(true).elliptic;
    const smooth::EllipticResult whole =
        smooth::elliptic_smooth(face.patches.patches[0], face.whole, whole_opt);
    REQUIRE(whole.ok());
    const double start_gap = face.largest_gap(face.grids, whole.grid);
    std::vector<const io::Block*> of = {&face.blocks.blocks[0], &face.blocks.blocks[1]};
    const smooth::ModelSmoothResult moved =
        smooth::smooth_model(face.patches, face.blocks, of, face.grids, options(true));
    INFO("flip " << flip << ": outer iterations " << moved.outer_iterations);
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
      const Vec3 p = a.point(a.ni - 1, j),
                 q = flip ? b.point(b.ni - 1, b.nj - 1 - j) : b.point(0, j);
      CHECK((p.x == q.x && p.y == q.y && p.z == q.z));
    }
  }
}
