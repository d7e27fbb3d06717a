#include "surfgrid/nurbs/bspline.h"

#include "surfgrid/core/error.h"
#include "surfgrid/nurbs/basis.h"

#include <algorithm>
#include <cmath>

namespace sg::nurbs {
namespace {

void fail(const std::string& what, const std::string& reason) {
  throw_bad_input("", what, reason);
}

void validate_direction(int degree, int pole_count, const std::vector<double>& knots,
                        const std::string& what, const std::string& dir) {
  if (degree < 1 || degree > kMaxDegree)
    fail(what, "degree" + dir + " " + std::to_string(degree) + " is outside 1.." +
                   std::to_string(kMaxDegree));
  if (pole_count < degree + 1)
    fail(what, std::to_string(pole_count) + " poles" + dir +
                   " is fewer than degree + 1 = " + std::to_string(degree + 1));
  if (int(knots.size()) != pole_count + degree + 1)
    fail(what, std::to_string(knots.size()) + " knots" + dir +
                   ", expected poles + degree + 1 = " + std::to_string(pole_count + degree + 1));
  for (size_t k = 0; k < knots.size(); ++k) {
    if (!std::isfinite(knots[k]))
      fail(what, "knot" + dir + " " + std::to_string(k) + " is not finite");
    if (k > 0 && knots[k] < knots[k - 1])
      fail(what, "knots" + dir + " decrease at index " + std::to_string(k));
  }
  // Multiplicity: interior knots at most degree; the end knots may reach degree + 1 (clamped).
  size_t k = 0;
  while (k < knots.size()) {
    size_t m = 1;
    while (k + m < knots.size() && knots[k + m] == knots[k]) ++m;
    const bool at_end = k == 0 || k + m == knots.size();
    if (int(m) > degree + (at_end ? 1 : 0))
      fail(what, "knot" + dir + " " + std::to_string(knots[k]) + " has multiplicity " +
                     std::to_string(m) + ", above the degree " + std::to_string(degree));
    k += m;
  }
  if (!(knots[pole_count] > knots[degree])) fail(what, "empty parameter domain" + dir);
}

void validate_weights_and_poles(const std::vector<double>& weights, const std::vector<Vec3>& poles,
                                const std::string& what) {
  for (size_t k = 0; k < poles.size(); ++k)
    if (!is_finite(poles[k])) fail(what, "pole " + std::to_string(k) + " is not finite");
  if (weights.empty()) return;
  if (weights.size() != poles.size())
    fail(what, std::to_string(weights.size()) + " weights for " + std::to_string(poles.size()) +
                   " poles");
  for (size_t k = 0; k < weights.size(); ++k)
    if (!std::isfinite(weights[k]) || weights[k] <= 0)
      fail(what, "weight " + std::to_string(k) + " is not finite and positive");
}

} // namespace

void validate(const BSplineCurve& c, const std::string& what) {
  validate_direction(c.degree, c.pole_count(), c.knots, what, "");
  validate_weights_and_poles(c.weights, c.poles, what);
}

void validate(const BSplineSurface& s, const std::string& what) {
  if (s.poles_u < 0 || s.poles_v < 0 || size_t(s.poles_u) * size_t(s.poles_v) != s.poles.size())
    fail(what, std::to_string(s.poles.size()) + " poles, expected poles_u * poles_v = " +
                   std::to_string(size_t(s.poles_u) * size_t(s.poles_v)));
  validate_direction(s.degree_u, s.poles_u, s.knots_u, what, " in u");
  validate_direction(s.degree_v, s.poles_v, s.knots_v, what, " in v");
  validate_weights_and_poles(s.weights, s.poles, what);
}

bool rational_weights_differ(const std::vector<double>& weights) {
  if (weights.empty()) return false;
  const auto [lo, hi] = std::minmax_element(weights.begin(), weights.end());
  return *hi - *lo > 1e-15 * std::abs(*hi);
}

double bounding_box_diagonal(const std::vector<Vec3>& points) {
  if (points.empty()) return 0.0;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  return norm(hi - lo);
}

} // namespace sg::nurbs
