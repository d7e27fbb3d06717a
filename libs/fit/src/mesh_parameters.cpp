// The only file of libs/fit that includes CGAL (CGAL headers compile slowly): point-set reading
// (read_points.h) and mesh parameterization (mesh_parameters.h).
#include "surfgrid/fit/mesh_parameters.h"

#include "surfgrid/core/error.h"
#include "surfgrid/fit/plane_parameters.h"
#include "surfgrid/fit/read_points.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Eigen_svd.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/Discrete_authalic_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Discrete_conformal_map_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Square_border_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>
#include <CGAL/jet_smooth_point_set.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

namespace sg::fit {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// Time stamps on the triangulation's vertices and cells: CGAL then orders handles by creation
// (Compact_container's Time_stamper) instead of by address, e.g. which of a facet's two cells the
// facet iterator reports it from. The base is ours, so std::less may be specialized below.
template <class Base> struct TimeStamped : Base {
  template <class Tds2> struct Rebind_TDS {
    using Other = TimeStamped<typename Base::template Rebind_TDS<Tds2>::Other>;
  };
  using Base::Base;
  using Has_timestamp = CGAL::Tag_true;
  std::size_t time_stamp() const { return time_stamp_; }
  void set_time_stamp(const std::size_t& ts) { time_stamp_ = ts; }
  std::size_t time_stamp_ = std::size_t(-1);
};
using FrontVertex = CGAL::Advancing_front_surface_reconstruction_vertex_base_3<
    Kernel, TimeStamped<CGAL::Triangulation_vertex_base_3<Kernel>>>;
using FrontCell = CGAL::Advancing_front_surface_reconstruction_cell_base_3<
    Kernel, TimeStamped<CGAL::Triangulation_cell_base_3<Kernel>>>;
using FrontTriangulation =
    CGAL::Delaunay_triangulation_3<Kernel,
                                   CGAL::Triangulation_data_structure_3<FrontVertex, FrontCell>>;
using FrontEntry = FrontTriangulation::Vertex::Radius_ptr_type; // (priority, border edge*)

} // namespace
} // namespace sg::fit

// CGAL's advancing front keeps its border edges in a std::set of (priority, pointer to the edge
// record) and so breaks ties by memory address: many edges share a priority (the standby and
// not-valid constants, the two edges of an ear), and which is taken first changed the mesh from
// one call to the next in the same process (heap layout). Ties are broken here by the edge's
// point indices instead (the input order), then, for two records of one edge, by address.
template <> struct std::less<sg::fit::FrontEntry> {
  bool operator()(const sg::fit::FrontEntry& a, const sg::fit::FrontEntry& b) const {
    if (a.first < b.first) return true;
    if (b.first < a.first) return false;
    const auto ka = key(*a.second), kb = key(*b.second);
    if (ka != kb) return ka < kb;
    return std::less<const void*>()(a.second, b.second);
  }
  // The edge (i1, i2) of a cell and the vertex opposite it in the facet: the same three point
  // indices from whichever of the facet's two cells the record refers to.
  template <class Edge> static std::array<std::size_t, 3> key(const Edge& e) {
    const auto& [edge, facet] = e.first; // ((cell, i1, i2), index of the facet in the cell)
    const std::size_t p = edge.first->vertex(edge.second)->id();
    const std::size_t q = edge.first->vertex(edge.third)->id();
    const std::size_t r = edge.first->vertex(6 - facet - edge.second - edge.third)->id();
    return {std::min(p, q), std::max(p, q), r};
  }
};

namespace sg::fit {
namespace {

using Point3 = Kernel::Point_3;
using Point2 = Kernel::Point_2;
using Mesh = CGAL::Surface_mesh<Point3>;
using VertexIndex = Mesh::Vertex_index;
using HalfedgeIndex = Mesh::Halfedge_index;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMP = CGAL::Surface_mesh_parameterization;
using PointOfVertex = Mesh::Property_map<VertexIndex, std::size_t>; // index in the input points
using UvOfVertex = Mesh::Property_map<VertexIndex, Point2>;

constexpr std::size_t kMeshPoints = 4000; // points the mesh is built on, at most
constexpr unsigned kJetNeighbours = 24;   // neighbours of each local jet fit (CGAL's example)

} // namespace

std::vector<Vec3> read_points_cgal(const std::string& path) {
  std::vector<Point3> cgal_points;
  bool ok = false;
  try {
    ok = CGAL::IO::read_points(path, std::back_inserter(cgal_points));
  } catch (const std::exception& e) {
    throw_bad_input(path, "", std::string("CGAL point-set reader: ") + e.what());
  }
  if (!ok) throw_bad_input(path, "", "CGAL could not read the points (not a valid PLY/OFF file?)");
  std::vector<Vec3> points;
  points.reserve(cgal_points.size());
  for (const Point3& p : cgal_points) points.push_back({p.x(), p.y(), p.z()});
  return points;
}

namespace {

// Step 1: the facets (sample indices) of a triangle mesh through every s-th point (at most
// kMeshPoints), smoothed by local quadric jets: where the noise is a fair part of the point
// spacing the front reconstruction leaves holes and ragged borders (20,000 points of the
// 200-degree cylinder with 1% radial noise: no disk in 8 of 10 clouds). The parameters are
// initial values for the correction; every point gets its own from its closest point on this
// mesh. `sample` gets the smoothed points, `sample_point` the index in `points` of each.
std::vector<std::array<std::size_t, 3>> reconstruct(const std::vector<Point3>& cgal_points,
                                                    std::vector<Point3>& sample,
                                                    std::vector<std::size_t>& sample_point) {
  const std::size_t stride = (cgal_points.size() + kMeshPoints - 1) / kMeshPoints;
  for (std::size_t k = 0; k < cgal_points.size(); k += stride)
    sample.push_back(cgal_points[k]), sample_point.push_back(k);
  if (sample.size() > kJetNeighbours)
    CGAL::jet_smooth_point_set<CGAL::Sequential_tag>(
        sample, kJetNeighbours, CGAL::parameters::svd_traits(CGAL::Eigen_svd()));
  std::vector<std::array<std::size_t, 3>> facets;
  // CGAL::advancing_front_surface_reconstruction's own body, on FrontTriangulation (its
  // vertices carry the sample indices, assigned in input order).
  std::vector<std::pair<Point3, std::size_t>> input;
  input.reserve(sample.size());
  for (std::size_t k = 0; k < sample.size(); ++k) input.emplace_back(sample[k], k);
  FrontTriangulation dt(input.begin(), input.end());
  CGAL::Advancing_front_surface_reconstruction<FrontTriangulation> front(dt);
  front.run(5, 0.52); // CGAL's defaults: radius ratio bound, beta
  CGAL::write_triple_indices(std::back_inserter(facets), front);
  return facets;
}

// Step 2: the reconstruction may bridge gaps with long thin triangles (it closes a cylinder
// segment into a tube across its open side): drop facets with an edge longer than 6 times the
// median edge.
void drop_long_facets(std::vector<std::array<std::size_t, 3>>& facets,
                      const std::vector<Point3>& sample) {
  auto length = [&](std::size_t a, std::size_t b) {
    return std::sqrt(CGAL::squared_distance(sample[a], sample[b]));
  };
  std::vector<double> longest(facets.size());
  for (std::size_t f = 0; f < facets.size(); ++f) {
    const auto& t = facets[f];
    longest[f] = std::max({length(t[0], t[1]), length(t[1], t[2]), length(t[2], t[0])});
  }
  std::vector<double> sorted = longest;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double limit = 6 * sorted[sorted.size() / 2];
  std::vector<std::array<std::size_t, 3>> kept;
  for (std::size_t f = 0; f < facets.size(); ++f)
    if (longest[f] <= limit) kept.push_back(facets[f]);
  facets.swap(kept);
}

// Step 3: the largest connected component of the facets as a Surface_mesh whose vertices know
// their point (`point_index`).
void build_mesh(const std::vector<std::array<std::size_t, 3>>& facets,
                const std::vector<Point3>& sample, const std::vector<std::size_t>& sample_point,
                Mesh& mesh, PointOfVertex& point_index) {
  std::map<std::size_t, VertexIndex> vertex_of;
  auto vertex = [&](std::size_t k) {
    auto it = vertex_of.find(k);
    if (it != vertex_of.end()) return it->second;
    VertexIndex v = mesh.add_vertex(sample[k]);
    point_index[v] = sample_point[k];
    vertex_of.emplace(k, v);
    return v;
  };
  for (const auto& f : facets) {
    VertexIndex a = vertex(f[0]), b = vertex(f[1]), c = vertex(f[2]);
    // AFSR orients its facets consistently; a facet that would make the mesh non-manifold is
    // dropped (its points still get parameters from their nearest triangle below).
    if (mesh.add_face(a, b, c) == Mesh::null_face()) mesh.add_face(a, c, b);
  }
  // Isolated vertices (all their facets dropped) and small components go.
  PMP::keep_largest_connected_components(mesh, 1);
  for (VertexIndex v : mesh.vertices())
    if (mesh.is_isolated(v)) mesh.remove_vertex(v);
  mesh.collect_garbage();
}

// Step 4: one border: the longest is kept, the other holes are closed (their vertices stay
// interior); a hole longer than a quarter of the border means no disk. Returns the number of
// border cycles there were.
int single_border(Mesh& mesh, HalfedgeIndex border, const std::string& source) {
  std::vector<HalfedgeIndex> holes;
  std::set<HalfedgeIndex> seen;
  for (HalfedgeIndex h : CGAL::halfedges_around_face(border, mesh)) seen.insert(h);
  for (HalfedgeIndex h : mesh.halfedges()) {
    if (!mesh.is_border(h) || seen.count(h)) continue;
    holes.push_back(h);
    for (HalfedgeIndex g : CGAL::halfedges_around_face(h, mesh)) seen.insert(g);
  }
  const double border_length = PMP::longest_border(mesh).second;
  for (HalfedgeIndex h : holes) {
    double hole_length = 0;
    for (HalfedgeIndex g : CGAL::halfedges_around_face(h, mesh))
      hole_length +=
          std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(g)), mesh.point(mesh.target(g))));
    if (hole_length > 0.25 * border_length)
      throw_bad_input(source, "--param mesh",
                      "the reconstructed mesh is no topological disk (a tube or a large hole): "
                      "--param mesh needs a patch-like cloud with one boundary");
  }
  std::vector<Mesh::Face_index> new_faces;
  for (HalfedgeIndex h : holes) PMP::triangulate_hole(mesh, h, std::back_inserter(new_faces));
  return 1 + int(holes.size());
}

// Step 5: the border vertices nearest the corners (0,0), (1,0), (1,1), (0,1) of the plane
// parametrization, and a border halfedge leaving each.
void border_corners(const Mesh& mesh, HalfedgeIndex border, const PointOfVertex& point_index,
                    const PlaneParameters& plane, VertexIndex corner[4],
                    HalfedgeIndex corner_h[4]) {
  const double corner_u[4] = {0, 1, 1, 0}, corner_v[4] = {0, 0, 1, 1};
  for (int c = 0; c < 4; ++c) {
    double best = INFINITY;
    for (HalfedgeIndex h : CGAL::halfedges_around_face(border, mesh)) {
      const std::size_t k = point_index[mesh.source(h)];
      const double du = plane.parameters.u[k] - corner_u[c],
                   dv = plane.parameters.v[k] - corner_v[c];
      const double d = du * du + dv * dv;
      bool taken = false;
      for (int e = 0; e < c; ++e) taken = taken || corner[e] == mesh.source(h);
      if (!taken && d < best) best = d, corner[c] = mesh.source(h), corner_h[c] = h;
    }
  }
}

// Step 6: the map of the mesh onto the unit square, the border by arc length from corner 0.
void parameterize_square(Mesh& mesh, MeshMap map, const VertexIndex corner[4], HalfedgeIndex start,
                         UvOfVertex& uv, const std::string& source) {
  using Border = SMP::Square_border_arc_length_parameterizer_3<Mesh>;
  Border border_map(corner[0], corner[1], corner[2], corner[3]);
  SMP::Error_code status;
  if (map == MeshMap::Authalic) {
    SMP::Discrete_authalic_parameterizer_3<Mesh, Border> parameterizer(border_map);
    status = SMP::parameterize(mesh, parameterizer, start, uv);
  } else {
    SMP::Discrete_conformal_map_parameterizer_3<Mesh, Border> parameterizer(border_map);
    status = SMP::parameterize(mesh, parameterizer, start, uv);
  }
  if (status != SMP::OK)
    throw_numerical(source, "--param mesh",
                    std::string("CGAL surface parameterization failed: ") +
                        SMP::get_error_message(status));
}

// Step 7: each point's (u,v) from the triangle nearest to it (barycentric coordinates of its
// closest point), clamped to the square.
PointParameters interpolate_parameters(const std::vector<Point3>& cgal_points, const Mesh& mesh,
                                       const UvOfVertex& uv) {
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  Tree tree(faces(mesh).first, faces(mesh).second, mesh);
  tree.accelerate_distance_queries();
  PointParameters par;
  par.u.resize(cgal_points.size());
  par.v.resize(cgal_points.size());
  for (std::size_t k = 0; k < cgal_points.size(); ++k) {
    const auto hit = tree.closest_point_and_primitive(cgal_points[k]);
    const Mesh::Face_index f = hit.second;
    HalfedgeIndex h = mesh.halfedge(f);
    const VertexIndex a = mesh.source(h), b = mesh.target(h), c = mesh.target(mesh.next(h));
    const Kernel::Vector_3 e0 = mesh.point(b) - mesh.point(a), e1 = mesh.point(c) - mesh.point(a),
                           ep = hit.first - mesh.point(a);
    const double d00 = e0 * e0, d01 = e0 * e1, d11 = e1 * e1, dp0 = ep * e0, dp1 = ep * e1;
    const double det = d00 * d11 - d01 * d01;
    double lb = det > 0 ? (d11 * dp0 - d01 * dp1) / det : 0;
    double lc = det > 0 ? (d00 * dp1 - d01 * dp0) / det : 0;
    lb = std::clamp(lb, 0.0, 1.0), lc = std::clamp(lc, 0.0, 1.0 - lb);
    const double la = 1 - lb - lc;
    // The border is the unit square, but the discrete authalic (and conformal) weights can be
    // negative and put an interior vertex outside it: one vertex at u = 1.12 in a cloud of
    // 4,000 noisy cylinder points (seed 9), whose bounding box then squeezed every other point
    // below u = 0.92 and left a row of poles without data (exit 4). Clamped to the square.
    par.u[k] = std::clamp(la * uv[a].x() + lb * uv[b].x() + lc * uv[c].x(), 0.0, 1.0);
    par.v[k] = std::clamp(la * uv[a].y() + lb * uv[b].y() + lc * uv[c].y(), 0.0, 1.0);
  }
  return par;
}

// Step 8: the border runs either way round: make (u,v) agree in orientation with the plane
// parametrization (swap u and v if the map is mirrored), so the normal keeps its side.
void orient_like_plane(PointParameters& par, const PlaneParameters& plane) {
  double suu = 0, suv = 0, svu = 0, svv = 0;
  for (std::size_t k = 0; k < par.size(); ++k) {
    const double du = par.u[k] - 0.5, dv = par.v[k] - 0.5;
    const double pu = plane.parameters.u[k] - 0.5, pv = plane.parameters.v[k] - 0.5;
    suu += du * pu, suv += du * pv, svu += dv * pu, svv += dv * pv;
  }
  if (suu * svv - suv * svu < 0) std::swap(par.u, par.v);
}

} // namespace

MeshParameters mesh_parameters(const std::vector<Vec3>& points, MeshMap map,
                               const std::string& source) {
  if (points.size() < 4) throw_bad_input(source, "--param mesh", "fewer than 4 points");
  std::vector<Point3> cgal_points;
  cgal_points.reserve(points.size());
  for (const Vec3& p : points) cgal_points.emplace_back(p.x, p.y, p.z);
  std::vector<Point3> sample;
  std::vector<std::size_t> sample_point;
  std::vector<std::array<std::size_t, 3>> facets = reconstruct(cgal_points, sample, sample_point);
  if (facets.empty())
    throw_bad_input(source, "--param mesh", "the surface reconstruction gave no triangle");
  drop_long_facets(facets, sample);

  Mesh mesh;
  PointOfVertex point_index = mesh.add_property_map<VertexIndex, std::size_t>("v:point").first;
  build_mesh(facets, sample, sample_point, mesh, point_index);
  const HalfedgeIndex border = PMP::longest_border(mesh).first;
  if (border == Mesh::null_halfedge())
    throw_bad_input(source, "--param mesh", "the reconstructed mesh is closed (no border)");
  const int borders = single_border(mesh, border, source);

  const PlaneParameters plane = plane_parameters(points, source);
  VertexIndex corner[4];
  HalfedgeIndex corner_h[4];
  border_corners(mesh, border, point_index, plane, corner, corner_h);
  if (std::distance(CGAL::halfedges_around_face(border, mesh).begin(),
                    CGAL::halfedges_around_face(border, mesh).end()) < 4)
    throw_bad_input(source, "--param mesh", "the reconstructed mesh has fewer than 4 border edges");
  UvOfVertex uv = mesh.add_property_map<VertexIndex, Point2>("v:uv").first;
  parameterize_square(mesh, map, corner, corner_h[0], uv, source);

  MeshParameters result;
  result.parameters = interpolate_parameters(cgal_points, mesh, uv);
  orient_like_plane(result.parameters, plane);
  normalize_to_unit_square(result.parameters);
  result.vertices = mesh.number_of_vertices();
  result.faces = mesh.number_of_faces();
  result.borders = borders;
  return result;
}

} // namespace sg::fit
