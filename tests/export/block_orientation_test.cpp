// orient_blocks on a closed cube of six grids in mixed orientations: afterwards every normal
// points out (checked by the normal of every cell against the cube's centre), and the two cells
// beside every interface node agree; an open strip of two blocks is made consistent.
#include "export_test_grids.h"
#include "surfgrid/io/block_grids.h"
#include "surfgrid/io/block_orientation.h"

#include <catch2/catch.hpp>

#include <functional>

using namespace sg;
using namespace sg::io;

namespace {

// Interfaces found from the coordinates: every pair of sides (of different grids) whose nodes
// coincide forwards or backwards.
BlocksFile connect(const std::vector<Grid>& grids) {
  BlocksFile file;
  for (size_t a = 0; a < grids.size(); ++a) {
    Block b;
    b.id = int(a) + 1, b.ni = grids[a].ni, b.nj = grids[a].nj;
    file.blocks.push_back(b);
  }
  for (size_t a = 0; a < grids.size(); ++a)
    for (size_t b = a + 1; b < grids.size(); ++b)
      for (int sa = 0; sa < 4; ++sa)
        for (int sb = 0; sb < 4; ++sb) {
          const Grid &ga = grids[a], &gb = grids[b];
          const int n = side_nodes(ga, Side(sa));
          if (n != side_nodes(gb, Side(sb))) continue;
          for (bool backwards : {false, true}) {
            bool same = true;
            for (int k = 0; k < n && same; ++k) {
              const auto p = side_node(ga, Side(sa), k);
              const auto q = side_node(gb, Side(sb), backwards ? n - 1 - k : k);
              same = distance(ga.point(p[0], p[1]), gb.point(q[0], q[1])) < 1e-12;
            }
            if (!same) continue;
            BlockInterface f;
            f.block = int(a) + 1, f.side = sa, f.begin = 0, f.end = n - 1;
            f.donor = int(b) + 1, f.donor_side = sb;
            f.donor_begin = backwards ? n - 1 : 0, f.donor_end = backwards ? 0 : n - 1;
            f.reversed = backwards;
            file.interfaces.push_back(f);
          }
        }
  return file;
}

Vec3 cell_normal(const Grid& g, int i, int j) {
  return cross(g.point(i + 1, j + 1) - g.point(i, j), g.point(i, j + 1) - g.point(i + 1, j));
}

BlockTurns orient(const BlocksFile& file, const std::vector<Grid>& grids) {
  std::vector<const Block*> of;
  std::vector<const Grid*> pointers;
  for (size_t k = 0; k < grids.size(); ++k)
    of.push_back(&file.blocks[k]), pointers.push_back(&grids[k]);
  return orient_blocks(file, of, pointers);
}

} // namespace

TEST_CASE("orient_blocks: a closed cube ends up with every normal pointing out",
          "[export][orientation]") {
  // The six faces of [-1,1]^3, each gridded 4 x 3 with its own (u,v) axes, some inward.
  using Map = std::function<Vec3(double, double)>;
  const std::vector<Map> faces = {
      [](double s, double t) {
        return Vec3{1, 2 * s - 1, 2 * t - 1};
      }, // x = 1, out
      [](double s, double t) {
        return Vec3{-1, 2 * s - 1, 2 * t - 1};
      }, // x = -1, in
      [](double s, double t) {
        return Vec3{2 * t - 1, 1, 2 * s - 1};
      }, // y = 1, out
      [](double s, double t) {
        return Vec3{2 * s - 1, -1, 2 * t - 1};
      }, // y = -1, out
      [](double s, double t) {
        return Vec3{2 * s - 1, 2 * t - 1, 1};
      }, // z = 1, out
      [](double s, double t) {
        return Vec3{2 * s - 1, 2 * t - 1, -1};
      }, // z = -1, in
  };
  std::vector<Grid> grids;
  for (const Map& f : faces)
    grids.push_back(
        test::grid_of(4, 4, [&](int i, int j, double, double) { return f(i / 3.0, j / 3.0); }));
  const BlocksFile file = connect(grids);
  REQUIRE(file.interfaces.size() == 12);
  const BlockTurns turns = orient(file, grids);
  CHECK(turns.conflicts == 0);
  for (size_t k = 0; k < grids.size(); ++k) {
    const Grid g = turns.turn[k] ? reversed_in_i(grids[k]) : grids[k];
    for (int j = 0; j + 1 < g.nj; ++j)
      for (int i = 0; i + 1 < g.ni; ++i) {
        const Vec3 centre =
            0.25 * (g.point(i, j) + g.point(i + 1, j) + g.point(i + 1, j + 1) + g.point(i, j + 1));
        INFO("face " << k << " cell " << i << "," << j);
        CHECK(dot(cell_normal(g, i, j), centre) > 0);
      }
  }
  // Exactly the inward faces are turned.
  CHECK(turns.turn == std::vector<bool>{false, true, false, false, false, true});
}

TEST_CASE("orient_blocks: an open strip of two blocks becomes consistent",
          "[export][orientation]") {
  // B shares A's imax side, its own jmin, running the same way: B's normal points down.
  std::vector<Grid> grids = {test::grid_of(3, 3,
                                           [](int i, int j, double, double) {
                                             return Vec3{i / 2.0, j / 2.0, 0};
                                           }),
                             test::grid_of(3, 3, [](int i, int j, double, double) {
                               return Vec3{1 + j / 2.0, i / 2.0, 0};
                             })};
  const BlocksFile file = connect(grids);
  REQUIRE(file.interfaces.size() == 1);
  const BlockTurns turns = orient(file, grids);
  const Grid a = turns.turn[0] ? reversed_in_i(grids[0]) : grids[0];
  const Grid b = turns.turn[1] ? reversed_in_i(grids[1]) : grids[1];
  CHECK(turns.turn[0] != turns.turn[1]);
  CHECK(dot(cell_normal(a, 0, 0), cell_normal(b, 0, 0)) > 0);
}
