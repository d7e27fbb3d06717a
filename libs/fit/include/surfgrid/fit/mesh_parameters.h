// mesh_parameters: (u,v) of a curved point cloud that is no height field (--param mesh): a
// triangle mesh through every s-th point (at most 4,000, smoothed by local quadric jets, CGAL
// jet_smooth_point_set, so that noise near the point spacing leaves no holes) by CGAL's
// advancing-front surface reconstruction (Cohen-Steiner & Da 2004), parameterized onto the unit
// square with a fixed square border (arc length along the border) by a discrete authalic (Desbrun,
// Meyer & Alliez 2002) or discrete conformal map (Eck et al. 1995), CGAL
// Surface_mesh_parameterization. Each point's (u,v) is interpolated with the barycentric
// coordinates of its closest point on the mesh (points the reconstruction left out get theirs from
// the nearest triangle too). Corners: the four border vertices nearest to the corners of the
// points' minimum-area enclosing rectangle in their least-squares plane (plane_parameters.h) map to
// (0,0), (1,0), (1,1), (0,1), so that a patch-shaped cloud keeps its corners at the square's
// corners. The largest connected component is used, and its longest border is the one mapped to the
// square. In: m >= 4 points (model units). Out: MeshParameters. Errors (BadInput): the
// reconstruction gives no triangle or a closed mesh (no border); (Numerical) CGAL's
// parameterization fails. Deterministic: the same points give the same bits in any process (CGAL's
// ties by memory address are broken by creation order and point indices, mesh_parameters.cpp).
// Cost: reconstruction O(m log m) (Delaunay), one sparse solve with ~m unknowns, an AABB tree
// query per point. All CGAL code lives in mesh_parameters.cpp.
#pragma once

#include "surfgrid/core/vec3.h"
#include "surfgrid/fit/point_parameters.h"

#include <string>
#include <vector>

namespace sg::fit {

enum class MeshMap { Authalic, Conformal };

struct MeshParameters {
  PointParameters parameters;
  size_t vertices = 0, faces = 0; // of the parameterized mesh component
  int borders = 0;                // border cycles of that component (1 for a disk)
};

MeshParameters mesh_parameters(const std::vector<Vec3>& points, MeshMap map = MeshMap::Authalic,
                               const std::string& source = "");

} // namespace sg::fit
