#include "surfgrid/grid/side_path.h"

#include "surfgrid/core/error.h"
#include "surfgrid/nurbs/evaluate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace sg::grid {

namespace {

// 5-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr double kGaussX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                               0.9061798459386640};
constexpr double kGaussW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                               0.4786286704993665, 0.2369268850561891};

struct LocalPoint {
  double u, v, u_r, v_r;
};

LocalPoint piece_at(const SidePiece& p, double r) {
  if (p.is_line)
    return {p.a.u + r * (p.b.u - p.a.u), p.a.v + r * (p.b.v - p.a.v), p.b.u - p.a.u, p.b.v - p.a.v};
  const double dt = p.t_to - p.t_from;
  const nurbs::CurveDerivatives d = nurbs::evaluate_curve(p.pcurve, p.t_from + r * dt);
  return {d.c.x, d.c.y, d.c_t.x * dt, d.c_t.y * dt};
}

double piece_speed(const nurbs::BSplineSurface& surface, const SidePiece& p, double r) {
  const LocalPoint q = piece_at(p, r);
  const nurbs::SurfaceDerivatives d = nurbs::evaluate_surface(surface, q.u, q.v);
  return norm(q.u_r * d.s_u + q.v_r * d.s_v);
}

int subdivisions(const SidePiece& p) {
  if (p.is_line) return 48;
  const int spans = std::max(1, p.pcurve.pole_count() - p.pcurve.degree);
  return std::clamp(8 * spans, 48, 2000);
}

double piece_gauss(const nurbs::BSplineSurface& surface, const SidePiece& p, double r0, double r1) {
  const double half = 0.5 * (r1 - r0), mid = 0.5 * (r0 + r1);
  double sum = 0;
  for (int g = 0; g < 5; ++g) sum += kGaussW[g] * piece_speed(surface, p, mid + half * kGaussX[g]);
  return sum * half;
}

} // namespace

SidePath::SidePath(const nurbs::BSplineSurface& surface, std::vector<SidePiece> pieces)
    : surface_(surface), pieces_(std::move(pieces)) {
  const int n = int(pieces_.size());
  // Per-piece tables in the local parameter r, then shares proportional to 3D length.
  std::vector<std::vector<double>> local(n);
  std::vector<double> len3(n, 0.0), len2(n, 0.0);
  for (int k = 0; k < n; ++k) {
    const int m = subdivisions(pieces_[k]);
    local[k].assign(m + 1, 0.0);
    for (int a = 0; a < m; ++a)
      local[k][a + 1] =
          local[k][a] + piece_gauss(surface_, pieces_[k], double(a) / m, double(a + 1) / m);
    len3[k] = local[k][m];
    // (u,v) length by the same rule, for collapsed paths.
    for (int a = 0; a < m; ++a) {
      const LocalPoint q = piece_at(pieces_[k], (a + 0.5) / m);
      len2[k] += std::hypot(q.u_r, q.v_r) / m;
    }
  }
  double total3 = 0, total2 = 0;
  for (int k = 0; k < n; ++k) total3 += len3[k], total2 += len2[k];
  const double size = nurbs::bounding_box_diagonal(surface_.poles);
  const bool collapsed = total3 <= 1e-13 * std::max(size, 1e-300);
  share_.assign(n + 1, 0.0);
  for (int k = 0; k < n; ++k) {
    double w = collapsed ? (total2 > 0 ? len2[k] / total2 : 1.0 / n) : len3[k] / total3;
    share_[k + 1] = share_[k] + w;
  }
  if (n > 0) share_[n] = 1.0;
  knots_.clear();
  table_.clear();
  knots_.push_back(0.0);
  table_.push_back(0.0);
  for (int k = 0; k < n; ++k) {
    const double width = share_[k + 1] - share_[k];
    if (width <= 0) continue; // a piece with no length takes no share of s
    const int m = int(local[k].size()) - 1;
    for (int a = 1; a <= m; ++a) {
      knots_.push_back(share_[k] + width * double(a) / m);
      table_.push_back(table_.back() + (local[k][a] - local[k][a - 1]));
    }
  }
  if (knots_.size() > 1) knots_.back() = 1.0;
}

SidePath SidePath::line(const nurbs::BSplineSurface& surface, UV a, UV b) {
  SidePiece p;
  p.is_line = true;
  p.a = a;
  p.b = b;
  return SidePath(surface, {p});
}

SidePath SidePath::curves(const io::Patch& patch, const std::vector<io::SideSegment>& segments) {
  std::vector<SidePiece> pieces;
  const std::string place = "patch " + std::to_string(patch.id);
  if (segments.empty()) throw_bad_input("", place, "a side of kind 'curves' has no segments");
  for (const io::SideSegment& sg : segments) {
    if (sg.loop < 0 || sg.loop >= int(patch.loops.size()))
      throw_bad_input("", place,
                      "side segment names loop " + std::to_string(sg.loop) + ", the patch has " +
                          std::to_string(patch.loops.size()));
    const io::Loop& loop = patch.loops[sg.loop];
    if (sg.use < 0 || sg.use >= int(loop.edges.size()))
      throw_bad_input("", place,
                      "side segment names edge use " + std::to_string(sg.use) + " of loop " +
                          std::to_string(sg.loop) + ", which has " +
                          std::to_string(loop.edges.size()));
    SidePiece p;
    p.is_line = false;
    p.pcurve = loop.edges[sg.use].pcurve;
    p.t_from = sg.t_from;
    p.t_to = sg.t_to;
    pieces.push_back(std::move(p));
  }
  return SidePath(patch.surface, std::move(pieces));
}

SidePath SidePath::polyline(const nurbs::BSplineSurface& surface, const std::vector<UV>& nodes) {
  std::vector<SidePiece> pieces;
  for (size_t k = 0; k + 1 < nodes.size(); ++k) {
    SidePiece p;
    p.a = nodes[k];
    p.b = nodes[k + 1];
    pieces.push_back(p);
  }
  if (pieces.empty() && !nodes.empty()) {
    SidePiece p;
    p.a = p.b = nodes[0];
    pieces.push_back(p);
  }
  return SidePath(surface, std::move(pieces));
}

SidePath::Point SidePath::at(double s) const {
  s = std::clamp(s, 0.0, 1.0);
  const int n = int(pieces_.size());
  int k = 0;
  while (k + 1 < n && (s > share_[k + 1] || share_[k + 1] <= share_[k])) ++k;
  // Skip forward over zero-width pieces, but never past the last one.
  const double width = share_[k + 1] - share_[k];
  const double r = width > 0 ? (s - share_[k]) / width : 0.0;
  const LocalPoint q = piece_at(pieces_[k], std::clamp(r, 0.0, 1.0));
  const double scale = width > 0 ? 1.0 / width : 0.0;
  return {q.u, q.v, q.u_r * scale, q.v_r * scale};
}

Vec3 SidePath::point(double s) const {
  const Point p = at(s);
  return nurbs::surface_point(surface_, p.u, p.v);
}

double SidePath::speed(double s) const {
  const Point p = at(s);
  const nurbs::SurfaceDerivatives d = nurbs::evaluate_surface(surface_, p.u, p.v);
  return norm(p.u_s * d.s_u + p.v_s * d.s_v);
}

int SidePath::sub_of(double s) const {
  // The sub-interval [knots_[k], knots_[k+1]] holding s.
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), s);
  int k = int(it - knots_.begin()) - 1;
  return std::clamp(k, 0, int(knots_.size()) - 2);
}

double SidePath::gauss_length(double s0, double s1) const {
  const double half = 0.5 * (s1 - s0), mid = 0.5 * (s0 + s1);
  double sum = 0;
  for (int g = 0; g < 5; ++g) sum += kGaussW[g] * speed(mid + half * kGaussX[g]);
  return sum * half;
}

double SidePath::length_at(double s) const {
  if (knots_.size() < 2) return 0.0;
  s = std::clamp(s, 0.0, 1.0);
  const int k = sub_of(s);
  return table_[k] + gauss_length(knots_[k], s);
}

double SidePath::s_at_length(double target) const {
  if (knots_.size() < 2 || length() <= 0) return 0.0;
  if (target <= 0) return 0.0;
  if (target >= length()) return 1.0;
  const auto it = std::upper_bound(table_.begin(), table_.end(), target);
  const int k = std::clamp(int(it - table_.begin()) - 1, 0, int(knots_.size()) - 2);
  double lo = knots_[k], hi = knots_[k + 1];
  const double base = table_[k];
  const double seg = table_[k + 1] - base;
  double s = seg > 0 ? lo + (hi - lo) * (target - base) / seg : lo;
  // Safeguarded Newton: the residual is monotone in s, the bracket [lo, hi] always holds the root.
  for (int iter = 0; iter < 60; ++iter) {
    const double f = base + gauss_length(knots_[k], s) - target;
    if (f > 0)
      hi = s;
    else
      lo = s;
    const double d = speed(s);
    double next = d > 0 ? s - f / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - s) <= 1e-15 * std::max(1.0, std::abs(s))) {
      s = next;
      break;
    }
    s = next;
  }
  return s;
}

double SidePath::nearest(Vec3 target, double s_hint) const {
  // Coarse scan of a window around the hint (widened to the whole path if the hint's window does
  // not contain an interior minimum), then Gauss-Newton on (C(s) - P) . C'(s) = 0.
  auto dist2 = [&](double s) {
    const Vec3 d = point(s) - target;
    return dot(d, d);
  };
  auto scan = [&](double a, double b, int count, double& best_s) {
    double best = std::numeric_limits<double>::infinity();
    for (int q = 0; q <= count; ++q) {
      const double s = a + (b - a) * q / count;
      const double d = dist2(s);
      if (d < best) best = d, best_s = s;
    }
    return best;
  };
  s_hint = std::clamp(s_hint, 0.0, 1.0);
  const double w = 0.1;
  double s = s_hint;
  const double a = std::max(0.0, s_hint - w), b = std::min(1.0, s_hint + w);
  scan(a, b, 40, s);
  if ((s == a && a > 0) || (s == b && b < 1)) scan(0.0, 1.0, 400, s);
  double f = dist2(s);
  for (int iter = 0; iter < 50; ++iter) {
    const Point p = at(s);
    const nurbs::SurfaceDerivatives d = nurbs::evaluate_surface(surface_, p.u, p.v);
    const Vec3 c_s = p.u_s * d.s_u + p.v_s * d.s_v;
    const double g = dot(d.s - target, c_s), h = dot(c_s, c_s);
    if (h <= 0) break;
    double step = -g / h;
    double next = std::clamp(s + step, 0.0, 1.0);
    double fn = dist2(next);
    int halvings = 0;
    while (fn > f && halvings < 30) {
      step *= 0.5;
      next = std::clamp(s + step, 0.0, 1.0);
      fn = dist2(next);
      ++halvings;
    }
    if (fn > f) break;
    const bool done = std::abs(next - s) < 1e-15;
    s = next, f = fn;
    if (done) break;
  }
  return s;
}

} // namespace sg::grid
