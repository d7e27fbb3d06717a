// thin_plate_energy: the fairing term of the fit, E = integral over [0,1]^2 of
// |S_uu|^2 + 2|S_uv|^2 + |S_vv|^2 du dv, as a quadratic form in the poles: E = sum_c P_c^T K P_c
// over the coordinates c = x, y, z.
//
// With S = sum_ij P_ij N_i(u) M_j(v), K = G2v0 (x) ... precisely, for poles a = (i,j), b = (k,l):
// K_ab = Gu22_ik Gv00_jl + 2 Gu11_ik Gv11_jl + Gu00_ik Gv22_jl, where Gd_rs_ik = integral of
// N_i^(r) N_k^(s) dt is a 1D Gram matrix of basis derivatives. Each is integrated exactly by
// (p+1)-point Gauss-Legendre quadrature per knot span (the integrand has degree <= 2p).
// In: the degrees, knot vectors and pole counts of a non-rational surface (knots clamped, any
// domain: E is over the surface's own domain). Out: K, n x n with n = poles_u * poles_v, index
// i + poles_u*j (u fastest), symmetric positive semi-definite (bilinear functions in its null
// space), in Eigen column-major sparse form. Units: model length^2 per (parameter unit)^2.
// Cost: O(n (2p+1)(2q+1)). See also: least_squares_fit.h.
#pragma once

#include "surfgrid/nurbs/bspline.h"

#include <Eigen/Sparse>

#include <vector>

namespace sg::fit {

/// 1D Gram matrix G_ik = integral of N_i^(r)(t) N_k^(s)(t) dt over the domain, dense n x n
/// (row-major, n = knots.size() - degree - 1).
std::vector<double> basis_gram_matrix(int degree, const std::vector<double>& knots, int r, int s);

Eigen::SparseMatrix<double> thin_plate_energy_matrix(const nurbs::BSplineSurface& shape);

/// E of a surface (the poles of `surface` in the quadratic form above).
double thin_plate_energy(const nurbs::BSplineSurface& surface);

} // namespace sg::fit
