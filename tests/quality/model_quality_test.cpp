// model_quality on in-memory models with known answers: two squares sharing an edge (matched,
// then one node moved), a periodic strip (its seam), a hole nobody declared, an omitted block, and
// the spacing jump across an interface.
#include "grid_fixtures.h"
#include "surfgrid/quality/model_quality.h"

#include <catch2/catch.hpp>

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
  const ModelQuality q = m.run();
  CHECK(q.unmatched == 0);
  CHECK(q.max_interface_jump == Approx(8));
  CHECK(q.max_growth_ratio == Approx(8));
  CHECK(q.worst_interface.find("block 1") != std::string::npos);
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
