// Control functions P, Q of Eq. (3.22) (see control_functions.h).
#include "surfgrid/smooth/control_functions.h"

#include "level_controls.h"
#include "surfgrid/core/error.h"
#include "surfgrid/io/grid_folds.h"

#include <algorithm>
#include <cmath>

namespace sg::smooth {

ControlMode parse_control_mode(const std::string& text) {
  if (text == "none") return ControlMode::none;
  if (text == "initial") return ControlMode::initial;
  if (text == "boundary") return ControlMode::boundary;
  if (text == "blend") return ControlMode::blend;
  throw_usage("--control: '" + text + "' is not blend, none, initial or boundary");
}

namespace {

constexpr double kControlLimit = 2.0; // per index step: a spacing ratio of ~5 between cells

double clamp_control(double x) {
  if (!std::isfinite(x)) return 0.0;
  return std::min(std::max(x, -kControlLimit), kControlLimit);
}

// P = -s_xixi / s_xi along a line of points (the 1D form of (3.20) in arc length); `closed`
// wraps the ends (a periodic line whose last point repeats the first).
std::vector<double> line_control(const std::vector<Vec3>& pts, bool closed) {
  const int n = int(pts.size());
  std::vector<double> s(n, 0.0), out(n, 0.0);
  for (int k = 1; k < n; ++k) s[k] = s[k - 1] + distance(pts[k], pts[k - 1]);
  const double total = s[n - 1];
  if (!(total > 0)) return out;
  for (int k = 0; k < n; ++k) {
    double sm, sp;
    if (k > 0 && k < n - 1) {
      sm = s[k - 1], sp = s[k + 1];
    } else if (closed) {
      sm = k == 0 ? s[n - 2] - total : s[k - 1];
      sp = k == 0 ? s[1] : s[1] + total;
    } else {
      continue;
    }
    const double s_xi = 0.5 * (sp - sm), s_xixi = sp - 2.0 * s[k] + sm;
    out[k] = s_xi > 0 ? clamp_control(-s_xixi / s_xi) : 0.0;
  }
  if (!closed && n >= 3) out[0] = out[1], out[n - 1] = out[n - 2];
  return out;
}

// The nodes whose stencil straddles a C0 knot line of the surface (knot_lines_of_continuity):
// their controls hold what the pointwise Beltramians miss there (the line's delta functions),
// a spike that must stay where it is (spread to the neighbouring columns by a 1-2-1 pass, it
// skews the smoothed grid: docs/method.md "Control functions").
std::vector<std::uint8_t> beside_c0_lines(const io::Patch& patch,
                                          const detail::SurfaceSampler& sampler,
                                          const detail::Level& l) {
  std::vector<std::uint8_t> mask(size_t(l.ni) * l.nj, 0);
  KnotLines c0 = knot_lines_of_continuity(patch.surface, sampler.u_min, sampler.u_max,
                                          sampler.v_min, sampler.v_max, true);
  if (sampler.reparam) c0.u = sampler.reparam->to_s(c0.u), c0.v = sampler.reparam->to_t(c0.v);
  if (c0.empty()) return mask;
  for (int j = 0; j < l.nj; ++j)
    for (int i = 0; i < l.ni; ++i) {
      const int k = l.index(i, j);
      if (l.role[k] != detail::active) continue;
      NodeStencil s;
      l.gather(i, j, s);
      const double u0 = double(l.u[k]), v0 = double(l.v[k]);
      for (int e : {1, 3, 5, 7}) {
        auto crosses = [](const std::vector<double>& lines, double x0, double dx) {
          for (double line : lines)
            if ((line - x0) * (line - x0 - dx) < 0 || line == x0) return true;
          return false;
        };
        if (crosses(c0.u, u0, s.u[e]) || crosses(c0.v, v0, s.v[e])) mask[k] = 1;
      }
    }
  return mask;
}

// One 1-2-1 pass along i (along_i) or j over the active nodes; a neighbour that is not active
// (a side) or is held (`held`, beside a C0 line) counts as the node itself, a seam wraps; held
// nodes keep their value. By rows on `threads` threads (each node reads a, writes b: the same
// bits); `b` is scratch of a's size (it comes back holding a's old values).
void smooth_pass(const detail::Level& l, std::vector<double>& a, bool along_i,
                 const std::vector<std::uint8_t>& held, int threads, std::vector<double>& b) {
  b.resize(a.size());
  detail::for_chunks(l.nj, threads, [&](int jb, int je) {
    for (int j = jb; j < je; ++j)
      for (int i = 0; i < l.ni; ++i) {
        const int k = l.index(i, j);
        if (l.role[k] != detail::active || held[k]) {
          b[k] = a[k];
          continue;
        }
        auto value = [&](int ii, int jj) {
          if (l.periodic_i) ii = (ii + l.ni - 1) % (l.ni - 1);
          if (l.periodic_j) jj = (jj + l.nj - 1) % (l.nj - 1);
          if (ii < 0 || jj < 0 || ii >= l.ni || jj >= l.nj) return a[k];
          const int kk = l.index(ii, jj);
          return l.role[kk] == detail::fixed || held[kk] ? a[k] : a[kk];
        };
        b[k] = along_i ? 0.25 * (value(i - 1, j) + 2.0 * a[k] + value(i + 1, j))
                       : 0.25 * (value(i, j - 1) + 2.0 * a[k] + value(i, j + 1));
      }
  });
  a.swap(b);
  // Mirrors (fine_level: the last column of a grid periodic in i, the last row of one periodic in
  // j) follow their owners.
  auto follow = [&](int i, int j) {
    const int k = l.index(i, j);
    if (l.role[k] != detail::mirror) return;
    const int ii = l.periodic_i && i == l.ni - 1 ? 0 : i;
    const int jj = l.periodic_j && j == l.nj - 1 ? 0 : j;
    a[k] = a[l.index(ii, jj)];
  };
  if (l.periodic_i)
    for (int j = 0; j < l.nj; ++j) follow(l.ni - 1, j);
  if (l.periodic_j)
    for (int i = 0; i < l.ni; ++i) follow(i, l.nj - 1);
}

// The cosine of the angle between the grid lines that the face's corners impose, interpolated
// bilinearly in index space from the four corners' angles between their sides (0 at a corner
// whose angle is not defined): a Dirichlet corner keeps its angle whatever the controls, and a
// TFI carries it inwards (fuselage_bare.stp face 5: 75 degrees at (40,30)).
constexpr int kCornerReach = 16; // index steps
struct CornerCosines {
  explicit CornerCosines(const io::Grid& g);
  double at(int i, int j) const; // the interpolated cosine at node (i,j)
  int ie, je;
  bool periodic;
  double c00 = 0, c10 = 0, c01 = 0, c11 = 0; // at corners (0,0), (ie,0), (0,je), (ie,je)
};
// The corners' angles once per grid (per node they were ~1/3 of the initial controls' own work).
CornerCosines::CornerCosines(const io::Grid& g)
    : ie(g.ni - 1), je(g.nj - 1), periodic(g.periodic_i || g.periodic_j) {
  auto at = [&](int ci, int cj) {
    const int di = ci == 0 ? 1 : -1, dj = cj == 0 ? 1 : -1;
    const Vec3 c = g.point(ci, cj), a = g.point(ci + di, cj) - c, b = g.point(ci, cj + dj) - c;
    const double la = norm(a), lb = norm(b);
    // Signed as g12 is: along +xi and +eta.
    const double cosine = la > 0 && lb > 0 ? di * dj * dot(a, b) / (la * lb) : 0.0;
    return std::isfinite(cosine) ? cosine : 0.0;
  };
  if (periodic) return;
  c00 = at(0, 0), c10 = at(ie, 0), c01 = at(0, je), c11 = at(ie, je);
}
double CornerCosines::at(int i, int j) const {
  if (periodic) return 0.0;
  auto reach = [](int d) { return std::max(0.0, 1.0 - d / double(kCornerReach)); };
  return reach(i) * reach(j) * c00 + reach(ie - i) * reach(j) * c10 +
         reach(i) * reach(je - j) * c01 + reach(ie - i) * reach(je - j) * c11;
}

// Beside a side that bends sharply at one of its nodes (a junction inside a side: sg-tfi's grid
// around a slot, s1_revolutions.stp faces 130 and 151), the cosine of the angle between the grid
// lines that the boundary alone imposes: that of the transfinite interpolation of the boundary
// nodes in space (linear blending in the index fractions). Where the start's lines cross at that
// angle the skew is geometry, as beside a corner. NaN elsewhere, where the interpolation's lines
// cross within 30 degrees of parallel, on closed grids, with sides that slide or are pulled
// orthogonal (their angles are not held) and on a start folded in (u,v).
class BoundaryCosines {
public:
  BoundaryCosines(const io::Grid& g, bool sides_held);
  double at(int i, int j) const { return cosine_[size_t(j) * ni_ + i]; }

private:
  int ni_;
  std::vector<double> cosine_;
};
// The nodes within kCornerReach index steps (each way) of a side node where the side's edges
// turn by more than 30 degrees.
std::vector<std::uint8_t> near_side_kinks(const io::Grid& g) {
  const int ni = g.ni, nj = g.nj, ie = ni - 1, je = nj - 1;
  std::vector<std::uint8_t> near(size_t(ni) * nj, 0);
  auto turns = [](const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 d0 = b - a, d1 = c - b;
    const double l0 = norm(d0), l1 = norm(d1);
    return l0 > 0 && l1 > 0 && dot(d0, d1) < std::cos(M_PI / 6) * l0 * l1;
  };
  auto mark = [&](int ki, int kj) {
    for (int j = std::max(0, kj - kCornerReach); j <= std::min(je, kj + kCornerReach); ++j)
      for (int i = std::max(0, ki - kCornerReach); i <= std::min(ie, ki + kCornerReach); ++i)
        near[size_t(j) * ni + i] = 1;
  };
  for (int j : {0, je})
    for (int i = 1; i < ie; ++i)
      if (turns(g.point(i - 1, j), g.point(i, j), g.point(i + 1, j))) mark(i, j);
  for (int i : {0, ie})
    for (int j = 1; j < je; ++j)
      if (turns(g.point(i, j - 1), g.point(i, j), g.point(i, j + 1))) mark(i, j);
  return near;
}

BoundaryCosines::BoundaryCosines(const io::Grid& g, bool sides_held)
    : ni_(g.ni), cosine_(size_t(g.ni) * g.nj, std::nan("")) {
  const int ni = g.ni, nj = g.nj, ie = ni - 1, je = nj - 1;
  if (!sides_held || g.periodic_i || g.periodic_j || ie < 1 || je < 1) return;
  const std::vector<std::uint8_t> near = near_side_kinks(g);
  if (std::find(near.begin(), near.end(), 1) == near.end()) return;
  // A start folded in (u,v) has angles that are no geometry to keep.
  if (io::folds_in_parameters(g.ni, g.nj, g.u, g.v)) return;
  std::vector<Vec3> x(size_t(ni) * nj);
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const double s = double(i) / ie, t = double(j) / je;
      x[size_t(j) * ni + i] = (1 - s) * g.point(0, j) + s * g.point(ie, j) +
                              (1 - t) * g.point(i, 0) + t * g.point(i, je) -
                              ((1 - s) * (1 - t) * g.point(0, 0) + s * (1 - t) * g.point(ie, 0) +
                               (1 - s) * t * g.point(0, je) + s * t * g.point(ie, je));
    }
  // Centred differences inside, one-sided at a side.
  auto lo = [](int k) { return std::max(0, k - 1); };
  auto hi = [](int k, int n) { return std::min(n - 1, k + 1); };
  std::vector<double> cosine(size_t(ni) * nj);
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      auto at = [&](int ii, int jj) { return x[size_t(jj) * ni + ii]; };
      const Vec3 a = at(hi(i, ni), j) - at(lo(i), j), b = at(i, hi(j, nj)) - at(i, lo(j));
      // An interpolation that turns against the start somewhere is no geometry to keep.
      const Vec3 sa = g.point(hi(i, ni), j) - g.point(lo(i), j);
      const Vec3 sb = g.point(i, hi(j, nj)) - g.point(i, lo(j));
      if (dot(cross(a, b), cross(sa, sb)) < 0) return;
      const double la = norm(a), lb = norm(b);
      const double c = la > 0 && lb > 0 ? dot(a, b) / (la * lb) : 0.0;
      // Lines within 30 degrees of parallel are the interpolation squeezed into a wedge of the
      // side, no angle that geometry imposes (turbine.stp face 6: 140 degrees at (0,23)).
      cosine[size_t(j) * ni + i] = !std::isfinite(c)                   ? 0.0
                                   : std::fabs(c) > std::cos(M_PI / 6) ? std::nan("")
                                                                       : c;
    }
  for (size_t k = 0; k < near.size(); ++k)
    if (near[k]) cosine_[k] = cosine[k];
}

// --control initial: (3.20)-(3.21) solved for P, Q at every interior node with the initial grid's
// differences (unsmoothed), and the node's grid-line angle error |cos| = |g12| / sqrt(g11 g22)
// (NaN where the metric is degenerate); metric non-null: the surface metric of each active node
// into it (the solver's first residual reads it: the same gather, unfold and node_metric).
// By rows on `threads` threads (each node writes only its own entries: the same bits).
void initial_controls(const io::Grid& grid, const detail::Level& level,
                      const detail::SurfaceSampler& sampler, int threads, ControlFunctions& cf,
                      std::vector<double>* angle_error, std::vector<SurfaceMetric>* metric,
                      bool sides_held) {
  const int ni = grid.ni, nj = grid.nj;
  if (angle_error) angle_error->assign(size_t(ni) * nj, std::nan(""));
  const CornerCosines corners(grid);
  const BoundaryCosines boundary(grid, sides_held);
  detail::for_chunks(nj, threads, [&](int jb, int je) {
    for (int j = jb; j < je; ++j)
      for (int i = 0; i < ni; ++i) {
        const int k = grid.index(i, j);
        if (level.role[k] == detail::fixed) continue;
        NodeStencil s;
        level.gather(i, j, s);
        nurbs::SpanHint hint;
        sampler.unfold(double(level.u[k]), double(level.v[k]), s, hint);
        const SurfaceMetric m =
            sampler.node_metric(double(level.u[k]), double(level.v[k]), s, hint);
        if (metric && level.role[k] == detail::active) (*metric)[k] = m;
        if (!(m.surface_jacobian > 0)) continue;
        // With P = Q = 0 the operator leaves N0; (3.20)-(3.21) with P, Q then read
        // [g22 u_xi, g11 u_eta; g22 v_xi, g11 v_eta] [P; Q] = -N0.
        const NodeResidual r = elliptic_residual(s, m, 0.0, 0.0);
        const double u_xi = 0.5 * (s.u[5] - s.u[3]), u_eta = 0.5 * (s.u[7] - s.u[1]);
        const double v_xi = 0.5 * (s.v[5] - s.v[3]), v_eta = 0.5 * (s.v[7] - s.v[1]);
        const double jac = r.metric.param_jacobian;
        const double g11 = r.metric.grid_g11, g12 = r.metric.grid_g12, g22 = r.metric.grid_g22;
        cf.control_p[k] =
            clamp_control((-r.operator_u * v_eta + u_eta * r.operator_v) / (g22 * jac));
        cf.control_q[k] = clamp_control((-u_xi * r.operator_v + v_xi * r.operator_u) / (g11 * jac));
        if (angle_error && g11 * g22 > 0) {
          const double cosine = g12 / std::sqrt(g11 * g22), imposed = boundary.at(i, j);
          const double from_corners = std::fabs(cosine - corners.at(i, j));
          (*angle_error)[k] = std::isfinite(imposed)
                                  ? std::min(from_corners, std::fabs(cosine - imposed))
                                  : from_corners;
        }
      }
  });
}

// --control boundary (Thomas & Middlecoff): from the sides' arc-length distributions, linear in
// between.
void boundary_controls(const io::Grid& grid, const detail::Level& level, ControlFunctions& cf,
                       int threads) {
  const int ni = grid.ni, nj = grid.nj;
  auto row = [&](int j) {
    std::vector<Vec3> pts(ni);
    for (int i = 0; i < ni; ++i) pts[i] = grid.point(i, j);
    return line_control(pts, grid.periodic_i);
  };
  auto column = [&](int i) {
    std::vector<Vec3> pts(nj);
    for (int j = 0; j < nj; ++j) pts[j] = grid.point(i, j);
    return line_control(pts, grid.periodic_j);
  };
  auto length = [](const std::vector<Vec3>& pts) {
    double s = 0;
    for (size_t k = 1; k < pts.size(); ++k) s += distance(pts[k], pts[k - 1]);
    return s;
  };
  auto row_length = [&](int j) {
    std::vector<Vec3> pts(ni);
    for (int i = 0; i < ni; ++i) pts[i] = grid.point(i, j);
    return length(pts);
  };
  auto column_length = [&](int i) {
    std::vector<Vec3> pts(nj);
    for (int j = 0; j < nj; ++j) pts[j] = grid.point(i, j);
    return length(pts);
  };
  // Which lines carry the distributions: the sides, or the seam line when periodic.
  const int jb = 0, je = grid.periodic_j ? 0 : nj - 1;
  const int ib = 0, ie = grid.periodic_i ? 0 : ni - 1;
  const double lb = row_length(jb), le = row_length(je);
  const double tiny = 1e-12 * std::max(lb, le);
  const std::vector<double> p_lo = row(lb > tiny ? jb : je), p_hi = row(le > tiny ? je : jb);
  const double cb = column_length(ib), ce = column_length(ie);
  const double tinyc = 1e-12 * std::max(cb, ce);
  const std::vector<double> q_lo = column(cb > tinyc ? ib : ie),
                            q_hi = column(ce > tinyc ? ie : ib);
  detail::for_chunks(nj, threads, [&](int jb, int je) {
    for (int j = jb; j < je; ++j)
      for (int i = 0; i < ni; ++i) {
        const int k = grid.index(i, j);
        if (level.role[k] == detail::fixed) continue;
        const double t = nj > 1 ? double(j) / (nj - 1) : 0.0;
        const double s = ni > 1 ? double(i) / (ni - 1) : 0.0;
        cf.control_p[k] = (1.0 - t) * p_lo[i] + t * p_hi[i];
        cf.control_q[k] = (1.0 - s) * q_lo[j] + s * q_hi[j];
      }
  });
}

// The blend's weight of the initial grid's controls at a node from its grid-line angle error
// |cos| (see control_functions.h): 1 up to kBlendGood, 0 from kBlendBad, linear in between.
constexpr double kBlendGood = 0.1, kBlendBad = 0.3; // |cos|: ~6 and ~17 deg off a right angle

} // namespace

ControlFunctions control_functions(const io::Patch& patch, const io::Grid& grid, ControlMode mode,
                                   double weight, int smoothing_passes, bool average_beltramians,
                                   std::shared_ptr<const nurbs::SurfaceGridEvaluator> evaluator,
                                   int threads,
                                   std::shared_ptr<const detail::Reparametrization> reparam,
                                   bool sides_held) {
  const detail::Level level = detail::fine_level(grid, false);
  // The sampler on the caller's evaluator if given (its constructor tabulates the surface); the
  // boundary controls do not read it.
  detail::SurfaceSampler sampler;
  if (mode != ControlMode::boundary && mode != ControlMode::none) {
    sampler = detail::make_sampler(patch, level, true, std::move(evaluator), reparam);
    sampler.average_beltramians = average_beltramians;
  }
  bool metric_written = false;
  return detail::level_control_functions(patch, grid, mode, weight, smoothing_passes, level,
                                         sampler, threads, nullptr, metric_written, sides_held);
}

namespace detail {

void clamp_and_smooth_initial_controls(const Level& level, ControlFunctions& cf, int passes) {
  for (double& p : cf.control_p) p = clamp_control(p);
  for (double& q : cf.control_q) q = clamp_control(q);
  const std::vector<std::uint8_t> none(cf.control_p.size(), 0);
  std::vector<double> scratch;
  for (int pass = 0; pass < passes; ++pass) {
    smooth_pass(level, cf.control_p, false, none, 1, scratch);
    smooth_pass(level, cf.control_q, true, none, 1, scratch);
  }
}

ControlFunctions level_control_functions(const io::Patch& patch, const io::Grid& grid,
                                         ControlMode mode, double weight, int smoothing_passes,
                                         const Level& level, const SurfaceSampler& sampler,
                                         int threads, std::vector<SurfaceMetric>* metric,
                                         bool& metric_written, bool sides_held) {
  const int n = grid.ni * grid.nj;
  ControlFunctions cf;
  cf.control_p.assign(n, 0.0);
  cf.control_q.assign(n, 0.0);
  metric_written = false;
  if (mode == ControlMode::none || weight == 0.0) return cf;
  // f(k) at every node, by chunks on `threads` threads (each writes its own node: the same bits).
  auto by_nodes = [&](const auto& f) {
    detail::for_chunks(n, threads, [&](int b, int e) {
      for (int k = b; k < e; ++k) f(k);
    });
  };
  if (mode == ControlMode::boundary) {
    boundary_controls(grid, level, cf, threads);
  } else {
    std::vector<double> angle_error;
    initial_controls(grid, level, sampler, threads, cf,
                     mode == ControlMode::blend ? &angle_error : nullptr, metric, sides_held);
    metric_written = metric != nullptr;
    // P along eta lines, Q along xi lines: the spacing along each line family is kept.
    // Where the solver unfolds the C0 lines (surface_metric.h) its operator holds them, and the
    // controls there are the spacing like anywhere else; where it does not (a face with a pole),
    // the controls beside the lines hold them and are not smoothed.
    const bool unfolded = !sampler.c0_lines.empty();
    const std::vector<std::uint8_t> held =
        unfolded ? std::vector<std::uint8_t>(n, 0) : beside_c0_lines(patch, sampler, level);
    std::vector<double> scratch;
    for (int pass = 0; pass < smoothing_passes; ++pass) {
      smooth_pass(level, cf.control_p, false, held, threads, scratch);
      smooth_pass(level, cf.control_q, true, held, threads, scratch);
    }
    // Beside a pole the sides' distributions say nothing about the rings' spacing (the harmonic
    // index there goes as log r, Thomas-Middlecoff interpolates between a side and a point): on a
    // face with a degenerate side the blend is the initial grid's controls alone (docs/method.md
    // "Control functions: the default").
    bool pole = false;
    for (int side = 0; side < 4; ++side)
      pole = pole || detail::side_is_degenerate(grid, io::Side(side));
    if (mode == ControlMode::blend && !pole) {
      ControlFunctions from_sides = cf;
      boundary_controls(grid, level, from_sides, threads);
      std::vector<double> w(n, 1.0);
      by_nodes([&](int k) {
        if (std::isfinite(angle_error[k]))
          w[k] =
              std::min(1.0, std::max(0.0, (kBlendBad - angle_error[k]) / (kBlendBad - kBlendGood)));
      });
      // One 1-2-1 pass each way: a weight that turns over within a few cells (a wavy side) must
      // not be spread further (docs/method.md "Control functions: the default", turbine face 10).
      const std::vector<std::uint8_t> none(w.size(), 0);
      smooth_pass(level, w, true, none, threads, scratch);
      smooth_pass(level, w, false, none, threads, scratch);
      by_nodes([&](int k) {
        cf.control_p[k] = w[k] * cf.control_p[k] + (1.0 - w[k]) * from_sides.control_p[k];
        cf.control_q[k] = w[k] * cf.control_q[k] + (1.0 - w[k]) * from_sides.control_q[k];
      });
    }
  }
  if (weight != 1.0) by_nodes([&](int k) { cf.control_p[k] *= weight, cf.control_q[k] *= weight; });
  return cf;
}

} // namespace detail

} // namespace sg::smooth
