// Test shapes for the nurbs tests: random B-spline surfaces and curves (clamped, unclamped,
// periodic, rational or not), and their conversion to OpenCASCADE for cross-checks.
// Poles sit on a gently perturbed grid so the shapes are smooth and non-folded (projection tests
// need a unique nearest point close to the surface).
#pragma once

#include "surfgrid/nurbs/bspline.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace sg::test {

enum class KnotKind { Clamped, Unclamped, Periodic };

/// A knot vector of degree p for n poles on [0, length] (the domain for clamped/periodic;
/// unclamped knots run outside it). Periodic: uniform-ish spacing repeated by the period, n
/// includes the p repeated poles. Interior knots may get multiplicity up to `max_mult`.
inline std::vector<double> random_knots(std::mt19937& rng, int p, int n, KnotKind kind,
                                        double length = 1.0, int max_mult = 1) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> k;
  if (kind == KnotKind::Periodic) {
    // n - p distinct spans in the period; knots outside repeat the spacing periodically.
    const int spans = n - p;
    std::vector<double> inner(spans + 1);
    inner[0] = 0;
    for (int i = 1; i <= spans; ++i) inner[i] = inner[i - 1] + 0.5 + unit(rng);
    for (double& t : inner) t *= length / inner[spans];
    const double period = length;
    for (int i = -p; i <= spans + p; ++i) {
      const int m = ((i % spans) + spans) % spans;
      const int wraps = (i - m) / spans;
      k.push_back(inner[m] + wraps * period);
    }
    return k; // size spans + 2p + 1 = n + p + 1
  }
  const int total = n + p + 1;
  if (kind == KnotKind::Clamped) {
    const int interior = n - p - 1;
    std::vector<double> in;
    while (int(in.size()) < interior) {
      const double t = 0.05 + 0.9 * unit(rng);
      const int m = std::min<int>(1 + int(unit(rng) * max_mult), interior - int(in.size()));
      for (int r = 0; r < m; ++r) in.push_back(t);
    }
    std::sort(in.begin(), in.end());
    for (int i = 0; i <= p; ++i) k.push_back(0);
    for (double t : in) k.push_back(t * length);
    for (int i = 0; i <= p; ++i) k.push_back(length);
    return k;
  }
  // Unclamped: all knots distinct, the domain [k[p], k[n]] rescaled to [0, length].
  std::vector<double> raw(total);
  raw[0] = 0;
  for (int i = 1; i < total; ++i) raw[i] = raw[i - 1] + 0.5 + unit(rng);
  const double a = raw[p], b = raw[n];
  for (double t : raw) k.push_back((t - a) / (b - a) * length);
  return k;
}

struct ShapeSpec {
  int degree_u = 3, degree_v = 3, poles_u = 8, poles_v = 8;
  KnotKind kind_u = KnotKind::Clamped, kind_v = KnotKind::Clamped;
  bool rational = false;
  int max_mult = 1;    // interior knot multiplicity up to this (clamped only)
  double size = 1.0;   // pole grid extent, model units
  double length = 1.0; // parameter domain width
  double bump = 0.15;  // random normal displacement, fraction of size
};

inline nurbs::BSplineSurface random_surface(std::mt19937& rng, const ShapeSpec& spec) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  nurbs::BSplineSurface s;
  s.degree_u = spec.degree_u, s.degree_v = spec.degree_v;
  s.poles_u = spec.poles_u, s.poles_v = spec.poles_v;
  s.knots_u = random_knots(rng, s.degree_u, s.poles_u, spec.kind_u, spec.length, spec.max_mult);
  s.knots_v = random_knots(rng, s.degree_v, s.poles_v, spec.kind_v, spec.length, spec.max_mult);
  s.periodic_u = spec.kind_u == KnotKind::Periodic;
  s.periodic_v = spec.kind_v == KnotKind::Periodic;
  // Distinct poles in a period (the rest repeat them).
  const int du = s.periodic_u ? s.poles_u - s.degree_u : s.poles_u;
  const int dv = s.periodic_v ? s.poles_v - s.degree_v : s.poles_v;
  s.poles.resize(size_t(s.poles_u) * s.poles_v);
  if (spec.rational) s.weights.resize(s.poles.size());
  const double pi = 3.14159265358979323846;
  std::vector<Vec3> base(size_t(du) * dv);
  std::vector<double> w(size_t(du) * dv);
  for (int j = 0; j < dv; ++j)
    for (int i = 0; i < du; ++i) {
      const double a = double(i) / (s.periodic_u ? du : du - 1);
      const double b = double(j) / (s.periodic_v ? dv : dv - 1);
      Vec3 p;
      const double h = spec.bump * spec.size * (2 * unit(rng) - 1);
      if (s.periodic_u && s.periodic_v) { // torus
        const double R = 0.5 * spec.size, r = 0.2 * spec.size + 0.3 * h;
        p = {(R + r * std::cos(2 * pi * b)) * std::cos(2 * pi * a),
             (R + r * std::cos(2 * pi * b)) * std::sin(2 * pi * a), r * std::sin(2 * pi * b)};
      } else if (s.periodic_u) { // cylinder-like
        const double r = 0.4 * spec.size + h;
        p = {r * std::cos(2 * pi * a), r * std::sin(2 * pi * a), spec.size * b};
      } else if (s.periodic_v) {
        const double r = 0.4 * spec.size + h;
        p = {spec.size * a, r * std::cos(2 * pi * b), r * std::sin(2 * pi * b)};
      } else {
        p = {spec.size * a, spec.size * b, h};
      }
      base[i + du * j] = p;
      w[i + du * j] = 0.5 + 1.5 * unit(rng);
    }
  for (int j = 0; j < s.poles_v; ++j)
    for (int i = 0; i < s.poles_u; ++i) {
      const size_t src = size_t(i % du) + size_t(du) * (j % dv);
      s.pole(i, j) = base[src];
      if (spec.rational) s.weights[i + size_t(s.poles_u) * j] = w[src];
    }
  return s;
}

struct CurveSpec {
  int degree = 3, poles = 8;
  KnotKind kind = KnotKind::Clamped;
  bool rational = false;
  int max_mult = 1;
  double size = 1.0, length = 1.0;
};

inline nurbs::BSplineCurve random_curve(std::mt19937& rng, const CurveSpec& spec) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  nurbs::BSplineCurve c;
  c.degree = spec.degree;
  c.knots = random_knots(rng, c.degree, spec.poles, spec.kind, spec.length, spec.max_mult);
  c.periodic = spec.kind == KnotKind::Periodic;
  const int distinct = c.periodic ? spec.poles - c.degree : spec.poles;
  const double pi = 3.14159265358979323846;
  std::vector<Vec3> base(distinct);
  std::vector<double> w(distinct);
  for (int i = 0; i < distinct; ++i) {
    const double a = double(i) / (c.periodic ? distinct : distinct - 1);
    const double r = spec.size * (0.4 + 0.1 * unit(rng));
    base[i] = c.periodic ? Vec3{r * std::cos(2 * pi * a), r * std::sin(2 * pi * a),
                                0.1 * spec.size * unit(rng)}
                         : Vec3{spec.size * a, spec.size * 0.3 * (2 * unit(rng) - 1),
                                spec.size * 0.3 * (2 * unit(rng) - 1)};
    w[i] = 0.5 + 1.5 * unit(rng);
  }
  for (int i = 0; i < spec.poles; ++i) {
    c.poles.push_back(base[i % distinct]);
    if (spec.rational) c.weights.push_back(w[i % distinct]);
  }
  return c;
}

} // namespace sg::test
