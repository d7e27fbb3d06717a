#include "surfgrid/cad/import_step_iges.h"

#include "extend_surface.h"
#include "face_topology.h"
#include "occt_nurbs.h"
#include "read_cad_model.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/tool_main.h"

#include <BRepBuilderAPI_NurbsConvert.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepLib.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <BndLib_Add2dCurve.hxx>
#include <Bnd_Box2d.hxx>
#include <Geom2dConvert.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_BezierCurve.hxx>
#include <Geom2d_Line.hxx>
#include <Geom2d_TrimmedCurve.hxx>
#include <GeomConvert.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_BezierCurve.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_Line.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <Precision.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_DataMapOfShapeInteger.hxx>
#include <TopoDS.hxx>

#include <algorithm>
#include <cmath>
#include <map>

namespace sg::cad {

double millimetres_per_unit(const std::string& unit) {
  static const std::map<std::string, double> units = {{"mm", 1.0},  {"cm", 10.0},  {"m", 1000.0},
                                                      {"in", 25.4}, {"ft", 304.8}, {"um", 1e-3}};
  const auto it = units.find(unit);
  if (it == units.end()) throw_usage("unknown unit '" + unit + "' (mm, cm, m, in, ft, um)");
  return it->second;
}

namespace {

struct Converter {
  const std::string& path;
  double scale;
  TopTools_IndexedMapOfShape edges;                  // of the model: edge id = index
  TopTools_DataMapOfShapeInteger converted_edge_ids; // converted edge -> id
  std::vector<char> edge_done;
  std::vector<io::Edge> table; // by edge id; filled in place, copied out in id order (moving an
                               // io::Edge trips GCC 12's -Wmaybe-uninitialized in std::sort)
  io::PatchFile& out;
  std::vector<std::string>& warnings;

  std::string place(int face_id) const { return "face " + std::to_string(face_id); }

  // The face's surface as a B-spline. NurbsConvert leaves B-spline faces as they are and turns
  // the others into B-splines; Bezier or trimmed leftovers are converted here.
  Handle(Geom_BSplineSurface) face_surface(const TopoDS_Face& face, int face_id) {
    Handle(Geom_Surface) s = BRep_Tool::Surface(face); // with the face's location applied
    if (s.IsNull()) throw_bad_input(path, place(face_id), "face without a surface");
    while (auto t = Handle(Geom_RectangularTrimmedSurface)::DownCast(s)) s = t->BasisSurface();
    if (auto b = Handle(Geom_BSplineSurface)::DownCast(s)) return b;
    if (s->IsKind(STANDARD_TYPE(Geom_BezierSurface)))
      return GeomConvert::SurfaceToBSplineSurface(s);
    double u0, u1, v0, v1;
    BRepTools::UVBounds(face, u0, u1, v0, v1);
    warnings.push_back(place(face_id) + ": surface not converted by NurbsConvert; converted on "
                                        "its parametric box");
    return GeomConvert::SurfaceToBSplineSurface(
        new Geom_RectangularTrimmedSurface(s, u0, u1, v0, v1));
  }

  static nurbs::BSplineCurve pcurve(const TopoDS_Edge& edge, const TopoDS_Face& face, double& first,
                                    double& last) {
    Handle(Geom2d_Curve) c = BRep_Tool::CurveOnSurface(edge, face, first, last);
    if (c.IsNull()) return {};
    while (auto t = Handle(Geom2d_TrimmedCurve)::DownCast(c)) c = t->BasisCurve();
    if (auto b = Handle(Geom2d_BSplineCurve)::DownCast(c)) return to_nurbs(*b);
    // Lines keep their parameter (degree-1 B-spline); conics are re-parametrised.
    Handle(Geom2d_BSplineCurve) b =
        Geom2dConvert::CurveToBSplineCurve(new Geom2d_TrimmedCurve(c, first, last));
    first = b->FirstParameter();
    last = b->LastParameter();
    return to_nurbs(*b);
  }

  int edge_id(const TopoDS_Edge& edge, int face_id) {
    int id = 0;
    if (!converted_edge_ids.Find(edge, id) || id == 0)
      throw_bad_input(path, place(face_id), "edge not found in the model's edge map");
    if (edge_done[size_t(id)]) return id;
    edge_done[size_t(id)] = 1;
    io::Edge& e = table[size_t(id)];
    e.id = id;
    e.degenerate = BRep_Tool::Degenerated(edge);
    if (!e.degenerate) {
      double f = 0, l = 0;
      Handle(Geom_Curve) c = BRep_Tool::Curve(edge, f, l);
      if (c.IsNull()) {
        // IGES trimming curves given only in (u,v): build the 3D curve from the pcurve, to the
        // edge's tolerance; BuildCurve3d raises the tolerance to what it reached.
        BRepLib::BuildCurve3d(edge, std::max(BRep_Tool::Tolerance(edge), Precision::Confusion()));
        c = BRep_Tool::Curve(edge, f, l);
      }
      if (c.IsNull()) {
        warnings.push_back(place(face_id) + ": edge " + std::to_string(id) +
                           " has no 3D curve; written without one");
      } else {
        while (auto t = Handle(Geom_TrimmedCurve)::DownCast(c)) c = t->BasisCurve();
        Handle(Geom_BSplineCurve) b = Handle(Geom_BSplineCurve)::DownCast(c);
        if (b.IsNull()) {
          b = GeomConvert::CurveToBSplineCurve(new Geom_TrimmedCurve(c, f, l));
          f = b->FirstParameter();
          l = b->LastParameter();
        }
        e.curve.emplace(to_nurbs(*b, scale));
        e.t_first = f;
        e.t_last = l;
      }
    }
    e.tolerance = BRep_Tool::Tolerance(edge) * scale;
    return id;
  }

  io::Patch patch(const TopoDS_Face& original, const TopoDS_Face& converted_in, int face_id) {
    const TopoDS_Face converted = TopoDS::Face(converted_in.Oriented(TopAbs_FORWARD));
    io::Patch p;
    p.id = face_id;
    p.source_type = surface_type_name(original);
    p.name = "face " + std::to_string(face_id) + " (" + p.source_type + ")";
    p.reversed = original.Orientation() == TopAbs_REVERSED;
    p.surface = to_nurbs(*face_surface(converted, face_id), scale);
    nurbs::validate(p.surface, place(face_id) + " surface");

    for (const FaceWire& wire : face_wires(converted)) {
      io::Loop loop;
      loop.outer = wire.outer;
      for (const TopoDS_Edge& edge : wire.edges) {
        io::EdgeUse use;
        use.pcurve = pcurve(edge, converted, use.t_first, use.t_last);
        if (use.pcurve.poles.empty())
          throw_bad_input(path, place(face_id), "edge without a 2D curve on the face");
        use.edge_id = edge_id(edge, face_id);
        use.reversed = edge.Orientation() == TopAbs_REVERSED;
        use.seam = BRep_Tool::IsClosed(edge, converted);
        loop.edges.push_back(std::move(use));
      }
      if (!loop.edges.empty()) p.loops.push_back(std::move(loop));
    }

    // The domain: the face's (u,v) box. BRepTools::UVBounds clamps it to the surface's
    // domain, but trimming curves may run a little outside it (up to 1e-3 of the range in
    // hammer_occt.igs); then the surface is extended exactly (extend_surface.h) and the box
    // taken from the pcurves themselves.
    BRepTools::UVBounds(converted, p.u_min, p.u_max, p.v_min, p.v_max);
    Bnd_Box2d poles_box;
    for (const io::Loop& loop : p.loops)
      for (const io::EdgeUse& use : loop.edges)
        for (const Vec3& q : use.pcurve.poles) poles_box.Add(gp_Pnt2d(q.x, q.y));
    if (!poles_box.IsVoid()) {
      double a, b, c, d;
      poles_box.Get(a, c, b, d);
      if (a < p.u_min || b > p.u_max || c < p.v_min || d > p.v_max) {
        Bnd_Box2d exact; // the convex hull of the poles overestimates; measure the curves
        for (const FaceWire& wire : face_wires(converted))
          for (const TopoDS_Edge& edge : wire.edges) {
            double f, l;
            Handle(Geom2d_Curve) c2 = BRep_Tool::CurveOnSurface(edge, converted, f, l);
            if (!c2.IsNull()) BndLib_Add2dCurve::AddOptimal(c2, f, l, 0.0, exact);
          }
        if (!exact.IsVoid()) {
          exact.Get(a, c, b, d);
          p.u_min = std::min(p.u_min, a);
          p.u_max = std::max(p.u_max, b);
          p.v_min = std::min(p.v_min, c);
          p.v_max = std::max(p.v_max, d);
        }
      }
    }
    extend_surface(p.surface, p.u_min, p.u_max, p.v_min, p.v_max);
    clamp_domain(p.u_min, p.u_max, p.surface.u_first(), p.surface.u_last(), p.surface.periodic_u);
    clamp_domain(p.v_min, p.v_max, p.surface.v_first(), p.surface.v_last(), p.surface.periodic_v);
    return p;
  }

  // UVBounds comes from the pcurves' boxes, which may stick out of the surface a little.
  static void clamp_domain(double& lo, double& hi, double first, double last, bool periodic) {
    if (periodic) {
      if (hi - lo > last - first) hi = lo + (last - first);
      return;
    }
    lo = std::max(lo, first);
    hi = std::min(hi, last);
  }
};

// True when some face, 3D curve or pcurve is not already a B-spline, Bezier or line: only then
// is NurbsConvert needed (rational 3D curves count as not simple, see below). Files of
// polynomial B-spline faces only (bearing_occt.igs, hammer_occt.igs) skip
// it; it cost them 1.5x the read and transfer (bench/cad). Lines convert to degree-1 B-splines
// with the same parameter, so pcurves and 3D curves stay in step without it.
bool needs_nurbs_convert(const TopoDS_Shape& shape) {
  auto simple_surface = [](Handle(Geom_Surface) s) {
    while (auto t = Handle(Geom_RectangularTrimmedSurface)::DownCast(s)) s = t->BasisSurface();
    return s->IsKind(STANDARD_TYPE(Geom_BSplineSurface)) ||
           s->IsKind(STANDARD_TYPE(Geom_BezierSurface));
  };
  // A rational 3D curve beside a polynomial pcurve is where files claim SameParameter without
  // it (as1_ideas_bspline.stp: 0.017 mm at 1e-7 tolerance); NurbsConvert re-fits those pcurves.
  auto simple_curve = [](Handle(Geom_Curve) c) {
    while (auto t = Handle(Geom_TrimmedCurve)::DownCast(c)) c = t->BasisCurve();
    if (auto b = Handle(Geom_BSplineCurve)::DownCast(c)) {
      const TColStd_Array1OfReal* w = b->Weights();
      if (!w) return true;
      for (int i = w->Lower(); i <= w->Upper(); ++i)
        if ((*w)(i) != (*w)(w->Lower())) return false;
      return true;
    }
    return c->IsKind(STANDARD_TYPE(Geom_Line));
  };
  auto simple_pcurve = [](Handle(Geom2d_Curve) c) {
    while (auto t = Handle(Geom2d_TrimmedCurve)::DownCast(c)) c = t->BasisCurve();
    return c->IsKind(STANDARD_TYPE(Geom2d_BSplineCurve)) || c->IsKind(STANDARD_TYPE(Geom2d_Line)) ||
           c->IsKind(STANDARD_TYPE(Geom2d_BezierCurve));
  };
  for (TopExp_Explorer f(shape, TopAbs_FACE); f.More(); f.Next()) {
    const TopoDS_Face face = TopoDS::Face(f.Current());
    const Handle(Geom_Surface) s = BRep_Tool::Surface(face);
    if (s.IsNull() || !simple_surface(s)) return true;
    for (TopExp_Explorer e(face, TopAbs_EDGE); e.More(); e.Next()) {
      const TopoDS_Edge edge = TopoDS::Edge(e.Current());
      double a, b;
      const Handle(Geom_Curve) c = BRep_Tool::Curve(edge, a, b);
      if (!c.IsNull() && !simple_curve(c)) return true;
      const Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(edge, face, a, b);
      if (pc.IsNull() || !simple_pcurve(pc)) return true;
    }
  }
  return false;
}

} // namespace

ImportResult import_step_iges(const std::string& path, const ImportOptions& options) {
  const double scale = 1.0 / millimetres_per_unit(options.unit);
  CadModel model = read_cad_model(path, options.heal);
  ImportResult result;
  result.warnings = model.warnings;
  result.model_face_count = model.faces.Extent();
  io::PatchFile& out = result.patches;
  out.units = options.unit;
  out.source_file = base_name(path);
  out.source_sha256 = model.sha256;
  out.generator = std::string("sg-import ") + version_string();

  std::vector<int> ids = options.faces;
  if (ids.empty())
    for (int i = 1; i <= model.faces.Extent(); ++i) ids.push_back(i);
  for (int id : ids)
    if (id < 1 || id > model.faces.Extent())
      throw_bad_input(path, "",
                      "face " + std::to_string(id) + " does not exist (the model has " +
                          std::to_string(model.faces.Extent()) + " faces)");

  // Edge ids: indices into the model's edge map; the converted edges are looked up through
  // the converter's history.
  Converter conv{path, scale, {}, {}, {}, {}, out, result.warnings};
  TopExp::MapShapes(model.shape, TopAbs_EDGE, conv.edges);
  conv.edge_done.assign(size_t(conv.edges.Extent()) + 1, 0);
  conv.table.resize(conv.edge_done.size());

  BRepBuilderAPI_NurbsConvert whole;
  bool whole_done = false;
  const bool convert = needs_nurbs_convert(model.shape);
  if (!convert)
    for (int i = 1; i <= conv.edges.Extent(); ++i) conv.converted_edge_ids.Bind(conv.edges(i), i);
  try {
    if (convert) whole.Perform(model.shape, false);
    whole_done = convert && whole.IsDone();
    if (whole_done)
      for (int i = 1; i <= conv.edges.Extent(); ++i)
        conv.converted_edge_ids.Bind(whole.ModifiedShape(conv.edges(i)), i);
  } catch (const Standard_Failure& e) {
    whole_done = false;
    conv.converted_edge_ids.Clear();
    result.warnings.push_back(std::string("converting the whole model to B-splines failed (") +
                              e.GetMessageString() + "); converting face by face");
  }

  for (int id : ids) {
    const TopoDS_Face original = TopoDS::Face(model.faces(id));
    try {
      TopoDS_Face face;
      if (!convert) {
        face = original;
      } else if (whole_done) {
        face = TopoDS::Face(whole.ModifiedShape(original));
      } else {
        BRepBuilderAPI_NurbsConvert one(original, false);
        face = TopoDS::Face(one.Shape());
        TopTools_IndexedMapOfShape face_edges;
        TopExp::MapShapes(original, TopAbs_EDGE, face_edges);
        for (int i = 1; i <= face_edges.Extent(); ++i)
          conv.converted_edge_ids.Bind(one.ModifiedShape(face_edges(i)),
                                       conv.edges.FindIndex(face_edges(i)));
      }
      out.patches.push_back(conv.patch(original, face, id));
    } catch (const Standard_Failure& e) {
      result.warnings.push_back(
          conv.place(id) + ": skipped, OpenCASCADE cannot convert it: " + e.GetMessageString());
    }
  }
  for (size_t id = 1; id < conv.table.size(); ++id)
    if (conv.edge_done[id]) out.edges.push_back(conv.table[id]);

  if (model.entities_failed > 0) {
    // Damaged records: say which of the faces that were read are not valid shapes.
    std::string invalid;
    int count = 0;
    for (int id : ids) {
      if (!BRepCheck_Analyzer(model.faces(id)).IsValid()) {
        if (count < 20) invalid += (invalid.empty() ? "" : ", ") + std::to_string(id);
        ++count;
      }
    }
    if (count > 0)
      result.warnings.push_back(std::to_string(count) + " faces are invalid (BRepCheck): " +
                                invalid + (count > 20 ? ", ..." : ""));
  }
  if (out.patches.empty())
    throw_bad_input(path, "", "no face could be converted to a B-spline patch");
  return result;
}

} // namespace sg::cad
