// Knot insertion (Boehm 1980; Piegl & Tiller 1997, Eq. (5.15) and A5.1 for curves, A5.3 for
// surfaces): the same shape with one more knot, and one more pole per inserted knot.
//
// insert_knot(curve, t, times): t inserted `times` times (in homogeneous coordinates P*w, w, so
// rational shapes are unchanged too). insert_knot_u / insert_knot_v do the same for every row /
// column of a surface's poles.
// Periodic directions stay periodic: t is inserted once per period (the unwrapped knot vector keeps
// its period structure, bspline.h) and the new poles are computed cyclically, so the last `degree`
// poles still repeat the first ones. Inserting t and t + period is the same operation.
// In: t in the open domain (first, last) for open directions, anywhere for periodic ones (wrapped
// into [first, last)); times >= 1. Out: the new shape; its domain is unchanged, and it evaluates
// to the same points and derivatives to rounding (~1e-16 relative per insertion).
// Errors: sg::Error(BadInput) when t is outside the open domain of an open direction, or when
// the resulting multiplicity would exceed the degree.
// Preconditions: validate() has passed. Cost: O(poles) per insertion (surfaces: per row).
// See also: bspline.h (the unwrapped periodic convention), evaluate.h.
#pragma once

#include "surfgrid/nurbs/bspline.h"

namespace sg::nurbs {

BSplineCurve insert_knot(const BSplineCurve& curve, double t, int times = 1);
BSplineSurface insert_knot_u(const BSplineSurface& surface, double u, int times = 1);
BSplineSurface insert_knot_v(const BSplineSurface& surface, double v, int times = 1);

} // namespace sg::nurbs
