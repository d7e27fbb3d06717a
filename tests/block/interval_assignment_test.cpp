// Interval assignment (GLPK) on problems whose optimum is known by hand.
#include "surfgrid/block/interval_assignment.h"

#include <catch2/catch.hpp>

using sg::block::IntervalProblem;
using sg::block::solve_intervals;

namespace {

IntervalProblem pieces(const std::vector<double>& targets) {
  IntervalProblem p;
  p.target = targets;
  p.lower.assign(targets.size(), 1);
  for (double t : targets) p.weight.push_back(1.0 / std::max(t, 1.0));
  return p;
}

} // namespace

TEST_CASE("interval assignment: a free piece takes its rounded target", "[block]") {
  const auto s = solve_intervals(pieces({3.4, 7.6, 0.2}));
  REQUIRE(s.feasible);
  CHECK(s.cells == std::vector<int>{3, 8, 1}); // 0.2 -> at least one cell
}

TEST_CASE("interval assignment: opposite sides equal, relative deviation minimised", "[block]") {
  // One block, sides of 3.2 and 4.9 cells wanted: n = 3 costs 0.2/3.2 + 1.9/4.9 = 0.450,
  // n = 4 costs 0.8/3.2 + 0.9/4.9 = 0.434, n = 5 costs 1.8/3.2 + 0.1/4.9 = 0.583.
  IntervalProblem p = pieces({3.2, 4.9});
  p.equalities.push_back({{0}, {1}, 1});
  const auto s = solve_intervals(p);
  REQUIRE(s.feasible);
  CHECK(s.cells == std::vector<int>{4, 4});
}

TEST_CASE("interval assignment: a chain of pieces on one side", "[block]") {
  // Side A = pieces 0 + 1 (targets 2 and 3), side B = piece 2 (target 5): exact.
  IntervalProblem p = pieces({2, 3, 5});
  p.equalities.push_back({{0, 1}, {2}, 1});
  const auto s = solve_intervals(p);
  REQUIRE(s.feasible);
  CHECK(s.cells == std::vector<int>{2, 3, 5});
}

TEST_CASE("interval assignment: lower bounds (--min-cells, --max-turn) hold", "[block]") {
  IntervalProblem p = pieces({1.0, 1.0});
  p.lower = {6, 1};
  p.equalities.push_back({{0}, {1}, 1});
  const auto s = solve_intervals(p);
  REQUIRE(s.feasible);
  CHECK(s.cells == std::vector<int>{6, 6});
}

TEST_CASE("interval assignment: an infeasible face is named, feasible ones are not", "[block]") {
  // Face 7: one side is piece 0, the opposite pieces 0 and 1: n1 = 0 is impossible (n >= 1).
  // Face 8 is an ordinary block on pieces 2 and 3.
  IntervalProblem p = pieces({4, 2, 5, 5});
  p.equalities.push_back({{0}, {0, 1}, 7});
  p.equalities.push_back({{2}, {3}, 8});
  const auto s = solve_intervals(p);
  CHECK_FALSE(s.feasible);
  CHECK(s.conflicts == std::vector<int>{7});
}

TEST_CASE("interval assignment: a conflict spread over two faces names both", "[block]") {
  // Face 1: a = b + c; face 2: b = a + d. Together c + d = 0: infeasible; each alone is fine.
  IntervalProblem p = pieces({4, 2, 2, 2});
  p.equalities.push_back({{0}, {1, 2}, 1});
  p.equalities.push_back({{1}, {0, 3}, 2});
  const auto s = solve_intervals(p);
  CHECK_FALSE(s.feasible);
  CHECK(s.conflicts == std::vector<int>{1, 2});
}
