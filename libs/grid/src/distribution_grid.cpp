#include "surfgrid/grid/distribution_grid.h"

#include <cassert>
#include <cstddef>

namespace sg::grid {

DistributionGrid distribution_grid(const std::vector<double>& s_jmin,
                                   const std::vector<double>& s_jmax,
                                   const std::vector<double>& t_imin,
                                   const std::vector<double>& t_imax) noexcept {
  assert(s_jmin.size() == s_jmax.size() && t_imin.size() == t_imax.size() &&
         "distribution_grid: opposite sides need the same count");
  DistributionGrid g;
  g.ni = int(s_jmin.size());
  g.nj = int(t_imin.size());
  g.s.resize(std::size_t(g.ni) * g.nj);
  g.t.resize(std::size_t(g.ni) * g.nj);
  for (int j = 0; j < g.nj; ++j) {
    const double t1 = t_imin[j], t2 = t_imax[j];
    for (int i = 0; i < g.ni; ++i) {
      const double s1 = s_jmin[i], s2 = s_jmax[i];
      // §4: the lines joining opposite boundary points, intersected.
      const double s = (s1 + t1 * (s2 - s1)) / (1.0 - (s2 - s1) * (t2 - t1));
      double t = t1 + s * (t2 - t1);
      double ss = s;
      // Boundary rows and columns exactly as given (the formula reproduces them up to rounding).
      if (j == 0) t = 0, ss = s1;
      if (j == g.nj - 1) t = 1, ss = s2;
      if (i == 0) ss = 0, t = t1;
      if (i == g.ni - 1) ss = 1, t = t2;
      g.s[g.index(i, j)] = ss;
      g.t[g.index(i, j)] = t;
    }
  }
  return g;
}

} // namespace sg::grid
