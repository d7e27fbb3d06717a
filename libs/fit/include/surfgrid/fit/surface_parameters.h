// surface_parameters: (u,v) of points by closest-point projection onto a given patch (--param
// surface --base PATCHES --patch N).
//
// In: m points (model units), the base surface and the domain [u_min,u_max]x[v_min,v_max] to map
// onto the fit domain. Out: PointParameters, (u - u_min)/(u_max - u_min) etc.; with
// `fit_bounding_box` the bounding box of the projected parameters is mapped onto [0,1]^2 instead
// (points covering part of the base then still fill the fit domain).
// Projection: nurbs::project_point (robust start for the first point of each block, then hinted by
// the previous point, with the robust start as fallback), Piegl & Tiller §6.1.
// Errors: none beyond those of project_point (none: an unconverged projection keeps its best
// point). Cost: one robust projection per block plus a few Newton steps per point; parallel over
// blocks
// (`threads`, 0 = all cores); the result does not depend on the thread count.
// See also: nurbs/project.h, fit_surface.h.
#pragma once

#include "surfgrid/fit/point_parameters.h"
#include "surfgrid/nurbs/bspline.h"

#include <vector>

namespace sg::fit {

PointParameters surface_parameters(const std::vector<Vec3>& points,
                                   const nurbs::BSplineSurface& base, double u_min, double u_max,
                                   double v_min, double v_max, bool fit_bounding_box,
                                   int threads = 0);

} // namespace sg::fit
