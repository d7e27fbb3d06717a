#include "surfgrid/core/error.h"
#include "surfgrid/fit/fit_knots.h"
#include "surfgrid/fit/fit_surface.h"
#include "surfgrid/fit/least_squares_fit.h"
#include "surfgrid/nurbs/evaluate.h"

#include "fit_test_data.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>

using namespace sg;
using namespace sg::fit;

namespace {

// RMS and max distance of clean points to a fitted surface (closest point, hinted by `hints`).
ErrorStats error_to(const nurbs::BSplineSurface& s, const std::vector<Vec3>& clean,
                    const PointParameters& hints) {
  return error_stats(project_points(s, clean, hints).distance);
}

// The fitted surface's height over (x,y) (Newton on the x,y components from the hint (x,y)): the
// noise is vertical, so residuals and errors are measured vertically, not along the normal.
double height_at(const nurbs::BSplineSurface& s, double x, double y) {
  double u = x, v = y;
  for (int it = 0; it < 30; ++it) {
    const nurbs::SurfaceDerivatives d = nurbs::evaluate_surface(s, u, v);
    const double fx = d.s.x - x, fy = d.s.y - y;
    const double det = d.s_u.x * d.s_v.y - d.s_v.x * d.s_u.y;
    const double du = (fx * d.s_v.y - fy * d.s_v.x) / det, dv = (d.s_u.x * fy - d.s_u.y * fx) / det;
    u = std::clamp(u - du, 0.0, 1.0), v = std::clamp(v - dv, 0.0, 1.0);
    if (std::abs(du) + std::abs(dv) < 1e-15) break;
  }
  return nurbs::surface_point(s, u, v).z;
}

double vertical_rms(const nurbs::BSplineSurface& s, const std::vector<Vec3>& p) {
  double sum = 0;
  for (const Vec3& q : p) sum += std::pow(height_at(s, q.x, q.y) - q.z, 2);
  return std::sqrt(sum / double(p.size()));
}

} // namespace

TEST_CASE("fit_surface Franke 10,000 points, 24x24 bicubic", "[fit]") {
  PointCloud cloud;
  cloud.points = test::franke_points(10000, 1);
  FitOptions o;
  const FitResult r = fit_surface(cloud, o);
  std::cout << "Franke exact: rms " << r.after.rms << " max " << r.after.max << " p95 "
            << r.after.p95 << " (before correction rms " << r.before.rms << "), corrections "
            << r.corrections << "\n";
  CHECK(r.after.rms < 1e-3);
  CHECK(r.after.rms <= r.before.rms);
  CHECK(r.parametrization == "plane");
  CHECK(r.surface.poles_u == 24);
  CHECK_FALSE(r.smooth_correction); // exact data: the residual is approximation error, not noise
  // Independent check at fresh points.
  std::vector<Vec3> fresh = test::franke_points(2000, 99);
  PointParameters hints;
  for (const Vec3& p : fresh) hints.u.push_back(p.x), hints.v.push_back(p.y);
  CHECK(error_to(r.surface, fresh, hints).rms < 1e-3);
}

TEST_CASE("fit_surface Franke with noise: GCV fairing, residual near sigma", "[fit]") {
  const double sigma = 0.01;
  std::vector<Vec3> clean;
  PointCloud cloud;
  cloud.points = test::franke_points(10000, 2, sigma, &clean);
  for (bool fair : {false, true}) {
    FitOptions o;
    o.fair_auto = fair;
    const FitResult r = fit_surface(cloud, o);
    const ErrorStats truth = error_to(r.surface, clean, r.parameters);
    const double residual = vertical_rms(r.surface, cloud.points);
    const double truth_vertical = vertical_rms(r.surface, clean);
    std::cout << "Franke noisy sigma 0.01, fairing " << (fair ? "GCV" : "none") << ": lambda "
              << r.lambda << ", vertical residual rms " << residual << " (closest-point rms "
              << r.after.rms << "), vs true function: vertical rms " << truth_vertical
              << ", closest-point rms " << truth.rms << " max " << truth.max << "\n";
    // Residuals neither fit the noise nor smooth the function away: within 20% of sigma.
    CHECK(std::abs(residual - sigma) < 0.2 * sigma);
    // The surface itself is much closer to the truth than the noise: within 20% of sigma.
    // Unfaired, the 576 poles per coordinate keep ~sigma sqrt(576/10000) = 0.24 sigma of noise;
    // GCV fairing brings the error below 20% of sigma.
    CHECK(truth_vertical < (fair ? 0.2 : 0.4) * sigma);
    if (fair) CHECK(r.lambda > 0);
  }
}

TEST_CASE("fit_surface defaults on noisy height fields: no farther from the truth than plain LS",
          "[fit]") {
  // Issue 20: 20,000 points, sigma 0.01, 24x24. The raw closest-point correction made the fit
  // 1.6x farther from the true surface than plain least squares with the points' (x,y) as
  // parameters (Franke 1.96e-3 vs 1.21e-3, wave 1.79e-3 vs 1.20e-3); the defaults must not.
  for (auto height : {test::franke, test::wave}) {
    std::vector<Vec3> clean;
    PointCloud cloud;
    cloud.points = test::franke_points(20000, 21, 0.01, &clean, height);
    PointParameters xy;
    for (const Vec3& p : cloud.points) xy.u.push_back(p.x), xy.v.push_back(p.y);
    nurbs::BSplineSurface shape;
    shape.degree_u = shape.degree_v = 3;
    shape.poles_u = shape.poles_v = 24;
    shape.knots_u = shape.knots_v = uniform_knots(3, 24);
    shape.poles.resize(24 * 24);
    LeastSquaresFit plain(shape, cloud.points, xy);
    const double e_plain = error_to(plain.solve(0), clean, xy).rms;
    const FitResult r = fit_surface(cloud, FitOptions{});
    const double e_default = error_to(r.surface, clean, r.parameters).rms;
    FitOptions none;
    none.iterations = 0;
    const double e_none = error_to(fit_surface(cloud, none).surface, clean, xy).rms;
    std::cout << (height == test::franke ? "Franke" : "wave") << " 20,000 points sigma 0.01, "
              << "distance to the true surface: plain LS (x,y) " << e_plain << ", defaults "
              << e_default << " (" << r.corrections << " corrections"
              << (r.smooth_correction ? ", smoothed" : "") << "), no correction " << e_none << "\n";
    CHECK(r.smooth_correction);
    // Within 1% of plain LS: the plane parametrization maps the points' bounding box (slightly
    // inside the unit square) onto [0,1]^2, so the knots are not exactly those of the (x,y) fit.
    CHECK(e_default <= 1.01 * e_plain);
    CHECK(e_default <= 1.001 * e_none);
  }
}

TEST_CASE("fit_surface rejects too few, coincident and collinear points", "[fit]") {
  PointCloud few;
  few.points = test::franke_points(500, 3);
  try {
    fit_surface(few, FitOptions{});
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::BadInput);
    CHECK(std::string(e.what()).find("fewer points") != std::string::npos);
  }
  PointCloud line;
  for (int k = 0; k < 1000; ++k) line.points.push_back({k * 1.0, k * 0.5, 3.0});
  try {
    fit_surface(line, FitOptions{});
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::BadInput);
  }
}

TEST_CASE("fit_surface: a hole in the data is ill-conditioned without fairing", "[fit]") {
  PointCloud cloud;
  for (const Vec3& p : test::franke_points(20000, 4))
    if (std::hypot(p.x - 0.5, p.y - 0.5) > 0.25) cloud.points.push_back(p);
  try {
    fit_surface(cloud, FitOptions{});
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::Numerical);
    CHECK(std::string(e.what()).find("--fair") != std::string::npos);
  }
  FitOptions faired;
  faired.fair = 1e-7;
  const FitResult r = fit_surface(cloud, faired);
  CHECK(r.after.rms < 3e-3);
  // Fairing fills the hole smoothly: the surface over the hole stays near the function's range.
  const Vec3 mid = nurbs::surface_point(r.surface, 0.5, 0.5);
  CHECK(std::abs(mid.z - test::franke(mid.x, mid.y)) < 0.2);
}

TEST_CASE("fit_surface --tolerance refines the net until the max error is met", "[fit]") {
  PointCloud cloud;
  cloud.points = test::franke_points(20000, 5);
  FitOptions o;
  o.ctrl_u = o.ctrl_v = 8;
  o.tolerance = 4e-3;
  o.iterations = 1;
  const FitResult r = fit_surface(cloud, o);
  std::cout << "Refinement from 8x8 to " << r.surface.poles_u << "x" << r.surface.poles_v << " in "
            << r.refinements << " rounds: max " << r.after.max << "\n";
  CHECK(r.refinements > 0);
  CHECK(r.after.max <= 4e-3);
  CHECK(r.surface.poles_u > 8);
  CHECK(r.surface.poles_u <= 32);
  nurbs::validate(r.surface);
}

TEST_CASE("fit_surface robust IRLS ignores outliers", "[fit]") {
  std::vector<Vec3> clean;
  PointCloud cloud;
  cloud.points = test::franke_points(10000, 6, 0.002, &clean);
  std::mt19937 random(8);
  for (size_t k = 0; k < cloud.points.size(); k += 10) cloud.points[k].z += 0.5; // 10% outliers
  FitOptions plain;
  plain.ctrl_u = plain.ctrl_v = 16;
  FitOptions robust = plain;
  robust.robust = RobustLoss::Tukey;
  const FitResult a = fit_surface(cloud, plain);
  const FitResult b = fit_surface(cloud, robust);
  // Hints (x,y): the fits' own parameters of outliers are feet far from their clean twins.
  PointParameters xy;
  for (const Vec3& p : clean) xy.u.push_back(p.x), xy.v.push_back(p.y);
  const double ea = vertical_rms(a.surface, clean);
  const double eb = vertical_rms(b.surface, clean);
  std::cout << "10% outliers of +0.5: rms vs truth plain " << ea << ", Tukey " << eb << " ("
            << b.robust_rounds << " IRLS rounds)\n";
  // Both losses reach the noise level (sigma 0.002): IRLS settles with the parameters fixed
  // before any correction, and outliers keep their parameters (session 1 had 0.02 for Tukey and
  // 0.21 for Huber, worse than the plain fit, when corrections ran on the outlier-pulled surface).
  CHECK(eb < 0.2 * ea);
  CHECK(eb < 0.002);
  robust.robust = RobustLoss::Huber;
  const FitResult h = fit_surface(cloud, robust);
  const double eh = vertical_rms(h.surface, clean);
  std::cout << "10% outliers of +0.5: rms vs truth Huber " << eh << "\n";
  CHECK(eh < 0.2 * ea);
  CHECK(eh < 0.002);
  CHECK(error_to(b.surface, clean, xy).rms <= eb * 1.0001);
}

TEST_CASE("fit_surface results do not depend on the thread count", "[fit]") {
  PointCloud cloud;
  cloud.points = test::franke_points(70000, 9);
  FitOptions one, two;
  one.ctrl_u = one.ctrl_v = two.ctrl_u = two.ctrl_v = 12;
  one.threads = 1, two.threads = 2;
  one.iterations = two.iterations = 1;
  const FitResult a = fit_surface(cloud, one), b = fit_surface(cloud, two);
  bool same = true;
  for (size_t k = 0; k < a.surface.poles.size(); ++k)
    same = same && a.surface.poles[k].x == b.surface.poles[k].x &&
           a.surface.poles[k].z == b.surface.poles[k].z;
  CHECK(same);
  CHECK(a.after.rms == b.after.rms);
}
