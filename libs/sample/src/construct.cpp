#include "surfgrid/sample/construct.h"
#include "surfgrid/core/numbers.h"

#include "surfgrid/core/error.h"

#include <cmath>

namespace sg::sample {

nurbs::BSplineCurve circular_arc(Vec3 center, Vec3 x_axis, Vec3 y_axis, double radius, double a0,
                                 double a1) {
  const double sweep = a1 - a0;
  if (!(radius > 0)) throw_usage("circular_arc: radius must be positive");
  if (!(sweep > 0) || sweep > 2 * kPi + 1e-12) throw_usage("circular_arc: sweep outside (0, 2 pi]");
  // Piegl & Tiller A7.1: one rational quadratic segment per quarter turn or less.
  const int segments = int(std::ceil(sweep / (kPi / 2) - 1e-12));
  const double step = sweep / segments;
  const double middle_weight = std::cos(step / 2);
  auto on_circle = [&](double a, double r) {
    return center + r * std::cos(a) * x_axis + r * std::sin(a) * y_axis;
  };
  nurbs::BSplineCurve arc;
  arc.degree = 2;
  arc.knots = {0, 0, 0};
  for (int k = 0; k < segments; ++k) {
    const double start = a0 + k * step;
    if (k == 0) {
      arc.poles.push_back(on_circle(start, radius));
      arc.weights.push_back(1.0);
    }
    // The middle pole is where the end tangents meet: at radius r / cos(step/2).
    arc.poles.push_back(on_circle(start + step / 2, radius / middle_weight));
    arc.weights.push_back(middle_weight);
    arc.poles.push_back(on_circle(start + step, radius));
    arc.weights.push_back(1.0);
    const double knot = double(k + 1) / segments;
    if (k + 1 < segments) arc.knots.insert(arc.knots.end(), {knot, knot});
  }
  arc.knots.insert(arc.knots.end(), {1, 1, 1});
  return arc;
}

nurbs::BSplineCurve line_curve(Vec3 a, Vec3 b) {
  nurbs::BSplineCurve line;
  line.degree = 1;
  line.knots = {0, 0, 1, 1};
  line.poles = {a, b};
  return line;
}

nurbs::BSplineSurface revolve(const nurbs::BSplineCurve& profile, double angle) {
  if (!(angle > 0) || angle > 2 * kPi + 1e-12) throw_usage("revolve: angle outside (0, 2 pi]");
  // The arc every profile pole sweeps: same knots and weights for all, so take them from a unit
  // arc.
  const nurbs::BSplineCurve unit = circular_arc({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1.0, 0.0, angle);
  nurbs::BSplineSurface s;
  s.degree_u = unit.degree;
  s.degree_v = profile.degree;
  s.knots_u = unit.knots;
  s.knots_v = profile.knots;
  s.poles_u = unit.pole_count();
  s.poles_v = profile.pole_count();
  s.poles.resize(size_t(s.poles_u) * s.poles_v);
  s.weights.resize(s.poles.size());
  for (int j = 0; j < s.poles_v; ++j) {
    const Vec3 p = profile.poles[j];
    const double r = std::hypot(p.x, p.y);
    const double phi = r > 0 ? std::atan2(p.y, p.x) : 0.0;
    const double wj = profile.rational() ? profile.weights[j] : 1.0;
    for (int i = 0; i < s.poles_u; ++i) {
      // Unit arc pole i rotated by phi and scaled by r, lifted to the pole's height.
      const Vec3 q = unit.poles[i];
      const double c = std::cos(phi), sn = std::sin(phi);
      s.pole(i, j) = {r * (c * q.x - sn * q.y), r * (sn * q.x + c * q.y), p.z};
      s.weights[i + s.poles_u * j] = unit.weights[i] * wj;
    }
  }
  return s;
}

} // namespace sg::sample
