// edge_node: where a node of a blocks file's CAD edge lies, the one rule sg-tfi --blocks grids
// with and sg-smooth --bc shared=floating moves nodes by (docs/blocking.md "Grids of blocks").
//
// edge_node_point: the node's x, y, z at edge parameter t: the edge's own 3D curve C_E(t), so
// every grid holding the node has it bit for bit (a degenerate edge, or one without a 3D curve:
// `start`, its vertex). edge_node_uv: its (u, v) on the face of one edge use: that use's pcurve
// at the pcurve parameter of t (imported edges are "same parameter"; other ranges are mapped
// linearly). edge_node_tangent: dC_E/dt at t (zero for a degenerate edge).
#pragma once

#include "surfgrid/core/vec3.h"
#include "surfgrid/io/patch.h"

namespace sg::block {

Vec3 edge_node_point(const io::Edge& edge, double t, const Vec3& start);
Vec3 edge_node_uv(const io::Edge& edge, const io::EdgeUse& use, double t); // (u, v, 0)
Vec3 edge_node_tangent(const io::Edge& edge, double t);

} // namespace sg::block
