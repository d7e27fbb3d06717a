// structured_parameters: (u,v) of an ni x nj point grid from the spacing along its grid lines.
//
// In: points[i + ni*j] (model units), ni, nj >= 2, and the spacing rule. Out: PointParameters in
// [0,1]^2 that form a tensor grid: u depends on i only, v on j only (Piegl & Tiller 1997, §9.2.5,
// Eqs. (9.5)-(9.6) for chord length and centripetal, and the averaging over the grid lines of
// §9.2.5 that gives one u_i for all rows). A row whose total length is 0 (a degenerate edge, a
// pole) is left out of the average.
// Chord: steps |P(i+1,j) - P(i,j)|; centripetal: their square roots; uniform: i/(ni-1).
// Errors (BadInput): every row (or column) has zero length: the grid is degenerate.
// Cost O(ni*nj). See also: fit_surface.h.
#pragma once

#include "surfgrid/core/vec3.h"
#include "surfgrid/fit/point_parameters.h"

#include <string>
#include <vector>

namespace sg::fit {

enum class GridSpacing { Chord, Centripetal, Uniform };

PointParameters structured_parameters(const std::vector<Vec3>& points, int ni, int nj,
                                      GridSpacing spacing, const std::string& source = "");

/// The 1D parameters along i (size ni) by the same rule; structured_parameters uses it twice.
std::vector<double> grid_line_parameters(const std::vector<Vec3>& points, int ni, int nj,
                                         GridSpacing spacing, bool along_i,
                                         const std::string& source = "");

} // namespace sg::fit
