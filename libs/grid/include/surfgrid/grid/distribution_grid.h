// distribution_grid: the distribution grid G_st on [0,1]^2 (Khamayseh & Mastin 1996, §4,
// Eqs. (4.4)-(4.5)): interior (s,t) where the straight line joining the i-th distribution points
// of the bottom and top sides meets the line joining the j-th points of the left and right sides.
//
// In:  s_jmin[ni], s_jmax[ni]: the normalized boundary distributions of sides jmin and jmax
//      (0 = first < ... < last = 1), t_imin[nj], t_imax[nj]: those of sides imin and imax.
// Out: DistributionGrid with s, t (ni*nj each, i fastest). With
//      line i: s = s_jmin[i] + t (s_jmax[i] - s_jmin[i]) and line j: t = t_imin[j] + s (t_imax[j] -
//      t_imin[j]), the intersection is s = (s1 + t1 (s2 - s1)) / (1 - (s2 - s1)(t2 - t1)),
//      t = t1 + s (t2 - t1). Boundary rows and columns are the given distributions exactly.
// Preconditions: each distribution starts at 0, ends at 1 and increases (checked by assert), so the
//      denominator is positive (|s2 - s1| < 1, |t2 - t1| < 1). Pure, noexcept.
// Cost: ~10 flops per node.
// See also: boundary_distribution.h, tfi.h, tfi_grid.h.
#pragma once

#include <vector>

namespace sg::grid {

struct DistributionGrid {
  int ni = 0, nj = 0;
  std::vector<double> s, t; // ni * nj each, i fastest
  int index(int i, int j) const { return i + ni * j; }
};

DistributionGrid distribution_grid(const std::vector<double>& s_jmin,
                                   const std::vector<double>& s_jmax,
                                   const std::vector<double>& t_imin,
                                   const std::vector<double>& t_imax) noexcept;

} // namespace sg::grid
