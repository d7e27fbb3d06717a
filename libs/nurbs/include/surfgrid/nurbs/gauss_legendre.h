// gauss_legendre: the n-point Gauss-Legendre rule on [-1, 1] (exact for polynomials of degree
// 2n - 1), for arc lengths (nurbs/arc_length.h) and the fitting's Gram matrices (libs/fit).
//
// Nodes by Newton on the Legendre polynomial P_n from the Chebyshev guess (accurate to rounding;
// Golub-Welsch would need an eigensolver, a table would be n hand-typed constants per rule),
// weights 2 / ((1 - x^2) P_n'(x)^2). Nodes in decreasing order. Cost: O(n^2) per rule.
#pragma once

#include <vector>

namespace sg::nurbs {

struct GaussLegendreRule {
  std::vector<double> x, w;
};

GaussLegendreRule gauss_legendre(int n);

} // namespace sg::nurbs
