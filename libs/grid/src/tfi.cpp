#include "surfgrid/grid/tfi.h"

#include <cassert>
#include <cstddef>

namespace sg::grid {

ParamGrid tfi(const std::vector<UV>& bottom, const std::vector<UV>& top,
              const std::vector<UV>& left, const std::vector<UV>& right,
              const DistributionGrid& st) noexcept {
  const int ni = st.ni, nj = st.nj;
  assert(int(bottom.size()) == ni && int(top.size()) == ni && int(left.size()) == nj &&
         int(right.size()) == nj && "tfi: side sizes differ from the distribution grid");
  ParamGrid g;
  g.ni = ni, g.nj = nj;
  g.u.resize(std::size_t(ni) * nj);
  g.v.resize(std::size_t(ni) * nj);
  const UV c00 = bottom[0], c10 = bottom[ni - 1], c01 = top[0], c11 = top[ni - 1];
  for (int j = 0; j < nj; ++j) {
    for (int i = 0; i < ni; ++i) {
      const int k = st.index(i, j);
      const double s = st.s[k], t = st.t[k];
      double u =
          (1 - s) * left[j].u + s * right[j].u + (1 - t) * bottom[i].u + t * top[i].u -
          ((1 - s) * (1 - t) * c00.u + s * (1 - t) * c10.u + (1 - s) * t * c01.u + s * t * c11.u);
      double v =
          (1 - s) * left[j].v + s * right[j].v + (1 - t) * bottom[i].v + t * top[i].v -
          ((1 - s) * (1 - t) * c00.v + s * (1 - t) * c10.v + (1 - s) * t * c01.v + s * t * c11.v);
      // The boundary is the given boundary, bit for bit (not the formula's rounding of it).
      if (j == 0)
        u = bottom[i].u, v = bottom[i].v;
      else if (j == nj - 1)
        u = top[i].u, v = top[i].v;
      else if (i == 0)
        u = left[j].u, v = left[j].v;
      else if (i == ni - 1)
        u = right[j].u, v = right[j].v;
      g.u[k] = u, g.v[k] = v;
    }
  }
  return g;
}

} // namespace sg::grid
