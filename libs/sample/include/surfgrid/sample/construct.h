// Exact NURBS constructions used to build the project's own sample geometry: straight lines,
// circular arcs and surfaces of revolution.
//
// circular_arc: the arc of radius r about `center` in the plane spanned by the orthonormal
// `x_axis`, `y_axis`, from angle a0 to a1 (radians, a1 > a0, a1 - a0 <= 2 pi), as a rational
// quadratic B-spline with one segment per quarter turn or less (Piegl & Tiller 1997, A7.1). The
// parametrization is [0,1] and is not proportional to angle (rational quadratics never are).
// line_curve: the degree-1 segment a -> b on [0,1].
// revolve: the surface swept by `profile` (a 3D curve) turning about the z axis by `angle`
// (radians, 0 < angle <= 2 pi) counter-clockwise: u runs along the angle, v along the profile;
// a full turn gives periodic_u = false but a closed surface (first and last pole columns equal),
// as CAD systems write closed revolutions. Weights are products of arc and profile weights.
// Errors: throws sg::Error(Usage) on a zero radius, an empty or too-large angle.
#pragma once

#include "surfgrid/nurbs/bspline.h"

namespace sg::sample {

nurbs::BSplineCurve circular_arc(Vec3 center, Vec3 x_axis, Vec3 y_axis, double radius, double a0,
                                 double a1);
nurbs::BSplineCurve line_curve(Vec3 a, Vec3 b);
nurbs::BSplineSurface revolve(const nurbs::BSplineCurve& profile, double angle);

} // namespace sg::sample
