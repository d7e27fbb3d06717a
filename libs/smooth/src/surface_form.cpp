// Gauss-Seidel sweeps on the surface form of (3.20)-(3.21) (see surface_form.h).
#include "surface_form.h"

#include "elliptic_level.h"
#include "level_controls.h"
#include "side_walk.h"
#include "sliding_sides.h"
#include "surfgrid/grid/side_curve.h"
#include "surfgrid/nurbs/evaluate_batch.h"
#include "surfgrid/quality/cell_metrics.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace sg::smooth::detail {

namespace {

constexpr int kCheckEvery = 10; // sweeps between residual evaluations
// Over each window of this many sweeps: no 1% gain of the lowest residual, or at that window's
// rate the tolerance beyond twice what is left of the cap, is a stagnation (the cap would be
// reached unconverged anyway; the parametric form's SOR sweeps stop alike).
constexpr int kReachWindow = 1000;
constexpr double kReachMargin = 2.0;
// Each slide moves the side nodes by the projection's tolerance, a floor of ~1e-7: below this
// relative residual the sides stay where they are and the sweeps finish the interior.
constexpr double kFreezeSidesBelow = 1e-6;

// The nodes of the grid in space with the surface's tangents there (the span-cached evaluator,
// evaluate_batch.h, a span hint per node).
struct SurfaceNodes {
  const nurbs::SurfaceGridEvaluator& surface;
  int ni, nj;
  std::vector<double> u, v;
  std::vector<Vec3> x, s_u, s_v;
  std::vector<nurbs::SpanHint> hint;

  void evaluate(int k) {
    const size_t m = size_t(k);
    const nurbs::SurfaceDerivatives d = surface.evaluate(u[m], v[m], hint[m]);
    x[m] = d.s, s_u[m] = d.s_u, s_v[m] = d.s_v;
  }
  Vec3 at(int i, int j) const { return x[size_t(i + ni * j)]; }
};

// The operator at interior node (i,j) with controls p, q, as a vector in space, its terms, and
// its derivative with respect to the centre point (-2 (g11 + g22): the metric does not depend on
// it).
struct SpaceOperator {
  Vec3 value, x_xi, x_eta;
  Vec3 terms[5]; // g22 x_xixi, -2 g12 x_xieta, g11 x_etaeta, g22 p x_xi, g11 q x_eta
  double g11 = 0, g22 = 0;
};

SpaceOperator space_operator(const SurfaceNodes& n, int i, int j, double p, double q) {
  SpaceOperator o;
  const Vec3 c = n.at(i, j);
  o.x_xi = 0.5 * (n.at(i + 1, j) - n.at(i - 1, j));
  o.x_eta = 0.5 * (n.at(i, j + 1) - n.at(i, j - 1));
  o.g11 = dot(o.x_xi, o.x_xi), o.g22 = dot(o.x_eta, o.x_eta);
  const double g12 = dot(o.x_xi, o.x_eta);
  const Vec3 x_xixi = n.at(i + 1, j) - 2.0 * c + n.at(i - 1, j);
  const Vec3 x_etaeta = n.at(i, j + 1) - 2.0 * c + n.at(i, j - 1);
  const Vec3 x_xieta =
      0.25 * (n.at(i + 1, j + 1) - n.at(i - 1, j + 1) - n.at(i + 1, j - 1) + n.at(i - 1, j - 1));
  o.terms[0] = o.g22 * x_xixi, o.terms[1] = -2.0 * g12 * x_xieta, o.terms[2] = o.g11 * x_etaeta;
  o.terms[3] = (o.g22 * p) * o.x_xi, o.terms[4] = (o.g11 * q) * o.x_eta;
  o.value = o.terms[0] + o.terms[1] + o.terms[2] + o.terms[3] + o.terms[4];
  return o;
}

// A vector of the tangent plane at node k in (u,v) components (the normal part drops out).
void tangent_components(const SurfaceNodes& n, int k, Vec3 d, double& du, double& dv) {
  const Vec3 su = n.s_u[size_t(k)], sv = n.s_v[size_t(k)];
  const double a = dot(su, su), b = dot(su, sv), c = dot(sv, sv), r1 = dot(su, d), r2 = dot(sv, d);
  const double det = a * c - b * b;
  du = (c * r1 - b * r2) / det, dv = (a * r2 - b * r1) / det;
}

// The initial grid's controls in this form: [g22 x_xi, g11 x_eta] [P; Q] = -D0 in the least
// squares sense (D0 the operator with P = Q = 0; its tangential part is met exactly where the
// grid lines are not parallel), then clamped and smoothed as the other form's.
ControlFunctions initial_controls(const SurfaceNodes& n, const Level& level, int passes) {
  ControlFunctions cf;
  cf.control_p.assign(n.x.size(), 0.0), cf.control_q.assign(n.x.size(), 0.0);
  for (int j = 1; j < n.nj - 1; ++j)
    for (int i = 1; i < n.ni - 1; ++i) {
      const SpaceOperator o = space_operator(n, i, j, 0.0, 0.0);
      const Vec3 a = o.g22 * o.x_xi, b = o.g11 * o.x_eta;
      const double aa = dot(a, a), ab = dot(a, b), bb = dot(b, b);
      const double ra = -dot(a, o.value), rb = -dot(b, o.value), det = aa * bb - ab * ab;
      const size_t k = size_t(i + n.ni * j);
      cf.control_p[k] = (bb * ra - ab * rb) / det; // NaN where det is 0: clamped to 0
      cf.control_q[k] = (aa * rb - ab * ra) / det;
    }
  clamp_and_smooth_initial_controls(level, cf, passes);
  return cf;
}

ControlFunctions controls(const io::Patch& patch, const io::Grid& initial, const SurfaceNodes& n,
                          const EllipticOptions& opt) {
  ControlFunctions cf;
  if (opt.control == ControlMode::none || opt.control_weight == 0.0) {
    cf.control_p.assign(n.x.size(), 0.0), cf.control_q.assign(n.x.size(), 0.0);
    return cf;
  }
  if (opt.control == ControlMode::boundary) // from the sides in space: the same in either form
    return control_functions(patch, initial, ControlMode::boundary, opt.control_weight);
  cf = initial_controls(n, fine_level(initial, false), opt.control_smoothing_passes);
  for (double& p : cf.control_p) p *= opt.control_weight;
  for (double& q : cf.control_q) q *= opt.control_weight;
  return cf;
}

// The weighted L2 norm of the residual in (u,v) over the interior nodes, and that of the sums of
// its terms' absolute values (the size a start that solves the system is measured against, as
// the parametric form's ResidualNorms::scale).
struct Norms {
  double residual = 0, scale = 0;
};

Norms residual_norms(const SurfaceNodes& n, const ControlFunctions& cf, double weight_u,
                     double weight_v) {
  double sum = 0, terms = 0;
  for (int j = 1; j < n.nj - 1; ++j)
    for (int i = 1; i < n.ni - 1; ++i) {
      const int k = i + n.ni * j;
      const SpaceOperator o =
          space_operator(n, i, j, cf.control_p[size_t(k)], cf.control_q[size_t(k)]);
      double ru = 0, rv = 0, su = 0, sv = 0;
      tangent_components(n, k, o.value, ru, rv);
      for (const Vec3& t : o.terms) {
        double tu = 0, tv = 0;
        tangent_components(n, k, t, tu, tv);
        su += std::fabs(tu), sv += std::fabs(tv);
      }
      sum += ru * weight_u * ru * weight_u + rv * weight_v * rv * weight_v;
      terms += su * weight_u * su * weight_u + sv * weight_v * sv * weight_v;
    }
  return {std::sqrt(sum), std::sqrt(terms)};
}

// One lexicographic Gauss-Seidel sweep; a node goes at most half way to the domain's bound (a
// bound can be a pole line) and a non-finite step is not taken.
void sweep(SurfaceNodes& n, const ControlFunctions& cf, const ParameterDomain& d) {
  for (int j = 1; j < n.nj - 1; ++j)
    for (int i = 1; i < n.ni - 1; ++i) {
      const int k = i + n.ni * j;
      const SpaceOperator o =
          space_operator(n, i, j, cf.control_p[size_t(k)], cf.control_q[size_t(k)]);
      double du = 0, dv = 0;
      tangent_components(n, k, o.value / (2.0 * (o.g11 + o.g22)), du, dv);
      if (!std::isfinite(du) || !std::isfinite(dv)) continue;
      auto step = [](double from, double by, double lo, double hi) {
        const double to = from + by;
        return to < lo ? 0.5 * (from + lo) : to > hi ? 0.5 * (from + hi) : to;
      };
      double& u = n.u[size_t(k)];
      double& v = n.v[size_t(k)];
      u = step(u, du, d.u_min, d.u_max), v = step(v, dv, d.v_min, d.v_max);
      n.evaluate(k);
    }
}

// The orthogonal sides: each non-corner node slides along its side's curve to the foot of the
// perpendicular from its interior neighbour, bounded as the parametric form's are (sliding_sides.h
// slide()).
struct SlidingSides {
  Level level; // the nodes' (u,v) for slide()
  std::vector<SlidingSide> sides;

  SlidingSides(const io::Patch& patch, const io::Grid& grid, const EllipticOptions& opt)
      : level(fine_level(grid, false)) {
    const std::vector<Level> levels(1, level);
    for (int s = 0; s < 4; ++s) {
      if (opt.boundary[size_t(s)].condition != SideCondition::orthogonal) continue;
      grid::SideCurve curve(patch, grid, io::Side(s));
      if (!curve.slidable()) continue;
      sides.push_back(make_sliding_side(SideWalk{io::Side(s), grid.ni, grid.nj}, std::move(curve),
                                        grid, levels));
    }
  }
  void slide_all(SurfaceNodes& n) {
    for (size_t k = 0; k < n.u.size(); ++k) level.u[k] = n.u[k], level.v[k] = n.v[k];
    for (SlidingSide& side : sides) {
      slide(side, level);
      for (int m = 1; m + 1 < side.walk.count(); ++m) {
        const auto [i, j] = side.walk.node(m);
        const int k = level.index(i, j);
        n.u[size_t(k)] = double(level.u[size_t(k)]), n.v[size_t(k)] = double(level.v[size_t(k)]);
        n.evaluate(k);
      }
    }
  }
};

// Max equiangle skew and min scaled Jacobian over the cells without a collapsed edge.
std::pair<double, double> skew_and_jacobian(const io::Grid& g) {
  const quality::CellMetrics m = quality::cell_metrics(g);
  std::vector<char> collapsed(m.cell_count(), 0);
  for (const quality::CellIndex& c : m.degenerate_cells) collapsed[m.cell_index(c.i, c.j)] = 1;
  double skew = 0, jacobian = HUGE_VAL;
  for (size_t c = 0; c < m.cell_count(); ++c) {
    if (collapsed[c]) continue;
    if (std::isfinite(m.equiangle_skew[c])) skew = std::max(skew, m.equiangle_skew[c]);
    if (std::isfinite(m.scaled_jacobian[c])) jacobian = std::min(jacobian, m.scaled_jacobian[c]);
  }
  return {skew, jacobian};
}

} // namespace

bool surface_form_applies(const io::Grid& grid, const EllipticOptions& opt) {
  if (grid.periodic_i || grid.periodic_j || !opt.given_p.empty()) return false;
  for (int s = 0; s < 4; ++s) {
    const SideCondition c = opt.boundary[size_t(s)].condition;
    if (c == SideCondition::dirichlet_orthogonal || side_is_degenerate(grid, io::Side(s)))
      return false;
  }
  return true;
}

EllipticResult surface_form_sweeps(const io::Patch& patch, const io::Grid& initial,
                                   const EllipticOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const nurbs::SurfaceGridEvaluator evaluator(patch.surface);
  SurfaceNodes n{evaluator, initial.ni, initial.nj, initial.u, initial.v, {}, {}, {}, {}};
  const size_t count = initial.node_count();
  n.x.resize(count), n.s_u.resize(count), n.s_v.resize(count), n.hint.resize(count);
  for (size_t k = 0; k < count; ++k) n.evaluate(int(k));
  const ControlFunctions cf = controls(patch, initial, n, opt);
  const ParameterDomain d = patch_domain(patch);
  const double weight_u = 1.0 / (d.u_max - d.u_min), weight_v = 1.0 / (d.v_max - d.v_min);

  EllipticResult result;
  const Norms start = residual_norms(n, cf, weight_u, weight_v);
  result.initial_residual = start.residual;
  const double r0 = start.residual;
  result.relative_residual = 1.0;
  result.stop = StopReason::converged;
  // A start that solves the system to the tolerance against its terms' size: no iteration.
  const bool solved = !(r0 > opt.tolerance * start.scale);
  std::vector<double> best_u = n.u, best_v = n.v;
  double best = 1.0, best_at_window = 1.0;
  int window_start = 0;
  SlidingSides sliding(patch, initial, opt);
  bool frozen = sliding.sides.empty();
  for (int it = 1; !solved && it <= opt.max_iterations; ++it) {
    sweep(n, cf, d);
    result.iterations = it;
    if (it % kCheckEvery != 0 && it != opt.max_iterations) continue;
    if (!frozen) sliding.slide_all(n);
    const double rel = residual_norms(n, cf, weight_u, weight_v).residual / r0;
    IterationRecord rec;
    rec.iteration = it, rec.relative_residual = rel;
    rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.history.push_back(rec);
    if (opt.on_iteration) opt.on_iteration(rec);
    result.relative_residual = rel;
    if (!std::isfinite(rel) || rel > 1e6) {
      result.stop = StopReason::diverged;
      break;
    }
    if (rel < best) best = rel, best_u = n.u, best_v = n.v;
    if (!frozen && rel < kFreezeSidesBelow) frozen = true;
    if (rel <= opt.tolerance) {
      result.stop = StopReason::converged;
      break;
    }
    if (it - window_start >= kReachWindow) {
      const double rate = best / best_at_window;
      const double needed = kReachWindow * std::log(opt.tolerance / best) / std::log(rate);
      if (rate > 0.99 || needed > kReachMargin * (opt.max_iterations - it)) {
        result.stop = StopReason::stagnated;
        result.iterations_needed = rate > 0.99 ? 0.0 : needed;
        break;
      }
      best_at_window = best, window_start = it;
    }
    result.stop = StopReason::max_iterations;
  }
  // A run that is no result ends on its lowest residual (never worse than where it started).
  if (result.stop != StopReason::converged) {
    n.u = best_u, n.v = best_v;
    for (size_t k = 0; k < count; ++k) n.evaluate(int(k));
    if (result.relative_residual > best && std::isfinite(best)) result.relative_residual = best;
  }
  result.grid = initial;
  result.grid.u = n.u, result.grid.v = n.v;
  for (size_t k = 0; k < count; ++k)
    result.grid.x[k] = n.x[k].x, result.grid.y[k] = n.x[k].y, result.grid.z[k] = n.x[k].z;
  result.fold = find_folded_cell(patch.surface, result.grid, &evaluator);
  result.control_p = cf.control_p, result.control_q = cf.control_q;
  result.levels = 1;
  return result;
}

std::string worse_than_start(const io::Grid& start, const io::Grid& grid) {
  const auto [skew0, jacobian0] = skew_and_jacobian(start);
  const auto [skew1, jacobian1] = skew_and_jacobian(grid);
  if (!(skew1 > 1.05 * skew0 + 0.01) && !(jacobian1 < jacobian0 / 1.05 - 0.01)) return "";
  char text[160];
  std::snprintf(text, sizeof text,
                "max equiangle skew %.3f -> %.3f, min scaled Jacobian %.3f -> %.3f", skew0, skew1,
                jacobian0, jacobian1);
  return text;
}

} // namespace sg::smooth::detail
