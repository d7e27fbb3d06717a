// B-spline and NURBS curves and surfaces: the plain data types and their validation.
//
// Conventions (Piegl & Tiller, "The NURBS Book", 1997, whose algorithms A2.1-A2.3, A3.6, A4.4 the
// evaluators follow):
// - A curve of degree p with n poles has n + p + 1 knots, non-decreasing. Its parameter domain is
//   [knots[p], knots[n]]. Clamped (end knots of multiplicity p+1), unclamped and periodic curves
//   all use this one representation.
// - Periodic means the curve closes smoothly: the knot vector is the unwrapped periodic one and the
//   last p poles (and weights) repeat the first p. `periodic` tells evaluators to wrap parameters
//   into the domain; it does not change the formula. From a CAD kernel's periodic form (distinct
//   knots k_1..k_m with multiplicities m_1..m_m, m_1 = m_m, period T = k_m - k_1, N poles): take
//   the N flat knots of one period t_0..t_{N-1} (k_1..k_{m-1} repeated), extend t_{i+N} = t_i + T,
//   and set knots[j] = t_{j - p + m_1 - 1} for j = 0..N+2p, poles[i] = kernel pole (i mod N). With
//   this alignment (the last copy of k_1 at index p) no pole shift is needed; tests/nurbs checks it
//   against OpenCASCADE's periodic constructor (occt_convert.h) and its InsertUKnot.
//   Evaluators use t in [first, last] as given (t = last takes the last span, the left-hand
//   limit, as for open shapes) and wrap only outside.
// - weights empty = non-rational; otherwise one weight per pole, all finite and > 0. Do not trust a
//   CAD kernel's "is rational" flag: read the weights (rational_weights_differ()).
// - A surface has poles_u x poles_v poles, u fastest: pole(i,j) = poles[i + poles_u * j].
// - 2D curves (pcurves in a patch's (u,v)) use the same type with z = 0.
#pragma once

#include "surfgrid/core/vec3.h"

#include <string>
#include <vector>

namespace sg::nurbs {

struct BSplineCurve {
  int degree = 0;
  std::vector<double> knots;   // n + degree + 1
  std::vector<Vec3> poles;     // n
  std::vector<double> weights; // empty or n
  bool periodic = false;

  int pole_count() const { return int(poles.size()); }
  bool rational() const { return !weights.empty(); }
  double first_parameter() const { return knots[degree]; }
  double last_parameter() const { return knots[poles.size()]; }
};

struct BSplineSurface {
  int degree_u = 0, degree_v = 0;
  int poles_u = 0, poles_v = 0;
  std::vector<double> knots_u; // poles_u + degree_u + 1
  std::vector<double> knots_v; // poles_v + degree_v + 1
  std::vector<Vec3> poles;     // poles_u * poles_v, u fastest
  std::vector<double> weights; // empty or poles_u * poles_v
  bool periodic_u = false, periodic_v = false;

  bool rational() const { return !weights.empty(); }
  const Vec3& pole(int i, int j) const { return poles[i + poles_u * j]; }
  Vec3& pole(int i, int j) { return poles[i + poles_u * j]; }
  double weight(int i, int j) const { return weights.empty() ? 1.0 : weights[i + poles_u * j]; }
  double u_first() const { return knots_u[degree_u]; }
  double u_last() const { return knots_u[poles_u]; }
  double v_first() const { return knots_v[degree_v]; }
  double v_last() const { return knots_v[poles_v]; }
};

/// Throws sg::Error(BadInput) with `what` as the place and the first problem found as the reason:
/// degree < 1, knot count != poles + degree + 1, knots not non-decreasing or not finite, an
/// interior knot multiplicity above the degree (end knots may reach degree + 1), an empty domain,
/// weights of the wrong count, not finite or <= 0, poles not finite.
void validate(const BSplineCurve& curve, const std::string& what = "curve");
void validate(const BSplineSurface& surface, const std::string& what = "surface");

/// True when the weights are present and not all equal (a rational shape that a polynomial cannot
/// reproduce). All-equal weights give the same shape as no weights.
bool rational_weights_differ(const std::vector<double>& weights);

/// The diagonal of the poles' bounding box: the "size of the surface" that tolerances scale with.
double bounding_box_diagonal(const std::vector<Vec3>& points);

} // namespace sg::nurbs
