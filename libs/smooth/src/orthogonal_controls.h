// Private to libs/smooth: Dirichlet-orthogonal sides (--bc SIDE=dirichlet-orthogonal:SPACING), by
// boundary control functions. At each side node (3.20)-(3.21) is solved for (P,Q) with the
// derivatives the grid should have there: along the side as it is, across it the spacing times
// the inward unit normal in the tangent plane, the second derivative across from Sorenson's
// one-sided formula (GRAPE, 1980). The values are relaxed, fed back by the first cell's spacing
// and angle errors, and decay into the interior as exp(-decay x index distance).
#pragma once

#include "elliptic_level.h"
#include "side_walk.h"

#include "surfgrid/smooth/elliptic_smooth.h"

#include <vector>

namespace sg::smooth::detail {

struct OrthogonalControlSide {
  SideWalk walk;
  double spacing = 0;
  std::vector<double> p, q;     // relaxed boundary values per side node
  std::vector<double> feedback; // integral of the first-spacing error, per side node
  int updates = 0;              // how many updates so far (the relaxation decays with it)
  // The integral of the first cell's tangential lean (its angle error), per side node.
  std::vector<double> feedback_along;
};

/// A side of the fine level with the first spacing `spacing`, its controls 0.
OrthogonalControlSide make_control_side(const SideWalk& walk, double spacing);

// Stability: the direct solution for (P,Q) jumps with the interior it is computed from, and full
// updates fed back into a grid that has not settled fold it. So |P|, |Q| <= kControlLimit per
// index step (a first spacing halved within ~2 cells needs ~0.35), an update moves them by at most
// kControlStep, and the relaxation decays as kControlDecay^updates so that the controls settle
// (below kControlSettled) and the grid then converges for fixed P, Q.
constexpr double kControlLimit = 0.5, kControlStep = 0.05, kControlDecay = 0.99;
constexpr double kControlSettled = 1e-4;

/// The relaxation of the side's next update (EllipticOptions::boundary_relaxation, decayed).
double control_relaxation(const OrthogonalControlSide& side, const EllipticOptions& opt);

/// One relaxed update of the side's boundary controls from the fine level as it is (none once
/// settled; the count of updates goes on).
void update_orthogonal_control(OrthogonalControlSide& side, const Level& fine,
                               const SurfaceSampler& sampler, const EllipticOptions& opt);

/// P, Q of every level: the base controls plus the sides' boundary controls decaying into the
/// fine level as exp(-decay depth), the coarse levels' from the fine ones (x2 per index step).
void apply_controls(std::vector<Level>& levels, const std::vector<double>& base_p,
                    const std::vector<double>& base_q,
                    const std::vector<OrthogonalControlSide>& sides, double decay);

} // namespace sg::smooth::detail
