// Accuracy across C1 knot lines: a torus section built as an exact rational NURBS (sample::revolve
// of a sample::circular_arc: rational quadratics with double knots, C1, every quarter turn) whose
// exact harmonic grid is known in closed form. The surface's second derivatives, hence the
// Beltramians (3.14)-(3.15), jump across the knot lines; the grid must still converge at second
// order, and the pointwise (old) treatment of the Beltramians must not (it is first order there).
#include "smooth_test_support.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/sample/construct.h"
#include "surfgrid/smooth/elliptic_smooth.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace sg;
using namespace sg::smooth;

namespace {
const double kPi = 3.14159265358979323846;
const double kBend = 3.0, kTube = 1.0; // R, r

// The torus x = (R + r cos phi)(cos theta, sin theta), z = r sin phi has ds^2 = (R + r cos phi)^2
// (dtheta^2 + dpsi^2) with psi(phi) = int r dphi / (R + r cos phi): (theta, psi) are conformal
// coordinates, so any linear function of them is harmonic on the surface (the Laplace-Beltrami
// operator is conformally invariant in 2D). With Dirichlet nodes uniform in theta on the parallels
// and uniform in psi on the meridians, the harmonic grid is therefore uniform in theta and psi:
// meridians and parallels, orthogonal, with the spacing of the 1D harmonic solution across the
// tube.
double psi_of(double phi) {
  const double c = std::sqrt(kBend * kBend - kTube * kTube);
  return 2 * kTube / c *
         std::atan(std::sqrt((kBend - kTube) / (kBend + kTube)) * std::tan(phi / 2));
}
double phi_of(double psi) {
  const double c = std::sqrt(kBend * kBend - kTube * kTube);
  return 2 *
         std::atan(std::tan(psi * c / (2 * kTube)) / std::sqrt((kBend - kTube) / (kBend + kTube)));
}

struct TorusCase {
  io::Patch patch;
  double theta0 = 0, theta1 = 0, phi0 = 0, phi1 = 0;
};

// Toroidal angle 0..pi (2 rational segments, a C1 knot line at theta = pi/2), tube angle
// -0.4 pi .. 0.6 pi (2 segments, a C1 knot line at phi = 0.1 pi). The patch domain is cut inside
// the surface's so that no knot line falls on a grid line of the exact grid.
TorusCase torus_case() {
  TorusCase c;
  const nurbs::BSplineCurve tube =
      sample::circular_arc({kBend, 0, 0}, {1, 0, 0}, {0, 0, 1}, kTube, -0.4 * kPi, 0.6 * kPi);
  c.patch = smooth::test::make_patch(sample::revolve(tube, kPi));
  c.patch.u_min = 0.07, c.patch.u_max = 0.91;
  c.patch.v_min = 0.04, c.patch.v_max = 0.97;
  auto angles = [&](double u, double v) {
    const Vec3 p = nurbs::surface_point(c.patch.surface, u, v);
    const double rho = std::hypot(p.x, p.y);
    return std::pair<double, double>(std::atan2(p.y, p.x), std::atan2(p.z, rho - kBend));
  };
  c.theta0 = angles(c.patch.u_min, 0.5).first, c.theta1 = angles(c.patch.u_max, 0.5).first;
  c.phi0 = angles(0.5, c.patch.v_min).second, c.phi1 = angles(0.5, c.patch.v_max).second;
  return c;
}

Vec3 exact_point(const TorusCase& c, int i, int j, int ni, int nj) {
  const double theta = c.theta0 + (c.theta1 - c.theta0) * i / (ni - 1);
  const double psi = psi_of(c.phi0) + (psi_of(c.phi1) - psi_of(c.phi0)) * j / (nj - 1);
  const double phi = phi_of(psi), rho = kBend + kTube * std::cos(phi);
  return {rho * std::cos(theta), rho * std::sin(theta), kTube * std::sin(phi)};
}

double torus_error(int n, bool knot_cells, EllipticResult* out = nullptr) {
  const TorusCase c = torus_case();
  auto exact = [&](int i, int j) { return exact_point(c, i, j, n, n); };
  io::Grid g = smooth::test::grid_from_uv(c.patch, n, n, [&](int i, int j) {
    const double s = double(i) / (n - 1), t = double(j) / (n - 1);
    const smooth::test::UV guess{c.patch.u_min + s * (c.patch.u_max - c.patch.u_min),
                                 c.patch.v_min + t * (c.patch.v_max - c.patch.v_min)};
    const bool side = i == 0 || j == 0 || i == n - 1 || j == n - 1;
    return side ? smooth::test::invert(c.patch.surface, exact(i, j), guess) : guess;
  });
  smooth::test::tfi_interior(c.patch, g);
  EllipticOptions o;
  o.control = ControlMode::none; // the exact harmonic grid
  o.threads = 1;
  o.knot_cells = knot_cells;
  EllipticResult r = elliptic_smooth(c.patch, g, o);
  const double e = smooth::test::max_error(r.grid, exact);
  if (std::getenv("SG_ACCURACY_VERBOSE")) {
    int wi = 0, wj = 0;
    double w = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double d = distance(r.grid.point(i, j), exact(i, j));
        if (d > w) w = d, wi = i, wj = j;
      }
    WARN(sg::test::formatted(
        "  n=%d knot_cells=%d stop=%s iterations=%d sor=%d rel.res=%.2e worst node (%d,%d)", n,
        int(knot_cells), stop_reason_name(r.stop), r.iterations, int(r.sor_fallback),
        r.relative_residual, wi, wj));
  }
  if (out) *out = std::move(r);
  return e;
}
} // namespace

TEST_CASE("accuracy: torus section across C1 knot lines -> conformal grid at second order",
          "[smooth][accuracy]") {
  const std::vector<int> sizes = {17, 33, 65, 129};
  std::vector<double> errors, old_errors;
  for (int n : sizes) {
    EllipticResult r;
    errors.push_back(torus_error(n, true, &r));
    CHECK(r.ok());
    CHECK(r.stop == StopReason::converged);
    old_errors.push_back(torus_error(n, false));
  }
  for (size_t k = 0; k < sizes.size(); ++k) {
    std::string line =
        sg::test::formatted("torus n=%3d  knot cells: max error %.3e", sizes[k], errors[k]);
    if (k > 0) line += sg::test::formatted(" order %.2f", std::log2(errors[k - 1] / errors[k]));
    line += sg::test::formatted("   pointwise: %.3e", old_errors[k]);
    if (k > 0)
      line += sg::test::formatted(" order %.2f", std::log2(old_errors[k - 1] / old_errors[k]));
    WARN(line);
  }
  // The error constant depends on where the knot lines fall between the nodes, which changes
  // with n, so single steps scatter (1.8 .. 3.4 measured): the order over the 3 refinements must
  // be ~2, every step clearly above first order.
  const double order = std::log2(errors.front() / errors.back()) / (sizes.size() - 1);
  const double old_order = std::log2(old_errors.front() / old_errors.back()) / (sizes.size() - 1);
  WARN(sg::test::formatted("torus: order over 3 refinements %.2f (pointwise %.2f)", order,
                           old_order));
  CHECK(order > 1.8);
  for (size_t k = 1; k < sizes.size(); ++k) {
    INFO("sizes " << sizes[k - 1] << " -> " << sizes[k] << ": " << errors[k - 1] << " -> "
                  << errors[k] << " (pointwise " << old_errors[k - 1] << " -> " << old_errors[k]
                  << ")");
    CHECK(std::log2(errors[k - 1] / errors[k]) > 1.5);
  }
  // The negative control: the pointwise Beltramians lose the order across the knot lines.
  CHECK(old_order < 1.5);
  CHECK(old_errors.back() > 30 * errors.back());
}
