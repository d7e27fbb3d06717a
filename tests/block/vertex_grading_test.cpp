// vertex_grading (libs/block/src, internal): the lower bound of cells for a geometric growth from
// a short neighbour (worked out by hand); a sheet of two opposite 10-cell edges next to 0.1
// edges at their starts is graded with the same fractions; a reversed partner gets them
// mirrored; a blocked or lone-uniform sheet is left as it is.
#include "vertex_grading.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sg;
using namespace sg::block;

namespace {

GradingEdge edge(int id, double length, int cells, double start_neighbour = NAN,
                 double end_neighbour = NAN) {
  GradingEdge e;
  e.id = id, e.length = length, e.cells = cells;
  e.start_neighbour = start_neighbour, e.end_neighbour = end_neighbour;
  e.gradable = true;
  return e;
}

} // namespace

TEST_CASE("graded_cells and grading_lower_bounds: a geometric growth of 1.3 from 0.1", "[block]") {
  // 0.1 * 1.3^k for k = 0..8 covers 0.1 (1.3^9 - 1) / 0.3 = 3.2015, the next would be 1.06 > 1:
  // then six cells of 1 and the rest 0.7985: 16 cells, the largest 1.
  const GradedCells g = graded_cells(10, 0.1, 0, 1, 1.3);
  CHECK(g.cells == 16);
  CHECK(g.largest == Approx(1));
  // Graded from both ends: 9 + 9 cells cover 6.403, then 3 of 1 and 0.597: 22.
  CHECK(graded_cells(10, 0.1, 0.1, 1, 1.3).cells == 22);
  CHECK(graded_cells(10, 0, 0, 1, 1.3).cells == 10); // nothing to grade from: uniform
  // Pieces: 0 short (0.1, 1 cell) before 1 (10 long, 10 cells) before 2 (10, 10): piece 1 needs
  // 16 + 1 cells; its far end reaches 1, so piece 2 keeps its 10. Piece 3 (10, 10) only meets
  // piece 0 at a block corner (no neighbour pair): kept.
  const std::vector<BoundPiece> pieces = {{0.1, 1}, {10, 10}, {10, 10}, {10, 10}};
  const Neighbours neighbours = {{{0, 1}, {1, 0}}, {{1, 1}, {2, 0}}};
  const std::vector<int> bounds = grading_lower_bounds(pieces, neighbours, 1);
  CHECK(bounds == std::vector<int>{1, 17, 10, 10});
}

TEST_CASE("vertex_gradings: a sheet graded towards short edges at its vertices", "[block]") {
  // A and B opposite, both next to 0.1 spacings at their starts (at B's end when reversed).
  for (bool reversed : {false, true}) {
    const std::vector<GradingEdge> edges = {
        edge(1, 10, 10, 0.1), reversed ? edge(2, 10, 10, NAN, 0.1) : edge(2, 10, 10, 0.1)};
    const auto graded = vertex_gradings(edges, {{1, 2, reversed}}, {});
    REQUIRE(graded.size() == 2);
    const grid::Distribution a = graded.at(1), b = graded.at(2);
    CHECK(a.kind == grid::Distribution::Kind::tanh);
    CHECK(a.first < 1.0 / kGradeAbove); // well below the uniform 1
    CHECK(a.first >= 0.1);
    CHECK((reversed ? b.last : b.first) == Approx(a.first));
    // Uniform: the jump 1 / 0.1 = 10 at the start. Graded: every ratio, the jump included, well
    // below it.
    const auto f = grid::distribution_fractions(a, 11, 10);
    CHECK(largest_size_ratio(f, 10, 0.1, NAN) < 0.5 * 10);
    std::vector<double> uniform(11);
    for (int k = 0; k <= 10; ++k) uniform[size_t(k)] = k / 10.0;
    CHECK(largest_size_ratio(uniform, 10, 0.1, NAN) == Approx(10));
  }
  // B opposite a side of several edges: the sheet keeps equal arc length.
  CHECK(vertex_gradings({edge(1, 10, 10, 0.1), edge(2, 10, 10)}, {{1, 2, false}}, {2}).empty());
  // No short neighbour: nothing to grade.
  CHECK(vertex_gradings({edge(1, 10, 10, 1.0), edge(2, 8, 10)}, {}, {}).empty());
}
