// interval_assignment: the node counts of every edge piece of a model at once (docs/blocking.md
// "Interval assignment"), as CUBIT's interval assignment does, solved as a mixed-integer program
// by GLPK (glp_intopt: branch and cut on the LP relaxation).
//
// Unknowns: n_p, the cells of piece p, integers >= lower_p. Constraints: for every block, the
// cells of opposite sides are equal (sum of the pieces of one side = sum of the other's).
// Objective: minimise sum_p w_p |n_p - target_p| with w_p = 1 / max(target_p, 1) (relative
// deviation, so a short edge is not sacrificed for a long one), written linearly with n_p -
// target_p = d+_p - d-_p, d+, d- >= 0. A piece with weight 0 (a degenerate edge: no length) only
// follows the constraints. In:  IntervalProblem. Out: IntervalSolution: cells per piece, or
// infeasible with a minimal set of
//      constraint owners (faces) whose constraints cannot hold together (a deletion filter: each
//      owner whose constraints can be dropped while the rest stays infeasible is dropped).
// Errors: sg::Error(Numerical) if GLPK fails for another reason than infeasibility.
// Cost: one MILP (milliseconds for a few hundred pieces); the filter, only when infeasible, one
//      LP per owner.
#pragma once

#include <string>
#include <vector>

namespace sg::block {

struct IntervalProblem {
  std::vector<double> target; // per piece: wanted cells (length / H)
  std::vector<int> lower;     // per piece: at least this many cells (>= 1)
  std::vector<double> weight; // per piece: weight of |n - target| (1/max(target,1), 0: none)
  struct Equality {
    std::vector<int> plus, minus; // sum of n over `plus` = sum over `minus` (pieces may repeat)
    int owner = 0;                // who imposes it (a patch id), for the infeasibility report
  };
  std::vector<Equality> equalities;
};

struct IntervalSolution {
  bool feasible = false;
  std::vector<int> cells;     // per piece, when feasible
  std::vector<int> conflicts; // owners of an infeasible subset, when not feasible
};

IntervalSolution solve_intervals(const IntervalProblem& problem);

} // namespace sg::block
