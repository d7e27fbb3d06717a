// Control functions P, Q of Eq. (3.22) (see control_functions.h).
#include "surfgrid/smooth/control_functions.h"

#include "elliptic_level.h"
#include "surfgrid/core/error.h"

#include <algorithm>
#include <cmath>

namespace sg::smooth {

ControlMode parse_control_mode(const std::string& text) {
  if (text == "none") return ControlMode::none;
  if (text == "initial") return ControlMode::initial;
  if (text == "boundary") return ControlMode::boundary;
  throw_usage("--control: '" + text + "' is not none, initial or boundary");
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

// One 1-2-1 pass along i (along_i) or j over the active nodes; a neighbour that is not active
// (a side) counts as the node itself, a seam wraps.
void smooth_pass(const detail::Level& l, std::vector<double>& a, bool along_i) {
  std::vector<double> b = a;
  for (int j = 0; j < l.nj; ++j)
    for (int i = 0; i < l.ni; ++i) {
      const int k = l.index(i, j);
      if (l.role[k] != detail::active) continue;
      auto value = [&](int ii, int jj) {
        if (l.periodic_i) ii = (ii + l.ni - 1) % (l.ni - 1);
        if (l.periodic_j) jj = (jj + l.nj - 1) % (l.nj - 1);
        if (ii < 0 || jj < 0 || ii >= l.ni || jj >= l.nj) return a[k];
        const int kk = l.index(ii, jj);
        return l.role[kk] == detail::fixed ? a[k] : a[kk];
      };
      b[k] = along_i ? 0.25 * (value(i - 1, j) + 2.0 * a[k] + value(i + 1, j))
                     : 0.25 * (value(i, j - 1) + 2.0 * a[k] + value(i, j + 1));
    }
  a.swap(b);
  // Mirrors follow their owners.
  for (int j = 0; j < l.nj; ++j)
    for (int i = 0; i < l.ni; ++i) {
      const int k = l.index(i, j);
      if (l.role[k] != detail::mirror) continue;
      const int ii = l.periodic_i && i == l.ni - 1 ? 0 : i;
      const int jj = l.periodic_j && j == l.nj - 1 ? 0 : j;
      a[k] = a[l.index(ii, jj)];
    }
}

} // namespace

ControlFunctions control_functions(const io::Patch& patch, const io::Grid& grid, ControlMode mode,
                                   double weight, int smoothing_passes) {
  const int ni = grid.ni, nj = grid.nj, n = ni * nj;
  ControlFunctions cf;
  cf.control_p.assign(n, 0.0);
  cf.control_q.assign(n, 0.0);
  if (mode == ControlMode::none || weight == 0.0) return cf;
  const detail::Level level = detail::fine_level(grid);
  if (mode == ControlMode::initial) {
    const detail::SurfaceSampler sampler = detail::make_sampler(patch, level);
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const int k = grid.index(i, j);
        if (level.role[k] == detail::fixed) continue;
        NodeStencil s;
        level.gather(i, j, s);
        nurbs::SpanHint hint;
        const SurfaceMetric m =
            sampler.node_metric(double(level.u[k]), double(level.v[k]), s, hint);
        if (!(m.surface_jacobian > 0)) continue;
        // With P = Q = 0 the operator leaves N0; (3.20)-(3.21) with P, Q then read
        // [g22 u_xi, g11 u_eta; g22 v_xi, g11 v_eta] [P; Q] = -N0.
        const NodeResidual r = elliptic_residual(s, m, 0.0, 0.0);
        const double u_xi = 0.5 * (s.u[5] - s.u[3]), u_eta = 0.5 * (s.u[7] - s.u[1]);
        const double v_xi = 0.5 * (s.v[5] - s.v[3]), v_eta = 0.5 * (s.v[7] - s.v[1]);
        const double jac = r.metric.param_jacobian;
        const double g11 = r.metric.grid_g11, g22 = r.metric.grid_g22;
        cf.control_p[k] =
            clamp_control((-r.operator_u * v_eta + u_eta * r.operator_v) / (g22 * jac));
        cf.control_q[k] = clamp_control((-u_xi * r.operator_v + v_xi * r.operator_u) / (g11 * jac));
      }
    // P along eta lines, Q along xi lines: the spacing along each line family is kept.
    for (int pass = 0; pass < smoothing_passes; ++pass) {
      smooth_pass(level, cf.control_p, false);
      smooth_pass(level, cf.control_q, true);
    }
  } else {
    // Thomas & Middlecoff: from the sides' arc-length distributions, linear in between.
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
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const int k = grid.index(i, j);
        if (level.role[k] == detail::fixed) continue;
        const double t = nj > 1 ? double(j) / (nj - 1) : 0.0;
        const double s = ni > 1 ? double(i) / (ni - 1) : 0.0;
        cf.control_p[k] = (1.0 - t) * p_lo[i] + t * p_hi[i];
        cf.control_q[k] = (1.0 - s) * q_lo[j] + s * q_hi[j];
      }
  }
  for (int k = 0; k < n; ++k) cf.control_p[k] *= weight, cf.control_q[k] *= weight;
  return cf;
}

} // namespace sg::smooth
