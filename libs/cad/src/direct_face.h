// direct_face (internal to libs/cad): a face's B-spline surface and pcurves without
// BRepBuilderAPI_NurbsConvert, for the faces where the conversion keeps the parameters, so that
// the file's own pcurves stay exact.
//
// Why: NurbsConvert re-projects (ProjLib) every pcurve of a face that has a line or conic pcurve
// or a non-B-spline 3D curve, even on B-spline surfaces it leaves unchanged; on the benchmark
// files that re-projection was 2/3 of sg-import's time (bench/cad), and it only approximates
// curves that were exact.
//
// Surfaces handled: B-spline (as is), Bezier (GeomConvert, same parameters), plane (GeomConvert
// on the face's (u,v) box with NurbsConvert's bound rules: a degree-1 B-spline with the plane's
// own parameters, the same surface point for point as NurbsConvert's). Others: ok() is false.
// 3D curves (convert_edge_curve): as BRepTools_NurbsConvertModification::NewCurve converts them:
// B-spline as is, Bezier and lines keep their parameter, conics by GeomConvert re-knotted onto
// the edge's range [first, last]; the same curve NurbsConvert gives, so faces converted either way
// share it.
// Pcurves: the file's pcurve in B-spline form with the same parameter (B-spline as is; line,
// Bezier by Geom2dConvert, which keeps the parameter) when the 3D curve keeps its parameter; a
// conic pcurve beside a 3D conic of the same kind is converted like the 3D curve (same
// angular parametrisation). Then checked: surface(pcurve(t)) against the 3D curve at 17 + 2n
// points (n poles, at most 129). A converted line or conic farther than its edge's tolerance
// gives nullopt and the caller re-projects that face with NurbsConvert. A B-spline pcurve is the
// file's own curve, which NurbsConvert keeps as well (raising the edge's tolerance to the gap:
// as1_ideas_bspline.stp has pcurves 0.017 mm off at 1e-7): it is returned with its gap (then
// measured by GeomLib_CheckCurveOnSurface, as NurbsConvert does), and the caller raises the edge's
// tolerance the same way.
// Thread safety: reads the shape only (no BRep_Builder), so faces can be converted in parallel.
// Cost: one GeomConvert per plane, O(samples) evaluations per edge use.
#pragma once

#include <Geom2d_BSplineCurve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>

#include <optional>

namespace sg::cad {

struct EdgeCurve {
  Handle(Geom_BSplineCurve) curve; // null: degenerate, or no 3D curve
  double first = 0, last = 0;      // the edge's range on `curve`
  int kind = 0;                    // 0 parameter kept (B-spline, Bezier, line), 1 circle,
                                   // 2 ellipse, 3 other conic or curve
};

/// The edge's 3D curve as NurbsConvert converts it. Reads the edge only.
EdgeCurve convert_edge_curve(const TopoDS_Edge& edge);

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
  /// within the edge's tolerance of `c3d`; nullopt otherwise.
  std::optional<DirectPcurve> pcurve(const TopoDS_Edge& edge, const EdgeCurve& c3d) const;

private:
  TopoDS_Face face_;
  Handle(Geom_BSplineSurface) surface_;
};

} // namespace sg::cad
