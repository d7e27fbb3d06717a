#include "surfgrid/cad/import_step_iges.h"

#include "direct_face.h"
#include "extend_surface.h"
#include "face_topology.h"
#include "occt_nurbs.h"
#include "read_cad_model.h"
#include "surfgrid/cad/face_selection.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/parallel.h"
#include "surfgrid/core/tool_main.h"
#include "surfgrid/io/loop_closure.h"

#include <BRepBuilderAPI_NurbsConvert.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepLib.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box2d.hxx>
#include <Geom2dConvert.hxx>
#include <Geom2dConvert_BSplineCurveToBezierCurve.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_BezierCurve.hxx>
#include <Geom2d_TrimmedCurve.hxx>
#include <GeomConvert.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Precision.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_DataMapOfShapeInteger.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopoDS.hxx>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <functional>
#include <map>
#include <optional>
#include <sstream>

namespace sg::cad {

namespace {

// Up to two threads, as the import has always run (its figures in docs/tools/sg-import.md were
// measured so); results go to per-index slots, the same for any count.
constexpr int kImportThreads = 2;

std::string place(int face_id) {
  return "face " + std::to_string(face_id);
}

struct Pcurve {
  Handle(Geom2d_BSplineCurve) curve;
  double first = 0, last = 0;
};

// The pcurve of a face NurbsConvert has converted (all B-splines then), or of any face: lines
// keep their parameter (degree-1 B-spline); conics are re-parametrised.
Pcurve converted_pcurve(const TopoDS_Edge& edge, const TopoDS_Face& face) {
  Pcurve out;
  Handle(Geom2d_Curve) c = BRep_Tool::CurveOnSurface(edge, face, out.first, out.last);
  if (c.IsNull()) return out;
  while (auto t = Handle(Geom2d_TrimmedCurve)::DownCast(c)) c = t->BasisCurve();
  if (auto b = Handle(Geom2d_BSplineCurve)::DownCast(c)) {
    out.curve = b;
    return out;
  }
  out.curve = Geom2dConvert::CurveToBSplineCurve(new Geom2d_TrimmedCurve(c, out.first, out.last));
  out.first = out.curve->FirstParameter();
  out.last = out.curve->LastParameter();
  return out;
}

// A face NurbsConvert did not turn into a B-spline (Bezier or trimmed leftovers): converted on
// its parametric box.
Handle(Geom_BSplineSurface) converted_surface(const std::string& path, const TopoDS_Face& face,
                                              int face_id, std::vector<std::string>& warnings) {
  Handle(Geom_Surface) s = BRep_Tool::Surface(face); // with the face's location applied
  if (s.IsNull()) throw_bad_input(path, place(face_id), "face without a surface");
  while (auto t = Handle(Geom_RectangularTrimmedSurface)::DownCast(s)) s = t->BasisSurface();
  if (auto b = Handle(Geom_BSplineSurface)::DownCast(s)) return b;
  if (s->IsKind(STANDARD_TYPE(Geom_BezierSurface))) return GeomConvert::SurfaceToBSplineSurface(s);
  double u0, u1, v0, v1;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  warnings.push_back(place(face_id) + ": surface not converted by NurbsConvert; converted on "
                                      "its parametric box");
  return GeomConvert::SurfaceToBSplineSurface(
      new Geom_RectangularTrimmedSurface(s, u0, u1, v0, v1));
}

// The largest value of sign * coordinate (coord 0: u, 1: v) on a rational Bezier arc given by
// homogeneous poles (w x, w y, w), to `tol`: branch and bound on the convex hull property (the
// arc lies within the hull of its poles; halves by de Casteljau shrink it quadratically).
double bezier_extreme(std::vector<std::array<double, 3>> poles, int coord, double sign,
                      double tol) {
  auto at = [&](const std::array<double, 3>& p) { return sign * p[size_t(coord)] / p[2]; };
  double best = std::max(at(poles.front()), at(poles.back()));
  std::vector<std::pair<std::vector<std::array<double, 3>>, int>> stack = {{poles, 0}};
  while (!stack.empty()) {
    auto [arc, depth] = std::move(stack.back());
    stack.pop_back();
    double bound = -HUGE_VAL;
    for (const auto& p : arc) bound = std::max(bound, at(p));
    if (!(bound > best + tol) || depth > 60) continue; // also when not finite: never loops
    // de Casteljau at 1/2: the left half's poles are the triangle's first column, the right
    // half's its last row.
    const size_t n = arc.size();
    std::vector<std::array<double, 3>> left(n), right(n);
    for (size_t k = 0; k < n; ++k) {
      left[k] = arc[0];
      right[n - 1 - k] = arc[n - 1 - k];
      for (size_t i = 0; i + k + 1 < n; ++i)
        for (size_t d = 0; d < 3; ++d) arc[i][d] = 0.5 * (arc[i][d] + arc[i + 1][d]);
      if (k + 1 < n) {
        left[k + 1] = arc[0];
        right[n - 2 - k] = arc[n - 2 - k];
      }
    }
    best = std::max(best, at(left.back())); // the arc's midpoint
    stack.push_back({std::move(left), depth + 1});
    stack.push_back({std::move(right), depth + 1});
  }
  return sign * best;
}

// Adds the exact (u,v) box of `c` on [first, last] to `box` (to 1e-13 of its coordinates).
// BndLib_Add2dCurve::AddOptimal does this by particle-swarm optimisation, a third of the
// import's conversion time; this bounds each Bezier arc by its poles and halves where the bound
// is not yet tight.
void add_exact_box(const Handle(Geom2d_BSplineCurve) & c, double first, double last,
                   Bnd_Box2d& box) {
  Geom2dConvert_BSplineCurveToBezierCurve arcs(c, first, last, Precision::PConfusion());
  for (int a = 1; a <= arcs.NbArcs(); ++a) {
    const Handle(Geom2d_BezierCurve) arc = arcs.Arc(a);
    std::vector<std::array<double, 3>> poles;
    double scale = 1;
    for (int k = 1; k <= arc->NbPoles(); ++k) {
      const gp_Pnt2d p = arc->Pole(k);
      const double w = arc->Weight(k);
      poles.push_back({w * p.X(), w * p.Y(), w});
      scale = std::max({scale, std::abs(p.X()), std::abs(p.Y())});
    }
    const double tol = 1e-13 * scale;
    box.Add(gp_Pnt2d(bezier_extreme(poles, 0, 1, tol), bezier_extreme(poles, 1, 1, tol)));
    box.Add(gp_Pnt2d(bezier_extreme(poles, 0, -1, tol), bezier_extreme(poles, 1, -1, tol)));
  }
}

// UVBounds comes from the pcurves' boxes, which may stick out of the surface a little.
void clamp_domain(double& lo, double& hi, double first, double last, bool periodic) {
  if (periodic) {
    if (hi - lo > last - first) hi = lo + (last - first);
    return;
  }
  lo = std::max(lo, first);
  hi = std::min(hi, last);
}

// One face as a patch. `walked` is the FORWARD face whose wires are walked (the model's face,
// or NurbsConvert's copy of it); `pcurve_of` gives each edge use's pcurve in the surface's
// (u,v) and `id_of` the model's edge id. Reads the shape only.
io::Patch build_patch(const std::string& path, double scale, const TopoDS_Face& original,
                      const TopoDS_Face& walked, const Handle(Geom_BSplineSurface) & surface,
                      int face_id, const std::function<Pcurve(const TopoDS_Edge&)>& pcurve_of,
                      const std::function<int(const TopoDS_Edge&)>& id_of) {
  io::Patch p;
  p.id = face_id;
  p.source_type = surface_type_name(original);
  p.name = "face " + std::to_string(face_id) + " (" + p.source_type + ")";
  p.reversed = original.Orientation() == TopAbs_REVERSED;
  p.surface = to_nurbs(*surface, scale);
  nurbs::validate(p.surface, place(face_id) + " surface");

  std::vector<Pcurve> curves; // for the exact (u,v) box below
  for (const FaceWire& wire : face_wires(walked)) {
    io::Loop loop;
    loop.outer = wire.outer;
    for (const TopoDS_Edge& edge : wire.edges) {
      io::EdgeUse use;
      const Pcurve pc = pcurve_of(edge);
      if (pc.curve.IsNull())
        throw_bad_input(path, place(face_id), "edge without a 2D curve on the face");
      use.pcurve = to_nurbs(*pc.curve);
      use.t_first = pc.first;
      use.t_last = pc.last;
      use.edge_id = id_of(edge);
      use.reversed = edge.Orientation() == TopAbs_REVERSED;
      use.seam = BRep_Tool::IsClosed(edge, walked);
      loop.edges.push_back(std::move(use));
      curves.push_back(pc);
    }
    if (!loop.edges.empty()) p.loops.push_back(std::move(loop));
  }

  // The domain: the face's (u,v) box. BRepTools::UVBounds clamps it to the surface's
  // domain, but trimming curves may run a little outside it (up to 1e-3 of the range in
  // hammer_occt.igs); then the surface is extended exactly (extend_surface.h) and the box
  // taken from the pcurves themselves.
  BRepTools::UVBounds(walked, p.u_min, p.u_max, p.v_min, p.v_max);
  Bnd_Box2d poles_box;
  for (const io::Loop& loop : p.loops)
    for (const io::EdgeUse& use : loop.edges)
      for (const Vec3& q : use.pcurve.poles) poles_box.Add(gp_Pnt2d(q.x, q.y));
  if (!poles_box.IsVoid()) {
    double a, b, c, d;
    poles_box.Get(a, c, b, d);
    if (a < p.u_min || b > p.u_max || c < p.v_min || d > p.v_max) {
      Bnd_Box2d exact; // the convex hull of the poles overestimates; measure the curves
      for (const Pcurve& pc : curves) add_exact_box(pc.curve, pc.first, pc.last, exact);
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

struct FaceResult {
  std::optional<io::Patch> patch;
  bool needs_nurbs_convert = false;
  bool invalid = false;                       // BRepCheck, when the reader reported failures
  std::vector<std::pair<int, double>> raised; // edge id, tolerance of NurbsConvert's edge
  std::vector<std::string> warnings;
  std::exception_ptr error; // an sg::Error, rethrown in face order
};

// Faces whose parameters the B-spline form keeps, straight from the model (direct_face.h);
// nothing is written to the shape, so this runs on several threads.
void convert_direct(const std::string& path, double scale, const TopoDS_Face& original, int face_id,
                    const TopTools_IndexedMapOfShape& edges, const std::vector<EdgeCurve>& curves,
                    FaceResult& r) {
  const DirectFace direct(original);
  if (!direct.ok()) {
    r.needs_nurbs_convert = true;
    return;
  }
  const TopoDS_Face walked = TopoDS::Face(original.Oriented(TopAbs_FORWARD));
  // A face NurbsConvert would not touch at all keeps the file's pcurves unchecked (hammer_occt.igs
  // has pcurves 4x their tolerance off; NurbsConvert and sg-import before it keep them so).
  bool as_is = direct.file_surface();
  for (TopExp_Explorer e(walked, TopAbs_EDGE); as_is && e.More(); e.Next())
    as_is = curves[size_t(edges.FindIndex(e.Current()))].untouched;
  struct NotExact {};
  auto id_of = [&](const TopoDS_Edge& e) {
    const int id = edges.FindIndex(e);
    if (id == 0) throw_bad_input(path, place(face_id), "edge not found in the model's edge map");
    return id;
  };
  auto pcurve_of = [&](const TopoDS_Edge& e) {
    const int id = id_of(e);
    const auto pc = direct.pcurve(e, curves[size_t(id)], as_is);
    if (!pc) throw NotExact{};
    if (pc->gap > BRep_Tool::Tolerance(e)) r.raised.push_back({id, pc->gap});
    return Pcurve{pc->curve, pc->first, pc->last};
  };
  try {
    r.patch =
        build_patch(path, scale, original, walked, direct.surface(), face_id, pcurve_of, id_of);
  } catch (const NotExact&) {
    r.needs_nurbs_convert = true;
    r.raised.clear();
  }
}

// The other faces: BRepBuilderAPI_NurbsConvert on the face alone (it re-projects the pcurves).
// It updates the tolerances of vertices it shares with other faces: one face at a time.
void convert_with_nurbs_convert(const std::string& path, double scale, const TopoDS_Face& original,
                                int face_id, const TopTools_IndexedMapOfShape& edges,
                                FaceResult& r) {
  BRepBuilderAPI_NurbsConvert one(original, false);
  const TopoDS_Face face = TopoDS::Face(one.Shape());
  TopTools_DataMapOfShapeInteger ids; // NurbsConvert's edge -> model edge id
  TopTools_IndexedMapOfShape face_edges;
  TopExp::MapShapes(original, TopAbs_EDGE, face_edges);
  for (int i = 1; i <= face_edges.Extent(); ++i) {
    const TopoDS_Shape converted = one.ModifiedShape(face_edges(i));
    const int id = edges.FindIndex(face_edges(i));
    ids.Bind(converted, id);
    r.raised.push_back({id, BRep_Tool::Tolerance(TopoDS::Edge(converted))});
  }
  const TopoDS_Face walked = TopoDS::Face(face.Oriented(TopAbs_FORWARD));
  auto id_of = [&](const TopoDS_Edge& e) {
    int id = 0;
    if (!ids.Find(e, id) || id == 0)
      throw_bad_input(path, place(face_id), "edge not found in the model's edge map");
    return id;
  };
  auto pcurve_of = [&](const TopoDS_Edge& e) { return converted_pcurve(e, walked); };
  r.patch =
      build_patch(path, scale, original, walked,
                  converted_surface(path, walked, face_id, r.warnings), face_id, pcurve_of, id_of);
}

// Loops that do not close (io::loop_gaps, the rule sg-tfi and sg-block refuse them by): one line
// per face with its widest gap. A gap far above the tolerance is a missing edge, not rounding.
void warn_open_loops(const io::PatchFile& file, bool healed, std::vector<std::string>& warnings) {
  for (const io::Patch& p : file.patches) {
    const std::vector<io::LoopGap> gaps = io::loop_gaps(p, &file);
    if (gaps.empty()) continue;
    const auto widest = std::max_element(
        gaps.begin(), gaps.end(), [](const auto& a, const auto& b) { return a.gap < b.gap; });
    std::ostringstream line;
    line.precision(5);
    line << place(p.id) << ": loop " << widest->loop << " is open after edge use " << widest->use
         << ": " << widest->gap << " apart in 3D (tolerance " << widest->tolerance << ")"
         << (widest->gap > 100 * widest->tolerance ? ", an edge is missing" : "")
         << (healed ? ", wider than --heal closes (" + std::to_string(kHealGapFraction) +
                          " of the model size)"
                    : std::string())
         << "; sg-tfi and sg-block will refuse the face";
    warnings.push_back(line.str());
  }
}

// The model's edges (ids: indices into `map`) and, per id, whether a face being converted uses
// it and its 3D curve as NurbsConvert converts it (curves[0] and used[0] unused).
struct ModelEdges {
  TopTools_IndexedMapOfShape map;
  std::vector<char> used;
  std::vector<EdgeCurve> curves;
};

// IGES trimming curves given only in (u,v) get a 3D curve built from the pcurve, to the edge's
// tolerance (BuildCurve3d raises the tolerance to what it reached); that writes to the shape,
// so it is done serially, before the parallel conversions read it.
void build_missing_3d_curves(const ModelEdges& edges) {
  for (int i = 1; i <= edges.map.Extent(); ++i) {
    const TopoDS_Edge edge = TopoDS::Edge(edges.map(i));
    if (!edges.used[size_t(i)] || BRep_Tool::Degenerated(edge)) continue;
    double f, l;
    if (BRep_Tool::Curve(edge, f, l).IsNull()) {
      try {
        BRepLib::BuildCurve3d(edge, std::max(BRep_Tool::Tolerance(edge), Precision::Confusion()));
      } catch (const Standard_Failure&) {
      }
    }
  }
}

// The edges of the faces `ids`, with their 3D curves converted (on kImportThreads threads; an
// edge OpenCASCADE cannot convert keeps an empty curve, reported when the edges are written).
ModelEdges model_edges(const TopoDS_Shape& shape, const TopTools_IndexedMapOfShape& faces,
                       const std::vector<int>& ids) {
  ModelEdges edges;
  TopExp::MapShapes(shape, TopAbs_EDGE, edges.map);
  edges.used.assign(size_t(edges.map.Extent()) + 1, 0);
  for (int id : ids)
    for (TopExp_Explorer e(faces(id), TopAbs_EDGE); e.More(); e.Next())
      edges.used[size_t(edges.map.FindIndex(e.Current()))] = 1;
  build_missing_3d_curves(edges);
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndAncestors(shape, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  edges.curves.resize(edges.used.size());
  parallel_for(edges.used.size() - 1, kImportThreads, [&](size_t k) {
    if (edges.used[k + 1]) {
      const TopoDS_Edge edge = TopoDS::Edge(edges.map(int(k) + 1));
      try {
        edges.curves[k + 1] = convert_edge_curve(edge);
        edges.curves[k + 1].untouched = edge_untouched(edge, edge_faces.FindFromKey(edge));
      } catch (const Standard_Failure&) {
        edges.curves[k + 1] = EdgeCurve{}; // reported as an edge without a 3D curve
      }
    }
  });
  return edges;
}

// Faces `ids` of the model converted, one FaceResult per id in order: the direct conversion on
// two threads, NurbsConvert for the rest, one at a time. A face OpenCASCADE cannot convert gets
// a warning; an sg::Error is kept in its result for the caller to rethrow in face order.
std::vector<FaceResult> convert_faces(const std::string& path, double scale, const CadModel& model,
                                      const std::vector<int>& ids, const ModelEdges& edges) {
  const bool check_validity = model.entities_failed > 0;
  std::vector<FaceResult> faces(ids.size());
  auto guarded = [&](size_t k, const std::function<void()>& fn) {
    try {
      fn();
    } catch (const Standard_Failure& e) {
      faces[k].patch.reset();
      faces[k].needs_nurbs_convert = false;
      faces[k].warnings.push_back(
          place(ids[k]) + ": skipped, OpenCASCADE cannot convert it: " + e.GetMessageString());
    } catch (const Error&) {
      faces[k].error = std::current_exception();
    }
  };
  parallel_for(ids.size(), kImportThreads, [&](size_t k) {
    const TopoDS_Face original = TopoDS::Face(model.faces(ids[k]));
    guarded(k, [&] {
      convert_direct(path, scale, original, ids[k], edges.map, edges.curves, faces[k]);
    });
  });
  if (check_validity) // BRepCheck may mark the shapes it checked: one face at a time
    for (size_t k = 0; k < ids.size(); ++k)
      faces[k].invalid = !BRepCheck_Analyzer(model.faces(ids[k])).IsValid();
  for (size_t k = 0; k < ids.size(); ++k) {
    if (!faces[k].needs_nurbs_convert) continue;
    const TopoDS_Face original = TopoDS::Face(model.faces(ids[k]));
    guarded(
        k, [&] { convert_with_nurbs_convert(path, scale, original, ids[k], edges.map, faces[k]); });
  }
  return faces;
}

// Per edge id, the edge's tolerance raised to what the conversions of `faces` reached.
std::vector<double> edge_tolerances(const std::vector<FaceResult>& faces, const ModelEdges& edges) {
  std::vector<double> tolerance(edges.used.size(), 0.0);
  for (size_t i = 1; i < edges.used.size(); ++i)
    if (edges.used[i]) tolerance[i] = BRep_Tool::Tolerance(TopoDS::Edge(edges.map(int(i))));
  for (const FaceResult& r : faces)
    for (const auto& [id, tol] : r.raised)
      tolerance[size_t(id)] = std::max(tolerance[size_t(id)], tol);
  return tolerance;
}

// Moves the converted patches into `out` and their warnings into `warnings`, in face order
// (rethrowing a face's sg::Error there). Returns, per edge id, whether a written patch uses it.
std::vector<char> collect_patches(std::vector<FaceResult>& faces, size_t edge_slots,
                                  io::PatchFile& out, std::vector<std::string>& warnings) {
  std::vector<char> referenced(edge_slots, 0);
  for (FaceResult& r : faces) {
    if (r.error) std::rethrow_exception(r.error);
    warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
    if (!r.patch) continue;
    for (const io::Loop& loop : r.patch->loops)
      for (const io::EdgeUse& use : loop.edges) referenced[size_t(use.edge_id)] = 1;
    out.patches.push_back(std::move(*r.patch));
  }
  return referenced;
}

// The edges the patches use, in id order, in the file's units.
void write_edges(const ModelEdges& edges, const std::vector<char>& referenced,
                 const std::vector<double>& tolerance, double scale, io::PatchFile& out,
                 std::vector<std::string>& warnings) {
  for (size_t id = 1; id < referenced.size(); ++id) {
    if (!referenced[id]) continue;
    const TopoDS_Edge edge = TopoDS::Edge(edges.map(int(id)));
    io::Edge e;
    e.id = int(id);
    e.degenerate = BRep_Tool::Degenerated(edge);
    e.tolerance = tolerance[id] * scale;
    if (!e.degenerate) {
      const EdgeCurve& c = edges.curves[id];
      if (c.curve.IsNull()) {
        warnings.push_back("edge " + std::to_string(id) + " has no 3D curve; written without one");
      } else {
        e.curve.emplace(to_nurbs(*c.curve, scale));
        e.t_first = c.first;
        e.t_last = c.last;
      }
    }
    out.edges.push_back(e);
  }
}

// Damaged records: one line saying which of the faces that were read are not valid shapes
// (FaceResult::invalid, set only when the reader reported failed entities).
void warn_invalid_faces(const std::vector<int>& ids, const std::vector<FaceResult>& faces,
                        std::vector<std::string>& warnings) {
  std::string invalid;
  int count = 0;
  for (size_t k = 0; k < ids.size(); ++k) {
    if (faces[k].invalid) {
      if (count < 20) invalid += (invalid.empty() ? "" : ", ") + std::to_string(ids[k]);
      ++count;
    }
  }
  if (count > 0)
    warnings.push_back(std::to_string(count) + " faces are invalid (BRepCheck): " + invalid +
                       (count > 20 ? ", ..." : ""));
}

} // namespace

ImportResult import_step_iges(const std::string& path, const ImportOptions& options) {
  const double scale = 1.0 / millimetres_per_unit(options.unit);
  CadModel model = read_cad_model(path, options.heal, options.sew);
  ImportResult result;
  result.warnings = model.warnings;
  result.model_face_count = model.faces.Extent();
  io::PatchFile& out = result.patches;
  out.units = options.unit;
  out.source_file = base_name(path);
  out.source_sha256 = model.sha256;
  out.generator = std::string("sg-import ") + version_string();

  const std::vector<int> ids = checked_face_ids(path, options.faces, model.faces.Extent());
  const ModelEdges edges = model_edges(model.shape, model.faces, ids);
  std::vector<FaceResult> faces = convert_faces(path, scale, model, ids, edges);
  const std::vector<double> tolerance = edge_tolerances(faces, edges);
  const std::vector<char> referenced =
      collect_patches(faces, edges.used.size(), out, result.warnings);
  write_edges(edges, referenced, tolerance, scale, out, result.warnings);
  warn_open_loops(out, options.heal, result.warnings);
  warn_invalid_faces(ids, faces, result.warnings);
  if (out.patches.empty())
    throw_bad_input(path, "", "no face could be converted to a B-spline patch");
  return result;
}

} // namespace sg::cad
