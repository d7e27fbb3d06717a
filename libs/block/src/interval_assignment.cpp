#include "surfgrid/block/interval_assignment.h"

#include "surfgrid/core/error.h"

#include <glpk.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>

namespace sg::block {

namespace {

// An upper bound keeps every variable finite for the solver; no sane grid needs more cells.
constexpr double kMaxCellsPerPiece = 1e6;
// Cells beyond a factor kBand of the target (n < target / kBand or n > kBand target) cost
// kBandPenalty times more: the deviation a constraint forces is spread over many edges rather
// than put on a few (an O-grid around exhaust.stp's holes had squeezed two 33-cell edges to one
// cell each).
constexpr double kBand = 2.0;
constexpr double kBandPenalty = 10.0;

struct ProblemDeleter {
  void operator()(glp_prob* p) const { glp_delete_prob(p); }
};

// Solve with the equalities of the owners in `active` (all when null). relax: LP only.
// Returns GLPK's status of the solution found (GLP_OPT / GLP_FEAS) or GLP_NOFEAS.
int solve(const IntervalProblem& pb, const std::set<int>* dropped, bool relax,
          std::vector<int>* cells) {
  const int n = int(pb.target.size());
  std::unique_ptr<glp_prob, ProblemDeleter> lp(glp_create_prob());
  glp_prob* p = lp.get();
  glp_set_obj_dir(p, GLP_MIN);
  // Columns: n_p (1..n), d+_p (n+1..2n), d-_p (2n+1..3n), below-band b_p (3n+1..4n),
  // above-band a_p (4n+1..5n).
  glp_add_cols(p, 5 * n);
  for (int k = 0; k < n; ++k) {
    glp_set_col_bnds(p, 1 + k, GLP_DB, std::max(1, pb.lower[k]), kMaxCellsPerPiece);
    if (!relax) glp_set_col_kind(p, 1 + k, GLP_IV);
    for (int c = 1; c <= 4; ++c) glp_set_col_bnds(p, 1 + c * n + k, GLP_LO, 0, 0);
    glp_set_obj_coef(p, 1 + n + k, pb.weight[k]);
    glp_set_obj_coef(p, 1 + 2 * n + k, pb.weight[k]);
    glp_set_obj_coef(p, 1 + 3 * n + k, kBandPenalty * pb.weight[k]);
    glp_set_obj_coef(p, 1 + 4 * n + k, kBandPenalty * pb.weight[k]);
  }
  std::vector<int> ia(1), ja(1);
  std::vector<double> ar(1);
  int row = 0;
  auto add_row = [&](const std::map<int, double>& coef, int type, double rhs) {
    glp_add_rows(p, 1);
    ++row;
    glp_set_row_bnds(p, row, type, rhs, rhs);
    for (const auto& [col, a] : coef) ia.push_back(row), ja.push_back(col), ar.push_back(a);
  };
  // Deviation rows: n_p - d+_p + d-_p = target_p.
  for (int k = 0; k < n; ++k)
    add_row({{1 + k, 1.0}, {1 + n + k, -1.0}, {1 + 2 * n + k, 1.0}}, GLP_FX, pb.target[k]);
  // Band rows: n_p + b_p >= target / kBand, n_p - a_p <= kBand target.
  for (int k = 0; k < n; ++k) {
    if (pb.weight[k] <= 0) continue;
    add_row({{1 + k, 1.0}, {1 + 3 * n + k, 1.0}}, GLP_LO, pb.target[k] / kBand);
    add_row({{1 + k, 1.0}, {1 + 4 * n + k, -1.0}}, GLP_UP, kBand * pb.target[k]);
  }
  for (const IntervalProblem::Equality& e : pb.equalities) {
    if (dropped && dropped->count(e.owner)) continue;
    std::map<int, double> coef;
    for (int q : e.plus) coef[1 + q] += 1.0;
    for (int q : e.minus) coef[1 + q] -= 1.0;
    for (auto it = coef.begin(); it != coef.end();)
      it = it->second == 0 ? coef.erase(it) : std::next(it);
    if (coef.empty()) continue; // the same pieces on both sides (a seam): always holds
    add_row(coef, GLP_FX, 0.0);
  }
  glp_load_matrix(p, int(ia.size()) - 1, ia.data(), ja.data(), ar.data());

  glp_smcp simplex;
  glp_init_smcp(&simplex);
  simplex.msg_lev = GLP_MSG_OFF;
  simplex.presolve = GLP_OFF;
  const int rc = glp_simplex(p, &simplex);
  if (rc != 0 && rc != GLP_ENOPFS && rc != GLP_ENODFS)
    throw_numerical("", "interval assignment",
                    "GLPK's simplex failed (code " + std::to_string(rc) + ")");
  if (rc == GLP_ENOPFS || glp_get_status(p) == GLP_NOFEAS) return GLP_NOFEAS;
  if (relax) return glp_get_status(p);
  glp_iocp integer;
  glp_init_iocp(&integer);
  integer.msg_lev = GLP_MSG_OFF;
  integer.presolve = GLP_OFF;
  // Gomory and MIR cuts: without them branch and bound ran into the time limit on exhaust.stp
  // (118 pieces: 60 s); with them it proves optimality in ~10 ms.
  integer.gmi_cuts = GLP_ON;
  integer.mir_cuts = GLP_ON;
  integer.tm_lim = 20000; // ms: only guards a pathology; the best solution found is then kept
  integer.mip_gap = 1e-4;
  const int irc = glp_intopt(p, &integer);
  const int status = glp_mip_status(p);
  if (status == GLP_NOFEAS) return GLP_NOFEAS;
  if ((irc != 0 && irc != GLP_ETMLIM && irc != GLP_EMIPGAP) ||
      (status != GLP_OPT && status != GLP_FEAS))
    throw_numerical("", "interval assignment",
                    "GLPK's branch and cut found no integer solution (code " + std::to_string(irc) +
                        ")");
  if (cells) {
    cells->resize(size_t(n));
    for (int k = 0; k < n; ++k) (*cells)[k] = int(std::lround(glp_mip_col_val(p, 1 + k)));
  }
  return status;
}

} // namespace

IntervalSolution solve_intervals(const IntervalProblem& problem) {
  IntervalSolution out;
  glp_term_out(GLP_OFF);
  if (solve(problem, nullptr, false, &out.cells) != GLP_NOFEAS) {
    out.feasible = true;
    return out;
  }
  // Deletion filter over owners: drop an owner's equalities whenever the rest stays infeasible.
  std::set<int> owners, dropped;
  for (const auto& e : problem.equalities) owners.insert(e.owner);
  for (int owner : owners) {
    dropped.insert(owner);
    if (solve(problem, &dropped, false, nullptr) != GLP_NOFEAS) dropped.erase(owner);
  }
  for (int owner : owners)
    if (!dropped.count(owner)) out.conflicts.push_back(owner);
  return out;
}

} // namespace sg::block
