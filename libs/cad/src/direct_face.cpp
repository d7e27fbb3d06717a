#include "direct_face.h"

#include "surfgrid/core/numbers.h"

#include <Adaptor2d_Curve2d.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <BSplCLib.hxx>
#include <ElCLib.hxx>
#include <ElSLib.hxx>
#include <Geom2dAdaptor_Curve.hxx>
#include <Geom2dConvert.hxx>
#include <Geom2dConvert_ApproxCurve.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_BezierCurve.hxx>
#include <Geom2d_Circle.hxx>
#include <Geom2d_Ellipse.hxx>
#include <Geom2d_Line.hxx>
#include <Geom2d_TrimmedCurve.hxx>
#include <GeomAdaptor_Curve.hxx>
#include <GeomAdaptor_Surface.hxx>
#include <GeomConvert.hxx>
#include <Geom_BezierCurve.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_Circle.hxx>
#include <Geom_ConicalSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_ElementarySurface.hxx>
#include <Geom_Ellipse.hxx>
#include <Geom_Line.hxx>
#include <Geom_Plane.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_SphericalSurface.hxx>
#include <Geom_ToroidalSurface.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TopTools_ListIteratorOfListOfShape.hxx>
#include <TopoDS.hxx>
#include <gp_Lin.hxx>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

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

// A 2D curve given by a function, with preferred cut points where it is only C1 or C0: the
// input of OpenCASCADE's adaptive approximation (AdvApprox, through Geom2dConvert_ApproxCurve).
class FunctionCurve : public Adaptor2d_Curve2d {
public:
  FunctionCurve(std::function<gp_Pnt2d(double)> f, std::vector<double> breaks)
      : f_(std::move(f)), breaks_(std::move(breaks)) {}
  Standard_Real FirstParameter() const override { return breaks_.front(); }
  Standard_Real LastParameter() const override { return breaks_.back(); }
  GeomAbs_Shape Continuity() const override { return GeomAbs_C0; }
  Standard_Integer NbIntervals(const GeomAbs_Shape) const override {
    return int(breaks_.size()) - 1;
  }
  void Intervals(TColStd_Array1OfReal& t, const GeomAbs_Shape) const override {
    for (size_t i = 0; i < breaks_.size(); ++i) t(t.Lower() + int(i)) = breaks_[i];
  }
  gp_Pnt2d Value(const Standard_Real u) const override { return f_(u); }
  void D0(const Standard_Real u, gp_Pnt2d& p) const override { p = f_(u); }
  void D1(const Standard_Real u, gp_Pnt2d& p, gp_Vec2d& v) const override {
    // Only the C0 approximation is used (values only); a difference quotient for callers that
    // ask anyway.
    const double h = 1e-7 * std::max(1.0, std::abs(breaks_.back() - breaks_.front()));
    p = f_(u);
    const double a = std::max(breaks_.front(), u - h), b = std::min(breaks_.back(), u + h);
    const gp_Pnt2d pa = f_(a), pb = f_(b);
    v = gp_Vec2d(pa, pb) / (b - a);
  }
  GeomAbs_CurveType GetType() const override { return GeomAbs_OtherCurve; }
  Handle(Adaptor2d_Curve2d) Trim(const Standard_Real first, const Standard_Real last,
                                 const Standard_Real) const override {
    std::vector<double> b = {first};
    for (double t : breaks_)
      if (t > first && t < last) b.push_back(t);
    b.push_back(last);
    return new FunctionCurve(f_, std::move(b));
  }

private:
  std::function<gp_Pnt2d(double)> f_;
  std::vector<double> breaks_;
};

struct NotExact {};

// Secant iterations for r(t) = 0 from t0 where r has slope close to 1 (the conversions keep
// radians and lengths as their parameters, re-spaced within spans by a few percent).
double solve_near(const std::function<double(double)>& r, double t0) {
  const double scale = std::max(1.0, std::abs(t0));
  double a = t0, ra = r(a);
  if (std::abs(ra) <= 1e-14 * scale) return a;
  double b = a - ra, rb = r(b);
  for (int i = 0; i < 30 && std::abs(rb) > 1e-14 * scale; ++i) {
    const double slope = (rb - ra) / (b - a);
    if (!std::isfinite(slope) || !(std::abs(slope) > 1e-3)) break; // at rounding level
    const double c = b - rb / slope;
    a = b;
    ra = rb;
    b = c;
    rb = r(b);
  }
  if (!(std::abs(rb) <= 1e-12 * scale)) throw NotExact{};
  return b;
}

// The B-spline parameter of angle `a` in GeomConvert's conversion of a circular arc (OpenCASCADE's
// Convert_TgtThetaOver2: spans of equal angle between the distinct knots, which are the angles
// themselves; within a span of angle d, a rational quadratic with weights 1, cos(d/2), 1, for
// which tan(phi/2) = tan(d/4) (2s - 1), phi measured from the span's middle and s in [0, 1]).
// Confirmed against the secant solve for each face before it is used.
double arc_parameter(double a, const std::vector<double>& knots, double period) {
  double shift = 0;
  if (period > 0) {
    shift = period * std::floor((a - knots.front()) / period);
    a -= shift;
  }
  size_t i = size_t(std::upper_bound(knots.begin(), knots.end(), a) - knots.begin());
  i = std::min(std::max<size_t>(i, 1), knots.size() - 1) - 1;
  const double d = knots[i + 1] - knots[i];
  const double phi = a - (knots[i] + 0.5 * d);
  const double s = 0.5 + std::tan(0.5 * phi) / (2 * std::tan(0.25 * d));
  return knots[i] + s * d + shift;
}

// What to do with a pcurve that misses its 3D curve: within twice the tolerance (files round,
// IGES 3D curves built from the pcurves reach about their tolerance) it is the file's geometry,
// kept. Farther (as1_ideas_bspline.stp: 0.017 mm at 1e-7) the 3D curve is projected instead, as
// NurbsConvert does; when that misses too (the 3D curve is off the surface), the closer of the
// two is kept. Whenever the result misses, the gap is returned (x1.25: samples underestimate
// the largest gap a little) and the caller raises the edge's tolerance to it, as NurbsConvert
// does.
template <class Projection>
std::optional<DirectPcurve> settle(DirectPcurve out, double tol, Projection projected) {
  if (out.gap <= tol) return out;
  if (out.gap > 2 * tol) {
    const std::optional<DirectPcurve> p = projected();
    if (p && p->gap <= tol) return p;
    if (p && p->gap < out.gap) out = *p; // the 3D curve is off the surface too
  }
  out.gap *= 1.25;
  return out;
}

// The largest distance between the pcurve mapped through the surface and the 3D curve, at n
// equally spaced parameters of [f, l]. Through adaptors, which cache each span's polynomial:
// consecutive samples mostly share a span (3x faster than the B-splines' own Value).
double gap_to_3d_curve(const Handle(Geom_BSplineSurface) & surface,
                       const Handle(Geom2d_BSplineCurve) & pcurve, const Handle(Geom_Curve) & curve,
                       double f, double l, int n) {
  GeomAdaptor_Surface s(surface);
  Geom2dAdaptor_Curve p(pcurve);
  GeomAdaptor_Curve c(curve);
  double gap = 0;
  for (int k = 0; k < n; ++k) {
    const double t = f + (l - f) * k / (n - 1);
    const gp_Pnt2d uv = p.Value(t);
    gap = std::max(gap, s.Value(uv.X(), uv.Y()).Distance(c.Value(t)));
  }
  return gap;
}

double wrap_angle(double a) {
  return std::remainder(a, 2 * kPi);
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
    out.original_bspline = true;
    return out;
  }
  if (basis->IsKind(STANDARD_TYPE(Geom_BezierCurve))) {
    out.curve = GeomConvert::CurveToBSplineCurve(basis); // knots 0 and 1: same parameter
    return out;
  }
  if (basis->IsKind(STANDARD_TYPE(Geom_Line)))
    out.kind = EdgeCurveKind::parameter_kept;
  else if (basis->IsKind(STANDARD_TYPE(Geom_Circle)))
    out.kind = EdgeCurveKind::circle;
  else if (basis->IsKind(STANDARD_TYPE(Geom_Ellipse)))
    out.kind = EdgeCurveKind::ellipse;
  else
    out.kind = EdgeCurveKind::other;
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

bool edge_untouched(const TopoDS_Edge& edge, const TopTools_ListOfShape& faces) {
  double f, l;
  const Handle(Geom_Curve) c = BRep_Tool::Curve(edge, f, l);
  if (c.IsNull() ||
      !(c->IsKind(STANDARD_TYPE(Geom_BSplineCurve)) || c->IsKind(STANDARD_TYPE(Geom_BezierCurve))))
    return false;
  auto spline_2d = [](const Handle(Geom2d_Curve) & p) {
    return !p.IsNull() && (p->IsKind(STANDARD_TYPE(Geom2d_BSplineCurve)) ||
                           p->IsKind(STANDARD_TYPE(Geom2d_BezierCurve)));
  };
  for (TopTools_ListIteratorOfListOfShape it(faces); it.More(); it.Next()) {
    const TopoDS_Face face = TopoDS::Face(it.Value());
    const Handle(Geom_Surface) s = BRep_Tool::Surface(face);
    if (s.IsNull() || !(s->IsKind(STANDARD_TYPE(Geom_BSplineSurface)) ||
                        s->IsKind(STANDARD_TYPE(Geom_BezierSurface))))
      return false;
    if (!spline_2d(BRep_Tool::CurveOnSurface(edge, face, f, l))) return false;
    if (BRep_Tool::IsClosed(edge, face) &&
        !spline_2d(BRep_Tool::CurveOnSurface(TopoDS::Edge(edge.Reversed()), face, f, l)))
      return false;
  }
  return true;
}

DirectFace::DirectFace(const TopoDS_Face& face)
    : face_(TopoDS::Face(face.Oriented(TopAbs_FORWARD))) {
  const Handle(Geom_Surface) s = BRep_Tool::Surface(face_); // with the face's location
  if (s.IsNull()) return;
  if (auto b = Handle(Geom_BSplineSurface)::DownCast(s)) {
    surface_ = b;
    file_surface_ = true;
    return;
  }
  if (s->IsKind(STANDARD_TYPE(Geom_BezierSurface))) {
    surface_ = GeomConvert::SurfaceToBSplineSurface(s); // knots 0 and 1: same parameters
    return;
  }
  const Handle(Standard_Type) type = s->DynamicType();
  if (type == STANDARD_TYPE(Geom_CylindricalSurface) ||
      type == STANDARD_TYPE(Geom_ConicalSurface) || type == STANDARD_TYPE(Geom_SphericalSurface) ||
      type == STANDARD_TYPE(Geom_ToroidalSurface)) {
    convert_analytic(s);
    return;
  }
  if (type != STANDARD_TYPE(Geom_Plane)) return;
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

// NurbsConvert's surface for an analytic face (BRepTools_NurbsConvertModification::NewSurface):
// the face's (u,v) box, snapped to the surface's bounds within a tenth of the face tolerance and
// clamped to them in non-periodic directions, at most one period; trimmed when it differs from
// the bounds by more than the tolerance; GeomConvert; a non-periodic direction re-knotted onto
// the box when GeomConvert moved its start by more than the resolution of the tolerance.
void DirectFace::convert_analytic(const Handle(Geom_Surface) & s) {
  double cu1, cu2, cv1, cv2, su1, su2, sv1, sv2;
  BRepTools::UVBounds(face_, cu1, cu2, cv1, cv2);
  s->Bounds(su1, su2, sv1, sv2);
  const double tol = BRep_Tool::Tolerance(face_);
  double u1 = cu1, u2 = cu2, v1 = cv1, v2 = cv2;
  auto snap = [&](double& x, double bound) {
    if (std::abs(x - bound) <= 0.1 * tol) x = bound;
  };
  snap(u1, su1);
  snap(u2, su2);
  snap(v1, sv1);
  snap(v2, sv2);
  if (!s->IsUPeriodic()) {
    u1 = std::max(su1, cu1);
    u2 = std::min(su2, cu2);
  } else if (u2 - u1 > s->UPeriod()) {
    u2 = u1 + s->UPeriod();
  }
  if (!s->IsVPeriodic()) {
    v1 = std::max(sv1, cv1);
    v2 = std::min(sv2, cv2);
  } else if (v2 - v1 > s->VPeriod()) {
    v2 = v1 + s->VPeriod();
  }
  if (!(u2 > u1) || !(v2 > v1)) return;
  Handle(Geom_Surface) trimmed = s;
  if (std::abs(su1 - u1) > tol || std::abs(su2 - u2) > tol || std::abs(sv1 - v1) > tol ||
      std::abs(sv2 - v2) > tol)
    trimmed = new Geom_RectangularTrimmedSurface(s, u1, u2, v1, v2);
  trimmed->Bounds(su1, su2, sv1, sv2);
  Handle(Geom_BSplineSurface) b = GeomConvert::SurfaceToBSplineSurface(trimmed);
  double ut = 0, vt = 0;
  b->Resolution(tol, ut, vt);
  if (std::abs(cu1 - su1) > ut && !b->IsUPeriodic()) {
    TColStd_Array1OfReal k(1, b->NbUKnots());
    b->UKnots(k);
    BSplCLib::Reparametrize(u1, u2, k);
    b->SetUKnots(k);
  }
  if (std::abs(cv1 - sv1) > vt && !b->IsVPeriodic()) {
    TColStd_Array1OfReal k(1, b->NbVKnots());
    b->VKnots(k);
    BSplCLib::Reparametrize(v1, v2, k);
    b->SetVKnots(k);
  }
  // Iso curves for psi^-1: along u at a v away from poles and apexes (the largest distance from
  // the axis among a few), along v at the middle of u.
  double bu1, bu2, bv1, bv2;
  b->Bounds(bu1, bu2, bv1, bv2);
  const gp_Ax1 axis = Handle(Geom_ElementarySurface)::DownCast(s)->Axis();
  double best = -1, v_ref = 0.5 * (bv1 + bv2);
  for (double w : {0.5, 0.3, 0.7, 0.1, 0.9}) {
    const double v = bv1 + w * (bv2 - bv1);
    const double d = gp_Lin(axis).Distance(b->Value(0.5 * (bu1 + bu2), v));
    if (d > best * 1.5) {
      best = d;
      v_ref = v;
    }
  }
  surface_ = b;
  analytic_ = s;
  u_iso_ = b->VIso(v_ref);
  v_iso_ = b->UIso(0.5 * (bu1 + bu2));
  v_angle_ = s->DynamicType() == STANDARD_TYPE(Geom_ToroidalSurface);
  // Cylinders and cones keep the length along the axis (or the generatrix) as v, linearly;
  // confirmed at a few points, then psi^-1 leaves v alone.
  if (s->DynamicType() == STANDARD_TYPE(Geom_CylindricalSurface) ||
      s->DynamicType() == STANDARD_TYPE(Geom_ConicalSurface)) {
    bool linear = true;
    for (double w : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      const double v = bv1 + w * (bv2 - bv1);
      double a, b;
      analytic_parameters(v_iso_->Value(v), a, b);
      linear = linear && std::abs(b - v) <= 1e-13 * std::max(1.0, std::abs(v));
    }
    v_linear_ = linear;
  }
  // Closed-form psi^-1 along the angular directions when it agrees with the solve.
  auto closed_form = [&](bool along_u, std::vector<double>& knots, double& period) {
    const TColStd_Array1OfReal& k = along_u ? b->UKnots() : b->VKnots();
    std::vector<double> ks(k.begin(), k.end());
    const bool periodic = along_u ? b->IsUPeriodic() : b->IsVPeriodic();
    const double p = periodic ? (along_u ? b->UPeriod() : b->VPeriod()) : 0.0;
    const double lo = along_u ? bu1 : bv1, hi = along_u ? bu2 : bv2;
    try {
      for (double w : {0.0, 0.07, 0.26, 0.5, 0.61, 0.93, 1.0}) {
        const double a = lo + w * (hi - lo);
        const double exact = solve_iso(a, along_u);
        if (!(std::abs(arc_parameter(a, ks, p) - exact) <= 1e-12 * std::max(1.0, std::abs(a))))
          return;
      }
    } catch (const NotExact&) {
      return;
    }
    knots = std::move(ks);
    period = p;
  };
  closed_form(true, u_knots_, u_period_);
  if (!v_linear_ && (s->DynamicType() == STANDARD_TYPE(Geom_SphericalSurface) || v_angle_))
    closed_form(false, v_knots_, v_period_);
}

void DirectFace::analytic_parameters(const gp_Pnt& p, double& u, double& v) const {
  if (auto c = Handle(Geom_CylindricalSurface)::DownCast(analytic_))
    ElSLib::Parameters(c->Cylinder(), p, u, v);
  else if (auto k = Handle(Geom_ConicalSurface)::DownCast(analytic_))
    ElSLib::Parameters(k->Cone(), p, u, v);
  else if (auto sp = Handle(Geom_SphericalSurface)::DownCast(analytic_))
    ElSLib::Parameters(sp->Sphere(), p, u, v);
  else
    ElSLib::Parameters(Handle(Geom_ToroidalSurface)::DownCast(analytic_)->Torus(), p, u, v);
}

double DirectFace::new_u(double u) const {
  if (!u_knots_.empty()) return arc_parameter(u, u_knots_, u_period_);
  return solve_iso(u, true);
}

double DirectFace::new_v(double v) const {
  if (v_linear_) return v;
  if (!v_knots_.empty()) return arc_parameter(v, v_knots_, v_period_);
  return solve_iso(v, false);
}

double DirectFace::solve_iso(double a, bool along_u) const {
  const Handle(Geom_Curve)& iso = along_u ? u_iso_ : v_iso_;
  const bool angle = along_u || v_angle_; // u is an angle on all four surfaces
  return solve_near(
      [&](double t) {
        double u, v;
        analytic_parameters(iso->Value(t), u, v);
        const double d = (along_u ? u : v) - a;
        return angle ? wrap_angle(d) : d;
      },
      a);
}

std::optional<DirectPcurve> DirectFace::pcurve(const TopoDS_Edge& edge, const EdgeCurve& c3d,
                                               bool as_is) const {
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
    if (!analytic_.IsNull()) return composed(edge, c3d, p, f2, l2);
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
  if (as_is && file_surface_ && c3d.untouched) {
    out.curve = same_parameter_form();
    if (!out.curve.IsNull()) return out;
  }
  const double range = std::max(1.0, std::abs(c3d.last - c3d.first));
  if (std::abs(f2 - c3d.first) > 1e-9 * range || std::abs(l2 - c3d.last) > 1e-9 * range)
    return std::nullopt; // not SameRange: the parameters cannot be kept
  if (!analytic_.IsNull()) return composed(edge, c3d, p, f2, l2);
  const double tol = BRep_Tool::Tolerance(edge);
  if (c3d.kind == EdgeCurveKind::parameter_kept) {
    out.curve = same_parameter_form();
  } else if ((c3d.kind == EdgeCurveKind::circle && basis->IsKind(STANDARD_TYPE(Geom2d_Circle))) ||
             (c3d.kind == EdgeCurveKind::ellipse && basis->IsKind(STANDARD_TYPE(Geom2d_Ellipse)))) {
    // The same conic conversion as the 3D curve's on the same range: the same angular
    // parametrisation; the check below confirms it.
    Handle(Geom2d_Curve) whole = p;
    if (!whole_period(p->IsPeriodic(), p->IsPeriodic() ? p->Period() : 0.0, f2, l2, tol))
      whole = new Geom2d_TrimmedCurve(p, f2, l2);
    Handle(Geom2d_BSplineCurve) b = Geom2dConvert::CurveToBSplineCurve(whole);
    if (!b->IsPeriodic()) reknot(b, f2, l2, 1e-12 * range);
    out.curve = b;
  }
  if (out.curve.IsNull()) return composed(edge, c3d, p, f2, l2);

  // The check: every pcurve, also the file's own B-spline ones, must land on the 3D curve within
  // the edge's tolerance. Files claim SameParameter without it (as1_ideas_bspline.stp: B-spline
  // pcurves 0.017 mm off at 1e-7); those are re-projected, as NurbsConvert does.
  out.gap = gap_to_3d_curve(surface_, out.curve, c3d.curve, f2, l2,
                            std::min(129, 17 + 2 * out.curve->NbPoles()));
  return settle(out, tol, [&] { return composed(edge, c3d, p, f2, l2, true); });
}

namespace {

// The point of the surface nearest `target`, by Gauss-Newton from `w`, damped so that it stands
// still along a collapsed direction at a pole; at most 8 steps.
gp_Pnt2d foot_point(const GeomAdaptor_Surface& surface, gp_Pnt2d w, const gp_Pnt& target) {
  for (int it = 0; it < 8; ++it) {
    gp_Pnt q;
    gp_Vec su, sv;
    surface.D1(w.X(), w.Y(), q, su, sv);
    const gp_Vec r(q, target);
    const double a = su.Dot(su), b = su.Dot(sv), c = sv.Dot(sv);
    const double lambda = 1e-14 * (a + c);
    const double det = (a + lambda) * (c + lambda) - b * b;
    if (!(det > 0)) break;
    const double ru = su.Dot(r), rv = sv.Dot(r);
    const double du = ((c + lambda) * ru - b * rv) / det;
    const double dv = ((a + lambda) * rv - b * ru) / det;
    w.SetCoord(w.X() + du, w.Y() + dv);
    if (std::abs(du) + std::abs(dv) <= 1e-14 * (1 + std::abs(w.X()) + std::abs(w.Y()))) break;
  }
  return w;
}

// Appends to `breaks` the parameters where the sampled composition (ws at ts, n >= 2) crosses
// one of `knots` in u (along_u) or v, interpolated linearly within its sample interval; a
// periodic direction crosses every period's copy of a knot.
void add_knot_crossings(const std::vector<double>& ts, const std::vector<gp_Pnt2d>& ws,
                        const TColStd_Array1OfReal& knots, bool periodic, double period,
                        bool along_u, std::vector<double>& breaks) {
  for (size_t k = 0; k + 1 < ts.size(); ++k) {
    const double a = along_u ? ws[k].X() : ws[k].Y();
    const double b = along_u ? ws[k + 1].X() : ws[k + 1].Y();
    const double lo = std::min(a, b), hi = std::max(a, b);
    if (!(hi > lo)) continue;
    for (int i = knots.Lower(); i <= knots.Upper(); ++i) {
      double kv = knots(i);
      if (periodic) kv += period * std::ceil((lo - kv) / period);
      for (; kv < hi; kv += periodic ? period : 2 * (hi - lo) + 1) {
        if (kv > lo) breaks.push_back(ts[k] + (ts[k + 1] - ts[k]) * (kv - a) / (b - a));
        if (!periodic) break;
      }
    }
  }
}

// Preferred cuts of the composition F on [f, l]: the 3D curve's knots (unless the parameter is
// kept), the file pcurve's knots and, when `crossed` is not null (analytic faces: psi^-1 is only
// C1 at the B-spline's knots), where F crosses that surface's knots. Sorted, ascending by more
// than 1e-9 of the range, from f to l.
std::vector<double> composition_cuts(const EdgeCurve& c3d, bool parameter_kept,
                                     const Handle(Geom2d_Curve) & p, double f, double l,
                                     const Handle(Geom_BSplineSurface) & crossed,
                                     const std::function<gp_Pnt2d(double)>& F) {
  std::vector<double> breaks = {f, l};
  auto add_knots = [&](const TColStd_Array1OfReal& knots) {
    for (int i = knots.Lower(); i <= knots.Upper(); ++i)
      if (knots(i) > f && knots(i) < l) breaks.push_back(knots(i));
  };
  if (!parameter_kept) add_knots(c3d.curve->Knots());
  if (auto b = Handle(Geom2d_BSplineCurve)::DownCast(strip(p))) add_knots(b->Knots());
  if (!crossed.IsNull()) {
    const int n = 33;
    std::vector<double> ts(n);
    std::vector<gp_Pnt2d> ws(n);
    for (int k = 0; k < n; ++k) {
      ts[size_t(k)] = f + (l - f) * k / (n - 1);
      ws[size_t(k)] = F(ts[size_t(k)]);
    }
    add_knot_crossings(ts, ws, crossed->UKnots(), crossed->IsUPeriodic(),
                       crossed->IsUPeriodic() ? crossed->UPeriod() : 0.0, true, breaks);
    add_knot_crossings(ts, ws, crossed->VKnots(), crossed->IsVPeriodic(),
                       crossed->IsVPeriodic() ? crossed->VPeriod() : 0.0, false, breaks);
  }
  std::sort(breaks.begin(), breaks.end());
  std::vector<double> cuts;
  for (double t : breaks)
    if (cuts.empty() || t - cuts.back() > 1e-9 * (l - f)) cuts.push_back(t);
  if (cuts.back() < l) cuts.back() = l;
  return cuts;
}

// The (u,v) tolerance AdvApprox works to for an edge of 3D tolerance `tol`: 1/20 of it through
// the surface's resolution, but not below what doubles resolve in the composition (secant solves
// to ~1e-14; a tighter request only multiplies AdvApprox's segments). A projection only has to
// stay within the tolerance of the 3D curve: 1/5 of it (3D curves off their surface make the
// projected points noisy at that level).
double composition_tolerance_2d(const Handle(Geom_BSplineSurface) & surface,
                                const GeomAdaptor_Surface& adaptor, double tol, bool project) {
  double u1, u2, v1, v2;
  surface->Bounds(u1, u2, v1, v2);
  const double floor2d = 1e-11 * (1 + std::max(std::abs(u2 - u1), std::abs(v2 - v1)));
  const double share = project ? 0.2 : 0.05;
  return std::max(floor2d, share * std::min(adaptor.UResolution(tol), adaptor.VResolution(tol)));
}

} // namespace

// p_new(t) = psi^-1(p_file(sigma(t))), approximated by AdvApprox to 1/20 of the edge tolerance
// in (u,v) (through the surface's resolution), cut preferably where the composition is only
// C1 or C0, then checked in 3D like the direct pcurves.
std::optional<DirectPcurve> DirectFace::composed(const TopoDS_Edge& edge, const EdgeCurve& c3d,
                                                 const Handle(Geom2d_Curve) & p, double f, double l,
                                                 bool project) const {
  if (c3d.kind == EdgeCurveKind::other || !(l > f)) return std::nullopt;
  const bool degenerate = BRep_Tool::Degenerated(edge);
  if (!degenerate && c3d.curve.IsNull()) return std::nullopt;
  try {
    gp_Circ circle;
    gp_Elips ellipse;
    if (!degenerate && c3d.kind != EdgeCurveKind::parameter_kept) {
      double a, b;
      const Handle(Geom_Curve) original = strip(BRep_Tool::Curve(edge, a, b));
      if (auto c = Handle(Geom_Circle)::DownCast(original))
        circle = c->Circ();
      else if (auto e = Handle(Geom_Ellipse)::DownCast(original))
        ellipse = e->Elips();
      else
        return std::nullopt;
    }
    const EdgeCurveKind kind = degenerate ? EdgeCurveKind::parameter_kept : c3d.kind;
    GeomAdaptor_Surface adaptor(surface_); // span caches for the many evaluations below
    GeomAdaptor_Curve curve3d;
    if (!c3d.curve.IsNull()) curve3d.Load(c3d.curve);
    Geom2dAdaptor_Curve file_pcurve(p);
    auto sigma = [&](double t) {
      if (kind == EdgeCurveKind::parameter_kept) return t;
      const gp_Pnt q = curve3d.Value(t);
      double s = kind == EdgeCurveKind::circle ? ElCLib::Parameter(circle, q)
                                               : ElCLib::Parameter(ellipse, q);
      s += 2 * kPi * std::round((t - s) / (2 * kPi));
      if (std::abs(s - t) > 0.5) throw NotExact{};
      return s;
    };
    auto F = [&](double t) {
      gp_Pnt2d w = file_pcurve.Value(sigma(t));
      if (!analytic_.IsNull()) w = gp_Pnt2d(new_u(w.X()), new_v(w.Y()));
      // The 3D curve's point projected onto the B-spline, from the file's pcurve.
      if (project && !degenerate) w = foot_point(adaptor, w, curve3d.Value(t));
      return w;
    };
    const std::vector<double> cuts =
        composition_cuts(c3d, kind == EdgeCurveKind::parameter_kept, p, f, l,
                         analytic_.IsNull() ? Handle(Geom_BSplineSurface)() : surface_, F);

    const double tol = BRep_Tool::Tolerance(edge);
    const double tol2d = composition_tolerance_2d(surface_, adaptor, tol, project);
    Handle(FunctionCurve) fc = new FunctionCurve(F, cuts);
    Geom2dConvert_ApproxCurve approx(fc, tol2d, GeomAbs_C0, project ? 64 : 1000, 14);
    if (!approx.HasResult() || !(approx.MaxError() <= tol2d)) return std::nullopt;
    DirectPcurve out;
    out.curve = approx.Curve();
    out.first = f;
    out.last = l;
    if (!degenerate) {
      out.gap = gap_to_3d_curve(surface_, out.curve, c3d.curve, f, l,
                                std::min(257, 17 + 2 * out.curve->NbPoles()));
      if (!project) return settle(out, tol, [&] { return composed(edge, c3d, p, f, l, true); });
    }
    return out;
  } catch (const NotExact&) {
    return std::nullopt;
  } catch (const Standard_Failure&) {
    return std::nullopt;
  }
}

} // namespace sg::cad
