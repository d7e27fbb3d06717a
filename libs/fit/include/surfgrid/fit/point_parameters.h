// PointParameters: the (u,v) assigned to each of m points, in the fit domain [0,1]^2.
//
// u[k], v[k] belong to point k. Every parametrization (plane_parameters.h, surface_parameters.h,
// mesh_parameters.h, structured_parameters.h) returns this; parameter correction updates it.
// normalize_to_unit_square maps the bounding box of the parameters affinely onto [0,1]^2 (a
// direction with zero extent is left at 0.5). noexcept apart from allocation. Cost O(m).
#pragma once

#include <cstddef>
#include <vector>

namespace sg::fit {

struct PointParameters {
  std::vector<double> u, v; // m each, in [0,1]
  std::size_t size() const { return u.size(); }
};

void normalize_to_unit_square(PointParameters& parameters);

} // namespace sg::fit
