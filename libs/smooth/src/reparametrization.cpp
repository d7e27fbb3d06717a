#include "reparametrization.h"

#include "elliptic_level.h"

#include "surfgrid/nurbs/evaluate_batch.h"

#include <algorithm>
#include <cmath>

namespace sg::smooth::detail {
namespace {
constexpr int kSamples = 1024; // pieces of w over the domain
constexpr int kAcross = 24;    // samples of the speed across the face, at midpoints
constexpr int kBuckets = 4096;
} // namespace

SpeedMap::SpeedMap(std::vector<double> x, std::vector<double> w0, std::vector<double> d0,
                   std::vector<double> w1, std::vector<double> d1)
    : x_(std::move(x)), w0_(std::move(w0)), d0_(std::move(d0)), w1_(std::move(w1)),
      d1_(std::move(d1)) {
  const int n = int(x_.size()) - 1;
  // A Hermite piece whose slopes would take it near zero inside is made linear (w stays > 0).
  for (int k = 0; k < n; ++k) {
    const double h = x_[k + 1] - x_[k];
    double wx;
    const double low = 0.25 * std::min(w0_[k], w1_[k]);
    for (double t : {0.25, 0.5, 0.75})
      if (speed(k, t * h, wx) < low) {
        d0_[k] = d1_[k] = (w1_[k] - w0_[k]) / h;
        break;
      }
  }
  s_.assign(n + 1, x_[0]);
  double total = 0;
  c_ = 1;
  for (int k = 0; k < n; ++k) total += integral(k, x_[k + 1] - x_[k]);
  c_ = (x_[n] - x_[0]) / total;
  for (int k = 0; k < n; ++k) s_[k + 1] = s_[k] + integral(k, x_[k + 1] - x_[k]);
  s_[n] = x_[n];
  // The quintic pieces from a, a' = 1 / (c w), a'' = -w' / (c^2 w^3) at the ends.
  quintic_.resize(6 * size_t(n));
  for (int k = 0; k < n; ++k) {
    const double h = s_[k + 1] - s_[k];
    const double p0 = x_[k], p1 = x_[k + 1];
    const double m0 = h / (c_ * w0_[k]), m1 = h / (c_ * w1_[k]);
    const double c0 = -h * h * d0_[k] / (c_ * c_ * w0_[k] * w0_[k] * w0_[k]);
    const double c1 = -h * h * d1_[k] / (c_ * c_ * w1_[k] * w1_[k] * w1_[k]);
    double* q = &quintic_[6 * size_t(k)];
    q[0] = p0, q[1] = m0, q[2] = 0.5 * c0;
    q[3] = 10 * (p1 - p0) - 6 * m0 - 4 * m1 - 1.5 * c0 + 0.5 * c1;
    q[4] = 15 * (p0 - p1) + 8 * m0 + 7 * m1 + 1.5 * c0 - c1;
    q[5] = 6 * (p1 - p0) - 3 * m0 - 3 * m1 - 0.5 * c0 + 0.5 * c1;
  }
  bucket_.resize(kBuckets + 1);
  int k = 0;
  for (int b = 0; b <= kBuckets; ++b) {
    const double s = x_[0] + (x_[n] - x_[0]) * b / kBuckets;
    while (k + 1 < n && s_[k + 1] <= s) ++k;
    bucket_[b] = k;
  }
}

double SpeedMap::speed(int k, double dx, double& w_x) const noexcept {
  const double h = x_[k + 1] - x_[k], t = dx / h;
  const double t2 = t * t, t3 = t2 * t;
  w_x = ((6 * t2 - 6 * t) * (w0_[k] - w1_[k]) + (3 * t2 - 4 * t + 1) * h * d0_[k] +
         (3 * t2 - 2 * t) * h * d1_[k]) /
        h;
  return (2 * t3 - 3 * t2 + 1) * w0_[k] + (t3 - 2 * t2 + t) * h * d0_[k] +
         (3 * t2 - 2 * t3) * w1_[k] + (t3 - t2) * h * d1_[k];
}

double SpeedMap::integral(int k, double dx) const noexcept {
  const double h = x_[k + 1] - x_[k], t = dx / h;
  const double t2 = t * t, t3 = t2 * t, t4 = t3 * t;
  return c_ * h *
         ((0.5 * t4 - t3 + t) * w0_[k] + (0.25 * t4 - 2.0 / 3 * t3 + 0.5 * t2) * h * d0_[k] +
          (t3 - 0.5 * t4) * w1_[k] + (0.25 * t4 - t3 / 3) * h * d1_[k]);
}

int SpeedMap::piece(double s) const noexcept {
  const int n = int(x_.size()) - 1;
  const double f = (s - s_[0]) / (s_[n] - s_[0]) * kBuckets;
  int k = bucket_[std::min(std::max(int(f), 0), kBuckets)];
  while (k + 1 < n && s_[k + 1] <= s) ++k;
  return k;
}

void SpeedMap::map(double s, double& x, double& x_s, double& x_ss) const noexcept {
  const int n = int(x_.size()) - 1;
  s = std::min(std::max(s, s_[0]), s_[n]);
  const int k = piece(s);
  const double h = s_[k + 1] - s_[k], t = (s - s_[k]) / h;
  const double* c = &quintic_[6 * size_t(k)];
  x = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
  x_s = (c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])))) / h;
  x_ss = (2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]))) / (h * h);
}

double SpeedMap::to_s(double x) const noexcept {
  const int n = int(x_.size()) - 1;
  x = std::min(std::max(x, x_[0]), x_[n]);
  const int k = std::min(int(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1, n - 1);
  // The exact map's inverse, then Newton on the quintic (a few ulps apart).
  double s = s_[k] + integral(k, x - x_[k]);
  for (int it = 0; it < 3; ++it) {
    double y, y_s, y_ss;
    map(s, y, y_s, y_ss);
    s -= (y - x) / y_s;
  }
  return std::min(std::max(s, s_[0]), s_[n]);
}

namespace {
// The pieces' ends: every distinct knot inside (lo, hi) a breakpoint, ~kSamples pieces in all,
// at least 2 per knot span, evenly within a span.
std::vector<double> breakpoints(const std::vector<double>& knots, double lo, double hi) {
  std::vector<double> ends{lo};
  for (double k : knots)
    if (k > lo + 1e-12 * (hi - lo) && k < hi - 1e-12 * (hi - lo) && k > ends.back())
      ends.push_back(k);
  ends.push_back(hi);
  std::vector<double> x{lo};
  for (size_t e = 0; e + 1 < ends.size(); ++e) {
    const int pieces = std::max(2, int(std::ceil(kSamples * (ends[e + 1] - ends[e]) / (hi - lo))));
    for (int p = 1; p <= pieces; ++p)
      x.push_back(p == pieces ? ends[e + 1] : ends[e] + (ends[e + 1] - ends[e]) * p / pieces);
  }
  return x;
}

SpeedMap speed_map(const nurbs::SurfaceGridEvaluator& eval, const std::vector<double>& knots,
                   bool along_u, double lo, double hi, double other_lo, double other_hi) {
  const std::vector<double> x = breakpoints(knots, lo, hi);
  const int n = int(x.size()) - 1;
  std::vector<double> w0(n), d0(n), w1(n), d1(n);
  nurbs::SpanHint hint;
  // Mean speed |S_x| across the face and its derivative S_x.S_xx / |S_x| at x (inside piece k).
  auto mean_speed = [&](double at, double& w, double& d) {
    w = 0, d = 0;
    for (int m = 0; m < kAcross; ++m) {
      const double y = other_lo + (other_hi - other_lo) * (m + 0.5) / kAcross;
      const nurbs::SurfaceDerivatives s =
          along_u ? eval.evaluate(at, y, hint) : eval.evaluate(y, at, hint);
      const Vec3 sx = along_u ? s.s_u : s.s_v, sxx = along_u ? s.s_uu : s.s_vv;
      const double len = norm(sx);
      w += len;
      if (len > 0) d += dot(sx, sxx) / len;
    }
    w /= kAcross, d /= kAcross;
  };
  double mean = 0;
  for (int k = 0; k < n; ++k) {
    const double eps = 1e-9 * (x[k + 1] - x[k]);
    mean_speed(x[k] + eps, w0[k], d0[k]);
    mean_speed(x[k + 1] - eps, w1[k], d1[k]);
    mean += w0[k] + w1[k];
  }
  const double floor = 1e-6 * mean / (2 * n);
  for (int k = 0; k < n; ++k) w0[k] = std::max(w0[k], floor), w1[k] = std::max(w1[k], floor);
  return SpeedMap(x, w0, d0, w1, d1);
}
} // namespace

Reparametrization uniform_speed_reparametrization(const nurbs::BSplineSurface& surface,
                                                  double u_min, double u_max, double v_min,
                                                  double v_max) {
  const nurbs::SurfaceGridEvaluator eval(surface);
  Reparametrization r;
  r.u = speed_map(eval, surface.knots_u, true, u_min, u_max, v_min, v_max);
  r.v = speed_map(eval, surface.knots_v, false, v_min, v_max, u_min, u_max);
  return r;
}

UniformSpeedStart::UniformSpeedStart(const io::Patch& patch, const io::Grid& initial,
                                     const EllipticOptions& opt)
    : patch_(patch), initial_(initial) {
  applies_ = !initial.periodic_i && !initial.periodic_j;
  for (const SideBoundary& side : opt.boundary)
    if (side.condition == SideCondition::orthogonal ||
        side.condition == SideCondition::dirichlet_orthogonal)
      applies_ = false;
}

std::shared_ptr<const Reparametrization> UniformSpeedStart::map(bool uniform_speed) {
  if (!uniform_speed || !applies_) return nullptr;
  if (!map_) {
    const ParameterDomain d = patch_domain(patch_);
    map_ = std::make_shared<const Reparametrization>(
        uniform_speed_reparametrization(patch_.surface, d.u_min, d.u_max, d.v_min, d.v_max));
    mapped_ = initial_;
    for (size_t k = 0; k < mapped_.u.size(); ++k)
      mapped_.u[k] = map_->u.to_s(initial_.u[k]), mapped_.v[k] = map_->v.to_s(initial_.v[k]);
  }
  return map_;
}

const io::Grid& UniformSpeedStart::start(bool uniform_speed) {
  return map(uniform_speed) ? mapped_ : initial_;
}

} // namespace sg::smooth::detail
