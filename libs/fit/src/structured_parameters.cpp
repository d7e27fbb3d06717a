#include "surfgrid/fit/structured_parameters.h"

#include "surfgrid/core/error.h"

#include <cmath>

namespace sg::fit {

std::vector<double> grid_line_parameters(const std::vector<Vec3>& points, int ni, int nj,
                                         GridSpacing spacing, bool along_i,
                                         const std::string& source) {
  const int n = along_i ? ni : nj, lines = along_i ? nj : ni;
  std::vector<double> t(n, 0.0);
  if (spacing == GridSpacing::Uniform) {
    for (int i = 0; i < n; ++i) t[i] = double(i) / (n - 1);
    return t;
  }
  std::vector<double> step(n);
  int used = 0;
  for (int line = 0; line < lines; ++line) {
    double total = 0;
    for (int i = 1; i < n; ++i) {
      const Vec3& a =
          along_i ? points[(i - 1) + size_t(ni) * line] : points[line + size_t(ni) * (i - 1)];
      const Vec3& b = along_i ? points[i + size_t(ni) * line] : points[line + size_t(ni) * i];
      double d = distance(a, b);
      if (spacing == GridSpacing::Centripetal) d = std::sqrt(d);
      step[i] = d;
      total += d;
    }
    if (!(total > 0)) continue; // a degenerate line (pole): no information
    ++used;
    double s = 0;
    for (int i = 1; i < n; ++i) {
      s += step[i];
      t[i] += s / total;
    }
  }
  if (used == 0)
    throw_bad_input(source, "",
                    std::string("every grid line along ") + (along_i ? "i" : "j") +
                        " has zero length: degenerate grid");
  for (int i = 1; i < n; ++i) t[i] /= used;
  t[0] = 0;
  t[n - 1] = 1;
  return t;
}

PointParameters structured_parameters(const std::vector<Vec3>& points, int ni, int nj,
                                      GridSpacing spacing, const std::string& source) {
  if (ni < 2 || nj < 2 || size_t(ni) * nj != points.size())
    throw_bad_input(source, "", "structured input needs ni, nj >= 2 and ni*nj points");
  const std::vector<double> tu = grid_line_parameters(points, ni, nj, spacing, true, source);
  const std::vector<double> tv = grid_line_parameters(points, ni, nj, spacing, false, source);
  PointParameters par;
  par.u.resize(points.size());
  par.v.resize(points.size());
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      par.u[i + size_t(ni) * j] = tu[i];
      par.v[i + size_t(ni) * j] = tv[j];
    }
  return par;
}

} // namespace sg::fit
