// fit_surface: a non-rational B-spline patch fitted to scattered or structured points by least
// squares, the entry of sg-fit (the second stage of the pipeline, DESIGN.md; Khamayseh & Mastin
// 1996 take the CAD surface as given, this is how a scan or a legacy point grid becomes one).
//
// In: PointCloud (m points, model units; ni x nj for structured input), FitOptions, and for
// --param surface or --knots base a FitBase (a patch's surface and domain).
// Out: FitResult: the surface (degree_u x degree_v, ctrl_u x ctrl_v poles or more after
// refinement, clamped knots on [0,1], domain [0,1]^2), each point's final (u,v), its closest-point
// distance (model units), the RMS / max / mean / 95th-percentile distance after the first fit
// ("before correction") and at the end ("after"), the fairing weight used.
// Steps:
// 1. parametrize: plane_parameters.h (default for scattered points), surface_parameters.h,
//    mesh_parameters.h (CGAL), structured_parameters.h (default for structured input);
// 2. knots: fit_knots.h (uniform, data quantiles) or the base patch's own knots;
// 3. least squares with thin-plate fairing: least_squares_fit.h, thin_plate_energy.h, lambda
//    given or by GCV (choose_fairing.h);
// 4. parameter correction: the parameters are replaced by the closest-point parameters on the
//    last fit (point_distances.h, Newton), or, for plane and grid-line parameters when the
//    residuals are mostly noise, moved by the smoothed and shrunk shift to them (the raw feet
//    chase the noise; fit_surface.cpp, docs/tools/sg-fit.md), and the fit repeated, at most
//    `iterations` times, until the RMS distance improves by less than 1e-4 relative (a worse fit
//    is never kept);
// 5. --robust: iteratively reweighted least squares (robust_weights.h) interleaved with step 4,
//    until the weights change by less than 1e-3 or `robust_iterations` rounds; the parameters
//    are corrected in every round (unless iterations = 0);
// 6. --tolerance: while the max distance exceeds it and the net is below max_ctrl, a knot is
//    inserted at the middle of every span (per direction) holding a distance above it, and steps
//    3-5 repeat (from the initial parameters when they are a smooth map: plane, grid lines).
// Errors: BadInput (exit 2): fewer points than poles; all points coincident or collinear; bad
// degrees or net sizes; --param surface without a base. Numerical (exit 4): an ill-conditioned
// system without fairing (the message advises --fair, fewer poles, --knots data).
// Cost: dominated by steps 3-4, O(m (p+1)^2 (q+1)^2) per fit and a few surface evaluations per
// point per projection, both parallel over `threads`; the points are processed in the order of
// their initial knot-span cells (sorted once, results returned in input order). A correction
// round = one assembly, a warm-started solve (least_squares_fit.h solve_near) and a converged
// closest-point projection (needed anyway for the distances it reports).
// Progress: options.on_progress is called after every fit (FitProgress).
// See also: fit_report.h (patch file, residuals, JSON summary), docs/tools/sg-fit.md.
#pragma once

#include "surfgrid/fit/point_distances.h"
#include "surfgrid/fit/read_points.h"
#include "surfgrid/fit/robust_weights.h"
#include "surfgrid/nurbs/bspline.h"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace sg::fit {

enum class Parametrization { Auto, Plane, Surface, Mesh, Chord, Centripetal, Uniform };
enum class KnotPlacement { Uniform, Data, Base };

/// What fit_surface reports after every fit (FitOptions::on_progress), e.g. for a progress line.
struct FitProgress {
  int fits = 0;                 // least-squares fits done so far
  int corrections = 0;          // parameter corrections accepted so far
  int robust_rounds = 0;        // IRLS rounds so far
  int refinements = 0;          // knot-insertion rounds so far
  int poles_u = 0, poles_v = 0; // the current net
  double rms = 0, max = 0;      // closest-point distances of the last fit (model units)
  double seconds = 0;           // since fit_surface began
};

struct FitOptions {
  int degree_u = 3, degree_v = 3;                // --degree 3x3
  int ctrl_u = 24, ctrl_v = 24;                  // --ctrl 24x24 (poles per direction)
  Parametrization param = Parametrization::Auto; // --param; Auto: plane, or chord if structured
  KnotPlacement knots = KnotPlacement::Uniform;  // --knots uniform|data|base
  double fair = 0;                      // --fair LAMBDA (dimensionless, least_squares_fit.h)
  bool fair_auto = false;               // --fair auto: lambda by GCV
  int iterations = 3;                   // --iterations: parameter corrections at most
  RobustLoss robust = RobustLoss::None; // --robust [huber|tukey]
  int robust_iterations = 30;           // IRLS rounds at most
  double tolerance = NAN;               // --tolerance T (model units); NaN = no refinement
  int max_ctrl_u = 0, max_ctrl_v = 0;   // --max-ctrl; 0 = 4x ctrl, at most 256
  bool signed_distances = false;        // also compute signed distances (for --residuals)
  int threads = 0;                      // --threads; 0 = all cores
  std::string source;                   // the input's name in messages
  std::function<void(const FitProgress&)> on_progress; // called after every fit; may be empty
};

struct FitBase {
  nurbs::BSplineSurface surface;
  double u_min = 0, u_max = 1, v_min = 0, v_max = 1; // the patch domain
};

struct FitResult {
  nurbs::BSplineSurface surface;   // domain [0,1]^2
  PointParameters parameters;      // final (u,v) per point = closest-point parameters on `surface`
  ClosestPoints closest;           // distances to `surface` (signed if asked)
  std::vector<double> weights;     // robust weights (m), empty without --robust
  ErrorStats before;               // distances after the first fit (before parameter correction)
  ErrorStats after;                // distances of the final surface
  std::vector<ErrorStats> history; // after each accepted fit
  double lambda = 0;               // fairing weight used
  bool lambda_auto = false;
  double gcv = NAN;               // GCV value at lambda (auto only)
  int corrections = 0;            // parameter corrections accepted
  bool smooth_correction = false; // corrections by the smoothed shift (noisy data), not the feet
  int robust_rounds = 0;          // IRLS rounds done
  double robust_scale = 0;        // last robust scale (model units)
  int refinements = 0;            // knot-insertion rounds
  std::string parametrization;    // "plane", "surface", "mesh", "chord", "centripetal", "uniform"
  std::string knot_placement;     // "uniform", "data", "base"
  double size = 0;                // diagonal of the points' bounding box (model units)
  double pivot_ratio = 0;         // conditioning indicator of the last factorization
};

FitResult fit_surface(const PointCloud& cloud, const FitOptions& options,
                      const FitBase* base = nullptr);

} // namespace sg::fit
