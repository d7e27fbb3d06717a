// Small analytic grids for the export tests, built without Grid::resize so that these tests do
// not depend on the grid-file code.
#pragma once

#include "surfgrid/core/vec3.h"
#include "surfgrid/io/export_block.h"
#include "surfgrid/io/grid.h"

#include <cmath>
#include <vector>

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

/// Three connected blocks with their interfaces and boundaries. A: the unit square, i along x,
/// j along y (5 x 5 nodes). B: the square beside it, i running down y (5 nodes), j along x (3
/// nodes): B's jmin side is A's imax side, run backwards. Steps of 1/4 and 1/2 are exact in
/// binary (and so is z = xy/2), so matched nodes are equal to the bit. C: a cylinder periodic in i
/// (9 x 3 nodes, the last column on the first), connected to itself across its seam.
struct ConnectedBlocks {
  std::vector<io::Grid> grids;
  std::vector<io::ExportBlock> blocks;
  ConnectedBlocks() {
    using io::Side;
    auto lifted = [](double x, double y) { return Vec3{x, y, x * y / 2}; }; // a saddle, not flat
    auto square = [&](int i, int j, double, double) { return lifted(i / 4.0, j / 4.0); };
    auto beside = [&](int i, int j, double, double) { return lifted(1 + j / 2.0, 1 - i / 4.0); };
    auto cylinder = [](int i, int, double, double v) {
      const double a = 2 * M_PI * (i % 8) / 8.0;
      return Vec3{std::cos(a), std::sin(a), v};
    };
    grids = {grid_of(5, 5, square), grid_of(5, 3, beside), grid_of(9, 3, cylinder)};
    grids[2].periodic_i = true;
    blocks = io::export_blocks(grids);
    blocks[0].interfaces = {{"edge12", {Side::imax, 0, 4}, 1, {Side::jmin, 4, 0}}};
    blocks[1].interfaces = {{"edge12", {Side::jmin, 0, 4}, 0, {Side::imax, 4, 0}}};
    blocks[2].interfaces = {{"seam", {Side::imin, 0, 2}, 2, {Side::imax, 0, 2}},
                            {"seam_back", {Side::imax, 0, 2}, 2, {Side::imin, 0, 2}}};
    blocks[0].boundaries = {{"edge1", {Side::imin, 0, 4}}, {"edge2", {Side::jmin, 0, 4}}};
    blocks[2].boundaries = {{"bottom", {Side::jmin, 0, 8}}, {"top", {Side::jmax, 0, 8}}};
  }
};

} // namespace sg::test
