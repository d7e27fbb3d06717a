#include "surfgrid/cad/list_faces.h"

#include "face_topology.h"
#include "read_cad_model.h"
#include "surfgrid/cad/face_selection.h"

#include <BRepGProp.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <Standard_Failure.hxx>
#include <TopTools_MapOfShape.hxx>
#include <TopoDS.hxx>

#include <cmath>

namespace sg::cad {

FaceList list_faces(const std::string& path, const ImportOptions& options) {
  const double scale = 1.0 / millimetres_per_unit(options.unit);
  CadModel model = read_cad_model(path, options.heal, options.sew);
  FaceList list;
  list.warnings = model.warnings;
  list.model_face_count = model.faces.Extent();
  for (int id : checked_face_ids(path, options.faces, model.faces.Extent())) {
    const TopoDS_Face face = TopoDS::Face(model.faces(id));
    FaceSummary s;
    s.id = id;
    s.surface_type = surface_type_name(face);
    s.reversed = face.Orientation() == TopAbs_REVERSED;
    TopTools_MapOfShape seams;
    for (const FaceWire& wire : face_wires(face)) {
      ++s.loops;
      for (const TopoDS_Edge& edge : wire.edges) {
        ++s.edges;
        if (BRep_Tool::Degenerated(edge)) ++s.degenerate_edges;
        if (BRep_Tool::IsClosed(edge, face)) seams.Add(edge);
      }
    }
    s.seam_edges = seams.Extent();
    try {
      // The adaptive integral to a relative error of 1e-9: the default Gauss rule is exact for
      // polynomial patches only (0.17% high on a rational quarter cylinder).
      GProp_GProps props;
      BRepGProp::SurfaceProperties(face, props, 1e-9);
      s.area = std::abs(props.Mass()) * scale * scale;
    } catch (const Standard_Failure&) {
      s.area = std::nan("");
    }
    list.faces.push_back(s);
  }
  return list;
}

} // namespace sg::cad
