#include "surfgrid/fit/least_squares_fit.h"

#include "surfgrid/core/error.h"
#include "surfgrid/fit/parallel_blocks.h"
#include "surfgrid/fit/thin_plate_energy.h"
#include "surfgrid/nurbs/basis.h"

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <random>

namespace sg::fit {

struct LeastSquaresFit::Factor {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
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

  // ---- band assembly per block of points
  const size_t block = std::max<size_t>(32768, m / 32 + 1);
  const size_t blocks = (m + block - 1) / block;
  std::vector<std::vector<double>> band(blocks), rhs(blocks);
  parallel_blocks(m, block, threads, [&](size_t b, size_t first, size_t last) {
    std::vector<double>& nb = band[b];
    std::vector<double>& rb = rhs[b];
    nb.assign(size_t(n_) * width, 0.0);
    rb.assign(size_t(n_) * 3, 0.0);
    PointBasis pb;
    const int lu = p + 1, lv = q + 1;
    for (size_t k = first; k < last; ++k) {
      const double w = weights.empty() ? 1.0 : weights[k];
      if (w == 0) continue;
      point_basis(shape, parameters.u[k], parameters.v[k], pb);
      const Vec3 d = points[k] - centroid_;
      for (int c = 0; c < lv; ++c)
        for (int r = 0; r < lu; ++r) {
          const double wb = w * pb.value[r + lu * c];
          const int a = (pb.i0 + r) + nu * (pb.j0 + c);
          rb[3 * size_t(a)] += wb * d.x;
          rb[3 * size_t(a) + 1] += wb * d.y;
          rb[3 * size_t(a) + 2] += wb * d.z;
          double* row = nb.data() + size_t(a) * width;
          for (int c2 = 0; c2 < lv; ++c2) {
            double* diag = row + (c2 - c + q) * bw_u + (p - r);
            const double* bv = pb.value + lu * c2;
            for (int r2 = 0; r2 < lu; ++r2) diag[r2] += wb * bv[r2];
          }
        }
    }
  });
  std::vector<double> total(size_t(n_) * width, 0.0);
  rhs_.setZero(n_, 3);
  for (size_t b = 0; b < blocks; ++b) {
    for (size_t e = 0; e < total.size(); ++e) total[e] += band[b][e];
    for (int a = 0; a < n_; ++a)
      for (int c = 0; c < 3; ++c) rhs_(a, c) += rhs[b][3 * size_t(a) + c];
    std::vector<double>().swap(band[b]);
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(total.size());
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = i + nu * j;
      for (int dj = -q; dj <= q; ++dj)
        for (int di = -p; di <= p; ++di) {
          const int i2 = i + di, j2 = j + dj;
          if (i2 < 0 || i2 >= nu || j2 < 0 || j2 >= nv) continue;
          const double value = total[size_t(a) * width + (dj + q) * bw_u + (di + p)];
          entries.emplace_back(a, i2 + nu * j2, value);
        }
    }
  normal_.resize(n_, n_);
  normal_.setFromTriplets(entries.begin(), entries.end());
}

LeastSquaresFit::~LeastSquaresFit() = default;

nurbs::BSplineSurface LeastSquaresFit::solve(double lambda) {
  Eigen::SparseMatrix<double> system = normal_;
  if (lambda > 0) {
    if (energy_.size() == 0) energy_ = thin_plate_energy_matrix(shape_);
    system += (lambda * weight_sum_) * energy_;
  }
  if (!factor_) {
    factor_ = std::make_unique<Factor>();
    factor_->ldlt.analyzePattern(system);
  }
  factor_->ldlt.factorize(system);
  const double largest = system.diagonal().cwiseAbs().maxCoeff();
  double smallest = INFINITY;
  if (factor_->ldlt.info() == Eigen::Success) {
    const Eigen::VectorXd d = factor_->ldlt.vectorD();
    smallest = d.minCoeff();
  } else {
    smallest = 0;
  }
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
  Eigen::MatrixX3d poles = factor_->ldlt.solve(rhs_);
  nurbs::BSplineSurface out = shape_;
  out.weights.clear();
  out.poles.resize(size_t(n_));
  for (int a = 0; a < n_; ++a)
    out.poles[a] = Vec3{poles(a, 0), poles(a, 1), poles(a, 2)} + centroid_;
  return out;
}

double LeastSquaresFit::hat_trace() {
  // tr(A M^-1 A^T W) = tr(M^-1 N), M the factored system.
  if (!factor_) return NAN;
  if (n_ <= 1500) {
    Eigen::MatrixXd dense = Eigen::MatrixXd(normal_);
    Eigen::MatrixXd x = factor_->ldlt.solve(dense);
    return x.trace();
  }
  std::mt19937_64 random(12345);
  const int probes = 32;
  double sum = 0;
  Eigen::VectorXd z(n_);
  for (int t = 0; t < probes; ++t) {
    for (int a = 0; a < n_; ++a) z(a) = (random() & 1) ? 1.0 : -1.0;
    Eigen::VectorXd nz = normal_ * z;
    sum += z.dot(factor_->ldlt.solve(nz));
  }
  return sum / probes;
}

void LeastSquaresFit::smooth(std::vector<double>& a, std::vector<double>& b) const {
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
  const Eigen::MatrixX2d x = factor_->ldlt.solve(rhs);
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
  const size_t block = 65536;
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
