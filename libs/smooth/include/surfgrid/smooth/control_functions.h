// control_functions: the control functions P, Q of Eq. (3.22) for the modes of --control.
//
// In:  the patch (its NURBS surface), the initial grid (ni x nj, i fastest, u,v in the patch
//      domain; periodic_i / periodic_j honoured), the mode, a weight that blends towards zero
//      (P, Q are multiplied by it), and the number of smoothing passes for `initial`.
// Out: control_p, control_q, ni*nj each, per index step (dimension 1/index step); boundary nodes
//      hold 0 (they never enter the interior equations).
// Modes (Khamayseh & Mastin 1996 §4):
// - blend (the default): those of `initial` where the initial grid's lines cross at nearly right
//   angles, those of `boundary` where they do not, blended node by node: weight w of `initial`
//   1 where |cos| of the grid-line angle (g12 / sqrt(g11 g22), less the angle the face's corners
//   impose within 16 index steps of them; within 16 steps of a side node where the side bends by
//   more than 30 deg, held sides and an unfolded start, the smaller of that and the deviation from
//   the angle of the boundary's own transfinite interpolation in space) is <= 0.1 (~6 deg off a
//   right angle), 0 where it is >= 0.3 (~17 deg), linear in between, then one 1-2-1 pass of w in
//   each direction. Keeps the spacing (clustering) and orthogonality of a good algebraic grid,
//   and replaces what a poor parametrization put into a skewed one by the sides' distributions.
//   Why, with the measurements: docs/method.md "Control functions: the default".
// - none: P = Q = 0, the harmonic (conformal for a square) grid.
// - initial: at every interior node (3.20)-(3.21) are solved for P and Q with the initial grid's
//   central differences: [g22 u_xi, g11 u_eta; g22 v_xi, g11 v_eta] [P; Q] = [J^2 Δ2u - g22 u_xixi
//   + 2 g12 u_xieta - g11 u_etaeta; the same with v], so the initial grid solves the system; then
//   P is smoothed along eta lines and Q along xi lines (passes of the 1-2-1 filter), which keeps
//   the relative spacing of the initial grid on a smoother grid. |P|, |Q| are clamped to 2.
//   On a face with a pole, nodes whose stencil straddles a C0 knot line (knot_lines_of_continuity)
//   are not smoothed and do not take part in their neighbours' smoothing: their controls hold
//   what the pointwise operator misses there. Elsewhere the operator unfolds the C0 lines
//   (surface_metric.h unfold_across_c0_lines) and their controls are smoothed like any other.
// - boundary (Thomas & Middlecoff 1980): P from the arc-length distribution of the jmin and jmax
//   sides (P = -s_xixi / s_xi), interpolated linearly in eta; Q likewise from imin/imax in xi.
//   For grids whose initial cells have near-zero area (paper Fig. 4). A degenerate side gives no
//   values; the opposite side's are used.
// Errors: none for valid grids (ni, nj >= 3). Cost: one surface evaluation per node (initial).
// Symbols: docs/method.md. See also: elliptic_smooth.h.
#pragma once

#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/evaluate_batch.h"

#include <memory>
#include <string>
#include <vector>

namespace sg::smooth {
namespace detail {
struct Reparametrization;
}

enum class ControlMode { blend, none, initial, boundary };

/// "blend" | "none" | "initial" | "boundary"; throws sg::Error(Usage) otherwise.
ControlMode parse_control_mode(const std::string& text);

struct ControlFunctions {
  std::vector<double> control_p, control_q; // ni*nj, per index step
};

/// average_beltramians: the Beltramians averaged over the cells, as the solver does on a
/// parametrization that varies at the grid's scale (elliptic_smooth.h). evaluator: one already
/// made for patch.surface (the solver's), null: a new one. threads: the initial grid's nodes by
/// rows on that many threads (the same bits for any count). reparam: the grid's (u,v) are the
/// solver's coordinates of smooth/src/reparametrization.h (null: the surface's own). sides_held:
/// no side slides or is pulled orthogonal (all_sides_held()), so the start's angles that the
/// boundary's own interpolation explains are geometry for the blend.
ControlFunctions control_functions(
    const io::Patch& patch, const io::Grid& grid, ControlMode mode, double weight = 1.0,
    int smoothing_passes = 2, bool average_beltramians = false,
    std::shared_ptr<const nurbs::SurfaceGridEvaluator> evaluator = nullptr, int threads = 1,
    std::shared_ptr<const detail::Reparametrization> reparam = nullptr, bool sides_held = true);

} // namespace sg::smooth
