#include "surfgrid/block/edge_node.h"

#include "surfgrid/nurbs/evaluate.h"

#include "edge_parameters.h"

namespace sg::block {

Vec3 edge_node_point(const io::Edge& edge, double t, const Vec3& start) {
  if (edge.degenerate || !edge.curve) return start;
  return nurbs::curve_point(*edge.curve, t);
}

Vec3 edge_node_uv(const io::Edge& edge, const io::EdgeUse& use, double t) {
  return nurbs::curve_point(use.pcurve, edge_to_pcurve(edge, use, t));
}

Vec3 edge_node_tangent(const io::Edge& edge, double t) {
  if (edge.degenerate || !edge.curve) return {0, 0, 0};
  return nurbs::evaluate_curve(*edge.curve, t).c_t;
}

} // namespace sg::block
