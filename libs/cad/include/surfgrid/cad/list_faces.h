// list_faces: one line of facts per face of a CAD model, for `sg-import --list`.
//
// In: path of an IGES or STEP file, options as for import_step_iges (unit for the area, heal;
// the face selection filters the rows). Out: one FaceSummary per face, in the model's face order
// (TopExp), ids 1..F. Nothing is written.
// Area: BRepGProp::SurfaceProperties with a relative error bound of 1e-9 (adaptive; the plain
// Gauss rule is 0.17% high on rational faces).
// Errors: as import_step_iges. Cost: one read and transfer plus one adaptive area integral per
// face.
// See also: import_step_iges.h.
#pragma once

#include "surfgrid/cad/import_step_iges.h"

#include <string>
#include <vector>

namespace sg::cad {

struct FaceSummary {
  int id = 0;               // 1-based, TopExp order
  std::string surface_type; // plane, cylinder, cone, sphere, torus, bezier, bspline, revolution,
                            // extrusion, offset, other
  int loops = 0;            // wires of the face
  int edges = 0;            // edge uses over all loops (a seam counts twice)
  int degenerate_edges = 0; // edge uses that collapse to a point
  int seam_edges = 0;       // distinct seam edges
  double area = 0;          // in options.unit squared
  bool reversed = false;    // face orientation in the model
};

struct FaceList {
  std::vector<FaceSummary> faces;
  std::vector<std::string> warnings;
  int model_face_count = 0;
};

FaceList list_faces(const std::string& path, const ImportOptions& options = {});

} // namespace sg::cad
