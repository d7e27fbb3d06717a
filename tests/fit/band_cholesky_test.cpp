#include "surfgrid/fit/band_cholesky.h"

#include <catch2/catch.hpp>

#include <random>
#include <vector>

using namespace sg::fit;

namespace {

// The normal-equation pattern of a nu x nv net of degree p x q (pole a = i + nu j), symmetric
// positive definite: random couplings within the stencil, a dominant diagonal.
Eigen::SparseMatrix<double> net_matrix(int nu, int nv, int p, int q, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> coupling(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> entries;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i)
      for (int dj = 0; dj <= q; ++dj)
        for (int di = -p; di <= p; ++di) {
          const int i2 = i + di, j2 = j + dj;
          if (i2 < 0 || i2 >= nu || j2 >= nv || (dj == 0 && di <= 0)) continue;
          const double value = coupling(random);
          entries.emplace_back(i + nu * j, i2 + nu * j2, value);
          entries.emplace_back(i2 + nu * j2, i + nu * j, value);
        }
  for (int a = 0; a < nu * nv; ++a) entries.emplace_back(a, a, double((2 * p + 1) * (2 * q + 1)));
  Eigen::SparseMatrix<double> m(nu * nv, nu * nv);
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

} // namespace

TEST_CASE("BandCholesky solves like a dense factorization, with and without a permutation",
          "[fit]") {
  // 70 x 9 poles: numbered along v first the half-bandwidth is 3 + 3*9 = 30, not 3 + 3*70.
  const int nu = 70, nv = 9, n = nu * nv;
  const Eigen::SparseMatrix<double> a = net_matrix(nu, nv, 3, 3, 7);
  std::vector<int> along_v(static_cast<size_t>(n));
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) along_v[size_t(i + nu * j)] = j + nv * i;
  const Eigen::MatrixXd dense = Eigen::MatrixXd(a);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 3), many = Eigen::MatrixXd::Random(n, 40);
  const Eigen::MatrixXd x = dense.llt().solve(b), x_many = dense.llt().solve(many);
  for (const std::vector<int>& permutation : {std::vector<int>{}, along_v}) {
    BandCholesky chol;
    REQUIRE(chol.factorize(a, permutation));
    CHECK(chol.half_bandwidth() == (permutation.empty() ? 3 + 3 * nu : 3 + 3 * nv));
    Eigen::MatrixXd y = b, y_many = many;
    chol.solve_in_place(y);
    chol.solve_in_place(y_many);
    CHECK((y - x).cwiseAbs().maxCoeff() < 1e-12 * x.cwiseAbs().maxCoeff());
    CHECK((y_many - x_many).cwiseAbs().maxCoeff() < 1e-12 * x_many.cwiseAbs().maxCoeff());
    // Pivots L_ii^2 = a_ii - (the squares left of the diagonal): positive, at most a_ii.
    CHECK(chol.min_pivot() > 0);
    CHECK(chol.max_pivot() <= dense.diagonal().maxCoeff());
  }
}

TEST_CASE("BandCholesky refuses a matrix with a zero row (a pole without data)", "[fit]") {
  Eigen::SparseMatrix<double> a = net_matrix(12, 12, 3, 3, 8);
  for (int k = 0; k < a.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, k); it; ++it)
      if (it.row() == 50 || it.col() == 50) it.valueRef() = 0;
  BandCholesky chol;
  CHECK_FALSE(chol.factorize(a, {}));
}
