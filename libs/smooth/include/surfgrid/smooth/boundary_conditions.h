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
// hold_shared_sides: a side with nodes shared with another block (io::GridSide::shared, from
// sg-tfi --blocks) must keep them, or the model opens: an orthogonal (sliding) condition there
// becomes dirichlet (dirichlet_orthogonal already keeps its nodes); returns the sides changed.
// take_shared_floating: removes every "shared=floating" item from a --bc text and says whether
// there was one (sg-smooth --blocks, smooth/model_smooth.h); any other shared=KIND is refused by
// parse_boundary_conditions.
// keep_shared_nodes: copies the input's u, v, x, y, z of every shared node into the output, so
// those nodes stay the CAD edge's points to the bit, whatever the solver evaluated there.
#pragma once

#include "surfgrid/io/grid.h"

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace sg::smooth {

enum class SideCondition { dirichlet, orthogonal, dirichlet_orthogonal, periodic, degenerate };

struct SideBoundary {
  SideCondition condition = SideCondition::dirichlet;
  double spacing = std::numeric_limits<double>::quiet_NaN(); // dirichlet_orthogonal: model units
};

using BoundaryConditions = std::array<SideBoundary, 4>; // indexed by io::Side

BoundaryConditions parse_boundary_conditions(const std::string& text);

/// Every side dirichlet, periodic or degenerate: no side's nodes move and none is pulled towards
/// right angles.
bool all_sides_held(const BoundaryConditions& conditions);

std::vector<io::Side> hold_shared_sides(const io::Grid& grid, BoundaryConditions& conditions);
bool take_shared_floating(std::string& text);
void keep_shared_nodes(const io::Grid& input, io::Grid& output);

} // namespace sg::smooth
