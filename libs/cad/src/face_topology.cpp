#include "face_topology.h"

#include <BRepAdaptor_Surface.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Iterator.hxx>

namespace sg::cad {

std::string surface_type_name(const TopoDS_Face& face) {
  switch (BRepAdaptor_Surface(face, false).GetType()) {
  case GeomAbs_Plane:
    return "plane";
  case GeomAbs_Cylinder:
    return "cylinder";
  case GeomAbs_Cone:
    return "cone";
  case GeomAbs_Sphere:
    return "sphere";
  case GeomAbs_Torus:
    return "torus";
  case GeomAbs_BezierSurface:
    return "bezier";
  case GeomAbs_BSplineSurface:
    return "bspline";
  case GeomAbs_SurfaceOfRevolution:
    return "revolution";
  case GeomAbs_SurfaceOfExtrusion:
    return "extrusion";
  case GeomAbs_OffsetSurface:
    return "offset";
  default:
    return "other";
  }
}

std::vector<FaceWire> face_wires(const TopoDS_Face& face_in) {
  const TopoDS_Face face = TopoDS::Face(face_in.Oriented(TopAbs_FORWARD));
  std::vector<FaceWire> wires;
  const TopoDS_Wire outer = BRepTools::OuterWire(face);
  std::vector<TopoDS_Wire> ordered;
  if (!outer.IsNull()) ordered.push_back(outer);
  for (TopoDS_Iterator it(face); it.More(); it.Next()) {
    if (it.Value().ShapeType() != TopAbs_WIRE) continue;
    const TopoDS_Wire w = TopoDS::Wire(it.Value());
    if (!outer.IsNull() && w.IsSame(outer)) {
      ordered.front() = w; // with the orientation it has in the face
      continue;
    }
    ordered.push_back(w);
  }
  for (const auto& w : ordered) {
    FaceWire fw;
    fw.outer = !outer.IsNull() && w.IsSame(outer);
    int stored = 0;
    for (TopoDS_Iterator it(w); it.More(); it.Next())
      if (it.Value().ShapeType() == TopAbs_EDGE) ++stored;
    for (BRepTools_WireExplorer ex(w, face); ex.More(); ex.Next()) fw.edges.push_back(ex.Current());
    if (int(fw.edges.size()) != stored) {
      fw.edges.clear();
      for (TopoDS_Iterator it(w); it.More(); it.Next())
        if (it.Value().ShapeType() == TopAbs_EDGE) fw.edges.push_back(TopoDS::Edge(it.Value()));
    }
    wires.push_back(std::move(fw));
  }
  return wires;
}

} // namespace sg::cad
