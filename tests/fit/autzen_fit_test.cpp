// Real data: the Autzen lidar sample (../shared/points, international feet). Ground returns only,
// and all returns (buildings and trees as outliers) fitted plainly and robustly.
#include "surfgrid/fit/fit_surface.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/project.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

using namespace sg;
using namespace sg::fit;

namespace {

void report(const char* what, const FitResult& r) {
  std::cout << what << ": " << r.surface.poles_u << "x" << r.surface.poles_v << ", lambda "
            << r.lambda << (r.lambda_auto ? " (GCV)" : "") << ", before correction rms "
            << r.before.rms << " max " << r.before.max << " p95 " << r.before.p95
            << " ft; after rms " << r.after.rms << " max " << r.after.max << " p95 " << r.after.p95
            << " ft (" << r.corrections << " corrections, " << r.robust_rounds << " IRLS rounds)\n";
}

// RMS distance from the ground fit's surface (at the ground points' feet) to another fit.
double rms_between(const FitResult& ground, const std::vector<Vec3>& ground_points,
                   const nurbs::BSplineSurface& other) {
  double sum = 0;
  size_t n = 0;
  for (size_t k = 0; k < ground_points.size(); k += 3) {
    const Vec3 foot =
        nurbs::surface_point(ground.surface, ground.parameters.u[k], ground.parameters.v[k]);
    const nurbs::SurfaceProjection pr = nurbs::project_point(other, foot);
    sum += pr.distance * pr.distance, ++n;
  }
  return std::sqrt(sum / double(n));
}

} // namespace

TEST_CASE("fit_surface Autzen lidar: ground, and all returns plain vs robust", "[fit][data]") {
  const PointCloud ground = read_points(test::shared_path("points/autzen_thin_ground.xyz"));
  const PointCloud all = read_points(test::shared_path("points/autzen_thin_all.txt"));
  FitOptions o;
  o.ctrl_u = o.ctrl_v = 16;
  o.fair_auto = true;
  const FitResult g = fit_surface(ground, o);
  report("Autzen ground (2719 points)", g);
  CHECK(g.after.rms < 5.0); // feet; the ground spans 75 ft of height
  CHECK(g.after.rms <= g.before.rms);
  const FitResult plain = fit_surface(all, o);
  report("Autzen all, plain", plain);
  FitOptions ro = o;
  ro.robust = RobustLoss::Tukey;
  const FitResult robust = fit_surface(all, ro);
  report("Autzen all, robust (Tukey)", robust);
  const double d_plain = rms_between(g, ground.points, plain.surface);
  const double d_robust = rms_between(g, ground.points, robust.surface);
  std::cout << "Autzen: RMS distance to the ground-only fit: plain " << d_plain << " ft, robust "
            << d_robust << " ft\n";
  CHECK(d_robust < d_plain);
}
