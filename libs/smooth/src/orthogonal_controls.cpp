// Boundary control functions of Dirichlet-orthogonal sides (see orthogonal_controls.h).
#include "orthogonal_controls.h"

#include <algorithm>
#include <cmath>

namespace sg::smooth::detail {

namespace {

// The boundary controls reach into the grid as exp(-decay depth); below this weight they stop.
constexpr double kControlReach = 1e-6;

// The derivatives the grid should have at the side's nodes, per index step: along the side (t)
// as it is, across it (n) the target spacing along the inward unit normal in the tangent plane.
struct SideTargets {
  std::vector<double> un, vn, ut, vt, utt, vtt;
  std::vector<SurfaceMetric> metric;
};

SideTargets side_targets(const OrthogonalControlSide& side, const Level& fine,
                         const SurfaceSampler& sampler) {
  const int n = side.walk.count();
  const double sg = side.walk.inward_sign();
  SideTargets t;
  for (auto* a : {&t.un, &t.vn, &t.ut, &t.vt, &t.utt, &t.vtt}) a->resize(n);
  t.metric.resize(n);
  auto uv = [&](int k, int depth) {
    const auto [i, j] = side.walk.node(k, depth);
    const int kk = fine.index(i, j);
    return std::pair<double, double>(double(fine.u[kk]), double(fine.v[kk]));
  };
  for (int k = 0; k < n; ++k) {
    const int km = std::max(k - 1, 0), kp = std::min(k + 1, n - 1);
    const auto [u0, v0] = uv(k, 0);
    const auto [um, vm] = uv(km, 0);
    const auto [up, vp] = uv(kp, 0);
    const double span = double(kp - km);
    t.ut[k] = (up - um) / span, t.vt[k] = (vp - vm) / span;
    t.utt[k] = (k > 0 && k < n - 1) ? up - 2 * u0 + um : 0.0;
    t.vtt[k] = (k > 0 && k < n - 1) ? vp - 2 * v0 + vm : 0.0;
    const nurbs::SurfaceDerivatives d = sampler.derivatives(u0, v0);
    t.metric[k] = surface_metric(d);
    const Vec3 tangent = t.ut[k] * d.s_u + t.vt[k] * d.s_v;
    Vec3 normal = cross(cross(d.s_u, d.s_v), tangent);
    const double nn = norm(normal);
    t.un[k] = t.vn[k] = 0;
    if (!(nn > 0)) continue;
    normal = normal / nn;
    // Orient towards the interior.
    const auto [u1, v1] = uv(k, 1);
    const nurbs::SurfaceDerivatives d1 = sampler.derivatives(u1, v1);
    if (dot(normal, d1.s - d.s) < 0) normal = -1.0 * normal;
    const Vec3 target = sg * side.spacing * normal; // d s / d(index across), index growing
    const SurfaceMetric& m = t.metric[k];
    const double a = m.surface_g11, b = m.surface_g12, c = m.surface_g22;
    const double ru = dot(d.s_u, target), rv = dot(d.s_v, target), det = a * c - b * b;
    t.un[k] = (c * ru - b * rv) / det;
    t.vn[k] = (a * rv - b * ru) / det;
  }
  return t;
}

// The formula alone settles short of the target (the controls decay into the interior and act
// from the first row on), so the control across the side also integrates the relative
// first-spacing error, and the control along it the first cell's lean along the side. In 1D,
// x_nn + Q x_n = 0 gives x_n ~ exp(-Q n): a negative control across shrinks the first spacing of
// a side at index 0 (sign sg flips it for the side at the last index); likewise x_tt + P x_t = 0:
// a larger control along draws the lines towards growing index, so a lean that way lowers it.
void add_feedback(OrthogonalControlSide& side, int k, const SideTargets& t,
                  const SurfaceSampler& sampler, double relaxation, double u0, double v0, double u1,
                  double v1, double& p, double& q) {
  const double sg = side.walk.inward_sign();
  const bool t_is_xi = side.walk.along_i();
  const Vec3 x0 = sampler.derivatives(u0, v0).s, x1 = sampler.derivatives(u1, v1).s;
  const double error = distance(x1, x0) / side.spacing - 1.0;
  side.feedback[k] -= sg * relaxation * std::min(std::max(error, -1.0), 1.0);
  side.feedback[k] = std::min(std::max(side.feedback[k], -kControlLimit), kControlLimit);
  (t_is_xi ? q : p) += side.feedback[k];
  const nurbs::SurfaceDerivatives d0 = sampler.derivatives(u0, v0);
  const Vec3 tangent = t.ut[k] * d0.s_u + t.vt[k] * d0.s_v;
  const double tn = norm(tangent);
  if (tn > 0) {
    const double lean = dot(x1 - x0, tangent) / (tn * side.spacing);
    side.feedback_along[k] -= relaxation * std::min(std::max(lean, -1.0), 1.0);
    side.feedback_along[k] =
        std::min(std::max(side.feedback_along[k], -kControlLimit), kControlLimit);
    (t_is_xi ? p : q) += side.feedback_along[k];
  }
}

} // namespace

OrthogonalControlSide make_control_side(const SideWalk& walk, double spacing) {
  OrthogonalControlSide side{walk, spacing, {}, {}, {}, 0, {}};
  side.p.assign(walk.count(), 0.0), side.q.assign(walk.count(), 0.0);
  side.feedback.assign(walk.count(), 0.0);
  side.feedback_along.assign(walk.count(), 0.0);
  return side;
}

double control_relaxation(const OrthogonalControlSide& side, const EllipticOptions& opt) {
  return opt.boundary_relaxation * std::pow(kControlDecay, side.updates);
}

void update_orthogonal_control(OrthogonalControlSide& side, const Level& fine,
                               const SurfaceSampler& sampler, const EllipticOptions& opt) {
  const double relaxation = control_relaxation(side, opt);
  ++side.updates;
  if (relaxation < kControlSettled) return; // settled
  const int n = side.walk.count();
  const double sg = side.walk.inward_sign();
  const SideTargets t = side_targets(side, fine, sampler);
  auto uv = [&](int k, int depth) {
    const auto [i, j] = side.walk.node(k, depth);
    const int kk = fine.index(i, j);
    return std::pair<double, double>(double(fine.u[kk]), double(fine.v[kk]));
  };
  for (int k = 1; k + 1 < n; ++k) {
    const auto [u0, v0] = uv(k, 0);
    const auto [u1, v1] = uv(k, 1);
    const auto [u2, v2] = uv(k, 2);
    // One-sided across, in the index direction that grows (sign sg flips the inward steps):
    // Sorenson's u_nn = (-7u0 + 8u1 - u2)/2 - 3u_n.
    const double unn = 0.5 * (-7 * u0 + 8 * u1 - u2) - 3.0 * sg * t.un[k];
    const double vnn = 0.5 * (-7 * v0 + 8 * v1 - v2) - 3.0 * sg * t.vn[k];
    const double utn = 0.5 * (t.un[k + 1] - t.un[k - 1]), vtn = 0.5 * (t.vn[k + 1] - t.vn[k - 1]);
    // Synthesize the stencil whose central differences are these derivatives.
    const bool t_is_xi = side.walk.along_i();
    const double u_xi = t_is_xi ? t.ut[k] : t.un[k], u_eta = t_is_xi ? t.un[k] : t.ut[k];
    const double v_xi = t_is_xi ? t.vt[k] : t.vn[k], v_eta = t_is_xi ? t.vn[k] : t.vt[k];
    const double u_xixi = t_is_xi ? t.utt[k] : unn, u_etaeta = t_is_xi ? unn : t.utt[k];
    const double v_xixi = t_is_xi ? t.vtt[k] : vnn, v_etaeta = t_is_xi ? vnn : t.vtt[k];
    NodeStencil s;
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) {
        const double x = a - 1, y = b - 1;
        s.u[a + 3 * b] =
            u0 + x * u_xi + y * u_eta + 0.5 * x * x * u_xixi + 0.5 * y * y * u_etaeta + x * y * utn;
        s.v[a + 3 * b] =
            v0 + x * v_xi + y * v_eta + 0.5 * x * x * v_xixi + 0.5 * y * y * v_etaeta + x * y * vtn;
      }
    if (!(t.metric[k].surface_jacobian > 0)) continue;
    const NodeResidual r = elliptic_residual(s, t.metric[k], 0.0, 0.0, opt.beltrami_scale);
    const double jac = r.metric.param_jacobian, g11 = r.metric.grid_g11, g22 = r.metric.grid_g22;
    double p = (-r.operator_u * v_eta + u_eta * r.operator_v) / (g22 * jac);
    double q = (-u_xi * r.operator_v + v_xi * r.operator_u) / (g11 * jac);
    if (!std::isfinite(p) || !std::isfinite(q)) continue;
    add_feedback(side, k, t, sampler, relaxation, u0, v0, u1, v1, p, q);
    p = std::min(std::max(p, -kControlLimit), kControlLimit);
    q = std::min(std::max(q, -kControlLimit), kControlLimit);
    auto step = [&](double target, double now) {
      const double d = relaxation * (target - now);
      return std::min(std::max(d, -kControlStep), kControlStep);
    };
    side.p[k] += step(p, side.p[k]);
    side.q[k] += step(q, side.q[k]);
  }
}

void apply_controls(std::vector<Level>& levels, const std::vector<double>& base_p,
                    const std::vector<double>& base_q,
                    const std::vector<OrthogonalControlSide>& sides, double decay) {
  Level& fine = levels[0];
  fine.p = base_p, fine.q = base_q;
  for (const OrthogonalControlSide& side : sides) {
    const int n = side.walk.count();
    const int depth_max = side.walk.along_i() ? fine.nj : fine.ni;
    for (int k = 1; k + 1 < n; ++k)
      for (int depth = 1; depth < depth_max - 1; ++depth) {
        const double w = std::exp(-decay * depth);
        if (w < kControlReach) break;
        const auto [i, j] = side.walk.node(k, depth);
        const int kk = fine.index(i, j);
        fine.p[kk] += w * side.p[k];
        fine.q[kk] += w * side.q[k];
      }
  }
  for (size_t l = 1; l < levels.size(); ++l) {
    Level& c = levels[l];
    const Level& f = levels[l - 1];
    for (int j = 0; j < c.nj; ++j)
      for (int i = 0; i < c.ni; ++i) {
        c.p[c.index(i, j)] = 2.0 * f.p[f.index(2 * i, 2 * j)];
        c.q[c.index(i, j)] = 2.0 * f.q[f.index(2 * i, 2 * j)];
      }
  }
}

} // namespace sg::smooth::detail
