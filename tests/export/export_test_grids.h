// Small analytic grids for the export tests, built without Grid::resize so that these tests do
// not depend on the grid-file code.
#pragma once

#include "surfgrid/core/vec3.h"
#include "surfgrid/io/grid.h"

#include <cmath>

namespace sg::test {

/// A grid with u = i/(ni-1), v = j/(nj-1) and the point xyz(i, j, u, v) (any type with x, y, z).
template <class PointOf> io::Grid grid_of(int ni, int nj, PointOf xyz) {
  io::Grid g;
  g.ni = ni;
  g.nj = nj;
  const size_t n = size_t(ni) * size_t(nj);
  g.u.resize(n), g.v.resize(n), g.x.resize(n), g.y.resize(n), g.z.resize(n);
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const size_t k = size_t(g.index(i, j));
      g.u[k] = double(i) / double(ni - 1);
      g.v[k] = double(j) / double(nj - 1);
      const auto p = xyz(i, j, g.u[k], g.v[k]);
      g.x[k] = p.x, g.y[k] = p.y, g.z[k] = p.z;
    }
  return g;
}

/// A wavy surface patch: values that are not exact in binary (so single precision shows).
inline io::Grid wavy_grid(int ni, int nj, double scale = 1.0, double shift = 0.0) {
  return grid_of(ni, nj, [&](int, int, double u, double v) {
    const double r = scale * (1.0 + 0.7 * v);
    return Vec3{r * std::cos(2.1 * u) + shift, r * std::sin(2.1 * u) - shift / 3.0,
                scale * (0.3 * v + 0.05 * std::sin(7.0 * u * v)) + shift / 7.0};
  });
}

/// The grid of the hand-written expected Plot3D files: x = i/2, y = j/4, z = (i+j)/3.
inline io::Grid simple_grid(int ni, int nj) {
  return grid_of(ni, nj, [](int i, int j, double, double) {
    return Vec3{double(i) / 2.0, double(j) / 4.0, double(i + j) / 3.0};
  });
}

} // namespace sg::test
