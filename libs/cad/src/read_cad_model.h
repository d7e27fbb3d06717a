// read_cad_model (internal to libs/cad): a CAD file into an OpenCASCADE shape, with the checks
// and repairs of import_step_iges.h step 1.
//
// In: path, heal (ShapeFix_Shape after the transfer), sew (BRepBuilderAPI_Sewing after that). Out:
// the transferred shape, its faces in TopExp order (an indexed map: stable, each face once),
// warnings, the file's sha256. Errors: sg::Error(BadInput) naming the file (see
// import_step_iges.h). OpenCASCADE exceptions become BadInput errors. OpenCASCADE's own console
// output is switched off.
#pragma once

#include "surfgrid/cad/detect_cad_format.h"

#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Shape.hxx>

#include <string>
#include <vector>

namespace sg::cad {

struct CadModel {
  TopoDS_Shape shape;
  TopTools_IndexedMapOfShape faces; // TopExp::MapShapes(shape, TopAbs_FACE)
  DetectedFormat format = DetectedFormat::unknown;
  std::vector<std::string> warnings;
  int entities_failed = 0; // entities the reader reported as failed (garbage in records)
  std::string sha256;
};

/// sew: BRepBuilderAPI_Sewing after healing, at 1e-6 of the model's size (IGES trimmed faces
/// arrive unsewn, each with its own edges); a warning says how many free edges remain.
/// --heal closes gaps up to this fraction of the model size (docs/tools/sg-import.md).
constexpr double kHealGapFraction = 1e-3;

CadModel read_cad_model(const std::string& path, bool heal, bool sew = false);

/// Read and transfer all roots with the plain OpenCASCADE readers and count the faces: no checks,
/// no repair, no conversion (the reference for tests and benchmarks). Returns -1 when OCCT's
/// reader reports a read error.
int bare_occt_face_count(const std::string& path, bool iges);

/// Switch off OpenCASCADE's console printers (once per process).
void silence_occt();

/// Base name of a path, for messages and the patch file's source_file.
std::string base_name(const std::string& path);

} // namespace sg::cad
