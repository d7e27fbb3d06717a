// elliptic_smooth: the elliptic surface grid of Khamayseh & Mastin 1996 from an initial grid.
//
// Solves the quasi-linear elliptic system (3.20)-(3.21) for the parameters (u,v) of the interior
// nodes, so the nodes stay on the surface:
//   g22 (u_xixi + P u_xi) - 2 g12 u_xieta + g11 (u_etaeta + Q u_eta) = J^2 Δ2u   (and v)
// with the grid metric g_ij of (3.18) from the analytic surface metric and central differences of
// (u,v), J = param_jacobian, and the Beltramians Δ2u, Δ2v of (3.14)-(3.15) from the NURBS's
// analytic second derivatives (surface_metric.h). Second-order central differences at unit index
// spacing.
// In:  patch (its NURBS surface and domain; its side curves for orthogonal sides), the initial
//      grid (ni x nj >= 3 x 3, i fastest, u,v inside the patch domain, x,y,z in model units,
//      not folded), options (below).
// Out: EllipticResult: the grid (u,v updated, x,y,z re-evaluated), why the solver stopped, the
//      residual history, and the fold report of the final grid. "Not converged" and "folded" are
//      fields, not exceptions; ok() is "converged and not folded" (sg-smooth exits 4 otherwise).
// Solvers: `multigrid` (default): nonlinear multigrid FAS, V(1,1) cycles of zebra line
// Gauss-Seidel (lines along i, then along j; tridiagonal, cyclic on closed lines), full
// weighting, bilinear correction, coarse operators rediscretized at each level's own index
// spacing; sliding (orthogonal) sides are unknowns of every level; when it stagnates, SOR
// continues from its state (sor_fallback). Without sliding sides, with 3 levels or more, first
// the fast cycle (V(2,2) on the coarse levels, the coarsest level probed before the cycles); a
// run of it that is no result is done again with the plain cycle; `sor`: lexicographic point SOR
// (the baseline, single-threaded). The unknowns are held in extended precision (docs/method.md
// "Solvers"). Stops when the relative residual ||R|| / ||R_0|| <= tolerance, or when it stagnates
// within 3x of its rounding level estimate (elliptic_residual.h): converged with at_rounding_floor,
// or within 10x of the tolerance against the larger of ||R_0|| and its terms' size: converged with
// near_tolerance; on other stagnation, divergence (also: a residual that ends above ||R_0||) or
// the cap (max_iterations; every iteration counts, fallbacks included). A run that does not
// converge is done again, within what is left of the cap: first in parameters of uniform mean
// speed (uniform_speed; on grids without sliding sides or seams), then with the Beltramians
// averaged over the cells (average_beltramians), last by Gauss-Seidel sweeps (SOR, omega 1) in
// parameters of uniform mean speed (multigrid runs without sliding sides or seams); the retries
// in parameters of uniform mean speed take the initial grid's controls in place of the default
// blend; the very last retry is Gauss-Seidel sweeps on the surface form (surface_form, with the
// initial grid's controls in place of the blend), whose grid is used only if it is not worse than
// the start (max equiangle skew, min scaled Jacobian); the first warning of a retry's result says
// so.
// Determinism: the multigrid result is bit-identical for any `threads` (colours are independent
// sets, sums are taken in a fixed order).
// Errors: sg::Error(BadInput) for a grid that does not fit the patch (sizes, NaN, ni or nj < 3),
// sg::Error(Usage) for invalid options. Cost: see docs/method.md and bench/smooth.
// See also: surface_metric.h, grid_metric.h, elliptic_residual.h, control_functions.h,
// boundary_conditions.h, grid_folding.h.
#pragma once

#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/smooth/boundary_conditions.h"
#include "surfgrid/smooth/control_functions.h"
#include "surfgrid/smooth/grid_folding.h"

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace sg::smooth {

enum class SolverKind { multigrid, sor };
/// "multigrid" | "sor"; throws sg::Error(Usage) otherwise.
SolverKind parse_solver_kind(const std::string& text);

// converged: the relative residual reached the tolerance, or (EllipticResult::at_rounding_floor)
// it stagnated at its rounding floor above the tolerance: it cannot fall further in this
// arithmetic, the grid is as converged as it can be. stagnated: it stopped falling above that.
enum class StopReason { converged, stagnated, max_iterations, diverged };
const char* stop_reason_name(StopReason reason);

struct IterationRecord {
  int iteration = 0;            // 1-based: multigrid cycles or SOR sweeps
  double relative_residual = 0; // ||R|| / ||R_0||
  double seconds = 0;           // wall time since the solver started
  double rounding_floor = 0;    // the residual's rounding level estimate / ||R_0||
};

struct EllipticOptions {
  ControlMode control = ControlMode::blend;  // --control
  double control_weight = 1.0;               // --control-weight: P, Q multiplied by it, [0,1]
  int control_smoothing_passes = 2;          // 1-2-1 passes for --control initial
  BoundaryConditions boundary{};             // --bc; periodic and degenerate sides are automatic
  SolverKind solver = SolverKind::multigrid; // --solver
  double tolerance = 1e-8;                   // --tolerance: relative residual
  // --max-iterations: iterations in all, cycles and fallback sweeps; 0: 20000 (of which at most
  // 200 multigrid cycles, 1000 with sliding sides) / 100000 SOR sweeps
  int max_iterations = 0;
  double sor_omega = std::numeric_limits<double>::quiet_NaN(); // NaN: 2/(1+sin(pi/(n-1)))
  // The multigrid's smoother: alternating zebra line Gauss-Seidel (true) or four-colour point
  // Gauss-Seidel (false, the smoother before line relaxation; for comparisons).
  bool line_relaxation = true;
  int threads = 0; // --threads; 0: all cores
  // 1: the paper's system. 0 drops the Beltramians (Winslow's equations in (u,v), what Gmsh's
  // smoother does); -1 flips their sign. Only for comparisons and the tests' negative controls.
  double beltrami_scale = 1.0;
  // Beltramians corrected where a node's stencil straddles a C1 knot line or a seam (their jump
  // there times the share of the stencil beyond it, surface_metric.h); false: pointwise
  // everywhere (first order across such lines; only for the tests' negative controls).
  bool knot_cells = true;
  // The Beltramians averaged over each node's cell (half the node's value and an eighth of each
  // value half way to its edge neighbours; second order, 4 more evaluations a node) instead of
  // sampled at it. elliptic_smooth sets it by itself for a second run when the first did not
  // converge (a parametrization that varies at the scale of the cells).
  bool average_beltramians = false;
  // Solve in coordinates (s,t) with u = a(s), v = b(t) in which the surface's speed averaged
  // across the face is uniform (smooth/src/reparametrization.h; the same continuous system, a
  // different discretization of it). Only on grids without sliding or controlled sides and not
  // periodic (elsewhere ignored). elliptic_smooth sets it by itself for a retry when the first
  // run did not converge or folded (docs/method.md "Parameters of uniform mean speed").
  bool uniform_speed = false;
  // Solve by Gauss-Seidel sweeps (omega 1, single-threaded) on the surface form of the system: the
  // central differences of the nodes' points in space, the tangential part of the equation (the
  // same continuous system, no Beltramian evaluated; docs/method.md "The surface form").
  // elliptic_smooth sets it by itself for its last retry. Only on grids without a seam, a
  // degenerate side or a controlled side, without given controls (else sg::Error Usage);
  // orthogonal sides slide; `blend` is taken as `initial` there; `solver` and `sor_omega` are
  // not used.
  bool surface_form = false;
  double boundary_decay = 0.5;      // dirichlet-orthogonal: control decays as exp(-decay * index)
  double boundary_relaxation = 0.3; // dirichlet-orthogonal: relaxation of the boundary controls
  // Control functions to use as they are (ni*nj each) instead of computing them by `control`
  // from the initial grid: smooth_model keeps the input grid's through its outer iterations.
  std::vector<double> given_p, given_q;
  std::function<void(const IterationRecord&)> on_iteration; // progress, --history
  // Called with each solve's output grid on a thread of its own while the fold check of that grid
  // runs (sg-smooth writes the file meanwhile: io::stage_grid); what it returns goes into
  // EllipticResult::staged_output. It must not throw: an exception there stages nothing.
  std::function<std::shared_ptr<AtomicFile>(const io::Grid&)> stage_output;
  void validate() const; // throws sg::Error(Usage)
};

struct EllipticResult {
  io::Grid grid;
  StopReason stop = StopReason::max_iterations;
  // Iterations in all, as counted against the cap: a result that is no result after its retries
  // counts theirs too (the first run's failure is the one described; `history` is its own).
  int iterations = 0;
  double relative_residual = std::numeric_limits<double>::quiet_NaN();
  double initial_residual = std::numeric_limits<double>::quiet_NaN(); // ||R_0||, weighted L2
  std::vector<IterationRecord> history;
  FoldReport fold;                          // of the final grid
  std::vector<double> control_p, control_q; // as used (ni*nj)
  int levels = 1;                           // multigrid levels used
  bool sor_fallback = false; // the multigrid stagnated and SOR finished (anisotropic cells)
  // converged, but at the rounding floor (relative_residual > tolerance; see StopReason).
  bool at_rounding_floor = false;
  // converged, stalled within 10x of the tolerance (relative_residual > tolerance).
  bool near_tolerance = false;
  // stagnated early: at the rate of its last sweeps the tolerance lay beyond twice what was left
  // of the cap (the number of further iterations that rate needed, else 0).
  double iterations_needed = 0;
  double rounding_floor = 0; // the final residual's rounding level estimate / ||R_0||
  // What the solver could not do as asked, one sentence each (e.g. a sliding side held fixed
  // because its orthogonality cannot be reached); sg-smooth prints them as warnings.
  std::vector<std::string> warnings;
  // What EllipticOptions::stage_output returned for this grid (null: nothing staged).
  std::shared_ptr<AtomicFile> staged_output;
  // Converged (to the tolerance, within 10x of it, or at the rounding floor) and not folded:
  // anything else is a numerical failure (sg-smooth exits 4).
  bool ok() const { return !fold.folded && stop == StopReason::converged; }
};

EllipticResult elliptic_smooth(const io::Patch& patch, const io::Grid& initial,
                               const EllipticOptions& options);

} // namespace sg::smooth
