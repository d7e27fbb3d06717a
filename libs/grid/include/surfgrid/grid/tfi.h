// tfi: transfinite interpolation of the boundary (u,v) into the interior of the parametric grid,
// with the distribution grid (s,t) as blending coordinates (Khamayseh & Mastin 1996, §4: G_uv
// from G_st "by some standard technique such as ... TFI"):
//   P(i,j) = (1-s) L(j) + s R(j) + (1-t) B(i) + t T(i)
//            - [(1-s)(1-t) B(0) + s(1-t) B(ni-1) + (1-s) t T(0) + s t T(ni-1)],  s,t = s_ij, t_ij
// with B, T, L, R the (u,v) of the sides jmin, jmax, imin, imax (each in increasing index).
// In:  bottom[ni], top[ni], left[nj], right[nj] (patch parameters; corners shared: bottom[0] =
//      left[0] etc.), the distribution grid (ni x nj). Out: u, v (ni*nj each, i fastest), the
//      boundary rows and columns equal to the given sides exactly.
// Reproduces any (u,v) bilinear in (s,t) when the boundary data are that map's boundary values at
// the grid's own boundary (s,t) (tests/grid/tfi_test.cpp). Pure, noexcept. Cost: ~20 flops/node.
// See also: distribution_grid.h, tfi_grid.h.
#pragma once

#include "surfgrid/grid/distribution_grid.h"
#include "surfgrid/grid/side_path.h"

#include <vector>

namespace sg::grid {

struct ParamGrid {
  int ni = 0, nj = 0;
  std::vector<double> u, v; // ni * nj each, i fastest
};

ParamGrid tfi(const std::vector<UV>& bottom, const std::vector<UV>& top,
              const std::vector<UV>& left, const std::vector<UV>& right,
              const DistributionGrid& st) noexcept;

} // namespace sg::grid
