#include "surfgrid/fit/least_squares_fit.h"

#include "surfgrid/core/error.h"
#include "surfgrid/core/parallel.h"
#include "surfgrid/fit/band_cholesky.h"
#include "surfgrid/fit/span_finder.h"
#include "surfgrid/fit/thin_plate_energy.h"
#include "surfgrid/nurbs/basis.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace sg::fit {

struct LeastSquaresFit::Factor {
  BandCholesky cholesky;
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const {
    Eigen::MatrixXd x = b;
    cholesky.solve_in_place(x);
    return x;
  }
  Eigen::MatrixXd precondition(const Eigen::MatrixXd& b) const {
    Eigen::MatrixXd x = b;
    cholesky.solve_in_place_single(x);
    return x;
  }
};

namespace {

// Basis values of one point: the first pole (i0, j0) of its support and the (p+1)(q+1) products
// N_i(u) M_j(v), r fastest.
struct PointBasis {
  int i0, j0;
  double value[(nurbs::kMaxDegree + 1) * (nurbs::kMaxDegree + 1)];
};

inline void point_basis(const nurbs::BSplineSurface& s, double u, double v, PointBasis& b) {
  const int p = s.degree_u, q = s.degree_v;
  double nu[nurbs::kMaxDegree + 1], nv[nurbs::kMaxDegree + 1];
  const int su = nurbs::find_span(p, s.knots_u, s.poles_u, u);
  const int sv = nurbs::find_span(q, s.knots_v, s.poles_v, v);
  nurbs::basis_derivatives(p, s.knots_u, su, u, 0, nu);
  nurbs::basis_derivatives(q, s.knots_v, sv, v, 0, nv);
  b.i0 = su - p;
  b.j0 = sv - q;
  for (int c = 0; c <= q; ++c)
    for (int r = 0; r <= p; ++r) b.value[r + (p + 1) * c] = nu[r] * nv[c];
}

// The m points grouped by knot-span cell (a stable counting sort): the points of cell
// c = su + spans_u * sv are order[start[c]] .. order[start[c + 1] - 1], in input order.
struct CellOrder {
  std::vector<std::uint32_t> start, order;
};

CellOrder points_by_cell(const nurbs::BSplineSurface& shape, const PointParameters& parameters,
                         size_t m, int threads) {
  const int p = shape.degree_u, q = shape.degree_v, nu = shape.poles_u, nv = shape.poles_v;
  const int spans_u = nu - p, spans_v = nv - q;
  CellOrder cells;
  std::vector<std::uint32_t> cell_of(m);
  cells.start.assign(size_t(spans_u) * spans_v + 1, 0);
  cells.order.resize(m);
  const SpanFinder span_u(p, shape.knots_u, nu), span_v(q, shape.knots_v, nv);
  parallel_blocks(m, 65536, threads, [&](size_t, size_t first, size_t last) {
    for (size_t k = first; k < last; ++k) {
      const int su = span_u(parameters.u[k]) - p;
      const int sv = span_v(parameters.v[k]) - q;
      cell_of[k] = std::uint32_t(su + spans_u * sv);
    }
  });
  std::vector<std::uint32_t>& start = cells.start;
  for (size_t k = 0; k < m; ++k) ++start[cell_of[k] + 1];
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t k = 0; k < m; ++k) cells.order[fill[cell_of[k]]++] = std::uint32_t(k);
  return cells;
}

// The normal equations' band and right-hand side (points relative to `centroid`), as the
// LeastSquaresFit constructor lays them out.
struct NormalBand {
  std::vector<double> total;    // pole a's row: (2q+1)(2p+1) entries, (dj + q)(2p+1) + (di + p)
  std::vector<double> rhs_band; // pole a's right-hand side at 3a .. 3a + 2
};

// Adds the cells of knot-span row sv to `band`: each cell's (p+1)(q+1) x (p+1)(q+1) Gram block
// and right-hand side are summed in a small dense buffer (cache-resident, vectorizable) and
// scattered into the band once per cell. Touches pole rows sv .. sv + q only.
void add_cell_row(const nurbs::BSplineSurface& shape, const SpanBasis& basis_u,
                  const SpanBasis& basis_v, const CellOrder& cells, const std::vector<Vec3>& points,
                  Vec3 centroid, const PointParameters& parameters,
                  const std::vector<double>& weights, int sv, NormalBand& band) {
  const int p = shape.degree_u, q = shape.degree_v, nu = shape.poles_u;
  const int bw_u = 2 * p + 1, width = (2 * p + 1) * (2 * q + 1);
  const int spans_u = nu - p, lu = p + 1, lv = q + 1, local = lu * lv;
  // The Gram block is a sum of Kronecker products: G[(r,c),(r2,c2)] = sum w U[r,r2] V[c,c2]
  // with U = bu bu^T, V = bv bv^T symmetric, so (p+1)(p+2)/2 x (q+1)(q+2)/2 sums (100 for a
  // bicubic) hold it all, not (p+1)^2 (q+1)^2 (256).
  const int pu = lu * (lu + 1) / 2, pv = lv * (lv + 1) / 2;
  std::vector<double> acc(size_t(pu) * pv), rl(size_t(local) * 3);
  int pair_u[nurbs::kMaxDegree + 1][nurbs::kMaxDegree + 1];
  int pair_v[nurbs::kMaxDegree + 1][nurbs::kMaxDegree + 1];
  for (int r = 0, e = 0; r < lu; ++r)
    for (int r2 = r; r2 < lu; ++r2, ++e) pair_u[r][r2] = pair_u[r2][r] = e;
  for (int c = 0, e = 0; c < lv; ++c)
    for (int c2 = c; c2 < lv; ++c2, ++e) pair_v[c][c2] = pair_v[c2][c] = e;
  double bu[nurbs::kMaxDegree + 1], bv[nurbs::kMaxDegree + 1];
  std::vector<double> uu(static_cast<size_t>(pu)), vv(static_cast<size_t>(pv));
  for (int su = 0; su < spans_u; ++su) {
    const size_t cell = size_t(su) + size_t(spans_u) * sv;
    if (cells.start[cell] == cells.start[cell + 1]) continue;
    std::fill(acc.begin(), acc.end(), 0.0);
    std::fill(rl.begin(), rl.end(), 0.0);
    for (std::uint32_t o = cells.start[cell]; o < cells.start[cell + 1]; ++o) {
      const size_t k = cells.order[o];
      const double w = weights.empty() ? 1.0 : weights[k];
      if (w == 0) continue;
      basis_u.values(su, parameters.u[k], bu);
      basis_v.values(sv, parameters.v[k], bv);
      for (int r = 0, e = 0; r < lu; ++r)
        for (int r2 = r; r2 < lu; ++r2, ++e) uu[size_t(e)] = w * bu[r] * bu[r2];
      for (int c = 0, e = 0; c < lv; ++c)
        for (int c2 = c; c2 < lv; ++c2, ++e) vv[size_t(e)] = bv[c] * bv[c2];
      for (int e = 0; e < pu; ++e) {
        double* row = acc.data() + size_t(e) * pv;
        for (int f = 0; f < pv; ++f) row[f] += uu[size_t(e)] * vv[size_t(f)];
      }
      const Vec3 d = points[k] - centroid;
      for (int c = 0; c < lv; ++c)
        for (int r = 0; r < lu; ++r) {
          const double wb = w * bu[r] * bv[c];
          double* rr = rl.data() + 3 * size_t(r + lu * c);
          rr[0] += wb * d.x, rr[1] += wb * d.y, rr[2] += wb * d.z;
        }
    }
    for (int c = 0; c < lv; ++c)
      for (int r = 0; r < lu; ++r) {
        const int i = r + lu * c, a = (su + r) + nu * (sv + c);
        double* band_row = band.total.data() + size_t(a) * width;
        for (int c2 = 0; c2 < lv; ++c2)
          for (int r2 = 0; r2 < lu; ++r2)
            band_row[(c2 - c + q) * bw_u + (r2 - r + p)] +=
                acc[size_t(pair_u[r][r2]) * pv + size_t(pair_v[c][c2])];
        for (int x = 0; x < 3; ++x) band.rhs_band[3 * size_t(a) + x] += rl[3 * size_t(i) + x];
      }
  }
}

} // namespace

LeastSquaresFit::LeastSquaresFit(const nurbs::BSplineSurface& shape,
                                 const std::vector<Vec3>& points, const PointParameters& parameters,
                                 const std::vector<double>& weights, int threads)
    : shape_(shape), points_(points), parameters_(parameters), weights_(weights),
      threads_(threads) {
  const int p = shape.degree_u, q = shape.degree_v, nu = shape.poles_u, nv = shape.poles_v;
  n_ = nu * nv;
  const size_t m = points.size();
  const int bw_u = 2 * p + 1, width = (2 * p + 1) * (2 * q + 1);
  // Centroid (weighted), in block order.
  double cx = 0, cy = 0, cz = 0, ws = 0;
  for (size_t k = 0; k < m; ++k) {
    const double w = weights.empty() ? 1.0 : weights[k];
    cx += w * points[k].x, cy += w * points[k].y, cz += w * points[k].z, ws += w;
  }
  weight_sum_ = ws;
  centroid_ = ws > 0 ? Vec3{cx / ws, cy / ws, cz / ws} : Vec3{};

  // ---- band assembly per knot-span cell (add_cell_row). Cell rows j = c mod (q+1) touch
  // disjoint pole rows, so they run in parallel, colour by colour: every band entry receives its
  // contributions in the same order for any thread count.
  const int spans_v = nv - q, lv = q + 1;
  const CellOrder cells = points_by_cell(shape, parameters, m, threads);
  const SpanBasis basis_u(p, shape.knots_u, nu), basis_v(q, shape.knots_v, nv);
  NormalBand band{std::vector<double>(size_t(n_) * width, 0.0),
                  std::vector<double>(size_t(n_) * 3, 0.0)};
  for (int colour = 0; colour < lv; ++colour) {
    const size_t rows = size_t((spans_v - colour + lv - 1) / lv);
    parallel_blocks(rows, 1, threads, [&](size_t row, size_t, size_t) {
      add_cell_row(shape, basis_u, basis_v, cells, points, centroid_, parameters, weights,
                   colour + int(row) * lv, band);
    });
  }
  rhs_.setZero(n_, 3);
  for (int a = 0; a < n_; ++a)
    for (int c = 0; c < 3; ++c) rhs_(a, c) = band.rhs_band[3 * size_t(a) + c];
  // Column a of N (compressed, rows ascending) from band row a: N is exactly symmetric (the
  // cell sums above are shared by (a, a2) and (a2, a)), and the band offsets in (dj, di) order
  // give increasing rows a2 = a + di + nu dj, |di| <= p < nu.
  normal_.resize(n_, n_);
  normal_.reserve(Eigen::Index(band.total.size()));
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = i + nu * j;
      normal_.startVec(a);
      for (int dj = -q; dj <= q; ++dj)
        for (int di = -p; di <= p; ++di) {
          const int i2 = i + di, j2 = j + dj;
          if (i2 < 0 || i2 >= nu || j2 < 0 || j2 >= nv) continue;
          normal_.insertBack(i2 + nu * j2, a) =
              band.total[size_t(a) * width + (dj + q) * bw_u + (di + p)];
        }
    }
  normal_.finalize();
}

LeastSquaresFit::~LeastSquaresFit() = default;

void LeastSquaresFit::build_system(double lambda) {
  lambda_ = lambda;
  system_ = normal_;
  if (lambda > 0) {
    if (energy_.size() == 0) energy_ = thin_plate_energy_matrix(shape_);
    system_ += (lambda * weight_sum_) * energy_;
  }
}

nurbs::BSplineSurface LeastSquaresFit::surface_from(const Eigen::MatrixX3d& poles) const {
  nurbs::BSplineSurface out = shape_;
  out.weights.clear();
  out.poles.resize(size_t(n_));
  for (int a = 0; a < n_; ++a)
    out.poles[a] = Vec3{poles(a, 0), poles(a, 1), poles(a, 2)} + centroid_;
  return out;
}

void LeastSquaresFit::factorize(double lambda) {
  build_system(lambda);
  if (!factor_ || !own_factor_) {
    factor_ = std::make_shared<Factor>();
    own_factor_ = true;
  }
  // Poles numbered along the shorter direction first: the half-bandwidth is p + q*poles_u, or
  // q + p*poles_v when that is smaller.
  std::vector<int> permutation;
  const int nu = shape_.poles_u, nv = shape_.poles_v;
  if (shape_.degree_v + shape_.degree_u * nv < shape_.degree_u + shape_.degree_v * nu) {
    permutation.resize(size_t(n_));
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) permutation[size_t(i + nu * j)] = j + nv * i;
  }
  const double largest = system_.diagonal().cwiseAbs().maxCoeff();
  const double smallest =
      factor_->cholesky.factorize(system_, permutation) ? factor_->cholesky.min_pivot() : 0.0;
  pivot_ratio_ = largest > 0 ? smallest / largest : 0;
  if (!(pivot_ratio_ > 1e-12)) {
    const int empty = poles_without_data(shape_, parameters_);
    std::string why = empty > 0 ? std::to_string(empty) + " of " + std::to_string(n_) +
                                      " poles have no point in their support"
                                : "the points do not determine all poles";
    throw_numerical("", "least-squares fit",
                    "ill-conditioned normal equations (" + why +
                        "): add fairing (--fair auto or --fair 1e-6), use fewer poles (--ctrl), "
                        "or --knots data");
  }
}

nurbs::BSplineSurface LeastSquaresFit::solve(double lambda) {
  factorize(lambda);
  return surface_from(factor_->solve(rhs_));
}

bool LeastSquaresFit::conjugate_gradients(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const {
  // Preconditioned CG on all columns at once (one triangular solve pair serves them all); the
  // preconditioner is the factorization at hand (this system's own, or a nearby one's), applied in
  // single precision: it only steers the iterations, and its solves cost half the memory traffic.
  // Converged at a residual of 1e-13 of the right-hand side, column by column.
  const Eigen::Index cols = b.cols();
  Eigen::ArrayXd target = 1e-13 * b.colwise().norm().transpose().array();
  Eigen::MatrixXd r = b - system_ * x;
  auto converged = [&]() {
    for (Eigen::Index c = 0; c < cols; ++c)
      if (r.col(c).norm() > target(c)) return false;
    return true;
  };
  if (converged()) return true;
  Eigen::MatrixXd z = factor_->precondition(r), d = z;
  Eigen::ArrayXd rz(cols);
  for (Eigen::Index c = 0; c < cols; ++c) rz(c) = r.col(c).dot(z.col(c));
  for (int it = 0; it < 30; ++it) {
    const Eigen::MatrixXd ad = system_ * d;
    for (Eigen::Index c = 0; c < cols; ++c) {
      const double dad = d.col(c).dot(ad.col(c));
      if (r.col(c).norm() <= target(c)) continue; // this column is done: leave it
      if (!(dad > 0)) return false;
      const double alpha = rz(c) / dad;
      x.col(c) += alpha * d.col(c);
      r.col(c) -= alpha * ad.col(c);
    }
    if (converged()) return true;
    z = factor_->precondition(r);
    for (Eigen::Index c = 0; c < cols; ++c) {
      const double next = r.col(c).dot(z.col(c));
      d.col(c) = z.col(c) + (rz(c) > 0 ? next / rz(c) : 0.0) * d.col(c);
      rz(c) = next;
    }
  }
  return false;
}

nurbs::BSplineSurface LeastSquaresFit::solve_near(double lambda, const LeastSquaresFit& previous,
                                                  const nurbs::BSplineSurface& start) {
  const bool same_shape =
      previous.factor_ && previous.n_ == n_ && previous.shape_.knots_u == shape_.knots_u &&
      previous.shape_.knots_v == shape_.knots_v && int(start.poles.size()) == n_;
  build_system(lambda);
  // A pole without data has a zero diagonal without fairing: the factorization reports it.
  if (!same_shape || !(lambda > 0 || normal_.diagonal().minCoeff() > 0)) return solve(lambda);
  factor_ = previous.factor_, own_factor_ = false, pivot_ratio_ = previous.pivot_ratio_;
  Eigen::MatrixXd x(n_, 3);
  for (int a = 0; a < n_; ++a) {
    const Vec3 q = start.poles[size_t(a)] - centroid_;
    x(a, 0) = q.x, x(a, 1) = q.y, x(a, 2) = q.z;
  }
  if (!conjugate_gradients(rhs_, x)) return solve(lambda);
  return surface_from(x);
}

double LeastSquaresFit::hat_trace() {
  // tr(A M^-1 A^T W) = tr(M^-1 N), M the factored system.
  if (!factor_) return NAN;
  if (!own_factor_) factorize(lambda_);
  if (n_ <= 1500) {
    Eigen::MatrixXd dense = Eigen::MatrixXd(normal_);
    Eigen::MatrixXd x = factor_->solve(dense);
    return x.trace();
  }
  std::mt19937_64 random(12345);
  const int probes = 32;
  Eigen::MatrixXd z(n_, probes);
  for (int t = 0; t < probes; ++t)
    for (int a = 0; a < n_; ++a) z(a, t) = (random() & 1) ? 1.0 : -1.0;
  const Eigen::MatrixXd x = factor_->solve(normal_ * z);
  double sum = 0;
  for (int t = 0; t < probes; ++t) sum += z.col(t).dot(x.col(t));
  return sum / probes;
}

void LeastSquaresFit::smooth(std::vector<double>& a, std::vector<double>& b) {
  const size_t m = points_.size();
  const int lu = shape_.degree_u + 1, lv = shape_.degree_v + 1, nu = shape_.poles_u;
  const size_t block = 65536, blocks = (m + block - 1) / block;
  std::vector<std::vector<double>> partial(blocks);
  parallel_blocks(m, block, threads_, [&](size_t blk, size_t first, size_t last) {
    std::vector<double>& rb = partial[blk];
    rb.assign(2 * size_t(n_), 0.0);
    PointBasis pb;
    for (size_t k = first; k < last; ++k) {
      const double w = weights_.empty() ? 1.0 : weights_[k];
      if (w == 0) continue;
      point_basis(shape_, parameters_.u[k], parameters_.v[k], pb);
      for (int c = 0; c < lv; ++c)
        for (int r = 0; r < lu; ++r) {
          const size_t i = 2 * size_t((pb.i0 + r) + nu * (pb.j0 + c));
          const double wb = w * pb.value[r + lu * c];
          rb[i] += wb * a[k], rb[i + 1] += wb * b[k];
        }
    }
  });
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(n_, 2);
  for (const std::vector<double>& rb : partial)
    for (int i = 0; i < n_; ++i) rhs(i, 0) += rb[2 * size_t(i)], rhs(i, 1) += rb[2 * size_t(i) + 1];
  Eigen::MatrixXd x = factor_->solve(Eigen::MatrixXd(rhs));
  if (!own_factor_ && !conjugate_gradients(rhs, x)) {
    factorize(lambda_);
    x = factor_->solve(Eigen::MatrixXd(rhs));
  }
  parallel_blocks(m, block, threads_, [&](size_t, size_t first, size_t last) {
    PointBasis pb;
    for (size_t k = first; k < last; ++k) {
      point_basis(shape_, parameters_.u[k], parameters_.v[k], pb);
      double sa = 0, sb = 0;
      for (int c = 0; c < lv; ++c)
        for (int r = 0; r < lu; ++r) {
          const int i = (pb.i0 + r) + nu * (pb.j0 + c);
          sa += pb.value[r + lu * c] * x(i, 0), sb += pb.value[r + lu * c] * x(i, 1);
        }
      a[k] = sa, b[k] = sb;
    }
  });
}

double LeastSquaresFit::weighted_residual_sum(const nurbs::BSplineSurface& surface) const {
  const size_t m = points_.size();
  // Blocks of 8192 (fixed, so the sum does not depend on the thread count): the noise test's
  // two sums over ~35,000 sample points ran on one core with blocks of 65536.
  const size_t block = 8192;
  std::vector<double> partial((m + block - 1) / block, 0.0);
  const int lu = surface.degree_u + 1, lv = surface.degree_v + 1;
  parallel_blocks(m, block, threads_, [&](size_t b, size_t first, size_t last) {
    PointBasis pb;
    double sum = 0;
    for (size_t k = first; k < last; ++k) {
      const double w = weights_.empty() ? 1.0 : weights_[k];
      point_basis(surface, parameters_.u[k], parameters_.v[k], pb);
      Vec3 s;
      for (int c = 0; c < lv; ++c)
        for (int r = 0; r < lu; ++r) s += pb.value[r + lu * c] * surface.pole(pb.i0 + r, pb.j0 + c);
      const Vec3 d = s - points_[k];
      sum += w * dot(d, d);
    }
    partial[b] = sum;
  });
  double total = 0;
  for (double s : partial) total += s;
  return total;
}

int poles_without_data(const nurbs::BSplineSurface& shape, const PointParameters& parameters) {
  std::vector<char> touched(size_t(shape.poles_u) * shape.poles_v, 0);
  for (size_t k = 0; k < parameters.size(); ++k) {
    const int su = nurbs::find_span(shape.degree_u, shape.knots_u, shape.poles_u, parameters.u[k]);
    const int sv = nurbs::find_span(shape.degree_v, shape.knots_v, shape.poles_v, parameters.v[k]);
    for (int c = 0; c <= shape.degree_v; ++c)
      for (int r = 0; r <= shape.degree_u; ++r)
        touched[(su - shape.degree_u + r) + size_t(shape.poles_u) * (sv - shape.degree_v + c)] = 1;
  }
  return int(std::count(touched.begin(), touched.end(), 0));
}

} // namespace sg::fit
