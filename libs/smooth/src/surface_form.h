// Private to libs/smooth: Gauss-Seidel sweeps on the surface form of (3.20)-(3.21), the last retry
// of elliptic_smooth (docs/method.md "The surface form: a singular point of the parametrization").
//
// The same continuous system in another discretization: the central differences are taken of
// the nodes' points x = S(u,v) in space, not of (u,v), and the equation is the tangential part of
//   g22 (x_xixi + P x_xi) - 2 g12 x_xieta + g11 (x_etaeta + Q x_eta) = 0,
// written in (u,v) components by the surface metric at the node: R = G^-1 [S_u.D, S_v.D] with
// G = [ḡ11 ḡ12; ḡ12 ḡ22]. With x = S(u(ξ,η), v(ξ,η)) the tangential part of the surface's second
// derivatives in x_ξξ ... is exactly the term J² Δ2 of (3.20)-(3.21), so no Beltramian is
// evaluated: the discrete operator does not see how the surface is parametrized, only where the
// nodes are in space. Its Newton step on the centre node is R / (2 (g11 + g22)).
// Controls: none, boundary (the sides' arc length: the same in either form) or the initial
// grid's, solved for in this form (then clamped and smoothed as control_functions() does; the
// default blend gives way to them, as in the other retries).
// Orthogonal sides slide every 10th sweep (sliding_sides.h slide(): the foot of the perpendicular
// from the interior neighbour, bounded), until the residual is below 1e-6 (the slides' floor is
// ~1e-7); then they stay and the sweeps finish the interior.
// Applies to grids without a seam, a degenerate side or a controlled (dirichlet-orthogonal) side,
// without given controls. Single-threaded, lexicographic.
#pragma once

#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/smooth/elliptic_smooth.h"

#include <string>

namespace sg::smooth::detail {

/// Whether surface_form_sweeps() can solve `grid` with `opt` (see above).
bool surface_form_applies(const io::Grid& grid, const EllipticOptions& opt);

/// Up to opt.max_iterations sweeps (> 0) from `initial`; stops at opt.tolerance (relative to the
/// start's residual), on divergence (non-finite or 1e6 x the start's), or on stagnation (no 1%
/// gain in 3000 sweeps). The result's grid has x, y, z evaluated and its fold report filled.
EllipticResult surface_form_sweeps(const io::Patch& patch, const io::Grid& initial,
                                   const EllipticOptions& opt);

/// Empty if `grid` is not worse than `start` by issue 16's measure (max equiangle skew above 1.05 x
/// the start's + 0.01, or min scaled Jacobian below the start's / 1.05 - 0.01; cells with a
/// collapsed edge left out, quality::cell_metrics), else what is worse, in a phrase. The last
/// retry's result must pass it: a retry is there to deliver a converged grid not worse than its
/// start, and one that is worse leaves the run refused.
std::string worse_than_start(const io::Grid& start, const io::Grid& grid);

} // namespace sg::smooth::detail
