// Small in-memory grids shared by the quality tests (no file I/O).
#pragma once

#include "surfgrid/io/grid.h"

#include <cmath>
#include <functional>

namespace sg::test {

/// A grid of ni x nj nodes with x,y,z = f(s,t) and u = s, v = t, s = i/(ni-1), t = j/(nj-1).
inline io::Grid make_grid(int ni, int nj, const std::function<Vec3(double, double)>& f) {
  io::Grid g;
  g.ni = ni;
  g.nj = nj;
  const size_t n = size_t(ni) * nj;
  g.u.resize(n), g.v.resize(n), g.x.resize(n), g.y.resize(n), g.z.resize(n);
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const int k = g.index(i, j);
      const double s = double(i) / (ni - 1), t = double(j) / (nj - 1);
      const Vec3 p = f(s, t);
      g.u[k] = s, g.v[k] = t, g.x[k] = p.x, g.y[k] = p.y, g.z[k] = p.z;
    }
  return g;
}

inline void set_point(io::Grid& g, int i, int j, Vec3 p) {
  const int k = g.index(i, j);
  g.x[k] = p.x, g.y[k] = p.y, g.z[k] = p.z;
}

/// A realistic curved grid: a stretched, sheared patch of a saddle-torus blend, non-uniform in
/// both directions, with non-planar cells of varied shape.
inline io::Grid curved_grid(int ni, int nj) {
  return make_grid(ni, nj, [](double s, double t) {
    const double a = std::pow(s, 1.3) * 2.0, b = 0.5 * (1 - std::cos(M_PI * t));
    const double r = 3.0 + std::cos(2.0 * a);
    return Vec3{r * std::cos(a) + 0.3 * b, r * std::sin(a) + 0.2 * s * b,
                1.5 * b + 0.4 * a * a * b};
  });
}

} // namespace sg::test
