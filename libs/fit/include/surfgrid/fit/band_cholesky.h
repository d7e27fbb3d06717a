// BandCholesky: the Cholesky factor L L^T of a sparse symmetric positive definite matrix whose
// entries lie within a narrow band after a given symmetric permutation (the normal equations of a
// tensor-product spline fit: poles ordered along the shorter direction, half-bandwidth
// p + q*min(poles_u, poles_v)). The band is stored densely by columns and factored in panels of 32
// columns with Eigen's dense kernels (panel LLT, triangular solve, rank-32 update of the trailing
// triangle), so there is no symbolic analysis and no per-entry index arithmetic: on the 64x64
// bicubic normal equations ~2.5x faster than Eigen's SimplicialLDLT with AMD ordering (whose
// ordering alone was a sixth of its time), although the band holds 1.5x its fill.
// In: the matrix (both triangles or the lower one; entries above the diagonal are ignored), the
// permutation (new index of each row; empty = identity). factorize returns false and keeps no
// factor when a pivot is not positive. Out: solve_in_place(B) overwrites B (n x any) by A^-1 B.
// Deterministic: the same matrix gives the same bits (one thread; Eigen's blocking depends on the
// cache sizes of the machine only).
// Cost: n kd^2 / 2 multiply-adds to factor, 2 n kd per right-hand side to solve; memory
// n (kd + 32) doubles and as many floats.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <vector>

namespace sg::fit {

class BandCholesky {
public:
  bool factorize(const Eigen::SparseMatrix<double>& a, const std::vector<int>& permutation);
  void solve_in_place(Eigen::MatrixXd& b) const;
  /// The same in single precision (relative error ~1e-7 times the condition number): half the
  /// memory traffic of solve_in_place, for preconditioning (conjugate gradients).
  void solve_in_place_single(Eigen::MatrixXd& b) const;
  /// The smallest and largest pivot (L_ii^2) of the last successful factorization.
  double min_pivot() const { return min_pivot_; }
  double max_pivot() const { return max_pivot_; }
  int half_bandwidth() const { return kd_; }

private:
  static constexpr int kPanel = 32;
  int n_ = 0, kd_ = 0, ld_ = 0; // column c holds rows c .. c + ld_ - 1 (band, then zeros)
  std::vector<int> permutation_;
  std::vector<double> band_;
  std::vector<float> band_single_;
  double min_pivot_ = 0, max_pivot_ = 0;
  int new_index(int i) const { return permutation_.empty() ? i : permutation_[size_t(i)]; }
};

} // namespace sg::fit
