#include "surfgrid/fit/thin_plate_energy.h"

#include "surfgrid/nurbs/basis.h"
#include "surfgrid/nurbs/gauss_legendre.h"

#include <cmath>

namespace sg::fit {
namespace {} // namespace

std::vector<double> basis_gram_matrix(int p, const std::vector<double>& knots, int r, int s) {
  const int n = int(knots.size()) - p - 1;
  std::vector<double> g(size_t(n) * n, 0.0);
  const nurbs::GaussLegendreRule rule = nurbs::gauss_legendre(p + 1);
  const std::vector<double>&gx = rule.x, &gw = rule.w;
  std::vector<double> ders(size_t(3) * (p + 1));
  for (int span = p; span < n; ++span) {
    const double a = knots[span], b = knots[span + 1];
    if (!(b > a)) continue;
    for (size_t q = 0; q < gx.size(); ++q) {
      const double t = 0.5 * (a + b) + 0.5 * (b - a) * gx[q];
      const double wq = 0.5 * (b - a) * gw[q];
      nurbs::basis_derivatives(p, knots, span, t, 2, ders.data());
      for (int i = 0; i <= p; ++i)
        for (int k = 0; k <= p; ++k)
          g[size_t(span - p + i) * n + (span - p + k)] +=
              wq * ders[r * (p + 1) + i] * ders[s * (p + 1) + k];
    }
  }
  return g;
}

Eigen::SparseMatrix<double> thin_plate_energy_matrix(const nurbs::BSplineSurface& shape) {
  const int p = shape.degree_u, q = shape.degree_v, nu = shape.poles_u, nv = shape.poles_v;
  const auto u00 = basis_gram_matrix(p, shape.knots_u, 0, 0);
  const auto u11 = basis_gram_matrix(p, shape.knots_u, 1, 1);
  const auto u22 = basis_gram_matrix(p, shape.knots_u, 2, 2);
  const auto v00 = basis_gram_matrix(q, shape.knots_v, 0, 0);
  const auto v11 = basis_gram_matrix(q, shape.knots_v, 1, 1);
  const auto v22 = basis_gram_matrix(q, shape.knots_v, 2, 2);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(size_t(nu) * nv * (2 * p + 1) * (2 * q + 1));
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i)
      for (int l = std::max(0, j - q); l <= std::min(nv - 1, j + q); ++l)
        for (int k = std::max(0, i - p); k <= std::min(nu - 1, i + p); ++k) {
          const size_t ik = size_t(i) * nu + k, jl = size_t(j) * nv + l;
          const double value = u22[ik] * v00[jl] + 2 * u11[ik] * v11[jl] + u00[ik] * v22[jl];
          entries.emplace_back(i + nu * j, k + nu * l, value);
        }
  Eigen::SparseMatrix<double> k(nu * nv, nu * nv);
  k.setFromTriplets(entries.begin(), entries.end());
  return k;
}

double thin_plate_energy(const nurbs::BSplineSurface& surface) {
  const Eigen::SparseMatrix<double> k = thin_plate_energy_matrix(surface);
  const int n = surface.poles_u * surface.poles_v;
  Eigen::MatrixX3d p(n, 3);
  for (int a = 0; a < n; ++a)
    p.row(a) << surface.poles[a].x, surface.poles[a].y, surface.poles[a].z;
  return (p.transpose() * (k * p)).trace();
}

} // namespace sg::fit
