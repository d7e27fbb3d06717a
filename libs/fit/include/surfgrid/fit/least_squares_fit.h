// LeastSquaresFit: the poles of a non-rational B-spline surface minimising
//   F(P) = sum_k w_k |S(u_k,v_k) - p_k|^2 / sum_k w_k  +  lambda E(P),
// E the thin-plate energy (thin_plate_energy.h). Dividing the data term by the total weight makes
// lambda dimensionless (both terms are model length^2) and independent of the point count.
//
// Normal equations (one matrix for x, y and z): (N + lambda W K) P = A^T W p, N = A^T W A,
// W = sum_k w_k, A_ka = N_i(u_k) M_j(v_k) for pole a = i + poles_u*j. N is assembled in band form
// (each point touches (p+1)^2(q+1)^2 pairs, all within (2p+1)(2q+1) diagonals) per knot-span
// cell: the points are grouped by cell (counting sort), a cell's Gram block is summed densely and
// scattered once; cell rows of one colour (row mod q+1) touch disjoint pole rows and run in
// parallel, colour after colour, so the sums do not depend on the thread count. The data are
// shifted by their centroid before assembly (coordinates of 10^6 ft do not lose digits in the
// residual sums). Points in cell order (fit_surface sorts them) assemble ~4x faster than in
// random order (cache misses).
// Solve: a dense-band Cholesky factorization (band_cholesky.h; poles numbered along the shorter
// direction), one factorization, three right-hand sides; solve_near reuses a nearby system's
// factorization (in single precision) as the preconditioner of conjugate gradients.
// Ill-conditioned: a pivot of the factorization at or below 1e-12 times the largest (a pole with
// no data in its support and no fairing to hold it) -> sg::Error Numerical (exit 4) with advice.
// In: the shape (degrees, knots on [0,1], pole counts; its poles are ignored), m points, their
// PointParameters in [0,1]^2, optional weights (m, >= 0). Out: the surface with fitted poles.
// Cost: assembly O(m (p+1)^2(q+1)^2), factorization O(n b^2) with b ~ (p+1)*poles_u; measured
// (bench_fit stages, 64x64 bicubic): factor + solve 0.020 s CPU (SimplicialLDLT: 0.067 s), at
// 1e6 points assembly 0.10 s, solve_near 0.005 s (2 CG iterations per coordinate; 1e5 points:
// 0.007 s with the double-precision preconditioner, 0.005 s in single).
// See also: choose_fairing.h (lambda by GCV), fit_surface.h.
#pragma once

#include "surfgrid/core/vec3.h"
#include "surfgrid/fit/point_parameters.h"
#include "surfgrid/nurbs/bspline.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <memory>
#include <vector>

namespace sg::fit {

class LeastSquaresFit {
public:
  /// Assembles N and A^T W p (the expensive part); `weights` empty = all 1.
  LeastSquaresFit(const nurbs::BSplineSurface& shape, const std::vector<Vec3>& points,
                  const PointParameters& parameters, const std::vector<double>& weights = {},
                  int threads = 0);
  ~LeastSquaresFit();

  /// Factor N + lambda W K and solve. Throws Numerical when ill-conditioned (see above).
  nurbs::BSplineSurface solve(double lambda);

  /// solve(lambda) warm-started for a system close to `previous`'s (same shape, the points moved
  /// a little: the next round of parameter correction): conjugate gradients preconditioned by
  /// `previous`'s factorization, from the poles `start`, to a residual of 1e-13 of the
  /// right-hand side; solve(lambda) when that takes over 30 iterations, the shapes differ or a
  /// pole lost its data. No factorization of its own (~2 triangular solves per iteration).
  nurbs::BSplineSurface solve_near(double lambda, const LeastSquaresFit& previous,
                                   const nurbs::BSplineSurface& start);

  /// tr(H) of the hat matrix H = A (N + lambda W K)^-1 A^T W at the last solve(): the effective
  /// number of parameters per coordinate (GCV). Exact for n <= 1500 poles, else a Hutchinson
  /// estimate with 32 fixed-seed Rademacher probes.
  double hat_trace();

  /// The least-squares fit of two scalars per point (e.g. parameter shifts) in the same spline
  /// space with the last factorization (same parameters, weights and fairing), evaluated at the
  /// points and returned in place. Cost: two basis evaluations per point and one solve.
  void smooth(std::vector<double>& a, std::vector<double>& b);

  /// sum_k w_k |S(u_k,v_k) - p_k|^2 of any surface at these points' parameters (parametric
  /// residuals).
  double weighted_residual_sum(const nurbs::BSplineSurface& surface) const;

  double weight_sum() const { return weight_sum_; }
  int pole_count() const { return n_; }
  size_t point_count() const { return points_.size(); }
  /// The smallest pivot of the last factorization over the largest (a conditioning indicator).
  double pivot_ratio() const { return pivot_ratio_; }

private:
  nurbs::BSplineSurface shape_;
  const std::vector<Vec3>& points_;
  const PointParameters& parameters_;
  std::vector<double> weights_; // a copy: callers pass temporaries ({} = all 1)
  int threads_;
  int n_ = 0;
  Vec3 centroid_;
  double weight_sum_ = 0;
  Eigen::SparseMatrix<double> normal_; // N (lower and upper)
  Eigen::MatrixX3d rhs_;               // A^T W (p - centroid)
  Eigen::SparseMatrix<double> energy_; // K, built on first use with lambda > 0
  Eigen::SparseMatrix<double> system_; // N + lambda W K of the last solve
  double lambda_ = 0;
  struct Factor;
  std::shared_ptr<Factor> factor_; // own, or borrowed from a nearby system (solve_near)
  bool own_factor_ = false;
  double pivot_ratio_ = 0;

  void build_system(double lambda);
  void factorize(double lambda);
  bool conjugate_gradients(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const;
  nurbs::BSplineSurface surface_from(const Eigen::MatrixX3d& poles) const;
};

/// Which poles' supports contain no data point (the cause of an ill-conditioned fit).
int poles_without_data(const nurbs::BSplineSurface& shape, const PointParameters& parameters);

} // namespace sg::fit
