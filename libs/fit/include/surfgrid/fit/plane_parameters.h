// plane_parameters: (u,v) of scattered points by projection onto their least-squares plane, the
// default parametrization for height fields.
//
// In: m points (model units). Out: PlaneFrame (the plane: centroid, unit normal = the eigenvector
// of the smallest eigenvalue of the 3x3 covariance, principal components) and PointParameters in
// [0,1]^2. The in-plane axes are those of the minimum-area rectangle enclosing the projected points
// (rotating calipers over their convex hull), so that data over a square or a rotated rectangle
// fills the whole unit square instead of the PCA axes' bounding box, which leaves empty corners.
// The rectangle side closest to the model's +x becomes u; the frame is right-handed with the
// normal towards +z (for a plane containing the z axis: towards +y, then +x).
// Projection direction: the PCA normal, or a coordinate axis within 60 degrees of it if that
// projection fills its rectangle better (more cells of a grid over it hold a point, by > 1%): a
// height field whose relief tilts the PCA plane (Franke's function, 45 degrees) projected along
// the PCA normal covers a distorted region and leaves poles without data; along z it does not.
// The reported plane (origin, axes) is then the one perpendicular to that axis.
// Errors (BadInput, exit 2): fewer than 3 points; all points coincident (extent 0) or collinear
// (second principal extent below 1e-9 of the first): "no surface to fit".
// Cost: O(m log m) (hull), one pass for the covariance.
// See also: fit_surface.h.
#pragma once

#include "surfgrid/core/vec3.h"
#include "surfgrid/fit/point_parameters.h"

#include <string>
#include <vector>

namespace sg::fit {

struct PlaneFrame {
  Vec3 origin;         // a corner of the enclosing rectangle: (u,v) = (0,0)
  Vec3 axis_u, axis_v; // unit in-plane axes
  Vec3 normal;         // unit normal, axis_u x axis_v
  double extent_u = 0; // rectangle side lengths along axis_u, axis_v (model units)
  double extent_v = 0;
  double thickness = 0; // RMS distance of the points from the plane (model units)
};

struct PlaneParameters {
  PlaneFrame frame;
  PointParameters parameters;
};

/// `source` names the input in error messages.
PlaneParameters plane_parameters(const std::vector<Vec3>& points, const std::string& source = "");

} // namespace sg::fit
