#include "surfgrid/fit/fit_surface.h"
#include "surfgrid/fit/mesh_parameters.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <random>

using namespace sg;
using namespace sg::fit;

namespace {

// m random points on a cylinder segment (radius 1, 200 degrees, height 1.5, axis x): more than a
// half cylinder, so no height field over any plane.
std::vector<Vec3> cylinder_points(size_t m, unsigned seed,
                                  std::vector<std::pair<double, double>>* local) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<Vec3> p;
  for (size_t k = 0; k < m; ++k) {
    double a = uniform(random), h = uniform(random);
    if (k < 4) a = double(k & 1), h = double(k >> 1); // the corners are in the data
    const double angle = (-100 + 200 * a) * M_PI / 180;
    p.push_back({1.5 * h, std::sin(angle), std::cos(angle)});
    if (local) local->emplace_back(a, h);
  }
  return p;
}

} // namespace

TEST_CASE("mesh_parameters maps a cylinder segment onto the unit square", "[fit]") {
  std::vector<std::pair<double, double>> local;
  const std::vector<Vec3> points = cylinder_points(3000, 1, &local);
  const MeshParameters mp = mesh_parameters(points);
  std::cout << "Mesh parameterization: " << mp.vertices << " vertices, " << mp.faces << " faces, "
            << mp.borders << " border(s)\n";
  CHECK(mp.faces > 4000);
  REQUIRE(mp.parameters.size() == points.size());
  // The map is an isometry up to scale for a developable surface; authalic on a random mesh is
  // not exact, but the parameters must follow the true (arc length, height) coordinates roughly,
  // in one of the square's symmetric placements.
  double best = INFINITY;
  for (int sym = 0; sym < 8; ++sym) {
    double worst = 0;
    for (size_t k = 0; k < points.size(); ++k) {
      double a = local[k].first, b = local[k].second;
      if (sym & 1) a = 1 - a;
      if (sym & 2) b = 1 - b;
      if (sym & 4) std::swap(a, b);
      worst = std::max(worst, std::hypot(mp.parameters.u[k] - a, mp.parameters.v[k] - b));
    }
    best = std::min(best, worst);
  }

  std::cout << "Mesh parameterization: max deviation from (arc length, height) " << best << "\n";
  CHECK(best < 0.3);
}

TEST_CASE("fit_surface --param mesh fits a 200 degree cylinder segment to 1e-3 of its size",
          "[fit]") {
  PointCloud cloud;
  cloud.points = cylinder_points(10000, 2, nullptr);
  FitOptions o;
  o.param = Parametrization::Mesh;
  o.iterations = 30;
  o.ctrl_u = o.ctrl_v = 32;
  o.knots = KnotPlacement::Data;
  const FitResult r = fit_surface(cloud, o);
  std::cout << "Cylinder segment, --param mesh, 32x32, data knots: max/size before correction "
            << r.before.max / r.size << ", after " << r.after.max / r.size << " (" << r.corrections
            << " corrections), rms/size " << r.after.rms / r.size << "\n";
  CHECK(r.parametrization == "mesh");
  CHECK(r.after.max < 1e-3 * r.size);
  // The plane parametrization cannot do it in the same net: the cloud is far from flat.
  FitOptions plane = o;
  plane.param = Parametrization::Plane;
  const FitResult rp = fit_surface(cloud, plane);
  std::cout << "Cylinder segment, --param plane: max/size " << rp.after.max / rp.size << "\n";
}
