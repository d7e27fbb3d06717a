// model_quality on in-memory models with known answers: two squares sharing an edge (matched,
// then one node moved), a periodic strip (its seam), a hole nobody declared, an omitted block, the
// spacing jump across an interface, and the per-cell growth ratio across interfaces (a straight
// and a reversed pairing, a block's interface with itself, a periodic seam).
#include "grid_fixtures.h"
#include "surfgrid/quality/cell_metrics.h"
#include "surfgrid/quality/model_quality.h"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace sg;
using namespace sg::quality;

namespace {

// A: [0,1]^2 with 5 x 5 nodes; B: [1,1+w] x [0,1] with 3 x 5 nodes (w its width), sharing A's
// imax side with B's imin side, same direction. Block ids 1 and 2.
struct TwoSquares {
  io::Grid a = test::make_grid(5, 5, [](double s, double t) { return Vec3{s, t, 0}; });
  io::Grid b;
  io::BlocksFile file;
  std::vector<const io::Block*> of;
  explicit TwoSquares(double w = 0.5) {
    b = test::make_grid(3, 5, [w](double s, double t) { return Vec3{1 + w * s, t, 0}; });
    for (int id : {1, 2}) {
      io::Block block;
      block.id = id;
      file.blocks.push_back(block);
    }
    io::BlockInterface f;
    f.block = 1, f.side = int(io::Side::imax), f.begin = 0, f.end = 4;
    f.donor = 2, f.donor_side = int(io::Side::imin), f.donor_begin = 0, f.donor_end = 4;
    f.edge = 7;
    file.interfaces = {f};
    // Every other side is a free side of the model.
    file.free_sides = {{1, int(io::Side::imin), 0, 4, 1}, {1, int(io::Side::jmin), 0, 4, 2},
                       {1, int(io::Side::jmax), 0, 4, 3}, {2, int(io::Side::imax), 0, 4, 4},
                       {2, int(io::Side::jmin), 0, 2, 5}, {2, int(io::Side::jmax), 0, 2, 6}};
    of = {&file.blocks[0], &file.blocks[1]};
  }
  ModelQuality run() const { return model_quality(file, of, {&a, &b}, {1.0, 1.0}); }
};

// Each grid's per-cell growth ratio as sg-quality --blocks reports it: the larger of the one
// inside the grid (cell_metrics) and the one across the interfaces.
std::vector<std::vector<double>> model_growth(const io::BlocksFile& file,
                                              const std::vector<const io::Block*>& of,
                                              const std::vector<const io::Grid*>& grids) {
  const auto across = interface_growth(file, of, grids);
  std::vector<std::vector<double>> out;
  for (size_t g = 0; g < grids.size(); ++g) {
    out.push_back(cell_metrics(*grids[g]).growth_ratio);
    for (size_t c = 0; c < out[g].size(); ++c) out[g][c] = std::max(out[g][c], across[g][c]);
  }
  return out;
}

double largest(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end());
}

// A unit cylinder of height 1, 3 nodes in j, nodes in i at the
// angles `turns` (fractions of a turn): the cells along i are chords 2 sin(pi dt).
io::Grid cylinder(const std::vector<double>& turns) {
  io::Grid g = test::make_grid(int(turns.size()), 3, [](double, double) { return Vec3{}; });
  for (int j = 0; j < g.nj; ++j)
    for (int i = 0; i < g.ni; ++i) {
      const double a = 2 * M_PI * turns[size_t(i)];
      test::set_point(g, i, j, {std::cos(a), std::sin(a), 0.5 * j});
    }
  for (int j = 0; j < g.nj; ++j) test::set_point(g, g.ni - 1, j, g.point(0, j)); // to the bit
  return g;
}

} // namespace

TEST_CASE("model_quality: a matched interface, then one node moved", "[quality][model]") {
  TwoSquares m;
  ModelQuality q = m.run();
  CHECK(q.blocks == 2);
  CHECK(q.interface_nodes == 5);
  CHECK(q.unmatched == 0);
  CHECK(q.max_gap == 0);
  CHECK(q.undeclared_free_edges == 0);
  CHECK(q.model_size == Approx(std::sqrt(1.5 * 1.5 + 1)));
  // First spacing across: 1/4 in A, 1/4 in B (w = 0.5 over 2 cells): no jump.
  CHECK(q.max_interface_jump == Approx(1));

  test::set_point(m.b, 0, 2, {1.0, 0.5 + 1e-3, 0});
  q = m.run();
  CHECK(q.unmatched == 1);
  CHECK(q.max_gap == Approx(1e-3));
  // The moved node splits two cell edges of B's side from A's: four cell edges now open.
  CHECK(q.undeclared_free_edges == 4);
}

TEST_CASE("model_quality: spacing jump across an interface and the growth ratio",
          "[quality][model]") {
  TwoSquares m(4.0); // B's first cell across the interface is 2, A's 1/4: a jump of 8
  const auto growth = model_growth(m.file, m.of, {&m.a, &m.b});
  const ModelQuality q =
      model_quality(m.file, m.of, {&m.a, &m.b}, {largest(growth[0]), largest(growth[1])});
  CHECK(q.unmatched == 0);
  CHECK(q.max_interface_jump == Approx(8));
  CHECK(q.max_growth_ratio == Approx(8));
  CHECK(q.worst_interface.find("block 1") != std::string::npos);
  // Without the neighbours across the interface both grids are uniform: growth 1 throughout.
  for (const io::Grid* g : {&m.a, &m.b}) CHECK(largest(cell_metrics(*g).growth_ratio) == 1);
  CHECK(model_quality(m.file, m.of, {&m.a, &m.b}, {1.0, 1.0}).max_growth_ratio == 1);
}

TEST_CASE("interface_growth: first cells 1/4 and 3/4 across a shared side, ratio 3",
          "[quality][model]") {
  TwoSquares m(1.5); // A's cells are 1/4 wide, B's 3/4 (1.5 over 2 cells)
  const auto across = interface_growth(m.file, m.of, {&m.a, &m.b});
  REQUIRE(across.size() == 2);
  REQUIRE(across[0].size() == 16);
  REQUIRE(across[1].size() == 8);
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) CHECK(across[0][size_t(i + 4 * j)] == Approx(i == 3 ? 3 : 1));
    for (int i = 0; i < 2; ++i) CHECK(across[1][size_t(i + 2 * j)] == Approx(i == 0 ? 3 : 1));
  }
  // A block given alone has no neighbour across: 1 everywhere.
  const auto alone = interface_growth(m.file, {m.of[0]}, {&m.a});
  CHECK(largest(alone[0]) == 1);
}

TEST_CASE("interface_growth: a reversed pairing from a j side to an i side", "[quality][model]") {
  // A: [0,1]^2, 3 x 3 nodes, cells 1/2. B above it: its imin runs along A's jmax backwards (B's
  // node j at x = 1 - j/2), its i lines go up by d_j = 1, 2, 5 per step: B's cell j is
  // (d_j + d_j+1)/2 = 1.5, 3.5 high.
  const io::Grid a = test::make_grid(3, 3, [](double s, double t) { return Vec3{s, t, 0}; });
  const double d[] = {1, 2, 5};
  io::Grid b = test::make_grid(2, 3, [](double, double) { return Vec3{}; });
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 2; ++i) test::set_point(b, i, j, {1 - 0.5 * j, 1 + i * d[j], 0});
  io::BlocksFile file;
  file.blocks.resize(2);
  file.blocks[0].id = 1, file.blocks[1].id = 2;
  io::BlockInterface f;
  f.block = 1, f.side = int(io::Side::jmax), f.begin = 0, f.end = 2;
  f.donor = 2, f.donor_side = int(io::Side::imin), f.donor_begin = 2, f.donor_end = 0;
  f.reversed = true;
  file.interfaces = {f};
  const auto across = interface_growth(file, {&file.blocks[0], &file.blocks[1]}, {&a, &b});
  // A's cell (0,1) (x in [0,1/2]) meets B's cell 1 (3.5 / 0.5 = 7), A's (1,1) B's cell 0 (3).
  CHECK_THAT(across[0], Catch::Approx(std::vector<double>{1, 1, 7, 3}));
  CHECK_THAT(across[1], Catch::Approx(std::vector<double>{3, 7}));
}

TEST_CASE("interface_growth: a block's interface with itself and a periodic seam",
          "[quality][model]") {
  // Cells along i of 1/8, 1/8, 1/4, 1/2 of a turn: the last and the first meet at the seam, chords
  // 2 sin(pi/2) = 2 and 2 sin(pi/8): the growth across is 1 / sin(pi/8) = 2.613.
  io::Grid c = cylinder({0, 0.125, 0.25, 0.5, 1});
  const double seam = 1 / std::sin(M_PI / 8);
  io::BlocksFile file;
  file.blocks.resize(1);
  file.blocks[0].id = 1;
  // Not periodic, its imin and imax declared an interface of the block with itself.
  io::BlockInterface f;
  f.block = 1, f.side = int(io::Side::imin), f.begin = 0, f.end = 2;
  f.donor = 1, f.donor_side = int(io::Side::imax), f.donor_begin = 0, f.donor_end = 2;
  file.interfaces = {f};
  const auto across = interface_growth(file, {&file.blocks[0]}, {&c});
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i)
      CHECK(across[0][size_t(i + 4 * j)] == Approx(i == 0 || i == 3 ? seam : 1));
  const double inside = largest(cell_metrics(c).growth_ratio);
  CHECK(inside == Approx(std::sin(M_PI / 4) / std::sin(M_PI / 8))); // a 1/4 turn after a 1/8
  CHECK(largest(model_growth(file, {&file.blocks[0]}, {&c})[0]) == Approx(seam));

  // The same block periodic (a seam, not listed as an interface): cell_metrics wraps across it.
  c.periodic_i = true;
  file.blocks[0].periodic_i = true;
  file.interfaces.clear();
  CHECK(largest(interface_growth(file, {&file.blocks[0]}, {&c})[0]) == 1);
  const CellMetrics periodic = cell_metrics(c);
  CHECK(periodic.growth_ratio[0] == Approx(seam));
  CHECK(periodic.growth_ratio[3] == Approx(seam));
  const ModelQuality q =
      model_quality(file, {&file.blocks[0]}, {&c}, {largest(periodic.growth_ratio)});
  CHECK(q.max_growth_ratio == Approx(seam));
}

TEST_CASE("model_quality: undeclared holes, omitted blocks and periodic seams",
          "[quality][model]") {
  TwoSquares m;
  m.file.free_sides.pop_back(); // B's jmax is no longer declared free: 2 cell edges open
  CHECK(m.run().undeclared_free_edges == 2);

  TwoSquares alone;
  alone.of = {&alone.file.blocks[0]};
  const ModelQuality part = model_quality(alone.file, alone.of, {&alone.a}, {1.0});
  CHECK(part.interface_nodes == 0);
  CHECK(part.open_by_omission == 4); // A's imax: its donor was not given
  CHECK(part.undeclared_free_edges == 0);

  // A cylinder periodic in i: its seam columns are compared node for node.
  io::Grid c = test::make_grid(9, 3, [](double s, double t) {
    const double a = 2 * M_PI * s;
    return Vec3{std::cos(a), std::sin(a), t};
  });
  c.periodic_i = true;
  for (int j = 0; j < 3; ++j) test::set_point(c, 8, j, c.point(0, j)); // the seam to the bit
  io::BlocksFile file;
  io::Block block;
  block.id = 1;
  block.periodic_i = true;
  file.blocks = {block};
  file.free_sides = {{1, int(io::Side::jmin), 0, 8, 1}, {1, int(io::Side::jmax), 0, 8, 2}};
  const ModelQuality seam = model_quality(file, {&file.blocks[0]}, {&c}, {1.0});
  CHECK(seam.interface_nodes == 3);
  CHECK(seam.unmatched == 0);
  CHECK(seam.undeclared_free_edges == 0);
}

TEST_CASE("model_figure names every figure a gate can ask for", "[quality][model]") {
  ModelQuality q;
  q.unmatched = 3;
  double v = 0;
  REQUIRE(model_figure(q, "unmatched", v));
  CHECK(v == 3);
  for (const char* name :
       {"interface_nodes", "max_gap", "max_gap_relative", "undeclared_free_edges",
        "open_by_omission", "skipped_faces", "max_interface_jump", "max_growth_ratio", "blocks"})
    CHECK(model_figure(q, name, v));
  CHECK_FALSE(model_figure(q, "unmatched_nodes", v));
}
