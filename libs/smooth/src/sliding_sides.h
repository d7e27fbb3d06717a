// Private to libs/smooth: sliding (orthogonal, Neumann) sides. Their nodes slide along the side
// curve until the grid line from the interior meets the side at a right angle (the discrete
// s_xi . s_eta = 0). The curve parameter s of each side node is an unknown of every multigrid
// level: relaxed after each sweep (relax_sliding), in the line solves (slide_line_ends), with a
// FAS coarse problem of its own (restrict_sliding, prolong_sliding); across a long strip the
// lines between two sliding sides also translate as a whole (translate_lines); docs/method.md
// "Solvers".
#pragma once

#include "elliptic_level.h"
#include "side_walk.h"
#include "tridiagonal.h"

#include "surfgrid/grid/side_curve.h"

#include <array>
#include <string>
#include <vector>

namespace sg::smooth::detail {

/// No gap between two side nodes shrinks below this fraction of its initial size: the clamp to the
/// middle 60% of the current gaps keeps their order for one step, not over many.
constexpr double kMinGap = 0.25;

struct SlidingSide {
  SideWalk walk; // on the fine level
  grid::SideCurve curve;
  std::vector<double> s; // curve parameter of each fine side node
  // Per level (0: the fine level): curve parameters, the FAS right-hand side of the
  // orthogonality condition and the smallest gap allowed between nodes k and k+1 (kMinGap x the
  // initial gap, bounded_slide()).
  std::vector<std::vector<double>> level_s, level_f, level_gap;
};

/// The side `walk` of the fine level as a sliding side: s of its nodes projected onto `curve`
/// (ends at 0 and 1), copied to every level of `levels`.
SlidingSide make_sliding_side(const SideWalk& walk, grid::SideCurve curve, const io::Grid& grid,
                              const std::vector<Level>& levels);
/// level_s of the coarse levels from the fine one (every other node), level_s[0] = s.
void inject_side_parameters(SlidingSide& side);

/// The orthogonality condition at a side node at curve parameter s whose interior neighbour is
/// at (u1, v1), in units of s: the component of x_b - x_1 along the side's tangent x_s over
/// |x_s|^2 (0 where the grid line meets the side at a right angle; dR/ds ~ 1, so s - (R - f) is a
/// Newton step), with its derivatives by (u1, v1) and the curve point. Scales as the index step
/// (2x per coarser level).
struct Orthogonality {
  double r = 0, dr_du1 = 0, dr_dv1 = 0;
  grid::SideCurve::Point p;
};
Orthogonality side_orthogonality(const grid::SideCurve& curve, const SurfaceSampler& sampler,
                                 double s, double u1, double v1);

/// s_new for side node k, bounded: within the middle 60% of the gaps to its neighbours (one step
/// never passes a neighbour) and with both gaps >= their minimum `gap` (over many steps no gap
/// collapses). The interval always holds s[k] itself (the bounds hold before the step), so a node
/// whose gaps are at their minimum just stays.
double bounded_slide(const std::vector<double>& s, const std::vector<double>& gap, int k,
                     double s_new);

/// "" when the orthogonality of the side can be reached by sliding, else the warning that says
/// why not: the feet of the perpendiculars from the interior fall beyond the side's ends at more
/// than a tenth of its nodes (at least 3), the grid lines lean by more than the side is long.
std::string unreachable(const SlidingSide& side, const Level& fine, const SurfaceSampler& sampler);

/// The fine side nodes slid to the feet of the perpendiculars from their interior neighbours
/// (side.s and the fine level's (u,v)).
void slide(SlidingSide& side, Level& fine);

/// One Newton step of the orthogonality condition at every node of the sliding sides of level l
/// (Gauss-Seidel along the side, each step bounded by bounded_slide()).
void relax_sliding(std::vector<SlidingSide>& sides, Level& level, const SurfaceSampler& sampler,
                   int l);

/// The FAS of the orthogonality condition, before the coarse correction of level l: s of the side
/// nodes at even indices injected to level l+1 and its right-hand side set from the fine residual
/// (injected, x2: the condition scales as the index step) plus the coarse condition of the
/// injected grid. Call after the coarse interior is injected. Returns the injected s per side.
std::vector<std::vector<double>> restrict_sliding(std::vector<SlidingSide>& sides,
                                                  const Level& fine, const SurfaceSampler& sampler,
                                                  const Level& coarse,
                                                  const SurfaceSampler& coarse_sampler, int l);
/// After it: the coarse correction of s (level l+1 minus `injected`) interpolated linearly along
/// each side onto level l, node after node within bounded_slide(), the nodes put at curve(s).
void prolong_sliding(std::vector<SlidingSide>& sides,
                     const std::vector<std::vector<double>>& injected, Level& fine, int l);

/// The sliding end nodes of one line of a line sweep (along_i: on sides imin and imax) as
/// unknowns of its solve; b holds the line's correction with the ends held and its matrix, a0 and
/// a1 the couplings of the second and last-but-one rows to the ends. Moves the end nodes by the
/// bounded steps and adds their effect to the line's correction.
void slide_line_ends(Level& level, const SurfaceSampler& sampler, const SlidingEnds& ends,
                     bool along_i, int line, int m, double a0, double a1, LineSystem& b);

/// No line moves by more than this fraction of the (u,v) distance to its neighbour lines in one
/// translate_lines() step: the step is linearized, and far from the solution it asks for several
/// gaps at once.
constexpr double kTranslateStep = 0.25;

/// Lines are translated only where the distance between them is at least this many times their
/// node spacing (mean over the inner nodes, model units): a long thin strip whose lines cross it.
constexpr double kStiffLines = 4.0;

/// Which lines lie across a long thin strip between two sliding sides: [0] the lines along i
/// (imin and imax slide), [1] those along j (jmin and jmax), at least kStiffLines apart in units
/// of their node spacing on `fine` (its cached metric). Decided once, when the sides start
/// sliding: on a grid far from its solution the ratio says little.
std::array<bool, 2> stiff_lines(std::vector<SlidingSide>& sides, const Level& fine);

/// The translation of whole grid lines along a pair of opposite sliding sides (`which`, as
/// stiff_lines()), one unknown per line: the two end nodes slide the same model distance t along
/// their sides and the line's nodes follow, interpolated between the ends' (u,v) directions. On
/// a long thin strip that mode is restrained only by the weak coupling across the lines, which
/// the line sweeps reduce at ~1 - O(1/n^2) per cycle; its Galerkin equations (the lines'
/// residuals along the mode, the Jacobian by differences with the metric cached) are tridiagonal
/// across the lines and solved exactly. The end steps are bounded (bounded_slide()) and no line
/// moves more than kTranslateStep of the distance to its neighbour lines. docs/method.md
/// "Solvers".
void translate_lines(std::vector<SlidingSide>& sides, Level& fine, const SurfaceSampler& sampler,
                     const SweepSettings& settings, double weight_u, double weight_v,
                     const std::array<bool, 2>& which);

} // namespace sg::smooth::detail
