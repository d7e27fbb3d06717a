#include "surfgrid/fit/fit_knots.h"
#include "surfgrid/fit/thin_plate_energy.h"

#include <Eigen/Dense>
#include <catch2/catch.hpp>

using namespace sg;
using namespace sg::fit;

namespace {

// Coefficients of t, t^2 in a degree-p B-spline basis: the blossoms (polar forms) at the knots
// t_{i+1..i+p}: mean of them for t, mean of their pairwise products for t^2.
double blossom1(const std::vector<double>& k, int i, int p) {
  double s = 0;
  for (int r = 1; r <= p; ++r) s += k[i + r];
  return s / p;
}
double blossom2(const std::vector<double>& k, int i, int p) {
  double s = 0;
  int n = 0;
  for (int r = 1; r <= p; ++r)
    for (int t = r + 1; t <= p; ++t) s += k[i + r] * k[i + t], ++n;
  return s / n;
}

nurbs::BSplineSurface shape(int p, int q, int nu, int nv, bool data) {
  nurbs::BSplineSurface s;
  s.degree_u = p, s.degree_v = q, s.poles_u = nu, s.poles_v = nv;
  s.knots_u = data ? data_knots(p, nu, {0.0, 0.01, 0.02, 0.05, 0.2, 0.4, 0.9, 0.95, 1.0, 0.03})
                   : uniform_knots(p, nu);
  s.knots_v = uniform_knots(q, nv);
  s.poles.resize(size_t(nu) * nv);
  return s;
}

} // namespace

TEST_CASE("thin_plate_energy is exact for quadratic surfaces", "[fit]") {
  for (bool data : {false, true}) {
    nurbs::BSplineSurface s = shape(3, 2, 7, 5, data);
    // S = (u, v, a u^2 + b u v + c v^2): E = 4a^2 + 2b^2 + 4c^2.
    const double a = 0.7, b = -1.3, c = 2.1;
    for (int j = 0; j < s.poles_v; ++j)
      for (int i = 0; i < s.poles_u; ++i) {
        const double u1 = blossom1(s.knots_u, i, 3), u2 = blossom2(s.knots_u, i, 3);
        const double v1 = blossom1(s.knots_v, j, 2), v2 = blossom2(s.knots_v, j, 2);
        s.pole(i, j) = {u1, v1, a * u2 + b * u1 * v1 + c * v2};
      }
    // P^T K P sums terms ~(poles/span)^3 that cancel to E: 1e-9 is rounding, not quadrature.
    CHECK(thin_plate_energy(s) == Approx(4 * a * a + 2 * b * b + 4 * c * c).epsilon(1e-9));
  }
}

TEST_CASE("thin_plate_energy vanishes on bilinear surfaces and is positive semi-definite",
          "[fit]") {
  nurbs::BSplineSurface s = shape(3, 3, 6, 6, false);
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i) {
      const double u = blossom1(s.knots_u, i, 3), v = blossom1(s.knots_v, j, 3);
      s.pole(i, j) = {u, v, 1 + 2 * u - 3 * v + 5 * u * v};
    }
  // Bilinear: S_uu = S_vv = 0 but S_uv = 5 in z: E = 2 * 25.
  CHECK(thin_plate_energy(s) == Approx(50).epsilon(1e-9));
  Eigen::SparseMatrix<double> k = thin_plate_energy_matrix(s);
  CHECK((Eigen::MatrixXd(k) - Eigen::MatrixXd(k).transpose()).cwiseAbs().maxCoeff() < 1e-12);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig{Eigen::MatrixXd(k)};
  CHECK(eig.eigenvalues().minCoeff() > -1e-9 * eig.eigenvalues().maxCoeff());
  // Null space: 1, u, v (affine functions); u v is not in it.
  int zero = 0;
  for (int i = 0; i < eig.eigenvalues().size(); ++i)
    zero += eig.eigenvalues()(i) < 1e-9 * eig.eigenvalues().maxCoeff();
  CHECK(zero == 3);
}

TEST_CASE("data_knots follow the data and keep spans open", "[fit]") {
  std::vector<double> t;
  for (int k = 0; k < 1000; ++k)
    t.push_back(k < 900 ? 0.1 * k / 900.0 : 0.1 + 0.9 * (k - 900) / 100.0);
  std::vector<double> k = data_knots(3, 10, t);
  REQUIRE(k.size() == 14);
  CHECK(k[4] < 0.1); // most data in [0, 0.1]: the first interior knots crowd there
  for (size_t i = 3; i + 1 < 11; ++i) CHECK(k[i + 1] - k[i] >= 1.0 / (20 * 7) * (1 - 1e-9));
  CHECK(uniform_knots(3, 10)[5] == Approx(2.0 / 7));
}
