// direct_face (internal to libs/cad): a face's B-spline surface and pcurves without
// BRepBuilderAPI_NurbsConvert, read-only, so that faces convert in parallel.
//
// Why: NurbsConvert re-projects (ProjLib_ComputeApproxOnPolarSurface, then a tolerance search)
// every pcurve of every face it rebuilds, also on B-spline surfaces it leaves unchanged; on the
// benchmark files that was 2/3 of sg-import's time (bench/cad), and it approximates pcurves that
// were exact.
//
// Surfaces: the same B-spline as NurbsConvert's, point for point: B-spline as is, Bezier by
// GeomConvert; planes, cylinders, cones, spheres and tori by GeomConvert on the face's (u,v) box
// with NurbsConvert's bound rules (BRepTools_NurbsConvertModification::NewSurface: snap, clamp,
// one period, trim, re-knot). Other surfaces (revolution, extrusion, offset, trimmed): ok() is
// false and the caller uses NurbsConvert for the face.
// 3D curves (convert_edge_curve): as NurbsConvert's NewCurve: B-spline as is; Bezier and lines
// keep their parameter; conics by GeomConvert re-knotted onto the edge's range [first, last].
// Pcurves, in this order:
//  - same parameters: on a B-spline, Bezier or plane surface (the B-spline has the surface's own
//    (u,v)) beside a 3D curve that keeps its parameter, the file's pcurve in B-spline form
//    (B-spline as is, lines and Bezier by Geom2dConvert); a 2D conic beside a 3D conic of the same
//    kind converted like the 3D one (same angular parametrisation). Exact.
//  - composed: p_new(t) = psi^-1(p_file(sigma(t))), sigma the converted 3D conic's parameter to
//    the conic's angle (ElCLib, closed form), psi^-1 the analytic surface's (u,v) to the
//    B-spline's: separable; per angular direction the inverse of GeomConvert's arc
//    parametrisation (tan(phi/2) = tan(d/4)(2s-1) per span, confirmed per face against a secant
//    solve on an iso curve with ElSLib, else that solve is used); lengths stay. The composition is
//    exact; it is represented by AdvApprox (Geom2dConvert_ApproxCurve, C0, degree <= 14) to 1/20
//    of the edge tolerance in (u,v), cut preferably at the 3D curve's and the file pcurve's knots
//    and where it crosses the surface's knots (psi^-1 is only C1 there).
//  - every result is checked: surface(pcurve(t)) against the 3D curve at 17 + 2n points (n poles).
//    Within the edge tolerance: done. Within twice it: the file's geometry, kept, gap returned
//    (x1.25) so that the caller raises the edge's tolerance. Farther (as1_ideas_bspline.stp:
//    B-spline pcurves 0.017 mm off at 1e-7): the 3D curve projected onto the B-spline instead
//    (Gauss-Newton from the file's pcurve, damped at poles), approximated and checked the same
//    way; if that misses too, nullopt and the caller uses NurbsConvert for the face.
// Degenerate edges (no 3D curve): the file's pcurve as is on B-spline surfaces, composed on
// analytic ones; no check.
// Cost: O(samples) evaluations per edge use, ~1e3 for a composed one; no projection except for
// pcurves that miss their edge.
#pragma once

#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_Curve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_Curve.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Pnt.hxx>

#include <optional>
#include <vector>

namespace sg::cad {

/// How NurbsConvert treats an edge's 3D curve, which decides how its pcurve is matched.
enum class EdgeCurveKind {
  parameter_kept, // B-spline, Bezier, line: the parameter carries over
  circle,
  ellipse,
  other // another conic or curve: no direct match
};

struct EdgeCurve {
  Handle(Geom_BSplineCurve) curve; // null: degenerate, or no 3D curve
  double first = 0, last = 0;      // the edge's range on `curve`
  bool original_bspline = false;   // the edge's own curve is a B-spline (used as it is)
  bool untouched = false; // NurbsConvert keeps the edge (set by the caller: edge_untouched)
  EdgeCurveKind kind = EdgeCurveKind::parameter_kept;
};

/// The edge's 3D curve as NurbsConvert converts it. Reads the edge only.
EdgeCurve convert_edge_curve(const TopoDS_Edge& edge);

/// True when NurbsConvert leaves the edge as it is (BRepTools_NurbsConvertModification's
/// IsConvert is false and the 3D curve is a B-spline or Bezier): every pcurve of it, on each of
/// `faces` (the model's faces holding it), is a B-spline or Bezier on a B-spline or Bezier surface.
bool edge_untouched(const TopoDS_Edge& edge, const TopTools_ListOfShape& faces);

struct DirectPcurve {
  Handle(Geom2d_BSplineCurve) curve;
  double first = 0, last = 0;
  double gap = 0; // the largest distance seen in the check, model units
};

class DirectFace {
public:
  explicit DirectFace(const TopoDS_Face& face); // any orientation
  bool ok() const { return !surface_.IsNull(); }
  const Handle(Geom_BSplineSurface) & surface() const { return surface_; }
  /// The pcurve of `edge` (oriented as in the FORWARD face) in the B-spline's (u,v), exact and
  /// within the edge's tolerance of `c3d`; nullopt otherwise. `as_is`: the face is one
  /// NurbsConvert leaves untouched (its B-spline surface and all its edges: edge_untouched), so
  /// its B-spline pcurves are the file's, returned unchecked with the file's tolerance, as
  /// NurbsConvert keeps them.
  std::optional<DirectPcurve> pcurve(const TopoDS_Edge& edge, const EdgeCurve& c3d,
                                     bool as_is = false) const;
  /// The surface is the file's own B-spline (or Bezier), not a conversion.
  bool file_surface() const { return file_surface_; }

private:
  void convert_analytic(const Handle(Geom_Surface) & s);
  // psi^-1 for an analytic face: the B-spline's (u,v) of the analytic (u,v); separable.
  double new_u(double u) const;
  double new_v(double v) const;
  // The secant solve behind new_u/new_v: the parameter along the iso curve whose analytic
  // parameter is `a`.
  double solve_iso(double a, bool along_u) const;
  void analytic_parameters(const gp_Pnt& p, double& u, double& v) const;
  std::optional<DirectPcurve> composed(const TopoDS_Edge& edge, const EdgeCurve& c3d,
                                       const Handle(Geom2d_Curve) & p, double f, double l,
                                       bool project = false) const;

  TopoDS_Face face_;
  Handle(Geom_BSplineSurface) surface_;
  bool file_surface_ = false;             // surface_ is the file's own B-spline
  Handle(Geom_Surface) analytic_;         // null: the B-spline has the surface's own parameters
  Handle(Geom_Curve) u_iso_, v_iso_;      // B-spline iso curves along u and along v
  bool v_angle_ = false;                  // v is a periodic angle (torus)
  bool v_linear_ = false;                 // psi^-1 keeps v (cylinders, cones)
  std::vector<double> u_knots_, v_knots_; // non-empty: psi^-1 in closed form (arc_parameter)
  double u_period_ = 0, v_period_ = 0;
};

} // namespace sg::cad
