// choose_fairing: the fairing weight lambda of least_squares_fit.h by generalized cross-validation
// (Craven & Wahba 1979; Wahba 1990, "Spline Models for Observational Data", §4.3).
//
// GCV(lambda) = m * RSS(lambda) / (m - tr H(lambda))^2 with RSS the weighted parametric residual
// sum over x, y, z divided by 3 and tr H the hat-matrix trace per coordinate
// (LeastSquaresFit::hat_trace). GCV estimates the mean squared prediction error at unseen points
// without knowing the noise level; its minimiser balances noise against smoothing.
// Search: lambda = 10^e on a grid e = -12, -11, ..., 0 (13 factorizations), then golden-section in
// e over the bracket around the best grid point (10 more), in log10 lambda.
// In: an assembled LeastSquaresFit. Out: FairingChoice (lambda, the GCV value, trace, the fitted
// surface at that lambda). Errors: as LeastSquaresFit::solve (a lambda whose system is
// ill-conditioned is skipped; if all are, the Numerical error of the largest is thrown).
// Cost: ~23 factorizations and hat-trace evaluations. See also: fit_surface.h.
#pragma once

#include "surfgrid/fit/least_squares_fit.h"

namespace sg::fit {

struct FairingChoice {
  double lambda = 0;             // the chosen weight (dimensionless, see least_squares_fit.h)
  double gcv = 0;                // GCV value at lambda (model length^2)
  double trace = 0;              // effective parameters per coordinate
  int evaluations = 0;           // factorizations done
  nurbs::BSplineSurface surface; // the fit at lambda
};

FairingChoice choose_fairing(LeastSquaresFit& fit);

} // namespace sg::fit
