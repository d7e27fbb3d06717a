// In-memory NURBS shapes and CAD-like faces for the grid tests: exact rational circles, surfaces
// of revolution (Piegl & Tiller A8.1: P_ij = (x_j cx_i, x_j cy_i, z_j), w_ij = w_i w_j), planes
// with non-uniform polynomial parametrizations, and patches with boundary loops built from
// straight pcurves.
#pragma once

#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/bspline.h"

#include <cmath>
#include <vector>

namespace sg::test {

struct Pole2 {
  double x, z, w; // a meridian pole (distance from the axis, height, weight)
};

/// The full unit circle as a closed quadratic rational curve on [0,1] (9 poles, 4 arcs of 90°).
inline void unit_circle(std::vector<double>& knots, std::vector<double>& cx,
                        std::vector<double>& cy, std::vector<double>& w) {
  const double h = std::sqrt(0.5);
  knots = {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1};
  cx = {1, 1, 0, -1, -1, -1, 0, 1, 1};
  cy = {0, 1, 1, 1, 0, -1, -1, -1, 0};
  w = {1, h, 1, h, 1, h, 1, h, 1};
}

/// Revolve a meridian (degree `degree_v`, knots_v, poles in (x,z) with weights) about the z axis
/// through 360°, u the angle (0..1), v along the meridian.
inline nurbs::BSplineSurface revolve(int degree_v, const std::vector<double>& knots_v,
                                     const std::vector<Pole2>& meridian) {
  std::vector<double> ku, cx, cy, wu;
  unit_circle(ku, cx, cy, wu);
  nurbs::BSplineSurface s;
  s.degree_u = 2;
  s.degree_v = degree_v;
  s.poles_u = 9;
  s.poles_v = int(meridian.size());
  s.knots_u = ku;
  s.knots_v = knots_v;
  for (int j = 0; j < s.poles_v; ++j)
    for (int i = 0; i < 9; ++i) {
      s.poles.push_back({meridian[j].x * cx[i], meridian[j].x * cy[i], meridian[j].z});
      s.weights.push_back(wu[i] * meridian[j].w);
    }
  return s;
}

inline nurbs::BSplineSurface cylinder(double radius, double height) {
  return revolve(1, {0, 0, 1, 1}, {{radius, 0, 1}, {radius, height, 1}});
}
/// Base circle of `radius` at z = 0 (v = 0), apex at z = height (v = 1).
inline nurbs::BSplineSurface cone(double radius, double height) {
  return revolve(1, {0, 0, 1, 1}, {{radius, 0, 1}, {0, height, 1}});
}
/// The upper hemisphere: equator at v = 0, the pole (0,0,radius) at v = 1.
inline nurbs::BSplineSurface hemisphere(double radius) {
  return revolve(2, {0, 0, 0, 1, 1, 1},
                 {{radius, 0, 1}, {radius, radius, std::sqrt(0.5)}, {0, radius, 1}});
}
/// A full torus: major radius R (u), minor radius r (v, the full circle).
inline nurbs::BSplineSurface torus(double R, double r) {
  std::vector<double> kv, cx, cy, w;
  unit_circle(kv, cx, cy, w);
  std::vector<Pole2> meridian;
  for (int j = 0; j < 9; ++j) meridian.push_back({R + r * cx[j], r * cy[j], w[j]});
  return revolve(2, kv, meridian);
}

/// The plane z = 0 with x = a u^3, y = b v^2 on [0,1]^2 (degree 3 x 2, one Bezier patch).
inline nurbs::BSplineSurface cubic_plane(double a = 1, double b = 1) {
  nurbs::BSplineSurface s;
  s.degree_u = 3, s.degree_v = 2, s.poles_u = 4, s.poles_v = 3;
  s.knots_u = {0, 0, 0, 0, 1, 1, 1, 1};
  s.knots_v = {0, 0, 0, 1, 1, 1};
  const double x[4] = {0, 0, 0, a}, y[3] = {0, 0, b};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) s.poles.push_back({x[i], y[j], 0});
  return s;
}

/// A bilinear patch through four corners (degree 1 x 1) on [u0,u1] x [v0,v1].
inline nurbs::BSplineSurface bilinear(Vec3 p00, Vec3 p10, Vec3 p01, Vec3 p11, double u0 = 0,
                                      double u1 = 1, double v0 = 0, double v1 = 1) {
  nurbs::BSplineSurface s;
  s.degree_u = s.degree_v = 1;
  s.poles_u = s.poles_v = 2;
  s.knots_u = {u0, u0, u1, u1};
  s.knots_v = {v0, v0, v1, v1};
  s.poles = {p00, p10, p01, p11};
  return s;
}

inline io::Patch rectangle_patch(const nurbs::BSplineSurface& s, int id = 1) {
  io::Patch p;
  p.id = id;
  p.surface = s;
  p.u_min = s.u_first(), p.u_max = s.u_last();
  p.v_min = s.v_first(), p.v_max = s.v_last();
  return p;
}

/// A straight pcurve from a to b on t in [0,1].
inline nurbs::BSplineCurve line_pcurve(double ua, double va, double ub, double vb) {
  nurbs::BSplineCurve c;
  c.degree = 1;
  c.knots = {0, 0, 1, 1};
  c.poles = {{ua, va, 0}, {ub, vb, 0}};
  return c;
}

struct LoopEdge {
  int edge_id;
  double ua, va, ub, vb;
  bool seam = false;
  bool degenerate = false;
};

/// A patch file holding one face on `s` whose outer loop runs through the given straight edges
/// (and inner loops, if any); the edge table gets one entry per distinct id.
inline io::PatchFile face_file(const nurbs::BSplineSurface& s,
                               const std::vector<std::vector<LoopEdge>>& loops) {
  io::PatchFile f;
  f.units = "mm";
  io::Patch p = rectangle_patch(s, 7);
  for (size_t l = 0; l < loops.size(); ++l) {
    io::Loop loop;
    loop.outer = l == 0;
    for (const LoopEdge& e : loops[l]) {
      io::EdgeUse use;
      use.edge_id = e.edge_id;
      use.pcurve = line_pcurve(e.ua, e.va, e.ub, e.vb);
      use.t_first = 0, use.t_last = 1;
      use.seam = e.seam;
      loop.edges.push_back(use);
      if (!f.find_edge(e.edge_id)) {
        io::Edge edge;
        edge.id = e.edge_id;
        edge.degenerate = e.degenerate;
        f.edges.push_back(edge);
      }
    }
    p.loops.push_back(loop);
  }
  f.patches.push_back(p);
  return f;
}

} // namespace sg::test
