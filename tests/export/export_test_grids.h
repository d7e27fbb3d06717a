// Small analytic grids for the export tests, built without Grid::resize so that these tests do
// not depend on the grid-file code.
#pragma once

#include "surfgrid/io/grid.h"

#include <cmath>

namespace sg::test {

/// A wavy surface patch: values that are not exact in binary (so single precision shows), with
/// u = i/(ni-1), v = j/(nj-1).
inline io::Grid wavy_grid(int ni, int nj, double scale = 1.0, double shift = 0.0) {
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
      const double r = scale * (1.0 + 0.7 * g.v[k]);
      g.x[k] = r * std::cos(2.1 * g.u[k]) + shift;
      g.y[k] = r * std::sin(2.1 * g.u[k]) - shift / 3.0;
      g.z[k] = scale * (0.3 * g.v[k] + 0.05 * std::sin(7.0 * g.u[k] * g.v[k])) + shift / 7.0;
    }
  return g;
}

/// The grid of the hand-written expected Plot3D files: x = i/2, y = j/4, z = (i+j)/3.
inline io::Grid simple_grid(int ni, int nj) {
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
      g.x[k] = double(i) / 2.0;
      g.y[k] = double(j) / 4.0;
      g.z[k] = double(i + j) / 3.0;
    }
  return g;
}

} // namespace sg::test
