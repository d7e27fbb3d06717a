#include "surfgrid/quality/verdict_quad.h"

#include "surfgrid/core/numbers.h"
#include "surfgrid/io/grid_folds.h"

#include <algorithm>
#include <cmath>

namespace sg::quality {

namespace {

// Verdict keeps every value inside [-1e30, 1e30].
double clamp_huge(double value) {
  return value > 0 ? std::min(value, kVerdictHuge) : std::max(value, -kVerdictHuge);
}

// Verdict's normalize(): divide by the length unless it is zero; return the length.
double normalize(Vec3& a) {
  const double length = norm(a);
  if (length != 0) a = a / length;
  return length;
}

std::array<Vec3, 4> edges(const QuadCorners& p) {
  return {p[1] - p[0], p[2] - p[1], p[3] - p[2], p[0] - p[3]};
}

// A quad whose last two corners coincide exactly is treated as the triangle p0 p1 p2.
bool is_collapsed(const QuadCorners& p) {
  return p[3].x == p[2].x && p[3].y == p[2].y && p[3].z == p[2].z;
}

double triangle_area(const QuadCorners& p) {
  return 0.5 * norm(cross(p[1] - p[0], p[2] - p[0]));
}

// Twice the area over the largest product of two edge lengths, scaled to 1 for an equilateral
// triangle (2/sqrt(3)).
double triangle_scaled_jacobian(const QuadCorners& p) {
  const Vec3 e0 = p[1] - p[0], e1 = p[2] - p[0], e2 = p[2] - p[1];
  const double l0 = norm(e0), l1 = norm(e1), l2 = norm(e2);
  const double largest = std::max({l0 * l1, l1 * l2, l0 * l2});
  if (largest < kVerdictTiny) return 0.0;
  return clamp_huge(norm(cross(e0, e1)) * (2.0 / std::sqrt(3.0)) / largest);
}

double triangle_condition(const QuadCorners& p) {
  const Vec3 v1 = p[1] - p[0], v2 = p[2] - p[0];
  const double twice_area = norm(cross(v1, v2));
  if (twice_area == 0.0) return kVerdictHuge;
  return clamp_huge((dot(v1, v1) + dot(v2, v2) - dot(v1, v2)) / (twice_area * std::sqrt(3.0)));
}

} // namespace

std::array<double, 4> quad_signed_corner_areas(const QuadCorners& p) noexcept {
  return io::quad_corner_areas(p);
}

double quad_jacobian(const QuadCorners& p) noexcept {
  if (is_collapsed(p)) return clamp_huge(2.0 * triangle_area(p));
  const auto a = quad_signed_corner_areas(p);
  return clamp_huge(std::min({a[0], a[1], a[2], a[3]}));
}

double quad_scaled_jacobian(const QuadCorners& p) noexcept {
  if (is_collapsed(p)) return triangle_scaled_jacobian(p);
  const auto a = quad_signed_corner_areas(p);
  const auto L = edges(p);
  const double l[4] = {norm(L[0]), norm(L[1]), norm(L[2]), norm(L[3])};
  if (std::min({l[0], l[1], l[2], l[3]}) < kVerdictTiny) return 0.0;
  double smallest = kVerdictHuge;
  for (int k = 0; k < 4; ++k) smallest = std::min(smallest, a[k] / (l[k] * l[(k + 3) % 4]));
  return clamp_huge(smallest);
}

double quad_skew(const QuadCorners& p) noexcept {
  Vec3 x1 = (p[1] + p[2]) - (p[3] + p[0]);
  Vec3 x2 = (p[2] + p[3]) - (p[0] + p[1]);
  if (normalize(x1) < kVerdictTiny || normalize(x2) < kVerdictTiny) return 0.0;
  return std::min(std::fabs(dot(x1, x2)), kVerdictHuge);
}

double quad_aspect_ratio(const QuadCorners& p) noexcept {
  const auto L = edges(p);
  const double a = norm(L[0]), b = norm(L[1]), c = norm(L[2]), d = norm(L[3]);
  const double longest = std::max({a, b, c, d});
  const double denominator = norm(cross(L[0], L[1])) + norm(cross(L[2], L[3]));
  if (denominator < kVerdictTiny) return kVerdictHuge;
  return clamp_huge(0.5 * longest * (a + b + c + d) / denominator);
}

double quad_taper(const QuadCorners& p) noexcept {
  const Vec3 x1 = (p[1] + p[2]) - (p[3] + p[0]);
  const Vec3 x2 = (p[2] + p[3]) - (p[0] + p[1]);
  const Vec3 x12 = (p[0] + p[2]) - (p[1] + p[3]);
  const double shortest = std::min(norm(x1), norm(x2));
  if (shortest < kVerdictTiny) return kVerdictHuge;
  return std::min(norm(x12) / shortest, kVerdictHuge);
}

double quad_warpage(const QuadCorners& p) noexcept {
  const auto L = edges(p);
  Vec3 m[4] = {cross(L[3], L[0]), cross(L[0], L[1]), cross(L[1], L[2]), cross(L[2], L[3])};
  for (auto& normal : m)
    if (normalize(normal) < kVerdictTiny) return kVerdictTiny;
  return clamp_huge(std::pow(std::min(dot(m[0], m[2]), dot(m[1], m[3])), 3));
}

double quad_stretch(const QuadCorners& p) noexcept {
  const auto L = edges(p);
  const double shortest2 =
      std::min({dot(L[0], L[0]), dot(L[1], L[1]), dot(L[2], L[2]), dot(L[3], L[3])});
  const Vec3 d02 = p[2] - p[0], d13 = p[3] - p[1];
  const double longest_diagonal2 = std::max(dot(d02, d02), dot(d13, d13));
  if (longest_diagonal2 < kVerdictTiny) return kVerdictHuge;
  return std::min(std::sqrt(2.0) * std::sqrt(shortest2 / longest_diagonal2), kVerdictHuge);
}

double quad_condition(const QuadCorners& p) noexcept {
  if (is_collapsed(p)) return triangle_condition(p);
  const auto a = quad_signed_corner_areas(p);
  double largest = 0.0;
  for (int k = 0; k < 4; ++k) {
    const Vec3 along = p[k] - p[(k + 1) % 4], back = p[k] - p[(k + 3) % 4];
    const double condition =
        a[k] < kVerdictTiny ? kVerdictHuge : (dot(along, along) + dot(back, back)) / a[k];
    largest = std::max(largest, condition);
  }
  // VTK 9.1 halves the "infinite" value too: a cell with a non-positive corner gives 5e29.
  return largest / 2.0;
}

double quad_area(const QuadCorners& p) noexcept {
  const auto a = quad_signed_corner_areas(p);
  return clamp_huge(0.25 * (a[0] + a[1] + a[2] + a[3]));
}

std::pair<double, double> quad_min_max_angle(const QuadCorners& p) noexcept {
  const auto L = edges(p);
  const double l[4] = {norm(L[0]), norm(L[1]), norm(L[2]), norm(L[3])};
  if (std::min({l[0], l[1], l[2], l[3]}) <= kVerdictTiny) return {360.0, 0.0};
  double smallest = 2 * kPi, largest = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double c = -dot(L[k], L[(k + 1) % 4]) / (l[k] * l[(k + 1) % 4]);
    const double angle = std::acos(std::clamp(c, -1.0, 1.0));
    smallest = std::min(smallest, angle);
    largest = std::max(largest, angle);
  }
  smallest *= 180.0 / kPi;
  largest *= 180.0 / kPi;
  const auto a = quad_signed_corner_areas(p);
  if (a[0] < 0 || a[1] < 0 || a[2] < 0 || a[3] < 0) largest = 360.0 - largest;
  return {smallest, largest};
}

double quad_equiangle_skew(const QuadCorners& p) noexcept {
  const auto [smallest, largest] = quad_min_max_angle(p);
  if (smallest > largest) return 1.0; // a zero-length edge: no angles, the worst value
  return std::max((largest - 90.0) / 90.0, (90.0 - smallest) / 90.0);
}

} // namespace sg::quality
