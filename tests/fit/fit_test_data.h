// Test data for the fit tests (and bench/fit): Franke's function and random samples of it, and of
// a 200-degree cylinder segment, optionally with Gaussian noise (the clean twins kept, so that a
// fit's distance to the true surface can be measured).
#pragma once

#include "surfgrid/core/vec3.h"

#include <cmath>
#include <random>
#include <utility>
#include <vector>

namespace sg::test {

/// Franke 1979, the standard test function on [0,1]^2 (range about -0.2 .. 1.22).
inline double franke(double x, double y) {
  return 0.75 * std::exp(-((9 * x - 2) * (9 * x - 2) + (9 * y - 2) * (9 * y - 2)) / 4) +
         0.75 * std::exp(-(9 * x + 1) * (9 * x + 1) / 49 - (9 * y + 1) / 10) +
         0.5 * std::exp(-((9 * x - 7) * (9 * x - 7) + (9 * y - 3) * (9 * y - 3)) / 4) -
         0.2 * std::exp(-(9 * x - 4) * (9 * x - 4) - (9 * y - 7) * (9 * y - 7));
}

/// A smooth tilted wave on [0,1]^2 (range about -0.3 .. 1.0): a second height field.
inline double wave(double x, double y) {
  return 0.3 * std::sin(2 * M_PI * x) * std::cos(M_PI * y) + 0.5 * x + 0.2 * y * y;
}

/// A chirp along x (its wavelength shrinks from left to right): a height field whose (x,y)
/// parametrization parameter correction improves over several rounds (bench/fit).
inline double chirp(double x, double y) {
  return 0.4 * std::sin(3 * M_PI * x * x) * std::cos(2 * y);
}

/// m points (x, y, franke(x,y)) at uniform random (x,y) in [0,1]^2, fixed seed; with `sigma`,
/// Gaussian noise is added to z (the clean points go to `clean` if given); `height` replaces
/// Franke's function (e.g. by `wave`).
inline std::vector<Vec3> franke_points(size_t m, unsigned seed, double sigma = 0,
                                       std::vector<Vec3>* clean = nullptr,
                                       double (*height)(double, double) = franke) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  std::vector<Vec3> points(m);
  if (clean) clean->resize(m);
  for (size_t k = 0; k < m; ++k) {
    const double x = uniform(random), y = uniform(random);
    points[k] = {x, y, height(x, y)};
    if (clean) (*clean)[k] = points[k];
    if (sigma > 0) points[k].z += noise(random);
  }
  return points;
}

/// m random points on a cylinder segment (radius 1, 200 degrees, height 1.5, axis x): more than a
/// half cylinder, so no height field over any plane. `local` gets each point's (angle, height)
/// fractions; with `sigma`, Gaussian noise of that standard deviation is added to the radius (the
/// clean points go to `clean` if given).
inline std::vector<Vec3> cylinder_points(size_t m, unsigned seed,
                                         std::vector<std::pair<double, double>>* local = nullptr,
                                         double sigma = 0, std::vector<Vec3>* clean = nullptr) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  std::vector<Vec3> p;
  if (clean) clean->clear();
  for (size_t k = 0; k < m; ++k) {
    double a = uniform(random), h = uniform(random);
    if (k < 4) a = double(k & 1), h = double(k >> 1); // the corners are in the data
    const double angle = (-100 + 200 * a) * M_PI / 180;
    p.push_back({1.5 * h, std::sin(angle), std::cos(angle)});
    if (local) local->emplace_back(a, h);
    if (clean) clean->push_back(p.back());
    if (sigma > 0) {
      const double r = 1 + noise(random);
      p.back() = {1.5 * h, r * std::sin(angle), r * std::cos(angle)};
    }
  }
  return p;
}

} // namespace sg::test
