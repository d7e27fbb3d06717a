// face_topology (internal to libs/cad): the pieces of one OpenCASCADE face that import and
// list need: its surface type name, its wires in order (outer wire first) and the edges of each
// wire in connection order.
#pragma once

#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Wire.hxx>

#include <string>
#include <vector>

namespace sg::cad {

/// "plane", "cylinder", "cone", "sphere", "torus", "bezier", "bspline", "revolution",
/// "extrusion", "offset" or "other" (BRepAdaptor_Surface::GetType()).
std::string surface_type_name(const TopoDS_Face& face);

struct FaceWire {
  bool outer = false;
  std::vector<TopoDS_Edge> edges; // oriented as used by the FORWARD face, in loop order
};

/// The wires of face.Oriented(FORWARD): BRepTools::OuterWire first, then the others in storage
/// order; edges by BRepTools_WireExplorer (connection order), or in storage order when the
/// explorer does not visit them all (open or badly ordered wires).
std::vector<FaceWire> face_wires(const TopoDS_Face& face);

} // namespace sg::cad
