#include "surfgrid/fit/plane_parameters.h"
#include "surfgrid/core/numbers.h"

#include "surfgrid/core/error.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace sg::fit {

void normalize_to_unit_square(PointParameters& parameters) {
  auto normalize = [](std::vector<double>& t) {
    if (t.empty()) return;
    auto [lo, hi] = std::minmax_element(t.begin(), t.end());
    const double a = *lo, w = *hi - *lo;
    for (double& x : t) x = w > 0 ? std::clamp((x - a) / w, 0.0, 1.0) : 0.5;
  };
  normalize(parameters.u);
  normalize(parameters.v);
}

namespace {

struct P2 {
  double x, y;
};

double cross2(P2 o, P2 a, P2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Akl-Toussaint: the points strictly inside the polygon of the extreme points in 8 directions
// cannot be on the hull; dropping them first leaves the sort a few thousand boundary points
// instead of all m (1e6 scattered points: the sort was most of plane_parameters).
std::vector<P2> hull_candidates(const std::vector<P2>& p) {
  if (p.size() < 64) return p;
  const double dx[8] = {1, 1, 0, -1, -1, -1, 0, 1}, dy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  P2 ext[8];
  double best[8];
  for (int d = 0; d < 8; ++d) best[d] = -INFINITY;
  for (const P2& q : p)
    for (int d = 0; d < 8; ++d) {
      const double s = dx[d] * q.x + dy[d] * q.y;
      if (s > best[d]) best[d] = s, ext[d] = q;
    }
  std::vector<P2> poly; // counter-clockwise (increasing direction angle), repeats dropped
  for (int d = 0; d < 8; ++d)
    if (poly.empty() || poly.back().x != ext[d].x || poly.back().y != ext[d].y)
      poly.push_back(ext[d]);
  while (poly.size() > 1 && poly.back().x == poly[0].x && poly.back().y == poly[0].y)
    poly.pop_back();
  if (poly.size() < 3) return p;
  std::vector<P2> out;
  for (const P2& q : p) {
    bool inside = true;
    for (size_t e = 0; e < poly.size() && inside; ++e)
      inside = cross2(poly[e], poly[(e + 1) % poly.size()], q) > 0;
    if (!inside) out.push_back(q);
  }
  return out;
}

// Andrew's monotone chain; counter-clockwise, no repeated end point.
std::vector<P2> convex_hull(std::vector<P2> p) {
  p = hull_candidates(p);
  std::sort(p.begin(), p.end(), [](P2 a, P2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (p.size() < 3) return p;
  std::vector<P2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

struct Rectangle {
  Eigen::Vector3d normal, axis_u, axis_v;
  double fill = 0; // fraction of the rectangle's grid cells that hold a point
};

// The minimum-area rectangle enclosing the points projected along `direction` onto the plane
// through c perpendicular to it; its side nearest to +x is u, normal towards +z (+y, +x).
Rectangle enclosing_rectangle(const std::vector<Vec3>& points, const Eigen::Vector3d& c,
                              Eigen::Vector3d n) {
  if (n.z() < -1e-12 ||
      (std::abs(n.z()) <= 1e-12 && (n.y() < -1e-12 || (std::abs(n.y()) <= 1e-12 && n.x() < 0))))
    n = -n;
  Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  a = (a - a.dot(n) * n).normalized();
  const Eigen::Vector3d b = n.cross(a);
  std::vector<P2> q(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    Eigen::Vector3d d(points[k].x - c.x(), points[k].y - c.y(), points[k].z - c.z());
    q[k] = {a.dot(d), b.dot(d)};
  }
  std::vector<P2> hull = convex_hull(std::move(q));
  double best_area = INFINITY, best_angle = 0;
  // Rotating calipers would be O(h); the hull of scattered data has at most a few hundred
  // vertices, so the O(h^2) scan over edge directions is simpler and fast enough.
  for (size_t i = 0; i < hull.size(); ++i) {
    P2 e{hull[(i + 1) % hull.size()].x - hull[i].x, hull[(i + 1) % hull.size()].y - hull[i].y};
    const double len = std::hypot(e.x, e.y);
    if (len == 0) continue;
    const double cx = e.x / len, cy = e.y / len;
    double lo_s = INFINITY, hi_s = -INFINITY, lo_t = INFINITY, hi_t = -INFINITY;
    for (const P2& h : hull) {
      const double s = cx * h.x + cy * h.y, t = -cy * h.x + cx * h.y;
      lo_s = std::min(lo_s, s), hi_s = std::max(hi_s, s);
      lo_t = std::min(lo_t, t), hi_t = std::max(hi_t, t);
    }
    const double area = (hi_s - lo_s) * (hi_t - lo_t);
    if (area < best_area * (1 - 1e-12)) best_area = area, best_angle = std::atan2(cy, cx);
  }
  Rectangle r;
  r.normal = n;
  r.axis_u = a, r.axis_v = b;
  double best_x = -INFINITY;
  for (int quarter = 0; quarter < 4; ++quarter) {
    const double angle = best_angle + quarter * kPi / 2;
    Eigen::Vector3d du = std::cos(angle) * a + std::sin(angle) * b;
    if (du.x() > best_x + 1e-12) best_x = du.x(), r.axis_u = du, r.axis_v = n.cross(du);
  }
  // Fill: the fraction of cells of a g x g grid over the rectangle that hold a point (the hull's
  // area would hide concave gaps, and an empty cell is what leaves poles without data).
  double lo_u = INFINITY, hi_u = -INFINITY, lo_v = INFINITY, hi_v = -INFINITY;
  std::vector<P2> uv(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    Eigen::Vector3d d(points[k].x - c.x(), points[k].y - c.y(), points[k].z - c.z());
    uv[k] = {r.axis_u.dot(d), r.axis_v.dot(d)};
    lo_u = std::min(lo_u, uv[k].x), hi_u = std::max(hi_u, uv[k].x);
    lo_v = std::min(lo_v, uv[k].y), hi_v = std::max(hi_v, uv[k].y);
  }
  const int g = std::clamp(int(std::sqrt(double(points.size()) / 8)), 2, 64);
  std::vector<char> occupied(size_t(g) * g, 0);
  for (const P2& q : uv) {
    const int i = std::min(g - 1, int((q.x - lo_u) / (hi_u - lo_u) * g));
    const int j = std::min(g - 1, int((q.y - lo_v) / (hi_v - lo_v) * g));
    if (i >= 0 && j >= 0) occupied[size_t(i) + size_t(g) * j] = 1;
  }
  r.fill = double(std::count(occupied.begin(), occupied.end(), 1)) / double(occupied.size());
  return r;
}

} // namespace

PlaneParameters plane_parameters(const std::vector<Vec3>& points, const std::string& source) {
  const size_t m = points.size();
  if (m < 3) throw_bad_input(source, "", "fewer than 3 points: no surface to fit");
  // ---- principal components (two passes: centroid, then covariance, for accuracy far from 0)
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Vec3& p : points) c += Eigen::Vector3d(p.x, p.y, p.z);
  c /= double(m);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) {
    Eigen::Vector3d d(p.x - c.x(), p.y - c.y(), p.z - c.z());
    cov.noalias() += d * d.transpose();
  }
  cov /= double(m);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d lambda = eig.eigenvalues(); // ascending
  if (!(lambda(2) > 0)) throw_bad_input(source, "", "all points coincide: no surface to fit");
  if (lambda(1) <= 1e-18 * lambda(2)) // second extent below 1e-9 of the first
    throw_bad_input(source, "", "all points are collinear: no surface to fit");
  Eigen::Vector3d pca_normal = eig.eigenvectors().col(0);
  // Candidate projection directions: the PCA normal, and the coordinate axes within 60 degrees of
  // it. A height field whose relief tilts the PCA plane (Franke's function: 45 degrees) projects
  // along the PCA normal onto a distorted region whose enclosing rectangle has empty corners (poles
  // without data); projected along z it fills the rectangle. The direction whose projection fills
  // its minimum-area rectangle best wins; the PCA normal unless another fills 1% more.
  std::vector<Eigen::Vector3d> directions{pca_normal};
  for (int axis = 0; axis < 3; ++axis)
    if (std::abs(pca_normal(axis)) > std::cos(kPi / 3) && std::abs(pca_normal(axis)) < 1 - 1e-12)
      directions.push_back(Eigen::Vector3d::Unit(axis));
  Rectangle best_rect;
  for (size_t d = 0; d < directions.size(); ++d) {
    Rectangle r = enclosing_rectangle(points, c, directions[d]);
    if (d == 0 || r.fill > best_rect.fill * 1.01) best_rect = r;
  }
  const Eigen::Vector3d n = best_rect.normal, best_u = best_rect.axis_u, best_v = best_rect.axis_v;
  double thickness2 = 0;
  for (const Vec3& p : points) {
    const double h = pca_normal.dot(Eigen::Vector3d(p.x - c.x(), p.y - c.y(), p.z - c.z()));
    thickness2 += h * h;
  }

  PlaneParameters result;
  PointParameters& par = result.parameters;
  par.u.resize(m);
  par.v.resize(m);
  double lo_u = INFINITY, hi_u = -INFINITY, lo_v = INFINITY, hi_v = -INFINITY;
  for (size_t k = 0; k < m; ++k) {
    Eigen::Vector3d d(points[k].x - c.x(), points[k].y - c.y(), points[k].z - c.z());
    par.u[k] = best_u.dot(d);
    par.v[k] = best_v.dot(d);
    lo_u = std::min(lo_u, par.u[k]), hi_u = std::max(hi_u, par.u[k]);
    lo_v = std::min(lo_v, par.v[k]), hi_v = std::max(hi_v, par.v[k]);
  }
  if (!(hi_v - lo_v > 1e-9 * (hi_u - lo_u)))
    throw_bad_input(source, "", "all points are collinear: no surface to fit");
  normalize_to_unit_square(par);
  PlaneFrame& f = result.frame;
  Eigen::Vector3d o = c + lo_u * best_u + lo_v * best_v;
  f.origin = {o.x(), o.y(), o.z()};
  f.axis_u = {best_u.x(), best_u.y(), best_u.z()};
  f.axis_v = {best_v.x(), best_v.y(), best_v.z()};
  f.normal = {n.x(), n.y(), n.z()};
  f.extent_u = hi_u - lo_u;
  f.extent_v = hi_v - lo_v;
  f.thickness = std::sqrt(thickness2 / double(m));
  return result;
}

} // namespace sg::fit
