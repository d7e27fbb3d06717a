// Private to libs/smooth: one level of the elliptic solver (the fine grid or a multigrid coarse
// level), the surface sampler that wraps seams, and the sweeps over a level. The hot loops of
// sg-smooth live in elliptic_level.cpp.
#pragma once

#include "surfgrid/grid/side_curve.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/bspline.h"
#include "surfgrid/nurbs/evaluate_batch.h"
#include "surfgrid/smooth/elliptic_residual.h"

#include "double_double.h"
#include "reparametrization.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace sg::smooth::detail {

/// Evaluates the surface metric at (u,v), bringing parameters that crossed a seam of a periodic
/// grid back into the domain by the seam offset, and clamping the rest to the domain.
struct SurfaceSampler {
  std::shared_ptr<const nurbs::SurfaceGridEvaluator> evaluator; // span-cached, shared by threads
  // Non-null: the solver's (u,v) are the coordinates (s,t) of reparametrization.h, derivatives()
  // is of S(a(s), b(t)) and the knot lines below are mapped to (s,t).
  std::shared_ptr<const Reparametrization> reparam;
  double u_min = 0, u_max = 1, v_min = 0, v_max = 1;
  bool wrap_i = false, wrap_j = false;
  double off_i_u = 0, off_i_v = 0, off_j_u = 0, off_j_v = 0;

  void to_domain(double& u, double& v) const noexcept;
  nurbs::SurfaceDerivatives derivatives(double u, double v, nurbs::SpanHint& hint) const noexcept;
  nurbs::SurfaceDerivatives derivatives(double u, double v) const noexcept {
    nurbs::SpanHint hint;
    return derivatives(u, v, hint);
  }
  // C1 knot lines and seams (surface_metric.h): a node whose stencil straddles one gets its
  // Beltramians corrected by their jump there (empty: pointwise everywhere).
  KnotLines knots;
  // C0 knot lines (surface_metric.h unfold_across_c0_lines): the neighbours of a node beyond one
  // are re-expressed in the parametrization of the node's side (empty: none).
  KnotLines c0_lines;
  /// unfold_across_c0_lines on the stencil s of the node (u,v); a no-op without C0 lines (inline:
  /// every node of every sweep asks).
  void unfold(double u, double v, NodeStencil& s, nurbs::SpanHint& hint) const noexcept {
    if (!c0_lines.empty()) unfold_c0(u, v, s, hint);
  }
  void unfold_c0(double u, double v, NodeStencil& s, nurbs::SpanHint& hint) const noexcept;
  /// The metric at the node (u,v) whose 3x3 stencil is s (only differences from s.u[4], s.v[4]
  /// are used, so absolute and centre-relative stencils both work).
  SurfaceMetric node_metric(double u, double v, const NodeStencil& s,
                            nurbs::SpanHint& hint) const noexcept;
  // The Beltramians of node_metric averaged over the node's cell: half the node's value plus an
  // eighth of each value half way to the four edge neighbours (Simpson-like, second order like
  // the pointwise value; 4 more evaluations a node). For a parametrization that varies at the
  // grid's scale (EllipticOptions::average_beltramians).
  bool average_beltramians = false;
  void average_over_cell(SurfaceMetric& m, double u, double v, const NodeStencil& s) const noexcept;
};

enum NodeRole : std::uint8_t { active = 0, fixed = 1, mirror = 2 };

struct Level {
  int ni = 0, nj = 0;
  bool periodic_i = false, periodic_j = false;
  double off_i_u = 0, off_i_v = 0, off_j_u = 0, off_j_v = 0; // seam offsets (last - first)
  std::vector<DoubleDouble> u, v;                            // the unknowns
  std::vector<double> f_u, f_v; // FAS right-hand side (0 on the finest level)
  std::vector<double> p, q;     // control functions, per index step of this level
  std::vector<std::uint8_t> role;
  // The surface metric at each active node where it was last evaluated (by its last relaxation
  // or a fresh residual). Residuals between relaxations reuse it: it lags by one update, which
  // vanishes at convergence, and saves 2 of the 5 fine-level evaluations of a cycle.
  std::vector<SurfaceMetric> metric;

  int index(int i, int j) const { return i + ni * j; }
  // The last row (column) that is updated: the mirror row of a grid periodic in j is not.
  int last_row() const { return periodic_j ? nj - 2 : nj - 1; }
  int last_column() const { return periodic_i ? ni - 2 : ni - 1; }
  /// The 3x3 stencil around (i,j) as differences from the centre (s.u[4] = s.v[4] = 0), taken in
  /// extended precision; neighbours across a seam shifted by the seam offset.
  /// Inline for an interior node (every node of every sweep and residual pass asks).
  void gather(int i, int j, NodeStencil& s) const noexcept {
    if (!(i > 0 && j > 0 && i < ni - 1 && j < nj - 1)) return gather_at_side(i, j, s);
    const int c = index(i, j);
    const DoubleDouble uc = u[c], vc = v[c];
    for (int b = 0; b < 3; ++b) {
      const int k = index(i - 1, j + b - 1);
      for (int a = 0; a < 3; ++a) {
        s.u[a + 3 * b] = difference(u[k + a], uc);
        s.v[a + 3 * b] = difference(v[k + a], vc);
      }
    }
  }
  /// gather() at a node on a side or seam of the level (neighbours wrapped or clamped).
  void gather_at_side(int i, int j, NodeStencil& s) const noexcept;
  /// The four edge neighbours of gather()'s stencil only (indices 1, 3, 5, 7 in that order),
  /// bit-identical to it.
  void gather_cross(int i, int j, double* du, double* dv) const noexcept;
  /// Set (u,v) of an owner node and copy it (with the seam offsets) to its mirrors.
  void set(int i, int j, DoubleDouble u_new, DoubleDouble v_new) noexcept;
};

// Inline: every node update of every sweep and prolongation calls it.
inline void Level::set(int i, int j, DoubleDouble u_new, DoubleDouble v_new) noexcept {
  const int k = index(i, j);
  u[k] = u_new;
  v[k] = v_new;
  const bool seam_i = periodic_i && i == 0, seam_j = periodic_j && j == 0;
  if (seam_i) {
    const int m = index(ni - 1, j);
    u[m] = u_new + off_i_u, v[m] = v_new + off_i_v;
  }
  if (seam_j) {
    const int m = index(i, nj - 1);
    u[m] = u_new + off_j_u, v[m] = v_new + off_j_v;
  }
  if (seam_i && seam_j) {
    const int m = index(ni - 1, nj - 1);
    u[m] = u_new + off_i_u + off_j_u, v[m] = v_new + off_i_v + off_j_v;
  }
}

/// The finest level of a grid: (u,v) copied, seam offsets from the first row/column, nodes on
/// non-periodic sides fixed, the last column (row) of a periodic grid a mirror; P = Q = f = 0.
/// with_metric false: Level::metric left empty (a level that is only gathered from).
Level fine_level(const io::Grid& grid, bool with_metric = true);
/// The sampler of a patch's surface for a level (the patch domain, or the surface's if empty).
/// knot_cells: fill SurfaceSampler::knots (EllipticOptions::knot_cells). evaluator: one already
/// made for patch.surface, shared (the levels of one solve); null: a new one (its constructor
/// tabulates the span polynomials).
/// The parameter domain a patch is gridded on: its own, or the surface's if it has none.
struct ParameterDomain {
  double u_min, u_max, v_min, v_max;
};
ParameterDomain patch_domain(const io::Patch& patch);
/// reparam: the solver's coordinates (SurfaceSampler::reparam), null: the surface's.
SurfaceSampler make_sampler(const io::Patch& patch, const Level& level, bool knot_cells = true,
                            std::shared_ptr<const nurbs::SurfaceGridEvaluator> evaluator = nullptr,
                            std::shared_ptr<const Reparametrization> reparam = nullptr);

/// Runs f(row_begin, row_end) over [0, count) in contiguous chunks on up to `threads` threads
/// (the caller's and kept workers; the chunks are claimed as the threads come, so f must not
/// depend on where a chunk begins or ends).
void for_chunks(int count, int threads, const std::function<void(int, int)>& f);

struct SweepSettings {
  double beltrami_scale = 1.0;
  double omega = 1.0;
  int threads = 1;
  // The domain that updated parameters are clamped to (infinite along a seam offset).
  double u_min = 0, u_max = 1, v_min = 0, v_max = 1;
};

/// One four-colour Gauss-Seidel sweep (colours (i%2, j%2)): the nodes of a colour depend only on
/// other colours, so a colour is updated in parallel without changing a bit.
/// Per active node: one surface evaluation with second derivatives, ~100 flops.
void colour_sweep(Level& level, const SurfaceSampler& sampler, const SweepSettings& settings);

/// A sliding (orthogonal) side of a level as the line sweep sees it: the curve parameter s of
/// each side node (its (u,v) is curve.at(s)), the FAS right-hand side f of the orthogonality
/// condition and the smallest gap allowed between nodes k and k+1 (bounded_slide()).
struct SlidingEnd {
  const grid::SideCurve* curve = nullptr;
  std::vector<double>* s = nullptr;
  const std::vector<double>* f = nullptr;
  const std::vector<double>* gap = nullptr;
};
/// The sliding sides of a level by io::Side (curve null: not sliding there).
using SlidingEnds = std::array<SlidingEnd, 4>;

/// What a line sweep along i assembles at the nodes of its first lines (the even rows), kept by a
/// residual pass (level_residual) for the sweep that follows it: those lines see the stencils and
/// the cached metric the pass saw when no node, metric or control moved in between, so the sweep
/// takes these instead of a second gather and node kernel (the same bits). Per node of an even
/// row: the operator, the Newton diagonal, the coupling along the line (g22) and the squared
/// distance to the nearest edge neighbour off the line or ahead of it (step_line's step bound).
struct KeptAssembly {
  struct Node {
    double operator_u, operator_v, diagonal, coupling, nearest2;
  };
  std::vector<Node> nodes; // at (j / 2) * ni + i for even j
  // Set by the residual pass that filled it; whoever moves the level or consumes it clears it.
  bool valid = false;
  Node& at(const Level& l, int i, int j) { return nodes[(j / 2) * l.ni + i]; }
  const Node& at(const Level& l, int i, int j) const { return nodes[(j / 2) * l.ni + i]; }
};

/// One zebra line Gauss-Seidel sweep: every line along i (along_i) or along j solved as a whole
/// (tridiagonal in the index along the line, cyclic on a closed line; Newton for the coupling
/// along the line, the rest lagged), even lines then odd lines. Robust where cells are strongly
/// anisotropic (beside a pole or apex): alternate both directions. Bit-identical for any thread
/// count. Per active node: one surface evaluation, ~150 flops.
/// `ends`: the sliding sides at the two ends of the lines (null: none); their nodes are
/// unknowns of the line solve with their orthogonality condition (a strip whose lines cross it
/// couples the end nodes strongly to the line: slid apart from it, they converge at 1 - O(h)).
/// `fresh` false: the surface metric of each node is level.metric, where it was last evaluated
/// (lagged by that node's last update), instead of a new evaluation.
/// `kept` (valid, along i, `fresh` false, no sliding ends): the even rows' assembly, as the
/// residual pass just before left it (KeptAssembly); ignored otherwise.
void line_sweep(Level& level, const SurfaceSampler& sampler, const SweepSettings& settings,
                bool along_i, const SlidingEnds* ends = nullptr, bool fresh = true,
                const KeptAssembly* kept = nullptr);

/// One lexicographic SOR sweep (j outer, i inner), single-threaded. Returns the weighted squared
/// residual seen at the nodes before their update (the on-the-fly residual) and the weighted
/// squared rounding level.
std::pair<double, double> sor_sweep(Level& level, const SurfaceSampler& sampler,
                                    const SweepSettings& settings, double weight_u,
                                    double weight_v);

struct ResidualNorms {
  double residual = 0; // sqrt(sum (r_u w_u)^2 + (r_v w_v)^2) over active nodes
  double scale = 0;    // the same with the sums of |terms|
  double rounding = 0; // the same with the rounding levels (elliptic_residual.h)
};

/// r = f - N(x) at active nodes (0 elsewhere; mirrors hold their owner's value), if r_u/r_v are
/// non-null; N(x) itself into n_u/n_v if those are non-null. Norms in a fixed order. `fresh`:
/// evaluate the surface (and refresh level.metric), else use level.metric. `with_norms` false: only
/// r and N (the returned norms are 0; the multigrid's transfers need no more). `keep` non-null:
/// the even rows' assembly for a line sweep along i that follows (KeptAssembly; made valid).
ResidualNorms level_residual(Level& level, const SurfaceSampler& sampler, bool fresh,
                             double beltrami_scale, int threads, double weight_u, double weight_v,
                             std::vector<double>* r_u, std::vector<double>* r_v,
                             std::vector<double>* n_u = nullptr, std::vector<double>* n_v = nullptr,
                             bool with_norms = true, KeptAssembly* keep = nullptr);

/// Whether a side of the grid is collapsed to one point (pole, apex): declared degenerate, or its
/// nodes within 1e-10 of the grid's extent of each other.
bool side_is_degenerate(const io::Grid& g, io::Side side);

} // namespace sg::smooth::detail
