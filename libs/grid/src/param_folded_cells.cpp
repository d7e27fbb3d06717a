#include "surfgrid/grid/param_folded_cells.h"

namespace sg::grid {

int param_folded_cells(const io::Grid& g) noexcept {
  int folded = 0;
  for (int j = 0; j + 1 < g.nj; ++j)
    for (int i = 0; i + 1 < g.ni; ++i) {
      const int a = g.index(i, j), b = g.index(i + 1, j), c = g.index(i + 1, j + 1),
                d = g.index(i, j + 1);
      const double cross =
          (g.u[c] - g.u[a]) * (g.v[d] - g.v[b]) - (g.v[c] - g.v[a]) * (g.u[d] - g.u[b]);
      folded += !(cross > 0);
    }
  return folded;
}

} // namespace sg::grid
