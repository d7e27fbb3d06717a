// elliptic_smooth: the entry of sg-smooth (see elliptic_smooth.h). Set-up, the multigrid cycle
// and the phases of a run (Phase, Solver::next_phase); the sweeps are in elliptic_level.cpp, the
// sliding sides in sliding_sides.cpp, the boundary controls in orthogonal_controls.cpp.
#include "surfgrid/smooth/elliptic_smooth.h"

#include "surfgrid/core/numbers.h"

#include "elliptic_level.h"
#include "level_controls.h"
#include "multigrid_transfer.h"
#include "orthogonal_controls.h"
#include "side_walk.h"
#include "sliding_sides.h"
#include "surface_form.h"
#include "surfgrid/core/error.h"
#include "surfgrid/grid/side_curve.h"
#include "surfgrid/nurbs/evaluate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <thread>

namespace sg::smooth {

SolverKind parse_solver_kind(const std::string& text) {
  if (text == "multigrid") return SolverKind::multigrid;
  if (text == "sor") return SolverKind::sor;
  throw_usage("--solver: '" + text + "' is not multigrid or sor");
}

const char* stop_reason_name(StopReason r) {
  switch (r) {
  case StopReason::converged:
    return "converged";
  case StopReason::stagnated:
    return "stagnated";
  case StopReason::max_iterations:
    return "max-iterations";
  case StopReason::diverged:
    return "diverged";
  }
  return "?";
}

void EllipticOptions::validate() const {
  if (!(tolerance > 0) || !std::isfinite(tolerance)) throw_usage("--tolerance must be > 0");
  if (max_iterations < 0) throw_usage("--max-iterations must be >= 0");
  if (!(control_weight >= 0 && control_weight <= 1))
    throw_usage("--control-weight must be in [0,1]");
  if (threads < 0) throw_usage("--threads must be >= 0");
  if (!std::isnan(sor_omega) && !(sor_omega > 0 && sor_omega < 2))
    throw_usage("--sor-omega must be in (0,2)");
  for (const SideBoundary& b : boundary)
    if (b.condition == SideCondition::dirichlet_orthogonal && !(b.spacing > 0))
      throw_usage("--bc: dirichlet-orthogonal needs a spacing > 0");
}

namespace {

using detail::Level;

// A residual below this fraction of its rounding level estimate (elliptic_residual.h) is solved
// already (the initial check); a stagnation within kFloorFactor x the estimate is reported as
// the rounding floor (StopReason::rounding_floor).
constexpr double kRoundingFactor = 0.1, kFloorFactor = 3.0;
// A stagnation within this factor of the tolerance is convergence (a stall just above it is not
// worth a fallback's thousands of sweeps).
constexpr double kToleranceFactor = 10.0;
// Default caps on the iterations of a run, fallbacks included: multigrid (of which at most 200
// cycles, 1000 with sliding sides, the rest SOR sweeps after a stagnation) and SOR alone.
constexpr int kDefaultCap = 20000, kDefaultSorCap = 100000;
int iteration_cap(const EllipticOptions& opt) {
  return opt.max_iterations > 0                ? opt.max_iterations
         : opt.solver == SolverKind::multigrid ? kDefaultCap
                                               : kDefaultSorCap;
}
// A residual this many times the initial one (or not finite) is divergence.
constexpr double kDivergedGrowth = 1e6;
// A multigrid cycle that multiplies the lowest residual so far by more than this drops the
// coarsest level (coarse_correction_overshot()).
constexpr double kOvershootGrowth = 2.0;
// A new best residual: below this fraction of the best so far (multigrid: halved; a healthy cycle
// divides it by ~10), or for SOR sweeps a 1% gain.
constexpr double kBestGainMultigrid = 0.5, kBestGainSor = 0.99;
// Steady progress over a window of cycles: the last residual at most this fraction of the one a
// window before (0.97 per cycle over 12 cycles).
constexpr double kSteadyGain = 0.7;
// SOR sweeps that fall steadily but too slowly stop once, at the rate of the last kReachWindow
// sweeps, the tolerance lies beyond kReachMargin x what remains of the cap: the cap would be
// reached unconverged (exit 4) anyway, only later (turbine.stp face 30 all=orthogonal: ~4e5
// more sweeps needed at 1e-2; 20000 sweeps, 41 s, before it said so).
constexpr int kReachWindow = 1000;
constexpr double kReachMargin = 2.0;
// Sliding sides start sliding when the relative residual is below kSlideStart, or after
// kSlideDelay cycles (release_sides()).
constexpr double kSlideStart = 1e-3;
constexpr int kSlideDelay = 10;
using detail::kControlDecay;
using detail::kControlSettled;
using detail::OrthogonalControlSide;
using detail::SideWalk;
using detail::SlidingSide;
using detail::SurfaceSampler;

// Hold the ring of nodes beside each degenerate side of `level` (the row one step inside it), on
// a level at least 4 nodes across that side (why: at the two calls, fine and coarse levels).
void hold_rings_beside_poles(Level& level, const std::array<SideCondition, 4>& cond) {
  for (int s = 0; s < 4; ++s) {
    if (cond[s] != SideCondition::degenerate) continue;
    const SideWalk walk{io::Side(s), level.ni, level.nj};
    if ((walk.along_i() ? level.nj : level.ni) < 4) continue;
    for (int n = 0; n < walk.count(); ++n) {
      const auto [i, j] = walk.node(n, 1);
      const int k = level.index(i, j);
      if (level.role[k] != detail::active) continue;
      level.role[k] = detail::fixed;
      // No metric where no residual is taken (the controls' is left at the held nodes).
      if (!level.metric.empty()) level.metric[k] = SurfaceMetric{};
    }
  }
}

// --------------------------------------------------------------------------------------------
// The solver

// The phases of a run, in the order they can follow one another; next_phase() holds the
// transitions. Every phase but sor runs multigrid cycles; the iteration count runs on through them.
enum class Phase {
  multigrid,      // cycles, no sliding side
  interior_first, // cycles, the sliding sides held until the interior has converged for them
  sliding,        // cycles, the sliding sides unknowns of every level and of the line solves
  // Fallbacks of the cycles with sliding sides when they stagnate or diverge (docs/method.md
  // "Solvers"): (1) the sides held on the coarsest level, only after an oscillation; (2) the side
  // nodes out of the line solves (their own point step only); (1) and (2) together; (3) the sides
  // slid once per cycle on the fine level only.
  coarsest_held,
  ends_out_of_lines,
  ends_out_coarsest_held,
  fine_level_sliding,
  sor,          // SOR sweeps: --solver sor, or the fallback after stagnated cycles
  frozen_sides, // cycles with the sliding sides frozen where the sweeps left them
  done
};

// Why a phase ended.
enum class PhaseEnd {
  stopped,         // record() stopped it (converged, stagnated, diverged) or its cap was reached
  sides_released,  // interior_first: the interior has converged, the sides start sliding
  sliding_stalled, // cycles with sliding sides stagnated or diverged: the next fallback
};

class Solver {
public:
  // `plain`: the plain cycle (V(1,1) on every level, no probe of the coarsest level; see
  // fast_cycle_). `used`: iterations an earlier run of the same solve took from the cap.
  // `reparam`: solve in the coordinates (s,t) of reparametrization.h; `grid` is then the
  // initial grid mapped to them and `original` the initial grid itself.
  Solver(const io::Patch& patch, const io::Grid& grid, const EllipticOptions& opt,
         bool plain = false, int used = 0,
         std::shared_ptr<const detail::Reparametrization> reparam = nullptr,
         const io::Grid* original = nullptr)
      : patch_(patch), grid_(grid), opt_(opt), plain_(plain), used_(used), kind_(opt.solver),
        reparam_(std::move(reparam)), original_(original ? original : &grid) {}
  EllipticResult run();
  bool fast_cycle() const { return fast_cycle_; }

private:
  void setup();
  bool start(EllipticResult& result);
  void set_caps();
  Phase run_phase(Phase phase, EllipticResult& result);
  Phase next_phase(Phase finished, PhaseEnd end, EllipticResult& result);
  PhaseEnd cycles_before_sliding(EllipticResult& result);
  PhaseEnd sliding_cycles(EllipticResult& result);
  PhaseEnd sor_sweeps(EllipticResult& result);
  PhaseEnd frozen_sides_cycles(EllipticResult& result);
  void finish(EllipticResult& result, bool solved);
  void release_cycle_memory();
  void write_grid(EllipticResult& result) const;

  bool cycle(int iteration, EllipticResult& result, double& rel);
  void v_cycle(int l);
  void smooth(int l, int step);
  bool fresh_metric(int l, int step) const;
  void release_sides(int iteration);
  void hold_unreachable_sides();
  bool coarse_correction_overshot(double rel, double lowest) const;
  bool drop_coarsest_level();
  bool coarsest_level_overshoots();
  bool controls_settled() const {
    for (const OrthogonalControlSide& side : controlled_)
      if (detail::control_relaxation(side, opt_) >= kControlSettled) return false;
    return true;
  }
  // The sliding sides are unknowns of the cycles (every level, relax_sliding, v_cycle's FAS).
  bool cycles_slide() const {
    return !sliding_.empty() &&
           (phase_ == Phase::sliding || phase_ == Phase::coarsest_held ||
            phase_ == Phase::ends_out_of_lines || phase_ == Phase::ends_out_coarsest_held);
  }
  bool coarsest_held() const {
    return phase_ == Phase::coarsest_held || phase_ == Phase::ends_out_coarsest_held;
  }
  bool ends_in_lines() const { return phase_ == Phase::sliding || phase_ == Phase::coarsest_held; }
  void boundary_update(int iteration);
  // The fine level's (u,v) replaced or swept outside smooth(): what a residual pass kept for its
  // next sweep (CycleWork::kept) no longer holds.
  void fine_moved() { work_[0].kept.valid = false; }
  detail::ResidualNorms fine_residual(bool fresh);
  detail::ResidualNorms fresh_residual();
  detail::ResidualNorms checked_residual(double r0);
  bool record(int iteration, double rel, double floor, EllipticResult& result);
  bool out_of_reach(int iteration, double rel, EllipticResult& result) const;
  int sor_first_ = 0; // the first SOR sweep of the run
  // The fine level's state and its true residual, to go back to when a fallback ends worse.
  struct Kept {
    std::vector<detail::DoubleDouble> u, v;
    std::vector<std::vector<double>> s;
    double relative_residual = 0;
  };
  Kept keep(double r0);
  void restore_if_worse(const Kept& kept, EllipticResult& result, double r0);

  const io::Patch& patch_;
  const io::Grid& grid_;
  const EllipticOptions opt_;
  const bool plain_;
  const int used_;
  // The fast cycle: V(2,2) on the coarse levels and the coarsest level probed before the cycles
  // (with line sweeps, no sliding side, pointwise Beltramians and 3 levels or more).
  bool fast_cycle_ = false;
  std::vector<Level> levels_;
  // v_cycle's fields of each level but the coarsest, kept between cycles (no allocation per
  // cycle).
  struct CycleWork {
    std::vector<double> r_u, r_v, n_u, n_v, rc_u, rc_v, e_u, e_v;
    std::vector<detail::DoubleDouble> u0, v0;
    // The residual pass just before the level's first pre-sweep of the fast cycle (the fine
    // level's stopping test, a coarse level's N_c(I u)) sees that sweep's first lines as it will:
    // the sweep takes their assembly from the pass (KeptAssembly).
    detail::KeptAssembly kept;
  };
  std::vector<CycleWork> work_;
  // The last fresh fine residual and the (u,v) it was taken at: the stopping test's is the
  // final one too when nothing moved since (one pass with surface evaluations fewer).
  struct FreshResidual {
    std::vector<detail::DoubleDouble> u, v;
    detail::ResidualNorms norms;
  } fresh_;
  std::vector<SurfaceSampler> samplers_;
  detail::SweepSettings sweep_;
  double weight_u_ = 1, weight_v_ = 1;
  std::vector<double> base_p_, base_q_;
  std::vector<SlidingSide> sliding_;
  std::vector<OrthogonalControlSide> controlled_;
  std::vector<std::string> warnings_;
  bool sliding_checked_ = false;         // hold_unreachable_sides() has run
  std::array<bool, 2> stiff_lines_{};    // lines across a long strip (detail::stiff_lines)
  int pre_sweeps_ = 2, post_sweeps_ = 1; // the fine level
  int coarse_pre_sweeps_ = 2, coarse_post_sweeps_ = 1; // the coarse levels but the coarsest
  // The fine level's metric cache is not where its nodes are (after a jump of the grid): the
  // next pre-sweep evaluates afresh.
  bool fine_metric_stale_ = false;
  // The fine level's metric at the initial grid's nodes is there already (the initial controls
  // evaluated it): the first residual need not evaluate the surface.
  bool initial_metric_ = false;

  // The state of the run: its phase and the solver that phase runs (after the run: the last).
  Phase phase_ = Phase::multigrid;
  SolverKind kind_;
  std::shared_ptr<const detail::Reparametrization> reparam_;
  const io::Grid* original_;
  double r0_ = 1;            // ||R_0||
  double scale_over_r0_ = 1; // the size of the initial residual's terms / ||R_0||
  int max_it_ = 0;           // the cap on all iterations
  int mg_max_ = 0;           // the cap on the iterations while cycles run
  std::chrono::steady_clock::time_point start_;
  double best_ = 0;
  int best_iteration_ = 0;
  // Where the sides started sliding (release_sides()), to go back to after an oscillation, and
  // whether a cycle with sliding sides has more than doubled the residual since.
  struct SlideStart {
    int iteration = 0;
    std::vector<detail::DoubleDouble> u, v;
    std::vector<std::vector<double>> s;
    double previous_rel = 0;
    bool oscillated = false;
  } slide_start_;
};

void Solver::setup() {
  Level fine = detail::fine_level(grid_);
  // Sides: periodic and degenerate are automatic; the rest as asked.
  std::array<SideCondition, 4> cond{};
  for (int s = 0; s < 4; ++s) {
    const io::Side side = io::Side(s);
    const bool periodic = s < 2 ? grid_.periodic_i : grid_.periodic_j;
    if (periodic)
      cond[s] = SideCondition::periodic;
    else if (detail::side_is_degenerate(grid_, side))
      cond[s] = SideCondition::degenerate;
    else
      cond[s] = opt_.boundary[s].condition;
  }
  const bool averaged = opt_.average_beltramians;
  sweep_.threads =
      opt_.threads > 0 ? opt_.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  // One evaluator for the controls and every level: it is the same surface, and its constructor
  // tabulates it. The fine level's sampler is the controls' too when it has the knot lines (they
  // always do): then the metric they evaluate at the initial nodes is the first residual's.
  const auto evaluator = std::make_shared<const nurbs::SurfaceGridEvaluator>(patch_.surface);
  samplers_.push_back(detail::make_sampler(patch_, fine, opt_.knot_cells, evaluator, reparam_));
  samplers_[0].average_beltramians = averaged;
  ControlFunctions cf{opt_.given_p, opt_.given_q};
  if (opt_.given_p.empty()) {
    SurfaceSampler own;
    if (!opt_.knot_cells) {
      own = detail::make_sampler(patch_, fine, true, evaluator, reparam_);
      own.average_beltramians = averaged;
    }
    cf = detail::level_control_functions(
        patch_, grid_, opt_.control, opt_.control_weight, opt_.control_smoothing_passes, fine,
        opt_.knot_cells ? samplers_[0] : own, sweep_.threads,
        opt_.knot_cells ? &fine.metric : nullptr, initial_metric_, all_sides_held(opt_.boundary));
  }
  base_p_ = cf.control_p, base_q_ = cf.control_q;
  fine.p = base_p_, fine.q = base_q_;
  // Beside a degenerate side (pole, apex) the ring of nodes next to it keeps its initial place: a
  // harmonic coordinate cannot take a value at a single point (a point has zero capacity), and
  // with the pole as the only condition across it the rows drift into the pole.
  hold_rings_beside_poles(fine, cond);
  levels_.push_back(std::move(fine));
  if (opt_.solver == SolverKind::multigrid)
    while (detail::can_coarsen(levels_.back()))
      levels_.push_back(detail::coarsen_structure(levels_.back()));
  // The coarse levels hold their ring beside a degenerate side too (their correction there is
  // 0): the fine ring held is not on them, and their own would drift into the pole.
  for (size_t l = 1; l < levels_.size(); ++l) hold_rings_beside_poles(levels_[l], cond);
  work_.resize(levels_.size());
  for (size_t l = 1; l < levels_.size(); ++l)
    samplers_.push_back(
        detail::make_sampler(patch_, levels_[l], opt_.knot_cells, evaluator, reparam_));
  for (SurfaceSampler& s : samplers_) s.average_beltramians = averaged;

  // Line sweeps: V(1,1) (along i before the coarse correction, along j after it), V(2,2) on the
  // coarse levels without sliding sides (below); point sweeps: V(2,1). The cheapest to a given
  // residual (docs/method.md "Solvers").
  if (opt_.line_relaxation)
    pre_sweeps_ = post_sweeps_ = coarse_pre_sweeps_ = coarse_post_sweeps_ = 1;
  const SurfaceSampler& s0 = samplers_[0];
  sweep_.beltrami_scale = opt_.beltrami_scale;
  sweep_.u_min = s0.u_min, sweep_.u_max = s0.u_max, sweep_.v_min = s0.v_min,
  sweep_.v_max = s0.v_max;
  const Level& l0 = levels_[0];
  auto unbound = [&](double du, double dv) {
    if (std::fabs(du) >= std::fabs(dv))
      sweep_.u_min = -HUGE_VAL, sweep_.u_max = HUGE_VAL;
    else
      sweep_.v_min = -HUGE_VAL, sweep_.v_max = HUGE_VAL;
  };
  if (l0.periodic_i) unbound(l0.off_i_u, l0.off_i_v);
  if (l0.periodic_j) unbound(l0.off_j_u, l0.off_j_v);
  weight_u_ = 1.0 / (s0.u_max - s0.u_min);
  weight_v_ = 1.0 / (s0.v_max - s0.v_min);

  for (int s = 0; s < 4; ++s) {
    const SideWalk walk{io::Side(s), grid_.ni, grid_.nj};
    if (cond[s] == SideCondition::orthogonal) {
      grid::SideCurve curve(patch_, grid_, io::Side(s));
      if (!curve.slidable()) continue;
      sliding_.push_back(detail::make_sliding_side(walk, std::move(curve), grid_, levels_));
    } else if (cond[s] == SideCondition::dirichlet_orthogonal && walk.count() >= 3 &&
               (walk.along_i() ? grid_.nj : grid_.ni) >= 4) {
      controlled_.push_back(detail::make_control_side(walk, opt_.boundary[s].spacing));
    }
  }
  // With sliding sides V(2,2) on the coarse levels stagnates (the 1:60 strip of
  // sliding_sides_test at 2.8e-2), and so does the retry with averaged Beltramians on some faces
  // (fuselage_bare.stp faces 6 and 7 at 65x49, which V(1,1) solves in ~250 cycles).
  fast_cycle_ = !plain_ && opt_.solver == SolverKind::multigrid && opt_.line_relaxation &&
                sliding_.empty() && !opt_.average_beltramians && levels_.size() > 2;
  if (fast_cycle_) coarse_pre_sweeps_ = coarse_post_sweeps_ = 2;
}

detail::ResidualNorms Solver::fine_residual(bool fresh) {
  return detail::level_residual(levels_[0], samplers_[0], fresh, opt_.beltrami_scale,
                                sweep_.threads, weight_u_, weight_v_, nullptr, nullptr, nullptr,
                                nullptr, true, fast_cycle_ ? &work_[0].kept : nullptr);
}

detail::ResidualNorms Solver::fresh_residual() {
  const Level& fine = levels_[0];
  if (fresh_.u.empty() || !(fresh_.u == fine.u && fresh_.v == fine.v)) {
    fresh_.norms = fine_residual(true);
    fresh_.u = fine.u, fresh_.v = fine.v;
  }
  return fresh_.norms;
}

// The residual after a cycle with the cached metric (elliptic_level.h); once that reaches the
// tolerance, the fresh one decides (the cache lags one update behind).
detail::ResidualNorms Solver::checked_residual(double r0) {
  const detail::ResidualNorms lagged = fine_residual(false);
  return lagged.residual <= opt_.tolerance * r0 ? fresh_residual() : lagged;
}

void Solver::v_cycle(int l) {
  Level& level = levels_[l];
  const SurfaceSampler& sampler = samplers_[l];
  if (l + 1 == int(levels_.size())) {
    const int sweeps = l == 0 ? 2 : std::min(400, 2 * (level.ni + level.nj));
    for (int s = 0; s < (opt_.line_relaxation ? sweeps / 2 : sweeps); ++s) smooth(l, s);
    return;
  }
  const int pre = l == 0 ? pre_sweeps_ : coarse_pre_sweeps_;
  const int post = l == 0 ? post_sweeps_ : coarse_post_sweeps_;
  for (int s = 0; s < pre; ++s) smooth(l, s);
  CycleWork& w = work_[l];
  detail::level_residual(level, sampler, false, opt_.beltrami_scale, sweep_.threads, 1.0, 1.0,
                         &w.r_u, &w.r_v, nullptr, nullptr, false);
  Level& coarse = levels_[l + 1];
  const int threads = sweep_.threads;
  detail::inject(level, coarse, threads);
  work_[l + 1].kept.valid = false;
  w.u0 = coarse.u, w.v0 = coarse.v;
  // With knot lines the injected metric holds the fine stencil's knot correction
  // (surface_metric.h), not the coarse one's: evaluate afresh so that N_c(I u) is consistent.
  const bool knotted = !samplers_[l + 1].knots.empty();
  detail::level_residual(coarse, samplers_[l + 1], knotted, opt_.beltrami_scale, sweep_.threads,
                         1.0, 1.0, nullptr, nullptr, &w.n_u, &w.n_v, false,
                         fresh_metric(l + 1, 0) ? nullptr : &work_[l + 1].kept);
  detail::restrict_full_weighting(level, w.r_u, coarse, w.rc_u, threads);
  detail::restrict_full_weighting(level, w.r_v, coarse, w.rc_v, threads);
  // Sliding sides: the FAS of the orthogonality condition.
  std::vector<std::vector<double>> s0;
  if (cycles_slide())
    s0 = detail::restrict_sliding(sliding_, level, sampler, coarse, samplers_[l + 1], l);
  // FAS right-hand side. Every term of the operator scales as (index step)^-4, and derivatives
  // per coarse step are twice those per fine step: in coarse units the residual is 16x larger.
  const int nodes = int(coarse.u.size());
  detail::for_chunks(nodes, threads, [&](int b, int e) {
    for (int k = b; k < e; ++k) {
      coarse.f_u[k] = w.n_u[k] + 16.0 * w.rc_u[k];
      coarse.f_v[k] = w.n_v[k] + 16.0 * w.rc_v[k];
    }
  });
  v_cycle(l + 1);
  w.e_u.resize(nodes), w.e_v.resize(nodes);
  detail::for_chunks(nodes, threads, [&](int b, int e) {
    for (int k = b; k < e; ++k)
      w.e_u[k] = double(coarse.u[k] - w.u0[k]), w.e_v[k] = double(coarse.v[k] - w.v0[k]);
  });
  detail::prolong_add(coarse, w.e_u, w.e_v, level, sweep_);
  w.kept.valid = false;
  if (cycles_slide()) detail::prolong_sliding(sliding_, s0, level, l);
  for (int s = 0; s < post; ++s) smooth(l, pre + s);
}

// A cycle that more than doubles the lowest residual so far, before any side slides or any
// boundary control moves the problem, has a coarse correction that overshoots: the coarsest
// levels cannot carry the parametrization (the badly-parametrized sample: a speed that changes
// 5x across the face, on 4 cells at the coarsest level; docs/method.md "Solvers").
bool Solver::coarse_correction_overshot(double rel, double lowest) const {
  return rel > kOvershootGrowth * lowest && controlled_.empty() && levels_.size() > 2;
}

// The multigrid goes on with one level fewer (its sliding-side state too).
bool Solver::drop_coarsest_level() {
  if (levels_.size() <= 2) return false;
  levels_.pop_back(), samplers_.pop_back();
  for (SlidingSide& side : sliding_)
    side.level_s.pop_back(), side.level_f.pop_back(), side.level_gap.pop_back();
  return true;
}

// Whether the coarsest level's correction overshoots (coarse_correction_overshot()), decided
// before the cycles instead of by a lost cycle: up to kProbeCycles two-grid cycles of the two
// coarsest levels on the next-to-coarsest one's own problem (the start injected, f = 0), by the
// cycles' own rule. Microseconds: those levels have 9x9 nodes or so.
bool Solver::coarsest_level_overshoots() {
  constexpr int kProbeCycles = 3;
  const int l = int(levels_.size()) - 2;
  for (int k = 1; k <= l; ++k) detail::inject(levels_[k - 1], levels_[k], 1);
  Level& level = levels_[l];
  std::fill(level.f_u.begin(), level.f_u.end(), 0.0);
  std::fill(level.f_v.begin(), level.f_v.end(), 0.0);
  auto residual = [&] {
    return detail::level_residual(level, samplers_[l], true, opt_.beltrami_scale, 1, weight_u_,
                                  weight_v_, nullptr, nullptr)
        .residual;
  };
  double lowest = residual();
  for (int c = 0; c < kProbeCycles; ++c) {
    v_cycle(l);
    const double r = residual();
    if (r > kOvershootGrowth * lowest) return true;
    lowest = std::min(lowest, r);
  }
  return false;
}

// Sliding sides whose orthogonality cannot be reached (unreachable()) are held where they are.
void Solver::hold_unreachable_sides() {
  sliding_checked_ = true;
  std::vector<SlidingSide> kept;
  for (SlidingSide& side : sliding_) {
    const std::string why = detail::unreachable(side, levels_[0], samplers_[0]);
    if (why.empty())
      kept.push_back(std::move(side));
    else
      warnings_.push_back(why);
  }
  sliding_ = std::move(kept);
}

// Whether smoothing step `step` of level l evaluates the surface afresh. The fast cycle's fine
// pre-sweep and its coarse levels' first post-sweep take the metric where the node's previous
// sweep evaluated it, one sweep behind; the coarse levels' first pre-sweep takes the one their
// FAS right-hand side N_c(I u) was computed with (injected, or fresh with knot lines). The lag
// vanishes at convergence, the cycles stay as many and the run takes 16% fewer instructions
// (docs/method.md "Cost of a cycle").
bool Solver::fresh_metric(int l, int step) const {
  if (!fast_cycle_ || (l == 0 && fine_metric_stale_)) return true;
  if (l == 0) return step != 0;
  const bool coarsest = l + 1 == int(levels_.size());
  return coarsest || !(step == 0 || step == coarse_pre_sweeps_);
}

// One smoothing step of the multigrid: a zebra line sweep, along i on even steps and along j on
// odd ones (cells beside a pole are thin across the meridians, on a long face along it: one of
// the two families is the strong one), or one four-colour point sweep.
void Solver::smooth(int l, int step) {
  // Sliding sides are relaxed on every level; after a stagnation or divergence of those cycles,
  // on every level but the coarsest, where they are then held (see run()).
  const bool slides = cycles_slide() && (l == 0 || l + 1 < int(levels_.size()) || !coarsest_held());
  if (opt_.line_relaxation) {
    detail::SlidingEnds ends{};
    if (slides)
      for (SlidingSide& side : sliding_)
        ends[int(side.walk.side)] = {&side.curve, &side.level_s[l], &side.level_f[l],
                                     &side.level_gap[l]};
    const bool fresh = fresh_metric(l, step);
    if (l == 0) fine_metric_stale_ = false; // a stale cache is renewed by this sweep (fresh)
    detail::line_sweep(levels_[l], samplers_[l], sweep_, step % 2 == 0,
                       slides && ends_in_lines() ? &ends : nullptr, fresh,
                       step == 0 ? &work_[l].kept : nullptr);
  } else {
    detail::colour_sweep(levels_[l], samplers_[l], sweep_);
  }
  work_[l].kept.valid = false; // the level moved
  if (slides) detail::relax_sliding(sliding_, levels_[l], samplers_[l], l);
}

void Solver::boundary_update(int iteration) {
  Level& fine = levels_[0];
  // Sliding costs a curve projection per side node: every cycle, or every 10th SOR sweep.
  // (In multigrid cycles the sides are unknowns of every level: v_cycle, relax_sliding.)
  if (cycles_slide())
    for (SlidingSide& side : sliding_) side.s = side.level_s[0];
  if ((phase_ == Phase::sor && iteration % 10 == 0) || phase_ == Phase::fine_level_sliding) {
    if (!sliding_checked_) hold_unreachable_sides();
    for (SlidingSide& side : sliding_) detail::slide(side, fine);
  }
  if (!controlled_.empty() && (kind_ == SolverKind::multigrid || iteration % 10 == 0)) {
    for (OrthogonalControlSide& side : controlled_)
      detail::update_orthogonal_control(side, fine, samplers_[0], opt_);
    detail::apply_controls(levels_, base_p_, base_q_, controlled_, opt_.boundary_decay);
    for (CycleWork& w : work_) w.kept.valid = false; // P and Q moved
  }
}

// The last record is the lowest of the last `window` + 1 and at most kSteadyGain x the one
// `window` before it: a rate of 0.97 per cycle or better, steadily.
bool steady_progress(const std::vector<IterationRecord>& history, int window) {
  const size_t n = history.size();
  if (n <= size_t(window)) return false;
  const double now = history[n - 1].relative_residual;
  for (size_t k = n - 1 - size_t(window); k + 1 < n; ++k)
    if (!(history[k].relative_residual > now)) return false;
  return now <= kSteadyGain * history[n - 1 - size_t(window)].relative_residual;
}

// Returns true when the solver should stop. `floor` is the rounding level estimate of the
// residual (elliptic_residual.h) relative to ||R_0||.
bool Solver::record(int iteration, double rel, double floor, EllipticResult& result) {
  IterationRecord rec;
  rec.iteration = iteration;
  rec.relative_residual = rel;
  rec.rounding_floor = floor;
  rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  result.history.push_back(rec);
  result.iterations = iteration;
  result.relative_residual = rel;
  if (opt_.on_iteration) opt_.on_iteration(rec);
  if (!std::isfinite(rel) || rel > kDivergedGrowth) {
    result.stop = StopReason::diverged;
    return true;
  }
  if (rel <= opt_.tolerance) {
    result.stop = StopReason::converged;
    result.at_rounding_floor = false;
    return true;
  }
  // Stagnation: no halving of the best residual in `window` multigrid cycles (a healthy cycle
  // divides it by ~10), or no 1% gain in 3000 SOR sweeps. Within kFloorFactor of the rounding
  // estimate a shorter window applies and the stop is reported as the rounding floor. The
  // estimate alone never stops the solver: it is a bound, the measured floors lie well below it.
  const bool multigrid = kind_ == SolverKind::multigrid;
  if (iteration == 1 || rel < (multigrid ? kBestGainMultigrid : kBestGainSor) * best_)
    best_ = rel, best_iteration_ = iteration;
  const bool near_floor = rel <= kFloorFactor * floor;
  // Near the tolerance: within 10x of it, against ||R_0|| or against the size of the terms,
  // whichever is larger (a start that nearly solves the system has a small ||R_0||, and the
  // relative residual then measures noise).
  const bool near_tolerance =
      rel <= kToleranceFactor * opt_.tolerance * std::max(1.0, scale_over_r0_);
  // Sliding sides travel far from a TFI start, and the cycles' residual oscillates on the way:
  // a longer window there.
  const int mg_window = cycles_slide() ? 12 : 5;
  const bool near = near_floor || near_tolerance;
  const int window = multigrid ? (near ? 3 : mg_window) : (near ? 300 : 3000);
  // The boundary controls (dirichlet-orthogonal) move the target of the cycles until they settle
  // (~800 updates, one per cycle): no stagnation is called on that moving problem.
  if (multigrid && !controls_settled()) {
    best_ = rel, best_iteration_ = iteration;
    return false;
  }
  // Cycles with sliding sides that keep a steady rate (at least 30% over the window, at a new
  // low) are converging, not stagnating, even when they do not halve it.
  if (multigrid && cycles_slide() && steady_progress(result.history, mg_window)) return false;
  if (!multigrid && !near && out_of_reach(iteration, rel, result)) {
    result.stop = StopReason::stagnated;
    return true;
  }
  if (iteration - best_iteration_ >= window) {
    result.stop = near ? StopReason::converged : StopReason::stagnated;
    result.at_rounding_floor = near_floor;
    result.near_tolerance = near_tolerance && !near_floor;
    return true;
  }
  return false;
}

// Whether the tolerance is out of reach of the SOR sweeps within the cap, at their rate over the
// last kReachWindow sweeps (result.iterations_needed set then).
bool Solver::out_of_reach(int iteration, double rel, EllipticResult& result) const {
  const size_t n = result.history.size();
  if (iteration - sor_first_ < kReachWindow || n <= size_t(kReachWindow)) return false;
  const double before = result.history[n - 1 - kReachWindow].relative_residual;
  if (!(before > rel) || !(rel > opt_.tolerance)) return false;
  const double rate = std::log(rel / before) / kReachWindow; // < 0
  const double needed = std::log(opt_.tolerance / rel) / rate;
  if (!(needed > kReachMargin * (max_it_ - iteration))) return false;
  result.iterations_needed = needed;
  return true;
}

Solver::Kept Solver::keep(double r0) {
  Kept k{levels_[0].u, levels_[0].v, {}, fine_residual(true).residual / r0};
  for (const SlidingSide& side : sliding_) k.s.push_back(side.s);
  return k;
}

void Solver::restore_if_worse(const Kept& kept, EllipticResult& result, double r0) {
  if (fine_residual(true).residual / r0 <= kept.relative_residual) return;
  levels_[0].u = kept.u, levels_[0].v = kept.v;
  fine_moved();
  for (size_t q = 0; q < sliding_.size() && q < kept.s.size(); ++q)
    sliding_[q].s = sliding_[q].level_s[0] = kept.s[q];
  result.relative_residual = kept.relative_residual;
  if (result.stop != StopReason::converged) result.stop = StopReason::stagnated;
}

EllipticResult Solver::run() {
  opt_.validate();
  setup();
  EllipticResult result;
  result.levels = int(levels_.size());
  start_ = std::chrono::steady_clock::now();
  const bool solved = start(result);
  // Without sliding sides or boundary controls the coarsest level is decided before the cycles
  // (the rule in the cycles stays, for what the probe does not see).
  if (!solved && fast_cycle_ && controlled_.empty() && coarsest_level_overshoots()) {
    drop_coarsest_level();
    result.levels = int(levels_.size());
  }
  Phase phase = Phase::done;
  if (!solved)
    phase = opt_.solver == SolverKind::sor ? Phase::sor
            : sliding_.empty()             ? Phase::multigrid
                                           : Phase::interior_first;
  while (phase != Phase::done) phase = run_phase(phase, result);
  finish(result, solved);
  release_cycle_memory();
  write_grid(result);
  return result;
}

// ||R_0|| and the caps; returns whether the start is solved already (result set).
bool Solver::start(EllipticResult& result) {
  detail::ResidualNorms initial = fine_residual(!initial_metric_);
  // A start that is harmonic already (residual at rounding) would be "solved" before any side
  // slid: sliding sides first slide once to the feet of the perpendiculars from the interior,
  // and the residual is taken afresh.
  if (!sliding_.empty() && !(initial.residual > kRoundingFactor * initial.rounding)) {
    hold_unreachable_sides();
    for (SlidingSide& side : sliding_) {
      detail::slide(side, levels_[0]);
      detail::inject_side_parameters(side);
    }
    initial = fine_residual(true);
  }
  result.initial_residual = initial.residual;
  r0_ = initial.residual;
  scale_over_r0_ = initial.scale / r0_;
  set_caps();
  // Solved to rounding already, or to the tolerance against the size of the equations' terms
  // (a start whose ||R_0|| is tiny against its terms is not to be reduced by another tolerance).
  const bool at_rounding = !(r0_ > kRoundingFactor * initial.rounding);
  const bool solved = at_rounding || r0_ <= opt_.tolerance * initial.scale;
  if (solved) {
    result.stop = StopReason::converged;
    result.at_rounding_floor = at_rounding;
    result.rounding_floor = initial.rounding / r0_;
    result.relative_residual = 0;
  }
  return solved;
}

void Solver::set_caps() {
  // Multigrid with boundary controls: by default enough cycles for the controls to settle
  // (controls_settled()) and 100 more.
  int settle = 0;
  if (!controlled_.empty())
    settle = int(
        std::ceil(std::log(kControlSettled / opt_.boundary_relaxation) / std::log(kControlDecay)));
  // With sliding sides, 1000 cycles: those that keep a steady rate go on past 200
  // (steady_progress()), the others stagnate well before.
  const int mg_cycles = sliding_.empty() ? 200 : 1000;
  // The cap counts every iteration, cycles and fallback sweeps alike (--max-iterations, or
  // kDefaultCap); the multigrid cycles among them are at most mg_cycles by default.
  max_it_ = iteration_cap(opt_) - used_;
  mg_max_ =
      opt_.max_iterations > 0 ? max_it_ : std::min(max_it_, std::max(mg_cycles, settle + 100));
}

Phase Solver::run_phase(Phase phase, EllipticResult& result) {
  phase_ = phase;
  kind_ = phase == Phase::sor ? SolverKind::sor : SolverKind::multigrid;
  PhaseEnd end = PhaseEnd::stopped;
  switch (phase) {
  case Phase::multigrid:
  case Phase::interior_first:
    end = cycles_before_sliding(result);
    break;
  case Phase::sliding:
  case Phase::coarsest_held:
  case Phase::ends_out_of_lines:
  case Phase::ends_out_coarsest_held:
  case Phase::fine_level_sliding:
    end = sliding_cycles(result);
    break;
  case Phase::sor:
    end = sor_sweeps(result);
    break;
  case Phase::frozen_sides:
    end = frozen_sides_cycles(result);
    break;
  case Phase::done:
    break;
  }
  return next_phase(phase, end, result);
}

// The transitions between phases, all of them.
Phase Solver::next_phase(Phase finished, PhaseEnd end, EllipticResult& result) {
  if (end == PhaseEnd::sides_released) return Phase::sliding;
  if (end == PhaseEnd::sliding_stalled) {
    // Fallback (1) only after an oscillation: a monotone stagnation goes to (2) directly.
    const bool held = coarsest_held(), in_lines = ends_in_lines();
    if (!held && slide_start_.oscillated && levels_.size() >= 2)
      return in_lines ? Phase::coarsest_held : Phase::ends_out_coarsest_held;
    if (in_lines) return held ? Phase::ends_out_coarsest_held : Phase::ends_out_of_lines;
    return Phase::fine_level_sliding;
  }
  // Stagnated cycles: SOR takes over from where they stopped (a point smoother loses its rate
  // beside a pole). Not after cycles that never got the residual below a tenth of its start with
  // pointwise Beltramians and no sliding side: no smoother fixes those, elliptic_smooth's second
  // run with averaged Beltramians does.
  // Not after the fast cycle: the plain run takes over from the start then (elliptic_smooth).
  if (finished != Phase::sor && finished != Phase::frozen_sides && !fast_cycle_ &&
      result.stop == StopReason::stagnated &&
      !(opt_.average_beltramians == false && sliding_.empty() && best_ >= 0.1)) {
    result.sor_fallback = true;
    best_iteration_ = result.iterations;
    return Phase::sor;
  }
  // Sliding sides leave a noise floor (each slide moves the side nodes by the projection's own
  // tolerance): a stagnation below 1e-6 is finished with the sides frozen. Higher up the grid is
  // still far from orthogonal sides, and freezing it there would lose orthogonality.
  if (finished != Phase::frozen_sides && result.stop == StopReason::stagnated &&
      !sliding_.empty() && result.relative_residual < 1e-6)
    return Phase::frozen_sides;
  return Phase::done;
}

// One multigrid cycle, its boundary update and its record; rel = the relative residual. Returns
// record()'s verdict. (Boundary nodes that slid changed their neighbours' stencils only through
// (u,v) differences, so the cached metric stays valid for them.)
bool Solver::cycle(int iteration, EllipticResult& result, double& rel) {
  // The fallbacks of the sliding cycles translate the lines across a long strip first, so that
  // the line sweeps follow them (docs/method.md "Solvers").
  if (cycles_slide() && phase_ != Phase::sliding)
    detail::translate_lines(sliding_, levels_[0], samplers_[0], sweep_, weight_u_, weight_v_,
                            stiff_lines_);
  v_cycle(0);
  boundary_update(iteration);
  const detail::ResidualNorms norms = checked_residual(r0_);
  rel = norms.residual / r0_;
  return record(iteration, norms.residual / r0_, norms.rounding / r0_, result);
}

// Phases multigrid and interior_first: a cycle whose coarse correction overshoots drops the
// coarsest level and goes on from the lowest-residual grid so far (the start if none was lower).
PhaseEnd Solver::cycles_before_sliding(EllipticResult& result) {
  result.stop = StopReason::max_iterations;
  std::vector<detail::DoubleDouble> best_u = levels_[0].u, best_v = levels_[0].v;
  double lowest = HUGE_VAL; // the lowest residual since the start or the last level dropped
  for (int it = result.iterations + 1; it <= mg_max_; ++it) {
    double rel = 0;
    const bool stop = cycle(it, result, rel);
    if (coarse_correction_overshot(rel, lowest) && drop_coarsest_level()) {
      levels_[0].u = best_u, levels_[0].v = best_v;
      fine_metric_stale_ = true;
      fine_moved();
      best_ = HUGE_VAL, best_iteration_ = it;
      result.stop = StopReason::max_iterations;
      result.levels = int(levels_.size());
      continue;
    }
    if (rel < lowest && levels_.size() > 2) // a level could still be dropped
      best_u = levels_[0].u, best_v = levels_[0].v;
    lowest = std::min(lowest, rel);
    if (phase_ == Phase::interior_first && result.stop != StopReason::diverged) {
      // Never stop before the sides slid.
      result.stop = StopReason::max_iterations;
      if (rel < kSlideStart || it >= kSlideDelay) {
        release_sides(it);
        return PhaseEnd::sides_released;
      }
      continue;
    }
    if (stop) break;
  }
  return PhaseEnd::stopped;
}

// The sides start sliding once the interior has converged for the initial sides: the side nodes
// then follow an interior that is right, not a TFI one.
void Solver::release_sides(int iteration) {
  hold_unreachable_sides();
  stiff_lines_ = detail::stiff_lines(sliding_, levels_[0]);
  best_ = HUGE_VAL, best_iteration_ = iteration; // the residual jumps when the sides move
  slide_start_.iteration = iteration;
  slide_start_.u = levels_[0].u, slide_start_.v = levels_[0].v;
  slide_start_.s.clear();
  for (const SlidingSide& side : sliding_) slide_start_.s.push_back(side.level_s[0]);
}

// Phases sliding to fine_level_sliding. A stagnation or divergence of cycles whose sides slide
// goes to the next fallback: back to where the sides started sliding after an oscillation or a
// divergence; a monotone stagnation goes on from its grid, the best so far.
PhaseEnd Solver::sliding_cycles(EllipticResult& result) {
  for (int it = result.iterations + 1; it <= mg_max_; ++it) {
    double rel = 0;
    const bool stop = cycle(it, result, rel);
    if (!cycles_slide()) {
      if (stop) break;
      continue;
    }
    if (it > slide_start_.iteration + 1 && rel > 2.0 * slide_start_.previous_rel)
      slide_start_.oscillated = true;
    slide_start_.previous_rel = rel;
    if (stop && (result.stop == StopReason::stagnated || result.stop == StopReason::diverged)) {
      if (slide_start_.oscillated || result.stop == StopReason::diverged) {
        levels_[0].u = slide_start_.u, levels_[0].v = slide_start_.v;
        fine_moved();
        for (size_t q = 0; q < sliding_.size(); ++q)
          sliding_[q].s = sliding_[q].level_s[0] = slide_start_.s[q];
      }
      best_ = HUGE_VAL, best_iteration_ = it;
      result.stop = StopReason::max_iterations;
      return PhaseEnd::sliding_stalled;
    }
    if (stop) break;
  }
  return PhaseEnd::stopped;
}

// SOR sweeps, within what remains of the cap. As a fallback it never leaves the residual above
// where it took over: then the grid it started from is kept.
PhaseEnd Solver::sor_sweeps(EllipticResult& result) {
  const int n = std::max(grid_.ni, grid_.nj);
  detail::SweepSettings sor = sweep_;
  sor.omega = std::isnan(opt_.sor_omega) ? std::min(1.95, 2.0 / (1.0 + std::sin(kPi / (n - 1))))
                                         : opt_.sor_omega;
  const int first = result.iterations + 1;
  sor_first_ = first;
  const Kept kept = keep(r0_);
  fine_moved();
  for (int it = first; it <= max_it_; ++it) {
    const auto seen = detail::sor_sweep(levels_[0], samplers_[0], sor, weight_u_, weight_v_);
    boundary_update(it);
    if (record(it, std::sqrt(seen.first) / r0_, std::sqrt(seen.second) / r0_, result)) break;
  }
  if (result.sor_fallback) restore_if_worse(kept, result, r0_);
  return PhaseEnd::stopped;
}

// Up to 200 cycles for the interior with the sliding sides where they are (they converge in tens
// on a fixed boundary). If they end above where the sweeps left the grid, that grid is kept.
PhaseEnd Solver::frozen_sides_cycles(EllipticResult& result) {
  const int first = result.iterations + 1, last = std::min(max_it_, result.iterations + 200);
  best_ = HUGE_VAL, best_iteration_ = result.iterations;
  const std::vector<detail::DoubleDouble> u_kept = levels_[0].u, v_kept = levels_[0].v;
  const double rel_kept = fine_residual(true).residual / r0_;
  for (int it = first; it <= last; ++it) {
    v_cycle(0);
    const detail::ResidualNorms norms = checked_residual(r0_);
    if (record(it, norms.residual / r0_, norms.rounding / r0_, result)) break;
  }
  if (result.stop != StopReason::converged && result.stop != StopReason::diverged)
    result.stop = StopReason::stagnated;
  if (result.stop != StopReason::converged && !(fine_residual(true).residual / r0_ <= rel_kept)) {
    levels_[0].u = u_kept, levels_[0].v = v_kept;
    fine_moved();
    result.stop = StopReason::stagnated;
  }
  return PhaseEnd::stopped;
}

void Solver::finish(EllipticResult& result, bool solved) {
  // The reported residual is the true one (fresh surface evaluations).
  if (!solved && result.stop != StopReason::diverged) {
    const detail::ResidualNorms last = fresh_residual();
    result.relative_residual = last.residual / r0_;
    result.rounding_floor = last.rounding / r0_;
  }
  if (result.iterations >= std::min(max_it_, kind_ == SolverKind::sor ? max_it_ : mg_max_) &&
      result.stop != StopReason::converged && result.stop != StopReason::diverged &&
      result.stop != StopReason::stagnated)
    result.stop = StopReason::max_iterations;
  // A run that ends with the residual above where it started has diverged, whatever stopped it.
  if (result.stop != StopReason::converged && !(result.relative_residual < 1.0))
    result.stop = StopReason::diverged;
}

// The cycles are over: their fields, the coarse levels and the fine level's metric cache go back
// to the heap, where the output grid and the fold check find them (a fresh page costs a fault).
void Solver::release_cycle_memory() {
  std::vector<CycleWork>().swap(work_);
  levels_.resize(1);
  samplers_.resize(1);
  std::vector<SurfaceMetric>().swap(levels_[0].metric);
  fresh_ = FreshResidual{};
}

// The grid: (u,v) of the fine level, points re-evaluated where a node moved. One evaluation a
// node gives its point and the fold check's normal there (the solver's tabulated surface).
void Solver::write_grid(EllipticResult& result) const {
  const Level& fine = levels_[0];
  const nurbs::SurfaceGridEvaluator& surface = *samplers_[0].evaluator;
  result.grid = *original_;
  io::Grid& g = result.grid;
  std::vector<Vec3> normal(g.node_count());
  // The solver's (s,t) to the surface's (u,v) (the identity without a reparametrization).
  auto to_surface = [&](double& u, double& v) {
    if (reparam_) u = reparam_->u.to_x(u), v = reparam_->v.to_x(v);
  };
  detail::for_chunks(g.nj, sweep_.threads, [&](int jb, int je) {
    nurbs::SpanHint hint;
    for (int j = jb; j < je; ++j)
      for (int i = 0; i < g.ni; ++i) {
        const int k = g.index(i, j);
        if (fine.role[k] == detail::mirror) continue;
        const bool moved = !(fine.u[k] == grid_.u[k] && fine.v[k] == grid_.v[k]);
        if (moved && !reparam_) {
          g.u[k] = double(fine.u[k]), g.v[k] = double(fine.v[k]);
        } else if (moved) {
          double u = double(fine.u[k]), v = double(fine.v[k]);
          samplers_[0].to_domain(u, v);
          to_surface(u, v);
          g.u[k] = u, g.v[k] = v;
        }
        const nurbs::SurfaceDerivatives d = surface.evaluate_first_order(g.u[k], g.v[k], hint);
        if (moved) g.x[k] = d.s.x, g.y[k] = d.s.y, g.z[k] = d.s.z;
        normal[size_t(k)] = fold_node_normal(d);
      }
  });
  nurbs::SpanHint hint;
  for (int j = 0; j < g.nj; ++j)
    for (int i = 0; i < g.ni; ++i) {
      const int k = g.index(i, j);
      if (fine.role[k] != detail::mirror) continue;
      const int ii = g.periodic_i && i == g.ni - 1 ? 0 : i;
      const int jj = g.periodic_j && j == g.nj - 1 ? 0 : j;
      const int ko = g.index(ii, jj);
      double u = double(fine.u[k]), v = double(fine.v[k]);
      to_surface(u, v);
      g.u[k] = u, g.v[k] = v;
      g.x[k] = g.x[ko], g.y[k] = g.y[ko], g.z[k] = g.z[ko];
      normal[size_t(k)] = fold_node_normal(surface.evaluate_first_order(u, v, hint));
    }
  result.control_p = fine.p, result.control_q = fine.q;
  result.warnings = warnings_;
  // The caller's staging of the output (its file written) beside the fold check of the grid.
  struct Joined {
    std::thread thread;
    ~Joined() {
      if (thread.joinable()) thread.join();
    }
  } stage;
  if (opt_.stage_output)
    stage.thread = std::thread([&] {
      try {
        result.staged_output = opt_.stage_output(g);
      } catch (...) {
        result.staged_output.reset();
      }
    });
  result.fold = find_folded_cell(patch_.surface, g, &surface, sweep_.threads, &normal);
}

// One solve: the fast cycle, and the plain one when the fast one is no result (turbine.stp face
// 14 at 65x49: stagnated at 0.46 after 14 cycles; plain: 56), within what is left of the cap.
// In parameters of uniform mean speed when options.uniform_speed (and the map applies).
EllipticResult solve_once(const io::Patch& patch, const io::Grid& initial,
                          const EllipticOptions& options, detail::UniformSpeedStart& reparam) {
  const io::Grid& start = reparam.start(options.uniform_speed);
  const auto map = reparam.map(options.uniform_speed);
  Solver solver(patch, start, options, false, 0, map, &initial);
  EllipticResult result = solver.run();
  if (!result.ok() && solver.fast_cycle() && result.iterations < iteration_cap(options)) {
    Solver plain(patch, start, options, true, result.iterations, map, &initial);
    EllipticResult again = plain.run();
    again.iterations += result.iterations;
    result = std::move(again);
  }
  return result;
}

// A retry of `first`, which was no result: one solve with `retry` within what is left of the cap
// after `used` iterations. Its result if it is one (the first warning says what failed and `how`
// it was solved; every iteration counted), else nothing; `used` grows by what it took either way.
std::optional<EllipticResult> retried(const io::Patch& patch, const io::Grid& initial,
                                      EllipticOptions retry, int cap, int& used,
                                      detail::UniformSpeedStart& reparam,
                                      const EllipticResult& first, const char* how) {
  retry.max_iterations = cap - used;
  EllipticResult again = solve_once(patch, initial, retry, reparam);
  const int before = used;
  used += again.iterations;
  if (!again.ok()) return std::nullopt;
  again.warnings.insert(again.warnings.begin(), std::string(stop_reason_name(first.stop)) +
                                                    " after " + std::to_string(first.iterations) +
                                                    " iterations " + how);
  again.iterations += before;
  return again;
}

// A retry in parameters of uniform mean speed. It runs where the default failed, and must still
// give a converged grid not worse than the start: the default blend gives way to the initial
// grid's controls, whose solution is the start up to their smoothing (docs/method.md "The last
// retry: Gauss-Seidel"). `how` is said in the warning.
EllipticOptions in_uniform_speed(const EllipticOptions& options, std::string& how) {
  EllipticOptions retry = options;
  retry.uniform_speed = true;
  if (options.control == ControlMode::blend && options.given_p.empty()) {
    retry.control = ControlMode::initial;
    how += " with the initial grid's controls";
  }
  return retry;
}

// The surface form's retry within what is left of the cap: its grid is taken only if it is not
// worse than the start (issue 16's measure); a worse one is said in `first`'s warnings.
std::optional<EllipticResult> surface_form_retry(const io::Patch& patch, const io::Grid& initial,
                                                 const EllipticOptions& options, int cap, int& used,
                                                 EllipticResult& first) {
  EllipticOptions retry = options;
  retry.surface_form = true;
  retry.max_iterations = cap - used;
  std::string how = "with every multigrid and Gauss-Seidel retry; solved by Gauss-Seidel sweeps "
                    "on the surface form of the equations (differences in space)";
  if (options.control == ControlMode::blend) {
    retry.control = ControlMode::initial;
    how += " with the initial grid's controls";
  }
  EllipticResult again = detail::surface_form_sweeps(patch, initial, retry);
  const int before = used;
  used += again.iterations;
  const std::string worse = again.ok() ? detail::worse_than_start(initial, again.grid) : "";
  if (!worse.empty())
    first.warnings.push_back("the surface form's grid was worse than the start (" + worse +
                             "), not used");
  if (again.ok() && worse.empty()) {
    again.warnings.insert(again.warnings.begin(), std::string(stop_reason_name(first.stop)) +
                                                      " after " + std::to_string(first.iterations) +
                                                      " iterations " + how);
    again.iterations += before;
    return again;
  }
  return std::nullopt;
}

// Throws bad input where the grid cannot be smoothed: fewer than 3x3 nodes, fields of other
// sizes, a u or v that is not finite.
void check_smoothable(const io::Grid& initial) {
  const size_t n = initial.node_count();
  if (initial.ni < 3 || initial.nj < 3)
    throw_bad_input("", "grid",
                    "the grid must have at least 3x3 nodes to smooth, has " +
                        std::to_string(initial.ni) + "x" + std::to_string(initial.nj));
  if (initial.u.size() != n || initial.v.size() != n || initial.x.size() != n ||
      initial.y.size() != n || initial.z.size() != n)
    throw_bad_input("", "grid", "field sizes do not match ni x nj");
  for (size_t k = 0; k < n; ++k)
    if (!std::isfinite(initial.u[k]) || !std::isfinite(initial.v[k]))
      throw_bad_input("",
                      "node (" + std::to_string(k % initial.ni) + "," +
                          std::to_string(k / initial.ni) + ")",
                      "u or v is not finite");
}

} // namespace

EllipticResult elliptic_smooth(const io::Patch& patch, const io::Grid& initial,
                               const EllipticOptions& options) {
  check_smoothable(initial);
  const int cap = iteration_cap(options);
  if (options.surface_form) {
    if (!detail::surface_form_applies(initial, options))
      throw_usage("surface_form: only on grids without a seam, a degenerate side or a sliding or "
                  "controlled side, without given controls");
    EllipticOptions o = options;
    o.max_iterations = cap;
    if (o.control == ControlMode::blend) o.control = ControlMode::initial;
    return detail::surface_form_sweeps(patch, initial, o);
  }
  detail::UniformSpeedStart reparam(patch, initial, options);
  EllipticResult result = solve_once(patch, initial, options, reparam);
  int used = result.iterations;
  // A parametrization that varies at the scale of the cells gives the discrete equations an O(1)
  // truncation error there: a run that is not a result is done again in parameters of uniform
  // mean speed, where that term is small (docs/method.md "Parameters of uniform mean speed").
  // Every retry counts against the cap.
  if (!result.ok() && !options.uniform_speed && reparam.applies() && used < cap) {
    std::string how = "in the surface's parameters; solved in parameters of uniform mean speed";
    const EllipticOptions retry = in_uniform_speed(options, how);
    how += " (the parametrization varies at the scale of the cells)";
    if (auto solved = retried(patch, initial, retry, cap, used, reparam, result, how.c_str()))
      return std::move(*solved);
  }
  // Multigrid cycles that stall or diverge with pointwise Beltramians: SOR sweeps on the fine
  // level with them, before the equations are changed (docs/method.md "SOR before averaging").
  if (result.stop != StopReason::converged && options.solver == SolverKind::multigrid &&
      !options.average_beltramians && used < cap) {
    EllipticOptions retry = options;
    retry.solver = SolverKind::sor;
    if (auto solved = retried(patch, initial, retry, cap, used, reparam, result,
                              "with multigrid cycles; solved by SOR sweeps"))
      return std::move(*solved);
  }
  // A parametrization that varies at the scale of the cells leaves the lagged iteration without
  // a stable fixed point with pointwise Beltramians: a run that did not converge is done again
  // with them averaged over the cells.
  if (result.stop != StopReason::converged && !options.average_beltramians && used < cap) {
    EllipticOptions retry = options;
    retry.average_beltramians = true;
    if (auto solved = retried(patch, initial, retry, cap, used, reparam, result,
                              "with the Beltramians at the nodes; solved with them averaged over "
                              "the cells (the parametrization varies at the scale of the cells; a "
                              "finer grid resolves it)"))
      return std::move(*solved);
  }
  // Where every multigrid solve diverges or stalls, Gauss-Seidel sweeps (SOR with omega 1) in
  // parameters of uniform mean speed (docs/method.md "The last retry: Gauss-Seidel").
  if (result.stop != StopReason::converged && options.solver == SolverKind::multigrid &&
      reparam.applies() && used < cap) {
    std::string how = "with multigrid cycles; solved by Gauss-Seidel sweeps in parameters of "
                      "uniform mean speed";
    EllipticOptions retry = in_uniform_speed(options, how);
    retry.solver = SolverKind::sor;
    retry.sor_omega = 1.0;
    if (auto solved = retried(patch, initial, retry, cap, used, reparam, result, how.c_str()))
      return std::move(*solved);
  }
  // The very last: Gauss-Seidel sweeps on the surface form of the equations, whose differences
  // are taken in space (docs/method.md "The surface form").
  if (result.stop != StopReason::converged && options.solver == SolverKind::multigrid &&
      detail::surface_form_applies(initial, options) && used < cap)
    if (auto solved = surface_form_retry(patch, initial, options, cap, used, result))
      return std::move(*solved);
  // Every attempt failed: the first run's failure is the one reported, with every iteration the
  // cap counted (the retries' too).
  if (used > result.iterations) {
    result.warnings.push_back("the retries failed too; " + std::to_string(used) +
                              " iterations in all, " + std::to_string(result.iterations) +
                              " in the first run, whose result is reported");
    result.iterations = used;
  }
  return result;
}

} // namespace sg::smooth
