#include "surfgrid/io/grid_folds.h"

#include <algorithm>
#include <cmath>

namespace sg::io {

std::array<double, 4> quad_corner_areas(const std::array<Vec3, 4>& p) noexcept {
  const std::array<Vec3, 4> L = {p[1] - p[0], p[2] - p[1], p[3] - p[2], p[0] - p[3]};
  Vec3 n = cross(L[0] - L[2], L[1] - L[3]);
  const double length = norm(n);
  if (length != 0) n = n / length; // Verdict's normalize(): a zero normal stays zero
  return {dot(n, cross(L[3], L[0])), dot(n, cross(L[0], L[1])), dot(n, cross(L[1], L[2])),
          dot(n, cross(L[2], L[3]))};
}

namespace {

int neighbour_cell(int k, int step, int cells, bool periodic) {
  const int m = k + step;
  if (m >= 0 && m < cells) return m;
  if (!periodic || cells < 2) return -1;
  return (m + cells) % cells;
}

// Cell (i,j)'s u_xi v_eta - u_eta v_xi by centre differences; the fields are ni wide, i fastest.
double param_jacobian(int ni, const std::vector<double>& u, const std::vector<double>& v, int i,
                      int j) {
  auto at = [&](const std::vector<double>& f, int di, int dj) {
    return f[size_t(i + di) + size_t(ni) * size_t(j + dj)];
  };
  const double u_xi = 0.5 * ((at(u, 1, 0) - at(u, 0, 0)) + (at(u, 1, 1) - at(u, 0, 1)));
  const double v_xi = 0.5 * ((at(v, 1, 0) - at(v, 0, 0)) + (at(v, 1, 1) - at(v, 0, 1)));
  const double u_eta = 0.5 * ((at(u, 0, 1) - at(u, 0, 0)) + (at(u, 1, 1) - at(u, 1, 0)));
  const double v_eta = 0.5 * ((at(v, 0, 1) - at(v, 0, 0)) + (at(v, 1, 1) - at(v, 1, 0)));
  return u_xi * v_eta - u_eta * v_xi;
}

} // namespace

bool folds_in_parameters(int ni, int nj, const std::vector<double>& u,
                         const std::vector<double>& v) {
  bool positive = false, negative = false;
  for (int j = 0; j + 1 < nj; ++j)
    for (int i = 0; i + 1 < ni; ++i) {
      const double jacobian = param_jacobian(ni, u, v, i, j);
      positive = positive || jacobian > 0, negative = negative || jacobian < 0;
      if (positive && negative) return true;
    }
  return false;
}

double mean_edge_length(const Grid& g) {
  double sum = 0;
  size_t count = 0;
  for (int j = 0; j < g.nj; ++j)
    for (int i = 0; i < g.ni; ++i) {
      if (i + 1 < g.ni) sum += distance(g.point(i, j), g.point(i + 1, j)), ++count;
      if (j + 1 < g.nj) sum += distance(g.point(i, j), g.point(i, j + 1)), ++count;
    }
  return count ? sum / double(count) : 0.0;
}

namespace {

// Cell (i,j)'s corner areas, degeneracy, normal and parametric Jacobian into `out`.
void measure_cell(const Grid& g, int i, int j, double tiny_length, bool has_parameters,
                  GridFolds& out, std::vector<char>& folded, std::vector<Vec3>& normal,
                  std::vector<double>& jacobian) {
  const size_t c = size_t(i) + size_t(g.ni - 1) * size_t(j);
  const double tiny_area = tiny_length * tiny_length;
  const std::array<Vec3, 4> p = {g.point(i, j), g.point(i + 1, j), g.point(i + 1, j + 1),
                                 g.point(i, j + 1)};
  const auto a = quad_corner_areas(p);
  bool degenerate = false;
  for (int k = 0; k < 4; ++k) {
    const double along = norm(p[size_t((k + 1) % 4)] - p[size_t(k)]);
    const double back = norm(p[size_t((k + 3) % 4)] - p[size_t(k)]);
    degenerate = degenerate || along <= tiny_length || std::fabs(a[size_t(k)]) <= tiny_area ||
                 std::fabs(a[size_t(k)]) <= kFlatCorner * along * back;
  }
  out.is_degenerate[c] = degenerate;
  if (!degenerate && std::min({a[0], a[1], a[2], a[3]}) < 0) folded[c] = 1;
  normal[c] = cross(p[2] - p[0], p[3] - p[1]);
  if (has_parameters) jacobian[c] = param_jacobian(g.ni, g.u, g.v, i, j);
}

// Cell (i,j) against its neighbours: its normal opposing theirs, its Jacobian of the minority
// sign.
void compare_cell(const Grid& g, int i, int j, double majority, bool has_parameters,
                  const GridFolds& out, std::vector<char>& folded, const std::vector<Vec3>& normal,
                  const std::vector<double>& jacobian) {
  const int ci = g.ni - 1, cj = g.nj - 1;
  const size_t c = size_t(i) + size_t(ci) * size_t(j);
  if (out.is_degenerate[c]) return;
  Vec3 around;
  for (int step : {-1, 1}) {
    const int a = neighbour_cell(i, step, ci, g.periodic_i);
    if (a >= 0) {
      const Vec3 m = normal[size_t(a) + size_t(ci) * size_t(j)];
      if (norm(m) > 0) around += m / norm(m);
    }
    const int b = neighbour_cell(j, step, cj, g.periodic_j);
    if (b >= 0) {
      const Vec3 m = normal[size_t(i) + size_t(ci) * size_t(b)];
      if (norm(m) > 0) around += m / norm(m);
    }
  }
  if (dot(normal[c], around) < 0) folded[c] = 1;
  if (has_parameters && !(jacobian[c] * majority > 0)) folded[c] = 1;
}

} // namespace

GridFolds grid_folds(const Grid& g, double degenerate_tolerance, const RowRunner& run_rows) {
  const int ci = g.ni - 1, cj = g.nj - 1;
  const size_t n = size_t(ci) * size_t(cj);
  const double tiny_length = degenerate_tolerance * mean_edge_length(g);
  const auto [u_lo, u_hi] = std::minmax_element(g.u.begin(), g.u.end());
  const auto [v_lo, v_hi] = std::minmax_element(g.v.begin(), g.v.end());
  const bool has_parameters = *u_lo != *u_hi || *v_lo != *v_hi;

  GridFolds out;
  out.is_degenerate.assign(n, 0);
  std::vector<char> folded(n, 0);
  std::vector<Vec3> normal(n);
  std::vector<double> jacobian(n, 0.0);
  // By rows, on the caller's runner if given (each cell writes its own entries, the counts are
  // integers per row: the same verdicts however the rows are run).
  const RowRunner serial = [](int rows, const std::function<void(int, int)>& f) { f(0, rows); };
  const RowRunner& run = run_rows ? run_rows : serial;
  std::vector<int> positive(size_t(cj), 0), negative(size_t(cj), 0);
  run(cj, [&](int jb, int je) {
    for (int j = jb; j < je; ++j) {
      int plus = 0, minus = 0;
      for (int i = 0; i < ci; ++i) {
        measure_cell(g, i, j, tiny_length, has_parameters, out, folded, normal, jacobian);
        const double jac = jacobian[size_t(i) + size_t(ci) * size_t(j)];
        plus += jac > 0, minus += jac < 0;
      }
      positive[size_t(j)] = plus, negative[size_t(j)] = minus;
    }
  });
  int all_positive = 0, all_negative = 0;
  for (int j = 0; j < cj; ++j)
    all_positive += positive[size_t(j)], all_negative += negative[size_t(j)];
  const double majority = all_positive >= all_negative ? 1.0 : -1.0;
  run(cj, [&](int jb, int je) {
    for (int j = jb; j < je; ++j)
      for (int i = 0; i < ci; ++i)
        compare_cell(g, i, j, majority, has_parameters, out, folded, normal, jacobian);
  });
  for (int j = 0; j < cj; ++j)
    for (int i = 0; i < ci; ++i) {
      const size_t c = size_t(i) + size_t(ci) * size_t(j);
      if (folded[c]) out.folded.push_back({i, j});
      if (out.is_degenerate[c]) out.degenerate.push_back({i, j});
    }
  return out;
}

std::string describe_folds(const GridFolds& folds, const Grid& grid) {
  if (folds.folded.empty()) return "";
  const CellIndex& first = folds.folded.front();
  return std::to_string(folds.folded.size()) + " of " +
         std::to_string(size_t(grid.ni - 1) * size_t(grid.nj - 1)) +
         " cells folded (in space or in (u,v)), the first at cell (" + std::to_string(first.i) +
         "," + std::to_string(first.j) + ")";
}

} // namespace sg::io
