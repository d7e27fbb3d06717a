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

namespace sg::test {

/// A bent, bumped sheet over [0,4] x [0,3] (model units), parametrized by (u,v) in [0,1]^2.
inline Vec3 demo_surface(double u, double v) {
  return {4 * u, 3 * v, 0.6 * std::sin(M_PI * u) * std::sin(M_PI * v) + 0.4 * u * v};
}

/// An algebraic grid with sheared, clustered interior lines on demo_surface ("TFI"), and after
/// `sweeps` Jacobi Laplace sweeps of the interior (u,v) (a stand-in for the elliptic smoother).
inline io::Grid demo_grid(int ni, int nj, int sweeps) {
  io::Grid g = make_grid(ni, nj, [](double s, double t) {
    const double u = s + 0.12 * std::sin(M_PI * s) * std::sin(2 * M_PI * t);
    const double v = std::pow(t, 1.6) + 0.1 * std::sin(2 * M_PI * s) * std::sin(M_PI * t);
    return Vec3{u, v, 0};
  });
  for (size_t k = 0; k < g.node_count(); ++k) g.u[k] = g.x[k], g.v[k] = g.y[k];
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    const auto u = g.u, v = g.v;
    for (int j = 1; j + 1 < nj; ++j)
      for (int i = 1; i + 1 < ni; ++i) {
        const int k = g.index(i, j);
        g.u[k] = 0.25 * (u[k - 1] + u[k + 1] + u[k - ni] + u[k + ni]);
        g.v[k] = 0.25 * (v[k - 1] + v[k + 1] + v[k - ni] + v[k + ni]);
      }
  }
  for (size_t k = 0; k < g.node_count(); ++k) {
    const Vec3 p = demo_surface(g.u[k], g.v[k]);
    g.x[k] = p.x, g.y[k] = p.y, g.z[k] = p.z;
  }
  return g;
}

} // namespace sg::test
