#include "smooth_test_support.h"

#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/project.h"
#include "surfgrid/sample/construct.h"

#include <algorithm>
#include <cmath>

namespace sg::smooth::test {

namespace {
const double kPi = 3.14159265358979323846;

std::vector<double> clamped_uniform_knots(int poles, int degree) {
  std::vector<double> k;
  const int spans = poles - degree;
  for (int i = 0; i <= degree; ++i) k.push_back(0.0);
  for (int i = 1; i < spans; ++i) k.push_back(double(i) / spans);
  for (int i = 0; i <= degree; ++i) k.push_back(1.0);
  return k;
}

double greville(const std::vector<double>& knots, int i, int degree) {
  double s = 0;
  for (int k = 1; k <= degree; ++k) s += knots[i + k];
  return s / degree;
}

// Mobius reparametrization of a single-segment rational quadratic: w_k *= c^k keeps the curve.
void reweight(nurbs::BSplineCurve& c, double factor) {
  if (c.weights.empty()) c.weights.assign(c.poles.size(), 1.0);
  double f = 1.0;
  for (size_t k = 0; k < c.weights.size(); ++k, f *= factor) c.weights[k] *= f;
}
} // namespace

io::Patch make_patch(const nurbs::BSplineSurface& surface) {
  io::Patch p;
  p.id = 1;
  p.name = "test";
  p.surface = surface;
  p.u_min = surface.u_first(), p.u_max = surface.u_last();
  p.v_min = surface.v_first(), p.v_max = surface.v_last();
  return p;
}

nurbs::BSplineSurface distorted_plane() {
  nurbs::BSplineSurface s;
  const int n = 9, p = 3;
  s.degree_u = s.degree_v = p;
  s.poles_u = s.poles_v = n;
  s.knots_u = s.knots_v = clamped_uniform_knots(n, p);
  s.poles.resize(n * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double a = greville(s.knots_u, i, p), b = greville(s.knots_v, j, p);
      // Clustered towards a = 0 (speed 0.4 .. 1.6) and b = 1 (1.3 .. 0.7), sheared both ways, not
      // separable; the speeds stay above ~0.2 (a corner where they approach 0 would need far
      // finer grids before the second order shows).
      const double x = a * (0.4 + 0.6 * a) + 0.06 * std::sin(kPi * a) * (2 * b - 1) * (1 + a * b);
      const double y = b * (1.3 - 0.3 * b) + 0.06 * std::sin(kPi * b) * (2 * a - 1) * (1 + 0.5 * a);
      s.pole(i, j) = {x, y, 0.0};
    }
  return s;
}

nurbs::BSplineSurface distorted_cylinder(double height, double c) {
  nurbs::BSplineCurve arc =
      sample::circular_arc({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1.0, 0.0, kPi / 2);
  reweight(arc, c);
  nurbs::BSplineSurface s;
  s.degree_u = arc.degree, s.degree_v = 1;
  s.poles_u = arc.pole_count(), s.poles_v = 2;
  s.knots_u = arc.knots, s.knots_v = {0, 0, 1, 1};
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < s.poles_u; ++i) {
      s.poles.push_back(arc.poles[i] + Vec3{0, 0, j * height});
      s.weights.push_back(arc.weights[i]);
    }
  return s;
}

nurbs::BSplineSurface full_cylinder(double height) {
  const nurbs::BSplineCurve arc =
      sample::circular_arc({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1.0, 0.0, 2 * kPi);
  nurbs::BSplineSurface s;
  s.degree_u = arc.degree, s.degree_v = 1;
  s.poles_u = arc.pole_count(), s.poles_v = 2;
  s.knots_u = arc.knots, s.knots_v = {0, 0, 1, 1};
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < s.poles_u; ++i) {
      s.poles.push_back(arc.poles[i] + Vec3{0, 0, j * height});
      s.weights.push_back(arc.weights.empty() ? 1.0 : arc.weights[i]);
    }
  return s;
}

nurbs::BSplineSurface closed_cylinder(double height) {
  const int m = 12, p = 3;
  nurbs::BSplineSurface s;
  s.degree_u = p, s.degree_v = 1;
  s.poles_u = m + p, s.poles_v = 2;
  for (int k = 0; k < m + 2 * p + 1; ++k) s.knots_u.push_back(double(k - p) / m);
  s.knots_v = {0, 0, 1, 1};
  s.periodic_u = true;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < m + p; ++i) {
      const int k = i % m;
      const double a = 2 * kPi * (double(k) / m + 0.06 * std::sin(2 * kPi * k / m));
      s.poles.push_back({std::cos(a), std::sin(a), j * height});
    }
  return s;
}

double closed_cylinder_u_at(const nurbs::BSplineSurface& s, double fraction) {
  static std::vector<double> table; // cumulative arc length at u = k / steps
  const int steps = 20000;
  if (table.empty()) {
    auto speed = [&](double u) { return norm(nurbs::evaluate_surface(s, u, 0.0).s_u); };
    table.assign(steps + 1, 0.0);
    for (int k = 0; k < steps; ++k) {
      const double a = double(k) / steps, b = double(k + 1) / steps;
      table[k + 1] = table[k] + (b - a) / 6 * (speed(a) + 4 * speed(0.5 * (a + b)) + speed(b));
    }
  }
  const double target = fraction * table[steps];
  const int k = int(std::upper_bound(table.begin(), table.end(), target) - table.begin()) - 1;
  if (k >= steps) return 1.0;
  // Newton inside the step from the table's linear guess.
  double u = (k + (target - table[k]) / (table[k + 1] - table[k])) / steps;
  for (int it = 0; it < 4; ++it) {
    const double a = double(k) / steps;
    auto speed = [&](double x) { return norm(nurbs::evaluate_surface(s, x, 0.0).s_u); };
    const double len = table[k] + (u - a) / 6 * (speed(a) + 4 * speed(0.5 * (a + u)) + speed(u));
    u -= (len - target) / speed(u);
  }
  return u;
}

nurbs::BSplineSurface sphere_zone(double lat0, double lat1, double lon, double c) {
  // The meridian in the xz plane: angle a from the x axis towards z.
  nurbs::BSplineCurve meridian =
      sample::circular_arc({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, 1.0, lat0, lat1);
  if (meridian.pole_count() == 3) reweight(meridian, c);
  return sample::revolve(meridian, lon);
}

nurbs::BSplineSurface cone(double lon) {
  return sample::revolve(sample::line_curve({0, 0, 1}, {1, 0, 0}), lon);
}

void evaluate_points(const io::Patch& patch, io::Grid& g) {
  for (size_t k = 0; k < g.node_count(); ++k) {
    const Vec3 p = nurbs::surface_point(patch.surface, g.u[k], g.v[k]);
    g.x[k] = p.x, g.y[k] = p.y, g.z[k] = p.z;
  }
}

io::Grid grid_from_uv(const io::Patch& patch, int ni, int nj,
                      const std::function<UV(int, int)>& f) {
  io::Grid g;
  g.ni = ni, g.nj = nj;
  const size_t n = size_t(ni) * nj;
  g.u.resize(n), g.v.resize(n), g.x.resize(n), g.y.resize(n), g.z.resize(n);
  g.patch_id = patch.id;
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const UV uv = f(i, j);
      g.u[g.index(i, j)] = uv.u, g.v[g.index(i, j)] = uv.v;
    }
  evaluate_points(patch, g);
  return g;
}

void tfi_interior(const io::Patch& patch, io::Grid& g) {
  const int ni = g.ni, nj = g.nj;
  auto at = [&](std::vector<double>& a, int i, int j) -> double& { return a[g.index(i, j)]; };
  for (std::vector<double>* f : {&g.u, &g.v}) {
    std::vector<double>& a = *f;
    const std::vector<double> b = a;
    auto B = [&](int i, int j) { return b[g.index(i, j)]; };
    for (int j = 1; j < nj - 1; ++j)
      for (int i = g.periodic_i ? 0 : 1; i < (g.periodic_i ? ni : ni - 1); ++i) {
        const double s = double(i) / (ni - 1), t = double(j) / (nj - 1);
        double value = (1 - t) * B(i, 0) + t * B(i, nj - 1);
        if (!g.periodic_i)
          value += (1 - s) * B(0, j) + s * B(ni - 1, j) -
                   ((1 - s) * (1 - t) * B(0, 0) + s * (1 - t) * B(ni - 1, 0) +
                    (1 - s) * t * B(0, nj - 1) + s * t * B(ni - 1, nj - 1));
        at(a, i, j) = value;
      }
  }
  evaluate_points(patch, g);
}

UV invert(const nurbs::BSplineSurface& surface, Vec3 p, UV hint) {
  nurbs::ProjectOptions o;
  const nurbs::SurfaceProjection r = nurbs::project_point(surface, p, hint.u, hint.v, o);
  return {r.u, r.v};
}

double max_error(const io::Grid& g, const std::function<Vec3(int, int)>& exact) {
  double e = 0;
  for (int j = 0; j < g.nj; ++j)
    for (int i = 0; i < g.ni; ++i) e = std::max(e, distance(g.point(i, j), exact(i, j)));
  return e;
}

io::Patch zone_patch() {
  return make_patch(sphere_zone(kZoneLat0, kZoneLat1, kZoneLon, 2.0));
}

io::Patch cap_patch() {
  return make_patch(sphere_zone(kCapLat, 0.5 * kPi, kCapLon, 2.0));
}

double mercator(double lat) {
  return std::log(std::tan(0.25 * kPi + 0.5 * lat));
}

io::Grid zone_start(const io::Patch& zone, int n, bool mercator_sides) {
  auto side_point = [n, mercator_sides](int i, int j) {
    const double lon = kZoneLon * i / (n - 1);
    const double y =
        mercator(kZoneLat0) + (mercator(kZoneLat1) - mercator(kZoneLat0)) * j / (n - 1);
    const double lat = mercator_sides ? 2.0 * std::atan(std::exp(y)) - 0.5 * kPi
                                      : kZoneLat0 + (kZoneLat1 - kZoneLat0) * j / (n - 1);
    return Vec3{std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
  };
  io::Grid g = grid_from_uv(zone, n, n, [&](int i, int j) {
    const double s = double(i) / (n - 1), t = double(j) / (n - 1);
    const bool side = i == 0 || j == 0 || i == n - 1 || j == n - 1;
    if (!side) return UV{s, t};
    return invert(zone.surface, side_point(i, j), {s, t});
  });
  tfi_interior(zone, g);
  return g;
}

io::Grid cap_start(const io::Patch& cap, int n) {
  io::Grid g = grid_from_uv(cap, n, n, [&](int i, int j) {
    const double s = double(i) / (n - 1), t = double(j) / (n - 1);
    const double v = cap.v_min + (cap.v_max - cap.v_min) * t;
    if (j != 0) return UV{cap.u_min + (cap.u_max - cap.u_min) * s, v};
    const double a = kCapLon * s;
    const Vec3 p{std::cos(kCapLat) * std::cos(a), std::cos(kCapLat) * std::sin(a),
                 std::sin(kCapLat)};
    return invert(cap.surface, p, {s, v});
  });
  tfi_interior(cap, g);
  return g;
}

} // namespace sg::smooth::test
