#include "direct_face.h"

#include <Adaptor3d_CurveOnSurface.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <BSplCLib.hxx>
#include <Geom2dAdaptor_Curve.hxx>
#include <Geom2dConvert.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_BezierCurve.hxx>
#include <Geom2d_Circle.hxx>
#include <Geom2d_Ellipse.hxx>
#include <Geom2d_Line.hxx>
#include <Geom2d_TrimmedCurve.hxx>
#include <GeomAdaptor_Curve.hxx>
#include <GeomAdaptor_Surface.hxx>
#include <GeomConvert.hxx>
#include <GeomLib_CheckCurveOnSurface.hxx>
#include <Geom_BezierCurve.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_Circle.hxx>
#include <Geom_Ellipse.hxx>
#include <Geom_Line.hxx>
#include <Geom_Plane.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TopoDS.hxx>

#include <algorithm>
#include <cmath>

namespace sg::cad {
namespace {

Handle(Geom_Curve) strip(Handle(Geom_Curve) c) {
  while (auto t = Handle(Geom_TrimmedCurve)::DownCast(c)) c = t->BasisCurve();
  return c;
}

Handle(Geom2d_Curve) strip(Handle(Geom2d_Curve) c) {
  while (auto t = Handle(Geom2d_TrimmedCurve)::DownCast(c)) c = t->BasisCurve();
  return c;
}

// NurbsConvert converts a conic on its range, or whole when the range is one full period
// (within a tenth of the tolerance), and re-knots a non-periodic result onto [f, l] when its
// ends are farther from f and l than the curve's resolution of the tolerance.
template <class Bs> void reknot(Bs& b, double f, double l, double resolution) {
  if (b->IsPeriodic()) return;
  if (std::abs(f - b->FirstParameter()) <= resolution &&
      std::abs(l - b->LastParameter()) <= resolution)
    return;
  TColStd_Array1OfReal knots(1, b->NbKnots());
  b->Knots(knots);
  BSplCLib::Reparametrize(f, l, knots);
  b->SetKnots(knots);
}

bool whole_period(bool periodic, double period, double f, double l, double tol) {
  return periodic && std::abs(std::abs(l - f) - period) <= 0.1 * tol && l <= period;
}

} // namespace

EdgeCurve convert_edge_curve(const TopoDS_Edge& edge) {
  EdgeCurve out;
  if (BRep_Tool::Degenerated(edge)) return out;
  double f = 0, l = 0;
  const Handle(Geom_Curve) c = BRep_Tool::Curve(edge, f, l); // with the edge's location
  if (c.IsNull()) return out;
  out.first = f;
  out.last = l;
  const Handle(Geom_Curve) basis = strip(c);
  if (auto b = Handle(Geom_BSplineCurve)::DownCast(basis)) {
    out.curve = b;
    return out;
  }
  if (basis->IsKind(STANDARD_TYPE(Geom_BezierCurve))) {
    out.curve = GeomConvert::CurveToBSplineCurve(basis); // knots 0 and 1: same parameter
    return out;
  }
  if (basis->IsKind(STANDARD_TYPE(Geom_Line)))
    out.kind = 0;
  else if (basis->IsKind(STANDARD_TYPE(Geom_Circle)))
    out.kind = 1;
  else if (basis->IsKind(STANDARD_TYPE(Geom_Ellipse)))
    out.kind = 2;
  else
    out.kind = 3;
  const double tol = BRep_Tool::Tolerance(edge);
  Handle(Geom_Curve) whole = c;
  if (!whole_period(c->IsPeriodic(), c->IsPeriodic() ? c->Period() : 0.0, f, l, tol))
    whole = new Geom_TrimmedCurve(c, f, l);
  Handle(Geom_BSplineCurve) b = GeomConvert::CurveToBSplineCurve(whole);
  if (!b->IsPeriodic()) {
    double resolution = 0;
    b->Resolution(tol, resolution);
    reknot(b, f, l, resolution);
  }
  out.curve = b;
  return out;
}

DirectFace::DirectFace(const TopoDS_Face& face)
    : face_(TopoDS::Face(face.Oriented(TopAbs_FORWARD))) {
  const Handle(Geom_Surface) s = BRep_Tool::Surface(face_); // with the face's location
  if (s.IsNull()) return;
  if (auto b = Handle(Geom_BSplineSurface)::DownCast(s)) {
    surface_ = b;
    return;
  }
  if (s->IsKind(STANDARD_TYPE(Geom_BezierSurface))) {
    surface_ = GeomConvert::SurfaceToBSplineSurface(s); // knots 0 and 1: same parameters
    return;
  }
  if (s->DynamicType() != STANDARD_TYPE(Geom_Plane)) return;
  // NurbsConvert's bounds for a plane: the face's (u,v) box (a plane is unbounded, so it is
  // always trimmed to it); GeomConvert keeps the plane's parameters on that box.
  double u1, u2, v1, v2;
  BRepTools::UVBounds(face_, u1, u2, v1, v2);
  if (!(u2 > u1) || !(v2 > v1)) return;
  surface_ =
      GeomConvert::SurfaceToBSplineSurface(new Geom_RectangularTrimmedSurface(s, u1, u2, v1, v2));
  if (std::abs(surface_->UKnot(1) - u1) > 1e-12 * (1 + std::abs(u1)) ||
      std::abs(surface_->VKnot(1) - v1) > 1e-12 * (1 + std::abs(v1)))
    surface_.Nullify(); // not the plane's parameters: leave it to NurbsConvert
}

std::optional<DirectPcurve> DirectFace::pcurve(const TopoDS_Edge& edge,
                                               const EdgeCurve& c3d) const {
  double f2 = 0, l2 = 0;
  const Handle(Geom2d_Curve) p = BRep_Tool::CurveOnSurface(edge, face_, f2, l2);
  if (p.IsNull()) return std::nullopt;
  const Handle(Geom2d_Curve) basis = strip(p);
  DirectPcurve out;
  out.first = f2;
  out.last = l2;
  auto same_parameter_form = [&]() -> Handle(Geom2d_BSplineCurve) {
    if (auto b = Handle(Geom2d_BSplineCurve)::DownCast(basis)) return b;
    if (basis->IsKind(STANDARD_TYPE(Geom2d_BezierCurve)))
      return Geom2dConvert::CurveToBSplineCurve(basis);
    if (basis->IsKind(STANDARD_TYPE(Geom2d_Line)))
      return Geom2dConvert::CurveToBSplineCurve(new Geom2d_TrimmedCurve(basis, f2, l2));
    return Handle(Geom2d_BSplineCurve)();
  };
  if (BRep_Tool::Degenerated(edge)) {
    // No 3D curve to keep in step with: NurbsConvert converts these as they are.
    out.curve = same_parameter_form();
    if (out.curve.IsNull()) {
      out.curve = Geom2dConvert::CurveToBSplineCurve(new Geom2d_TrimmedCurve(basis, f2, l2));
      out.first = out.curve->FirstParameter();
      out.last = out.curve->LastParameter();
    }
    return out;
  }
  if (c3d.curve.IsNull()) return std::nullopt;
  const double range = std::max(1.0, std::abs(c3d.last - c3d.first));
  if (std::abs(f2 - c3d.first) > 1e-9 * range || std::abs(l2 - c3d.last) > 1e-9 * range)
    return std::nullopt; // not SameRange: the parameters cannot be kept
  const double tol = BRep_Tool::Tolerance(edge);
  if (c3d.kind == 0) {
    out.curve = same_parameter_form();
  } else if ((c3d.kind == 1 && basis->IsKind(STANDARD_TYPE(Geom2d_Circle))) ||
             (c3d.kind == 2 && basis->IsKind(STANDARD_TYPE(Geom2d_Ellipse)))) {
    // The same conic conversion as the 3D curve's on the same range: the same angular
    // parametrisation; the check below confirms it.
    Handle(Geom2d_Curve) whole = p;
    if (!whole_period(p->IsPeriodic(), p->IsPeriodic() ? p->Period() : 0.0, f2, l2, tol))
      whole = new Geom2d_TrimmedCurve(p, f2, l2);
    Handle(Geom2d_BSplineCurve) b = Geom2dConvert::CurveToBSplineCurve(whole);
    if (!b->IsPeriodic()) reknot(b, f2, l2, 1e-12 * range);
    out.curve = b;
  }
  if (out.curve.IsNull()) return std::nullopt;

  // The check: the pcurve through the surface lands on the 3D curve within the tolerance.
  const int n = std::min(129, 17 + 2 * out.curve->NbPoles());
  for (int k = 0; k < n; ++k) {
    const double t = f2 + (l2 - f2) * k / (n - 1);
    const gp_Pnt2d uv = out.curve->Value(t);
    out.gap = std::max(out.gap, surface_->Value(uv.X(), uv.Y()).Distance(c3d.curve->Value(t)));
  }
  // A B-spline pcurve farther than the tolerance is the file's own curve: NurbsConvert keeps it
  // too (and raises the edge's tolerance); a converted line or conic is re-projected instead.
  if (out.gap > tol && !basis->IsKind(STANDARD_TYPE(Geom2d_BSplineCurve))) return std::nullopt;
  if (out.gap > tol) {
    // Samples underestimate the largest gap; the tolerance to raise to is OpenCASCADE's own
    // maximum search (what NurbsConvert's BRepTools::EvalAndUpdateTol uses), read-only here.
    GeomLib_CheckCurveOnSurface check(new GeomAdaptor_Curve(c3d.curve, f2, l2));
    check.Perform(new Adaptor3d_CurveOnSurface(new Geom2dAdaptor_Curve(out.curve, f2, l2),
                                               new GeomAdaptor_Surface(surface_)));
    if (check.IsDone()) out.gap = std::max(out.gap, check.MaxDistance());
  }
  return out;
}

} // namespace sg::cad
