// fit_knots: clamped knot vectors on [0,1] for a least-squares fit with n poles of degree p.
//
// uniform_knots: interior knots k/(n-p), k = 1..n-p-1. Out: n+p+1 knots.
// data_knots: interior knots at quantiles of the data parameters t (the scattered-data analogue of
// Piegl & Tiller 1997, Eq. (9.69), which places each knot so that every span holds about the same
// number of parameters); spans narrower than 1/(20(n-p)) are widened by blending with the uniform
// vector, so that no span is empty of data or nearly zero-length.
// Preconditions: 1 <= p, n >= p+1; t in [0,1] (any count; empty gives the uniform vector).
// noexcept apart from allocation. Cost O(|t| log |t|).
#pragma once

#include <vector>

namespace sg::fit {

std::vector<double> uniform_knots(int degree, int pole_count);
std::vector<double> data_knots(int degree, int pole_count, std::vector<double> t);

/// Insert `t` into a clamped knot vector (keeping it sorted); the caller adds one pole.
void insert_knot(std::vector<double>& knots, double t);

} // namespace sg::fit
