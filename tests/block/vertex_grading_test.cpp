// vertex_grading (libs/block/src, internal): a sheet of two opposite 10-cell edges next to 0.1
// edges at their starts is graded with the same fractions; a reversed partner gets them mirrored;
// a blocked or lone-uniform sheet is left as it is.
#include "vertex_grading.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sg;
using namespace sg::block;

namespace {

GradingEdge edge(int id, int a, int b, double length, int cells) {
  GradingEdge e;
  e.id = id, e.start_vertex = a, e.end_vertex = b, e.length = length, e.cells = cells;
  e.start_spacing = e.end_spacing = length / cells;
  e.gradable = true;
  return e;
}

} // namespace

TEST_CASE("vertex_gradings: a sheet graded towards short edges at its vertices", "[block]") {
  // A: vertices 1 -> 2, B: 3 -> 4 (or 4 -> 3 reversed), short edges 0.1 at vertices 1 and 3.
  for (bool reversed : {false, true}) {
    std::vector<GradingEdge> edges = {edge(1, 1, 2, 10, 10),
                                      reversed ? edge(2, 4, 3, 10, 10) : edge(2, 3, 4, 10, 10),
                                      edge(3, 1, 5, 0.1, 1), edge(4, 3, 6, 0.1, 1)};
    edges[2].gradable = edges[3].gradable = false;
    const auto graded = vertex_gradings(edges, {{1, 2, reversed}}, {});
    REQUIRE(graded.size() == 2);
    const grid::Distribution a = graded.at(1), b = graded.at(2);
    CHECK(a.kind == grid::Distribution::Kind::tanh);
    CHECK(std::isnan(a.last));
    CHECK(a.first < 1.0 / kGradeAbove); // well below the uniform 1
    CHECK(a.first >= 0.1);
    CHECK((reversed ? b.last : b.first) == Approx(a.first));
    CHECK(std::isnan(reversed ? b.first : b.last));
    // Uniform: the jump 1 / 0.1 = 10 at vertex 1. Graded: every ratio, the vertex's included,
    // well below it.
    const auto f = grid::distribution_fractions(a, 11, 10);
    const double graded_cost = largest_size_ratio(f, 10, 0.1, NAN);
    CHECK(graded_cost < 0.5 * 10);
    std::vector<double> uniform(11);
    for (int k = 0; k <= 10; ++k) uniform[size_t(k)] = k / 10.0;
    CHECK(largest_size_ratio(uniform, 10, 0.1, NAN) == Approx(10));
  }
  // B opposite a side of several edges: the sheet keeps equal arc length.
  std::vector<GradingEdge> edges = {edge(1, 1, 2, 10, 10), edge(2, 3, 4, 10, 10),
                                    edge(3, 1, 5, 0.1, 1)};
  edges[2].gradable = false;
  CHECK(vertex_gradings(edges, {{1, 2, false}}, {2}).empty());
  // No short neighbour: nothing to grade.
  CHECK(vertex_gradings({edge(1, 1, 2, 10, 10), edge(2, 2, 3, 8, 10)}, {}, {}).empty());
}
