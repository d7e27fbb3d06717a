#include "surfgrid/cad/export_step_iges.h"

#include "occt_nurbs.h"
#include "occt_shapes.h"
#include "read_cad_model.h"
#include "surfgrid/cad/import_step_iges.h"
#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/read_bytes.h"
#include "surfgrid/nurbs/evaluate.h"

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepLib.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <Precision.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>

#include <unistd.h>

#include <cctype>
#include <functional>
#include <map>
#include <sstream>

namespace sg::cad {
namespace {

// STEP/IGES names of our length units (write.step.unit, IGESControl_Writer's unit).
std::string cad_unit_name(const std::string& unit, CadFormat format) {
  if (unit == "in") return format == CadFormat::step ? "INCH" : "IN";
  std::string upper;
  for (char c : unit) upper += char(std::toupper(static_cast<unsigned char>(c)));
  return upper;
}

struct ShapeBuilder {
  const io::PatchFile& file;
  double scale; // patch-file unit -> mm
  BRep_Builder builder;
  std::map<int, TopoDS_Edge> edges;
  std::vector<TopoDS_Vertex> vertices;

  TopoDS_Vertex vertex(const gp_Pnt& p, double tol) {
    for (const TopoDS_Vertex& v : vertices)
      if (BRep_Tool::Pnt(v).Distance(p) <= std::max(tol, BRep_Tool::Tolerance(v))) return v;
    TopoDS_Vertex v;
    builder.MakeVertex(v, p, tol);
    vertices.push_back(v);
    return v;
  }

  // The edge of an id, with its 3D curve and end vertices (shared by position).
  TopoDS_Edge edge(const io::Edge& e, const gp_Pnt& degenerate_point) {
    auto it = edges.find(e.id);
    if (it != edges.end()) return it->second;
    const double tol = std::max(e.tolerance * scale, Precision::Confusion());
    TopoDS_Edge edge;
    builder.MakeEdge(edge);
    builder.UpdateEdge(edge, tol);
    TopoDS_Vertex v1, v2;
    if (e.curve && !e.degenerate) {
      Handle(Geom_BSplineCurve) c = to_occt(*e.curve, scale);
      builder.UpdateEdge(edge, c, tol);
      v1 = vertex(c->Value(e.t_first), tol);
      v2 = vertex(c->Value(e.t_last), tol);
    } else {
      builder.Degenerated(edge, true);
      v1 = v2 = vertex(degenerate_point, tol);
    }
    builder.Add(edge, v1.Oriented(TopAbs_FORWARD));
    builder.Add(edge, v2.Oriented(TopAbs_REVERSED));
    builder.Range(edge, e.t_first, e.t_last);
    edges.emplace(e.id, edge);
    return edge;
  }

  TopoDS_Face face(const io::Patch& p) {
    Handle(Geom_BSplineSurface) surface = to_occt(p.surface, scale);
    TopoDS_Face face;
    if (p.loops.empty()) {
      BRepBuilderAPI_MakeFace make(surface, p.u_min, p.u_max, p.v_min, p.v_max,
                                   Precision::Confusion());
      if (!make.IsDone())
        throw Error(ErrorKind::Output, "", "patch " + std::to_string(p.id),
                    "OpenCASCADE cannot make a face of the patch's domain");
      face = make.Face();
    } else {
      builder.MakeFace(face, surface, Precision::Confusion());
      for (const io::Loop& loop : p.loops) {
        TopoDS_Wire wire;
        builder.MakeWire(wire);
        // Seam edges: both pcurves go onto the one edge, FORWARD first.
        std::map<int, std::vector<const io::EdgeUse*>> seams;
        for (const io::EdgeUse& use : loop.edges)
          if (use.seam) seams[use.edge_id].push_back(&use);
        for (const io::EdgeUse& use : loop.edges) {
          const io::Edge* e = file.find_edge(use.edge_id);
          if (!e)
            throw Error(ErrorKind::Output, "", "patch " + std::to_string(p.id),
                        "edge " + std::to_string(use.edge_id) + " is not in the edge table");
          const Vec3 uv = nurbs::curve_point(use.pcurve, use.t_first);
          const gp_Pnt at = surface->Value(uv.x, uv.y);
          TopoDS_Edge edge = edge_of(*e, at);
          const double tol = std::max(e->tolerance * scale, Precision::Confusion());
          const auto& pair = seams[use.edge_id];
          if (use.seam && pair.size() == 2) {
            if (&use == pair[0]) {
              const io::EdgeUse* fwd = pair[0]->reversed ? pair[1] : pair[0];
              const io::EdgeUse* rev = pair[0]->reversed ? pair[0] : pair[1];
              builder.UpdateEdge(edge, to_occt_2d(fwd->pcurve), to_occt_2d(rev->pcurve), face, tol);
            }
          } else {
            builder.UpdateEdge(edge, to_occt_2d(use.pcurve), face, tol);
          }
          builder.Range(edge, face, use.t_first, use.t_last);
          builder.Add(wire, use.reversed ? edge.Reversed() : edge);
        }
        builder.Add(face, wire);
      }
      if (p.reversed) face.Reverse();
      return face;
    }
    if (p.reversed) face.Reverse();
    return face;
  }

  TopoDS_Edge edge_of(const io::Edge& e, const gp_Pnt& at) { return edge(e, at); }
};

} // namespace

void export_step_iges(const io::PatchFile& patches, const std::string& path, CadFormat format,
                      bool sew) {
  silence_occt();
  double scale = 1.0;
  try {
    scale = millimetres_per_unit(patches.units);
  } catch (const Error&) {
    throw Error(ErrorKind::Output, path, "", "unknown unit '" + patches.units + "'");
  }
  const std::string unit = cad_unit_name(patches.units, format);
  std::string bytes;
  try {
    ShapeBuilder b{patches, scale, {}, {}, {}};
    // Faces go into shells, one per connected set (faces linked by shared edge ids), and the
    // shells into a compound, in patch order. One shell for everything came back in another
    // face order (OpenCASCADE's reader splits a disconnected shell); a plain compound of faces
    // made the STEP writer duplicate shared edges.
    std::vector<int> component(patches.patches.size());
    for (size_t i = 0; i < component.size(); ++i) component[i] = int(i);
    std::function<int(int)> root = [&](int i) {
      return component[size_t(i)] == i ? i : component[size_t(i)] = root(component[size_t(i)]);
    };
    std::map<int, int> first_user; // edge id -> first patch index using it
    for (size_t i = 0; i < patches.patches.size(); ++i)
      for (const io::Loop& loop : patches.patches[i].loops)
        for (const io::EdgeUse& use : loop.edges) {
          auto [it, fresh] = first_user.emplace(use.edge_id, int(i));
          if (!fresh) {
            const int a = root(it->second), b = root(int(i));
            component[size_t(std::max(a, b))] = std::min(a, b);
          }
        }
    TopoDS_Compound shell;
    b.builder.MakeCompound(shell);
    std::map<int, TopoDS_Shell> shells;
    std::vector<int> shell_order;
    for (size_t i = 0; i < patches.patches.size(); ++i) {
      const io::Patch& p = patches.patches[i];
      nurbs::validate(p.surface, "patch " + std::to_string(p.id));
      const int r = root(int(i));
      if (!shells.count(r)) {
        b.builder.MakeShell(shells[r]);
        shell_order.push_back(r);
      }
      b.builder.Add(shells[r], b.face(p));
    }
    for (int r : shell_order) b.builder.Add(shell, shells[r]);
    TopoDS_Shape shape = shell;
    // The samples are exact: their shared circles agree to rounding.
    if (sew) shape = sewn(shell, std::max(1e-6 * shape_size(shell), Precision::Confusion()));
    if (format == CadFormat::step) {
      Interface_Static::SetCVal("write.step.unit", unit.c_str());
      STEPControl_Writer writer;
      if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone)
        throw Error(ErrorKind::Output, path, "",
                    "OpenCASCADE cannot translate the patches to STEP");
      // STEPControl_Writer writes to a path only: a private temporary, then into AtomicFile.
      char name[] = "/tmp/sg-export-XXXXXX";
      const int fd = ::mkstemp(name);
      if (fd < 0) throw Error(ErrorKind::Output, path, "", "cannot create a temporary file");
      const RemovedOnSignal removed_on_signal(name);
      ::close(fd);
      const IFSelect_ReturnStatus status = writer.Write(name);
      try {
        bytes = read_file_bytes(name);
      } catch (const Error&) {
        bytes.clear(); // reported below as a failed write
      }
      ::unlink(name);
      if (status != IFSelect_RetDone || bytes.empty())
        throw Error(ErrorKind::Output, path, "", "OpenCASCADE cannot write the STEP file");
    } else {
      IGESControl_Writer writer(unit.c_str(), 1); // 1: B-rep faces (510/514) keep shared edges
      if (!writer.AddShape(shape))
        throw Error(ErrorKind::Output, path, "",
                    "OpenCASCADE cannot translate the patches to IGES");
      writer.ComputeModel();
      std::ostringstream out;
      if (!writer.Write(out))
        throw Error(ErrorKind::Output, path, "", "OpenCASCADE cannot write the IGES file");
      bytes = out.str();
    }
  } catch (const Standard_Failure& e) {
    throw Error(ErrorKind::Output, path, "",
                std::string("OpenCASCADE failed building the faces: ") + e.GetMessageString());
  } catch (const Error& e) {
    if (e.file() == path) throw;
    throw Error(ErrorKind::Output, path, e.place(), e.reason());
  }
  write_file_atomically(path, [&](std::ostream& out) { out << bytes; });
}

} // namespace sg::cad
