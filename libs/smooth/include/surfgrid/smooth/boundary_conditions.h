// Boundary conditions of the elliptic smoother, one per grid side, and the parser of --bc.
//
// dirichlet: nodes fixed. orthogonal (Neumann): nodes slide along the side's curve in (u,v)
// (grid::SideCurve) to the foot of the perpendicular from their interior neighbour, so grid lines
// meet the side at right angles; corners stay. dirichlet_orthogonal: nodes fixed; boundary control
// functions (Steger & Sorenson 1979 type, computed from the (3.20)-(3.21) system at the side, see
// docs/method.md) drive the grid lines to meet the side at right angles with first-cell height
// `spacing` (model units). periodic: the seam of a periodic grid (automatic, not a boundary).
// degenerate: a collapsed side (pole, apex), fixed (automatic).
// parse_boundary_conditions("all=orthogonal,imin=dirichlet-orthogonal:0.01"): items are applied
// left to right; sides are imin, imax, jmin, jmax or all. Throws sg::Error(Usage) on anything
// else (unknown side or kind, a spacing that is missing, not finite or <= 0).
#pragma once

#include <array>
#include <limits>
#include <string>

namespace sg::smooth {

enum class SideCondition { dirichlet, orthogonal, dirichlet_orthogonal, periodic, degenerate };

struct SideBoundary {
  SideCondition condition = SideCondition::dirichlet;
  double spacing = std::numeric_limits<double>::quiet_NaN(); // dirichlet_orthogonal: model units
};

using BoundaryConditions = std::array<SideBoundary, 4>; // indexed by io::Side

BoundaryConditions parse_boundary_conditions(const std::string& text);
const char* side_condition_name(SideCondition condition);

} // namespace sg::smooth
