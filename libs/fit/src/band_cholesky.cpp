#include "surfgrid/fit/band_cholesky.h"

#include <algorithm>
#include <cmath>

namespace sg::fit {

namespace {
using Strided = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
} // namespace

// With column c stored from row c at band_[c * ld_], entry (r, c) sits at c * (ld_ - 1) + r:
// any block whose entries lie within ld_ - 1 below the diagonal is a plain column-major matrix
// with outer stride ld_ - 1 (its part above the diagonal aliases other columns and is not read).
bool BandCholesky::factorize(const Eigen::SparseMatrix<double>& a,
                             const std::vector<int>& permutation) {
  n_ = int(a.rows());
  permutation_ = permutation;
  kd_ = 0;
  for (int k = 0; k < a.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, k); it; ++it)
      kd_ = std::max(kd_, std::abs(new_index(int(it.row())) - new_index(int(it.col()))));
  kd_ = std::min(kd_, std::max(0, n_ - 1));
  ld_ = kd_ + kPanel;
  band_.assign(size_t(n_) * size_t(ld_), 0.0);
  band_single_.clear();
  for (int k = 0; k < a.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, k); it; ++it) {
      const int r = new_index(int(it.row())), c = new_index(int(it.col()));
      if (r >= c) band_[size_t(c) * ld_ + size_t(r - c)] = it.value();
    }
  min_pivot_ = INFINITY, max_pivot_ = 0;
  Eigen::MatrixXd panel;
  for (int k = 0; k < n_; k += kPanel) {
    const int w = std::min(kPanel, n_ - k), h = std::min(w + kd_, n_ - k), t = h - w;
    // The panel (rows k .. k+h-1, columns k .. k+w-1) in a dense copy: below the band it is 0.
    panel.setZero(h, w);
    for (int c = 0; c < w; ++c)
      for (int r = c; r < std::min(h, c + kd_ + 1); ++r)
        panel(r, c) = band_[size_t(k + c) * ld_ + size_t(r - c)];
    auto diagonal = panel.topRows(w);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(diagonal);
    if (llt.info() != Eigen::Success) {
      band_.clear();
      return false;
    }
    for (int c = 0; c < w; ++c) {
      const double pivot = diagonal(c, c) * diagonal(c, c);
      min_pivot_ = std::min(min_pivot_, pivot), max_pivot_ = std::max(max_pivot_, pivot);
    }
    if (t > 0) {
      auto below = panel.bottomRows(t);
      diagonal.triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(below);
      Strided trailing(&band_[size_t(k + w) * ld_], t, t, Eigen::OuterStride<>(ld_ - 1));
      trailing.triangularView<Eigen::Lower>() -= below * below.transpose();
    }
    for (int c = 0; c < w; ++c)
      for (int r = c; r < std::min(h, c + kd_ + 1); ++r)
        band_[size_t(k + c) * ld_ + size_t(r - c)] = panel(r, c);
  }
  if (!(min_pivot_ > 0)) {
    band_.clear();
    return false;
  }
  band_single_.assign(band_.begin(), band_.end());
  return true;
}

namespace {

// L y = b, then L^T x = y, panel by panel; x in the band's numbering.
template <class T>
void substitute(const std::vector<T>& band, int n, int kd, int ld,
                Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& x) {
  using Map =
      Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>, 0, Eigen::OuterStride<>>;
  const Eigen::OuterStride<> stride(ld - 1);
  const int panel = ld - kd;
  auto diagonal = [&](int k, int w) { return Map(&band[size_t(k) * ld], w, w, stride); };
  auto below = [&](int k, int w, int t) {
    return Map(&band[size_t(k) * ld + size_t(w)], t, w, stride);
  };
  for (int k = 0; k < n; k += panel) { // L y = b
    const int w = std::min(panel, n - k), t = std::min(w + kd, n - k) - w;
    diagonal(k, w).template triangularView<Eigen::Lower>().solveInPlace(x.middleRows(k, w));
    if (t > 0) x.middleRows(k + w, t).noalias() -= below(k, w, t) * x.middleRows(k, w);
  }
  for (int k = (n - 1) / panel * panel; k >= 0; k -= panel) { // L^T x = y
    const int w = std::min(panel, n - k), t = std::min(w + kd, n - k) - w;
    if (t > 0) x.middleRows(k, w).noalias() -= below(k, w, t).transpose() * x.middleRows(k + w, t);
    diagonal(k, w).transpose().template triangularView<Eigen::Upper>().solveInPlace(
        x.middleRows(k, w));
  }
}

} // namespace

void BandCholesky::solve_in_place(Eigen::MatrixXd& b) const {
  if (n_ == 0) return;
  Eigen::MatrixXd x(b.rows(), b.cols());
  for (int i = 0; i < n_; ++i) x.row(new_index(i)) = b.row(i);
  substitute(band_, n_, kd_, ld_, x);
  for (int i = 0; i < n_; ++i) b.row(i) = x.row(new_index(i));
}

void BandCholesky::solve_in_place_single(Eigen::MatrixXd& b) const {
  if (n_ == 0) return;
  Eigen::MatrixXf x(b.rows(), b.cols());
  for (int i = 0; i < n_; ++i) x.row(new_index(i)) = b.row(i).cast<float>();
  substitute(band_single_, n_, kd_, ld_, x);
  for (int i = 0; i < n_; ++i) b.row(i) = x.row(new_index(i)).cast<double>();
}

} // namespace sg::fit
