#include "surfgrid/fit/fit_surface.h"
#include "surfgrid/fit/mesh_parameters.h"

#include "fit_test_data.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <memory>
#include <random>

using namespace sg;
using namespace sg::fit;

TEST_CASE("mesh_parameters maps a cylinder segment onto the unit square", "[fit]") {
  std::vector<std::pair<double, double>> local;
  const std::vector<Vec3> points = test::cylinder_points(3000, 1, &local);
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
  cloud.points = test::cylinder_points(10000, 2, nullptr);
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

TEST_CASE("fit_surface --param mesh on a noisy cylinder segment: correction brings it closer",
          "[fit]") {
  // Issue 20: the noisy-data rule must not turn correction off where it matters. 4,000 points,
  // radial noise sigma 0.01 (1% of the radius), 16x16: the mesh parameters carry per-point
  // errors (barycentric coordinates on a noisy reconstruction) that only the feet remove.
  double e_default = 0, e_none = 0;
  for (unsigned seed : {1u, 2u}) {
    std::vector<Vec3> clean;
    PointCloud cloud;
    cloud.points = test::cylinder_points(4000, seed, nullptr, 0.01, &clean);
    FitOptions o;
    o.param = Parametrization::Mesh;
    o.ctrl_u = o.ctrl_v = 16;
    const FitResult r = fit_surface(cloud, o);
    CHECK_FALSE(r.smooth_correction);
    e_default += error_stats(project_points(r.surface, clean, r.parameters).distance).rms / 2;
    o.iterations = 0;
    const FitResult n = fit_surface(cloud, o);
    e_none += error_stats(project_points(n.surface, clean, n.parameters).distance).rms / 2;
  }
  std::cout << "Noisy cylinder segment, --param mesh, 16x16: distance to the true surface "
            << e_default << " with the default correction, " << e_none << " without\n";
  CHECK(e_default < 0.85 * e_none);
}

TEST_CASE("mesh_parameters: a vertex the authalic map puts outside the square squeezes no others",
          "[fit]") {
  // Issue 20: 4,000 noisy cylinder points (sigma 0.01), seed 9: the discrete authalic weights
  // can be negative, and one interior vertex landed at u = 1.12; normalizing by the bounding box
  // then left every other point below u = 0.92 and the 16x16 fit with poles without data (exit
  // 4). Every strip of the square as wide as a span of that net must hold points.
  std::vector<Vec3> clean;
  PointCloud cloud;
  cloud.points = test::cylinder_points(4000, 9, nullptr, 0.01, &clean);
  const MeshParameters mp = mesh_parameters(cloud.points);
  const int spans = 13;
  std::vector<int> in_u(spans, 0), in_v(spans, 0);
  for (size_t k = 0; k < cloud.points.size(); ++k) {
    ++in_u[size_t(std::min(spans - 1, int(mp.parameters.u[k] * spans)))];
    ++in_v[size_t(std::min(spans - 1, int(mp.parameters.v[k] * spans)))];
  }
  const int fewest = std::min(*std::min_element(in_u.begin(), in_u.end()),
                              *std::min_element(in_v.begin(), in_v.end()));
  std::cout << "Noisy cylinder seed 9, --param mesh: fewest points in a strip 1/13 wide " << fewest
            << "\n";
  CHECK(fewest > 100);
  FitOptions o;
  o.param = Parametrization::Mesh;
  o.ctrl_u = o.ctrl_v = 16;
  const FitResult r = fit_surface(cloud, o);
  const double to_truth = error_stats(project_points(r.surface, clean, r.parameters).distance).rms;
  std::cout << "Noisy cylinder seed 9, --param mesh, 16x16: distance to the true surface "
            << to_truth << "\n";
  CHECK(to_truth < 5e-3);
}

TEST_CASE("fit_surface --param mesh is bit-identical from call to call, whatever the threads",
          "[fit]") {
  // CGAL's advancing front and its triangulation ordered ties by memory address, so the mesh (and
  // so the patch) changed with the heap's layout: the same cloud gave different patches in one
  // process. Between the calls the heap is churned (blocks allocated, every other one freed).
  PointCloud cloud;
  cloud.points = test::cylinder_points(4000, 1, nullptr, 0.01);
  FitOptions o;
  o.param = Parametrization::Mesh;
  o.ctrl_u = o.ctrl_v = 16;
  std::vector<std::unique_ptr<char[]>> churn;
  std::mt19937 random(3);
  auto same = [](const FitResult& a, const FitResult& b) {
    if (a.surface.poles.size() != b.surface.poles.size()) return false;
    for (size_t i = 0; i < a.surface.poles.size(); ++i) {
      const Vec3 &p = a.surface.poles[i], &q = b.surface.poles[i];
      if (std::memcmp(&p, &q, sizeof p) != 0) return false;
    }
    return a.parameters.u == b.parameters.u && a.parameters.v == b.parameters.v &&
           a.surface.knots_u == b.surface.knots_u && a.surface.knots_v == b.surface.knots_v;
  };
  o.threads = 1;
  const FitResult first = fit_surface(cloud, o);
  int identical = 0;
  for (int run = 0; run < 3; ++run) {
    for (int i = 0; i < 20000; ++i) churn.emplace_back(new char[16 + random() % 200]);
    for (size_t i = 0; i < churn.size(); i += 2) churn[i].reset();
    o.threads = 1 + run % 2;
    identical += same(first, fit_surface(cloud, o));
  }
  std::cout << "Noisy cylinder segment, --param mesh: " << identical
            << " of 3 repeated fits bit-identical to the first\n";
  CHECK(identical == 3);
}

TEST_CASE("fit_surface --param mesh on 20,000 noisy cylinder points", "[fit]") {
  // Noise near the point spacing made the front reconstruction leave holes and ragged borders
  // (no disk in 8 of 10 such clouds); the mesh is now built on a jet-smoothed subsample.
  std::vector<Vec3> clean;
  PointCloud cloud;
  cloud.points = test::cylinder_points(20000, 5, nullptr, 0.01, &clean);
  FitOptions o;
  o.param = Parametrization::Mesh;
  o.ctrl_u = o.ctrl_v = 16;
  const FitResult r = fit_surface(cloud, o);
  const double to_truth = error_stats(project_points(r.surface, clean, r.parameters).distance).rms;
  std::cout << "20,000 noisy cylinder points (sigma 0.01), --param mesh, 16x16: rms distance "
            << r.after.rms << " to the points, " << to_truth << " to the true surface\n";
  CHECK(to_truth < 0.3 * 0.01);
}
