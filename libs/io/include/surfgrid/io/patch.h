// Patch: one NURBS surface with its parametric domain and, for a CAD face, its boundary loops.
// PatchFile: what a .nurbs.json file holds (docs/formats.md "Patch file").
//
// Boundary topology: the face's outer loop and any holes are sequences of edge uses. An edge use
// names an edge of the file-wide edge table (shared between neighbouring faces: faces that share an
// edge in the model share its id) and carries the edge's 2D curve in this patch's (u,v) with the
// parameter range [t_first, t_last] used, and whether the use runs against the curve's direction.
// A seam edge (periodic direction) appears twice in the same loop, once per side of the seam, with
// two different pcurves. A degenerate edge (pole, cone apex) has a pcurve but no 3D extent.
// Loops run counter-clockwise (outer) or clockwise (holes) in (u,v) when `reversed` is false.
#pragma once

#include "surfgrid/nurbs/bspline.h"

#include <optional>
#include <string>
#include <vector>

namespace sg::io {

struct Edge {
  int id = 0;                               // >= 1, unique in the file
  std::optional<nurbs::BSplineCurve> curve; // 3D curve; absent for a degenerate edge
  double t_first = 0, t_last = 0;           // range of `curve` the edge uses
  bool degenerate = false;                  // collapses to one point (pole, apex)
  double tolerance = 0;                     // the CAD edge tolerance, model units
};

struct EdgeUse {
  int edge_id = 0;            // into PatchFile::edges
  nurbs::BSplineCurve pcurve; // 2D curve in the patch's (u,v), z = 0
  double t_first = 0, t_last = 0;
  bool reversed = false; // the loop runs from t_last to t_first
  bool seam = false;     // this edge bounds the face on both sides (periodic direction)
};

struct Loop {
  bool outer = true;
  std::vector<EdgeUse> edges; // in loop order
};

struct Patch {
  int id = 0;              // >= 1; for sg-import the face's index in the model (TopExp order)
  std::string name;        // free text, e.g. "face 3 (cylinder)"
  std::string source_type; // the CAD surface type it came from: "bspline", "plane", "cylinder", ...
  nurbs::BSplineSurface surface;
  double u_min = 0, u_max = 0, v_min = 0, v_max = 0; // the parametric domain to grid
  bool reversed = false;   // the face's orientation is opposite to S_u x S_v
  std::vector<Loop> loops; // empty for an untrimmed surface (the whole domain)
};

struct PatchFile {
  std::string units = "mm";  // length unit of all coordinates
  std::string source_file;   // the CAD or point file it was made from (base name), may be empty
  std::string source_sha256; // of that file, may be empty
  std::string generator;     // e.g. "sg-import 0.1.0"
  std::vector<Edge> edges;
  std::vector<Patch> patches;

  const Patch* find_patch(int id) const;
  const Edge* find_edge(int id) const;
};

/// Read a patch file; throws sg::Error(BadInput) with the file, a JSON pointer to the place and the
/// reason for anything that does not match docs/formats.md (truncated, wrong format name, unknown
/// version, wrong array lengths, NaN or Inf, invalid NURBS, dangling edge ids).
PatchFile read_patch_file(const std::string& path);
PatchFile parse_patch_file(const std::string& text, const std::string& path_for_messages);

/// Write atomically (temporary file, then rename). Doubles round-trip bit-identically.
/// Refuses (sg::Error kind Output, with the JSON pointer of the value) anything the reader would
/// refuse: NaN/Inf, invalid NURBS, dangling or duplicate ids, a pcurve pole with z != 0.
/// Unknown members are ignored by the reader (forward compatibility within a version).
/// Cost (bench/io, 2 loaded cores): ~1.2 us per number written, ~1.7 us per number read.
void write_patch_file(const PatchFile& file, const std::string& path);
std::string format_patch_file(const PatchFile& file);

/// Content hash of a patch (SHA-256 of its canonical serialization: surface, domain, loops): what
/// a grid file records so that a grid is never smoothed on the wrong patch. The byte stream is
/// specified in docs/formats.md "Patch hash" (not the id, name, source type or `reversed`).
/// 64 lowercase hex digits; equal for a patch and the same patch written and read back.
std::string patch_hash(const Patch& patch);

} // namespace sg::io
