// import_step_iges: read an IGES or STEP model and turn every face into a NURBS patch with its
// boundary (the first stage of Khamayseh & Mastin 1996, §2: the surface is given parametrically).
//
// In: path of an IGES or STEP file (recognised by content, not by extension; see
// detect_cad_format.h), options (unit, healing, face selection).
// Out: ImportResult: a PatchFile (patch ids 1..F in the model's face order, OpenCASCADE's TopExp
// order, which is stable for a given file; a face selection keeps the model's ids) and the
// warnings the tool prints on stderr.
//
// Steps (each in its own file of libs/cad/src):
//  1. read_cad_model: checks the file (missing, directory, empty, binary, truncated STEP, no
//     faces), repairs IGES parameter data that runs into column 65 (repair_iges_columns.h), reads
//     with STEPControl_Reader / IGESControl_Reader, transfers all roots, optional ShapeFix_Shape,
//     optional BRepBuilderAPI_Sewing (face ids are then the sewn model's, in its TopExp order).
//  2. every face becomes a B-spline face, one face at a time: B-spline, Bezier and plane faces
//     directly (direct_face.h: the B-spline keeps the surface's parameters, so the file's
//     pcurves stay as they are, exact, each checked against its 3D edge), on two threads;
//     the others (cylinders, cones, spheres, tori, surfaces of revolution, extrusion, offset,
//     and faces whose line or conic pcurves miss their edge) by BRepBuilderAPI_NurbsConvert on
//     that face: exact (rational where needed) B-splines. Circles are represented exactly, but a
//     rational B-spline cannot be parametrised by angle, so the patch's (u,v) are the
//     B-spline's, not the analytic surface's; the face's pcurves are re-expressed in the same
//     (u,v) by OpenCASCADE. Offset surfaces that have no exact B-spline form are approximated by
//     OpenCASCADE (GeomConvert, tolerance 1e-4 model units; import warns about these faces).
//     3D edge curves are converted once per model edge, as NurbsConvert converts them.
//  3. occt_to_nurbs: the B-splines into nurbs::BSplineSurface / BSplineCurve; OpenCASCADE's
//     periodic B-splines into the unwrapped periodic form of nurbs/bspline.h (n + p poles, the
//     last p repeating the first p), weights read from the poles, not from IsURational().
//  4. boundary: the loops of the FORWARD face (outer loop first, counter-clockwise in (u,v);
//     holes clockwise, each use's `reversed` taken into account), edge uses in wire order with
//     their pcurves (B-splines in the patch's (u,v)) and parameter ranges; seam edges (twice in
//     a loop, one pcurve per side) and degenerate edges (no 3D curve) flagged. Edge ids are the
//     indices of an indexed map of the model's edges, so neighbouring faces share them.
//     Patch::reversed is the face's orientation in the model (material side against Su x Sv).
//  5. units: OpenCASCADE converts the file's unit to millimetres; the result is then scaled to
//     `unit` (poles, 3D curves, tolerances; parameters are left alone).
//
// Errors: sg::Error(BadInput) naming the file, one line: cannot be opened, is a directory, is
// empty, is binary or neither IGES nor STEP, a STEP file without its END-ISO-10303-21 line
// (truncated), OpenCASCADE cannot parse it, it has no faces (e.g. a 2D drawing), a face id in
// the selection does not exist, an unknown unit. Reading problems that still leave faces (e.g.
// garbage inside some STEP records) are warnings, with the faces BRepCheck finds invalid.
// Cost: OpenCASCADE's read and transfer, plus NurbsConvert's re-projection for the analytic faces
// (bench/cad); the direct faces are linear in the model size.
// Hangs: none seen on the 41 sample files; OpenCASCADE gives no time bound for pathological input.
// See also: read_cad_model (src), repair_iges_columns.h, detect_cad_format.h, face_selection.h,
// list_faces.h, export_step_iges.h.
#pragma once

#include "surfgrid/core/units.h"

#include "surfgrid/io/patch.h"

#include <string>
#include <vector>

namespace sg::cad {

struct ImportOptions {
  std::string unit = "mm"; // length unit of the output: mm, cm, m, in, ft, um
  bool heal = false;       // apply ShapeFix_Shape to the transferred shape first
  bool sew = false;        // then BRepBuilderAPI_Sewing at 1e-6 of the model size, so that
                           // neighbouring IGES trimmed faces share edges (and edge ids)
  std::vector<int> faces;  // 1-based model face ids to keep (face_selection.h); empty = all
};

struct ImportResult {
  io::PatchFile patches;
  std::vector<std::string> warnings; // one line each, without the file name
  int model_face_count = 0;          // faces in the model (before the selection)
};

ImportResult import_step_iges(const std::string& path, const ImportOptions& options = {});

/// Millimetres per unit: one list for every tool (core/units.h).
using sg::millimetres_per_unit;

} // namespace sg::cad
