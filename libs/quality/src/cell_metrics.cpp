#include "surfgrid/quality/cell_metrics.h"
#include "surfgrid/core/numbers.h"

#include "surfgrid/core/error.h"
#include "surfgrid/io/grid_folds.h"
#include "surfgrid/nurbs/project.h"
#include "surfgrid/quality/verdict_quad.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace sg::quality {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void check_grid(const io::Grid& grid) {
  if (grid.ni < 2 || grid.nj < 2)
    throw_bad_input("", "grid",
                    "needs at least 2x2 nodes, has " + std::to_string(grid.ni) + "x" +
                        std::to_string(grid.nj));
  const size_t n = grid.node_count();
  for (const auto* field : {&grid.u, &grid.v, &grid.x, &grid.y, &grid.z})
    if (field->size() != n)
      throw_bad_input("", "grid",
                      "a field has " + std::to_string(field->size()) +
                          " values, expected ni*nj = " + std::to_string(n));
  for (size_t k = 0; k < n; ++k)
    if (!std::isfinite(grid.x[k]) || !std::isfinite(grid.y[k]) || !std::isfinite(grid.z[k]) ||
        !std::isfinite(grid.u[k]) || !std::isfinite(grid.v[k]))
      throw_bad_input(
          "", "node (" + std::to_string(k % grid.ni) + "," + std::to_string(k / grid.ni) + ")",
          "not a finite value");
}

QuadCorners corners(const io::Grid& g, int i, int j) {
  return {g.point(i, j), g.point(i + 1, j), g.point(i + 1, j + 1), g.point(i, j + 1)};
}

// The index step at the cell centre: s_xi (along = 0) or s_eta (along = 1).
Vec3 centre_step(const QuadCorners& p, int along) {
  return along == 0 ? 0.5 * ((p[1] - p[0]) + (p[2] - p[3])) : 0.5 * ((p[3] - p[0]) + (p[2] - p[1]));
}

struct CellSizes {
  std::vector<double> xi, eta; // |s_xi|, |s_eta| per cell
};

double angle_degrees(Vec3 a, Vec3 b) {
  const double na = norm(a), nb = norm(b);
  if (na == 0 || nb == 0) return kNaN;
  return std::acos(std::clamp(dot(a, b) / (na * nb), -1.0, 1.0)) * 180.0 / kPi;
}

// Neighbouring node index along one direction, or -1 past a non-periodic boundary. A periodic
// direction of n nodes has n-1 distinct columns (the last repeats the first).
int neighbour_node(int k, int step, int n, bool periodic) {
  int m = k + step;
  if (m >= 0 && m < n) {
    if (periodic && (k == n - 1 && step > 0)) return 1;
    if (periodic && (k == 0 && step < 0)) return n - 2;
    return m;
  }
  if (!periodic) return -1;
  return step > 0 ? 1 : n - 2;
}

// Neighbouring cell index along one direction of c cells, or -1.
int neighbour_cell(int k, int step, int c, bool periodic) {
  const int m = k + step;
  if (m >= 0 && m < c) return m;
  if (!periodic || c < 2) return -1;
  return (m + c) % c;
}

void node_orthogonality(const io::Grid& g, std::vector<double>& out) {
  out.assign(g.node_count(), kNaN);
  for (int j = 0; j < g.nj; ++j)
    for (int i = 0; i < g.ni; ++i) {
      const int ip = neighbour_node(i, 1, g.ni, g.periodic_i);
      const int im = neighbour_node(i, -1, g.ni, g.periodic_i);
      const int jp = neighbour_node(j, 1, g.nj, g.periodic_j);
      const int jm = neighbour_node(j, -1, g.nj, g.periodic_j);
      const Vec3 p = g.point(i, j);
      // Differences along xi and eta: central where both neighbours exist, else one-sided.
      const Vec3 s_xi = (ip >= 0 ? g.point(ip, j) : p) - (im >= 0 ? g.point(im, j) : p);
      const Vec3 s_eta = (jp >= 0 ? g.point(i, jp) : p) - (jm >= 0 ? g.point(i, jm) : p);
      // At a boundary node the one-sided difference is the grid line leaving the boundary and
      // the central one along the boundary is its tangent t. The deviation of that line from the
      // boundary normal (in the plane of t and the line) is |angle(line, t) - 90|: the same
      // expression as at an interior node.
      const double deviation = std::fabs(angle_degrees(s_xi, s_eta) - 90.0);
      out[g.index(i, j)] = deviation;
    }
}

// Distance of p from the surface, hinted by (u0,v0); falls back to the robust start when the
// hinted answer is farther than `suspicious` (a wrong local minimum, e.g. across a seam).
double surface_distance(const nurbs::BSplineSurface& s, Vec3 p, double u0, double v0,
                        double suspicious) {
  auto hinted = nurbs::project_point(s, p, u0, v0);
  if (hinted.distance <= suspicious) return hinted.distance;
  auto robust = nurbs::project_point(s, p);
  return std::min(hinted.distance, robust.distance);
}

// The Verdict, corner-angle and paper (2.2) metrics of cell (i,j), and its sizes |s_xi|, |s_eta|.
void shape_metrics(const io::Grid& g, int i, int j, bool degenerate, CellMetrics& m,
                   CellSizes& sizes) {
  const int c = m.cell_index(i, j);
  const QuadCorners p = corners(g, i, j);
  m.jacobian[c] = quad_jacobian(p);
  m.scaled_jacobian[c] = quad_scaled_jacobian(p);
  m.skew[c] = quad_skew(p);
  m.aspect_ratio[c] = quad_aspect_ratio(p);
  m.taper[c] = quad_taper(p);
  m.warpage[c] = quad_warpage(p);
  m.stretch[c] = quad_stretch(p);
  m.condition[c] = quad_condition(p);
  m.area[c] = quad_area(p);
  m.equiangle_skew[c] = quad_equiangle_skew(p);

  double worst_corner = 0;
  for (int k = 0; k < 4; ++k) {
    const Vec3 along = p[(k + 1) % 4] - p[k], back = p[(k + 3) % 4] - p[k];
    const double deviation = std::fabs(angle_degrees(along, back) - 90.0);
    worst_corner = std::isnan(deviation) ? 90.0 : std::max(worst_corner, deviation);
  }
  m.orthogonality[c] = worst_corner;

  const Vec3 s_xi = centre_step(p, 0), s_eta = centre_step(p, 1);
  const double xi = norm(s_xi), eta = norm(s_eta);
  sizes.xi[c] = xi;
  sizes.eta[c] = eta;
  m.length_ratio[c] = eta > 0 ? xi / eta : kInf;
  m.conformality_angle[c] = (xi > 0 && eta > 0) ? dot(s_xi, s_eta) / (xi * eta) : kNaN; // (2.2)

  // A collapsed edge has no direction: the corner angles and Jacobians beside it are rounding
  // noise (healthy pole cells read scaled Jacobian -0.99, equiangle skew 1.99, orthogonality 90).
  // The cell is counted and located as degenerate (io::grid_folds); its angle and Jacobian
  // metrics are left out (non-finite), not made up.
  if (degenerate)
    for (auto* field : {&m.jacobian, &m.scaled_jacobian, &m.skew, &m.condition, &m.equiangle_skew,
                        &m.orthogonality, &m.conformality_angle})
      (*field)[c] = kNaN;
}

// u_xi v_eta - u_eta v_xi at the centre of cell (i,j), the same differences as s_xi, s_eta.
double parametric_jacobian(const io::Grid& g, int i, int j) {
  auto uv = [&](int di, int dj, const std::vector<double>& f) {
    return f[g.index(i + di, j + dj)];
  };
  const double u_xi = 0.5 * ((uv(1, 0, g.u) - uv(0, 0, g.u)) + (uv(1, 1, g.u) - uv(0, 1, g.u)));
  const double v_xi = 0.5 * ((uv(1, 0, g.v) - uv(0, 0, g.v)) + (uv(1, 1, g.v) - uv(0, 1, g.v)));
  const double u_eta = 0.5 * ((uv(0, 1, g.u) - uv(0, 0, g.u)) + (uv(1, 1, g.u) - uv(1, 0, g.u)));
  const double v_eta = 0.5 * ((uv(0, 1, g.v) - uv(0, 0, g.v)) + (uv(1, 1, g.v) - uv(1, 0, g.v)));
  return u_xi * v_eta - u_eta * v_xi;
}

// The mean aspect ratio F and the length deviation of (2.3).
void conformality_lengths(const CellSizes& sizes, const std::vector<char>& degenerate,
                          CellMetrics& m) {
  const size_t n = m.cell_count();
  double f_sum = 0;
  size_t f_count = 0;
  for (size_t c = 0; c < n; ++c)
    if (!degenerate[c] && sizes.xi[c] > 0 && sizes.eta[c] > 0) {
      f_sum += sizes.eta[c] / sizes.xi[c];
      ++f_count;
    }
  m.mean_aspect_ratio = f_count ? f_sum / double(f_count) : kNaN;
  for (size_t c = 0; c < n; ++c)
    m.conformality_length[c] =
        sizes.eta[c] > 0
            ? std::fabs(m.mean_aspect_ratio * sizes.xi[c] - sizes.eta[c]) / sizes.eta[c]
            : kNaN; // Eq. (2.3)
}

// Area and growth ratios to the neighbouring cells. A grid periodic in i has cells 0 and
// cells_i-1 side by side across the seam.
void neighbour_ratios(const io::Grid& g, const CellSizes& sizes, CellMetrics& m) {
  for (int j = 0; j < m.cells_j; ++j)
    for (int i = 0; i < m.cells_i; ++i) {
      const int c = m.cell_index(i, j);
      double ratio_i = 1, ratio_j = 1, growth = 1;
      for (int step : {-1, 1}) {
        const int ni_cell = neighbour_cell(i, step, m.cells_i, g.periodic_i);
        if (ni_cell >= 0) {
          const int nc = m.cell_index(ni_cell, j);
          ratio_i = std::max(ratio_i, larger_over_smaller(m.area[c], m.area[nc]));
          growth = std::max(growth, larger_over_smaller(sizes.xi[c], sizes.xi[nc]));
        }
        const int nj_cell = neighbour_cell(j, step, m.cells_j, g.periodic_j);
        if (nj_cell >= 0) {
          const int nc = m.cell_index(i, nj_cell);
          ratio_j = std::max(ratio_j, larger_over_smaller(m.area[c], m.area[nc]));
          growth = std::max(growth, larger_over_smaller(sizes.eta[c], sizes.eta[nc]));
        }
      }
      m.area_ratio_i[c] = ratio_i;
      m.area_ratio_j[c] = ratio_j;
      m.growth_ratio[c] = growth;
    }
}

// Distances from the surface of the bilinear cell centres and edge midpoints.
void surface_distances(const io::Grid& g, const nurbs::BSplineSurface& s, double tiny_length,
                       CellMetrics& m) {
  m.surface_distance_centre.assign(m.cell_count(), kNaN);
  m.surface_distance_edge.assign(m.cell_count(), 0.0);
  auto midpoint_distance = [&](int i0, int j0, int i1, int j1) {
    const int a = g.index(i0, j0), b = g.index(i1, j1);
    const Vec3 mid = 0.5 * (g.point(i0, j0) + g.point(i1, j1));
    const double length = distance(g.point(i0, j0), g.point(i1, j1));
    return surface_distance(s, mid, 0.5 * (g.u[a] + g.u[b]), 0.5 * (g.v[a] + g.v[b]),
                            0.5 * length + tiny_length);
  };
  // Edges along i: (ni-1) x nj, along j: ni x (nj-1); each shared by up to two cells.
  std::vector<double> along_i(size_t(g.ni - 1) * g.nj), along_j(size_t(g.ni) * (g.nj - 1));
  for (int j = 0; j < g.nj; ++j)
    for (int i = 0; i + 1 < g.ni; ++i)
      along_i[i + (g.ni - 1) * j] = midpoint_distance(i, j, i + 1, j);
  for (int j = 0; j + 1 < g.nj; ++j)
    for (int i = 0; i < g.ni; ++i) along_j[i + g.ni * j] = midpoint_distance(i, j, i, j + 1);
  for (int j = 0; j < m.cells_j; ++j)
    for (int i = 0; i < m.cells_i; ++i) {
      const int c = m.cell_index(i, j);
      const QuadCorners p = corners(g, i, j);
      const Vec3 centre = 0.25 * (p[0] + p[1] + p[2] + p[3]);
      double u0 = 0, v0 = 0;
      for (int k : {g.index(i, j), g.index(i + 1, j), g.index(i + 1, j + 1), g.index(i, j + 1)})
        u0 += 0.25 * g.u[k], v0 += 0.25 * g.v[k];
      m.surface_distance_centre[c] =
          surface_distance(s, centre, u0, v0, 0.5 * distance(p[0], p[2]) + tiny_length);
      m.surface_distance_edge[c] =
          std::max({along_i[i + (g.ni - 1) * j], along_i[i + (g.ni - 1) * (j + 1)],
                    along_j[i + g.ni * j], along_j[i + 1 + g.ni * j]});
    }
}

bool has_parameters(const io::Grid& g) {
  const auto [u_lo, u_hi] = std::minmax_element(g.u.begin(), g.u.end());
  const auto [v_lo, v_hi] = std::minmax_element(g.v.begin(), g.v.end());
  return *u_lo != *u_hi || *v_lo != *v_hi;
}

} // namespace

double larger_over_smaller(double a, double b) {
  a = std::fabs(a);
  b = std::fabs(b);
  const double lo = std::min(a, b), hi = std::max(a, b);
  if (hi == 0) return 1.0;
  if (lo == 0) return kInf;
  return hi / lo;
}

double cell_size(const io::Grid& grid, int i, int j, int along) {
  return norm(centre_step(corners(grid, i, j), along));
}

CellMetrics cell_metrics(const io::Grid& g, const CellMetricsOptions& options) {
  check_grid(g);
  CellMetrics m;
  m.cells_i = g.ni - 1;
  m.cells_j = g.nj - 1;
  const size_t n = m.cell_count();
  for (auto* field : {&m.jacobian, &m.scaled_jacobian, &m.skew, &m.aspect_ratio, &m.taper,
                      &m.warpage, &m.stretch, &m.condition, &m.area, &m.equiangle_skew,
                      &m.orthogonality, &m.area_ratio_i, &m.area_ratio_j, &m.growth_ratio,
                      &m.length_ratio, &m.conformality_angle, &m.conformality_length})
    field->assign(n, kNaN);
  const bool parametrized = has_parameters(g);
  if (parametrized) m.param_jacobian.assign(n, kNaN);

  const io::GridFolds folds = io::grid_folds(g, options.degenerate_tolerance);
  m.folded_cells = folds.folded;
  m.degenerate_cells = folds.degenerate;
  CellSizes sizes{std::vector<double>(n), std::vector<double>(n)};
  for (int j = 0; j < m.cells_j; ++j) // storage order
    for (int i = 0; i < m.cells_i; ++i) {
      const int c = m.cell_index(i, j);
      shape_metrics(g, i, j, folds.is_degenerate[size_t(c)], m, sizes);
      if (parametrized) m.param_jacobian[c] = parametric_jacobian(g, i, j);
    }
  conformality_lengths(sizes, folds.is_degenerate, m);
  neighbour_ratios(g, sizes, m);
  node_orthogonality(g, m.node_orthogonality);
  if (options.surface)
    surface_distances(g, *options.surface, options.degenerate_tolerance * io::mean_edge_length(g),
                      m);
  return m;
}

} // namespace sg::quality
