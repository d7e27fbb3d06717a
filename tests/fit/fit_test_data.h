// Test data for the fit tests: Franke's function and random samples of it and of a cylinder.
#pragma once

#include "surfgrid/core/vec3.h"

#include <cmath>
#include <random>
#include <vector>

namespace sg::test {

/// Franke 1979, the standard test function on [0,1]^2 (range about -0.2 .. 1.22).
inline double franke(double x, double y) {
  return 0.75 * std::exp(-((9 * x - 2) * (9 * x - 2) + (9 * y - 2) * (9 * y - 2)) / 4) +
         0.75 * std::exp(-(9 * x + 1) * (9 * x + 1) / 49 - (9 * y + 1) / 10) +
         0.5 * std::exp(-((9 * x - 7) * (9 * x - 7) + (9 * y - 3) * (9 * y - 3)) / 4) -
         0.2 * std::exp(-(9 * x - 4) * (9 * x - 4) - (9 * y - 7) * (9 * y - 7));
}

/// m points (x, y, franke(x,y)) at uniform random (x,y) in [0,1]^2, fixed seed; with `sigma`,
/// Gaussian noise is added to z (the clean points go to `clean` if given).
inline std::vector<Vec3> franke_points(size_t m, unsigned seed, double sigma = 0,
                                       std::vector<Vec3>* clean = nullptr) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  std::vector<Vec3> points(m);
  if (clean) clean->resize(m);
  for (size_t k = 0; k < m; ++k) {
    const double x = uniform(random), y = uniform(random);
    points[k] = {x, y, franke(x, y)};
    if (clean) (*clean)[k] = points[k];
    if (sigma > 0) points[k].z += noise(random);
  }
  return points;
}

} // namespace sg::test
