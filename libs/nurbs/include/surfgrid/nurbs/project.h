// Closest-point projection of a 3D point onto a NURBS surface or curve (Piegl & Tiller 1997,
// §6.1 "point inversion and projection", Eqs. (6.3)-(6.8), with second derivatives in the Newton
// matrix).
//
// project_point(surface, p): the parameters (u,v) of the surface point nearest to p, that point and
// its distance to p (model units). project_point(curve, p): likewise for t.
// Method:
// 1. Robust start (no hint, or the hinted Newton did not converge): the surface is sampled on a
//    tensor grid that covers EVERY knot span, its start (the knot, so creases are sampled) and
//    interior points: max(3, degree + 1) per span and up to 32 per direction spread over the
//    spans (max_samples caps that, but never below 2 per span). Newton starts from the local
//    minima of the sampled distance (best first; samples on a collapsed edge excluded), filled
//    up with the best other samples, at most `starts`; a start on a crease runs on both of its
//    sides. The nearest result wins, and it is never farther than the best sample.
//    Cost: the samples (~31 x 31 for a few spans) plus `starts` Newton runs (bench/nurbs).
// 2. Newton on f(u,v) = |S(u,v) - p|^2 / 2 with the full Hessian
//    [Su.Su + r.Suu, Su.Sv + r.Suv; Su.Sv + r.Suv, Sv.Sv + r.Svv], r = S - p; where that matrix is
//    not positive definite the Gauss-Newton matrix [Su.Su, Su.Sv; Su.Sv, Sv.Sv] is used. Newton
//    runs inside one crease-free box at a time (a crease: an interior knot of multiplicity >=
//    degree, where the surface is only C0), with the one-sided derivatives of that box on its
//    sides; steps are clamped to the box (a side whose gradient points outward is held fixed and
//    Newton runs in the remaining direction; a model minimum beyond a side is taken on the
//    side), periodic directions wrap; a backtracking line search keeps f from growing. Where it
//    stops on a crease, the neighbouring box's one-sided derivative (or a short probe, where
//    that derivative vanishes) decides whether f decreases across, and Newton continues there.
// 3. With a hint (u0,v0), e.g. the previous node's answer while tracking along a grid line, only
//    Newton from the hint runs (a few evaluations); the robust start is the fallback when it does
//    not converge. The hinted path finds the local minimum nearest the hint, which is the intended
//    behaviour for tracking (across a sharp ridge that may be a minimum on the other face).
//    ~0.8 us per point when tracking along a grid row (8x8 bicubic). No allocation.
// converged: the first-order condition (P&T Eq. (6.4)) holds at the answer: (S - p).S_u = 0 and
// (S - p).S_v = 0 to rounding (1e-7 |S - p| |S_u| + 1e-12 extent |S_u|) in a free direction, and
// in a direction held on a domain edge or a crease the one-sided condition (the gradient points
// out of the box, and f does not decrease into the neighbouring box). Not converging is not an
// error: the result then holds the best point found, with converged = false.
// Parameters returned lie in [first, last] (clamped) or [first, last) (periodic directions).
// Preconditions: validate() has passed. noexcept; the robust start allocates its samples.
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
