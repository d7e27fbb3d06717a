// Closest-point projection of a 3D point onto a NURBS surface or curve (Piegl & Tiller 1997,
// §6.1 "point inversion and projection", Eqs. (6.3)-(6.8), with second derivatives in the Newton
// matrix).
//
// project_point(surface, p): the parameters (u,v) of the surface point nearest to p, that point and
// its distance to p (model units). project_point(curve, p): likewise for t.
// Method:
// 1. Robust start (no hint, or the hinted Newton did not converge): the surface is sampled on a
//    coarse tensor grid (Greville abscissae and the midpoints between them, at least 8 and at most
//    `max_samples` per direction); Newton starts from the best few samples and the nearest result
//    wins. Cost: up to max_samples^2 point evaluations plus `starts` Newton runs; ~13 us for an
//    8x8 bicubic (bench/nurbs; OCCT's GeomAPI_ProjectPointOnSurf: ~90 us).
// 2. Newton on f(u,v) = |S(u,v) - p|^2 / 2 with the full Hessian
//    [Su.Su + r.Suu, Su.Sv + r.Suv; Su.Sv + r.Suv, Sv.Sv + r.Svv], r = S - p; where that matrix is
//    not positive definite the Gauss-Newton matrix [Su.Su, Su.Sv; Su.Sv, Sv.Sv] is used. Each step
//    is clamped to the domain (a bound whose gradient points outward is held fixed and Newton runs
//    in the remaining direction), periodic directions wrap; a backtracking line search keeps f from
//    growing.
// 3. With a hint (u0,v0), e.g. the previous node's answer while tracking along a grid line, only
//    Newton from the hint runs (a few evaluations); the robust start is the fallback when it does
//    not converge. The hinted path finds the local minimum nearest the hint, which is the intended
//    behaviour for tracking. ~0.8 us per point when tracking along a grid row (8x8 bicubic).
// converged: the last Newton step moved less than parameter_tolerance times the domain width, or
// (near a collapsed edge, where a parameter is ill-conditioned) moved the point by less than
// parameter_tolerance times the surface extent |S_u| du + |S_v| dv, or no step could lower the
// distance and the gradient is at rounding level. Not converging is not an error: the
// result then holds the best point found, with converged = false.
// Parameters returned lie in [first, last] (clamped) or [first, last) (periodic directions).
// Preconditions: validate() has passed. noexcept, no allocation on the hinted path.
// See also: evaluate.h (evaluate_surface), basis.h (wrap_parameter).
#pragma once

#include "surfgrid/nurbs/bspline.h"

#include <limits>

namespace sg::nurbs {

struct ProjectOptions {
  int max_iterations = 50;            // Newton iterations per start
  double parameter_tolerance = 1e-14; // converged when a step is below this x domain width
  int max_samples = 64;               // cap on coarse samples per direction for the robust start
  int starts = 8;                     // Newton runs from this many samples (robust start, <= 8)
};

struct SurfaceProjection {
  double u = std::numeric_limits<double>::quiet_NaN(); // parameter of the nearest point
  double v = std::numeric_limits<double>::quiet_NaN();
  Vec3 point;                                                // S(u,v), model units
  double distance = std::numeric_limits<double>::infinity(); // |S(u,v) - p|, model units
  bool converged = false;                                    // Newton met the tolerance
  int iterations = 0;                                        // Newton iterations, all starts
};

struct CurveProjection {
  double t = std::numeric_limits<double>::quiet_NaN();       // parameter of the nearest point
  Vec3 point;                                                // C(t), model units
  double distance = std::numeric_limits<double>::infinity(); // |C(t) - p|, model units
  bool converged = false;                                    // Newton met the tolerance
  int iterations = 0;                                        // Newton iterations, all starts
};

/// Robust projection (coarse sampling, then Newton).
SurfaceProjection project_point(const BSplineSurface& surface, Vec3 p,
                                const ProjectOptions& options = {}) noexcept;
/// Hinted projection for tracking: Newton from (u0,v0), robust start only if that fails.
SurfaceProjection project_point(const BSplineSurface& surface, Vec3 p, double u0, double v0,
                                const ProjectOptions& options = {}) noexcept;

CurveProjection project_point(const BSplineCurve& curve, Vec3 p,
                              const ProjectOptions& options = {}) noexcept;
CurveProjection project_point(const BSplineCurve& curve, Vec3 p, double t0,
                              const ProjectOptions& options = {}) noexcept;

} // namespace sg::nurbs
