// extend_surface (internal to libs/cad): widen a B-spline surface's domain exactly, by
// continuing its end spans' polynomials (in homogeneous coordinates, so a rational conic stays
// the same conic).
//
// Why: trimming curves of real files run a little outside the surface's domain (up to 1e-3 of
// the parameter range in hammer_occt.igs, tube_rev_sw.igs); OpenCASCADE evaluates a B-spline
// there by continuing its end polynomial, while nurbs::evaluate_surface clamps, which put
// boundary points up to 7e-3 mm off their edges. Extending the surface makes both agree.
// Method: the new end knots a' (p+1 times) replace a, and the p+1 end poles become the blossom
// of the end span's polynomial at the new knot windows (Ramshaw's blossoming; Piegl & Tiller
// §5.6 does the same for knot removal and degree elevation): P'_i = f(a' x (p-i),
// t_{p+1}..t_{p+i}). Only clamped, non-periodic directions are extended; a direction is left alone
// when the extension would make a weight <= 0. Returns true when the surface changed. noexcept
// apart from allocation.
#pragma once

#include "surfgrid/nurbs/bspline.h"

namespace sg::cad {

bool extend_surface(nurbs::BSplineSurface& surface, double u_lo, double u_hi, double v_lo,
                    double v_hi);

} // namespace sg::cad
