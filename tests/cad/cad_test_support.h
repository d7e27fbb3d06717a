// Helpers of the libs/cad tests: the OCCT 7.6.3 face counts recorded in ../shared/cad/SOURCES.md
// (the data set's own measurement of OpenCASCADE's transfer), and geometric checks of imported
// patches against OpenCASCADE (through cad/occt_reference.h).
#pragma once

#include "surfgrid/io/patch.h"

#include <map>
#include <string>

namespace sg::test {

/// File name -> face count from the "OCCT 7.6.3 read" column of cad/SOURCES.md.
std::map<std::string, int> sources_face_counts();

struct PatchCheck {
  double max_converted_gap = 0;     // patch vs BRepAdaptor_Surface of the converted face, mm
  double max_original_gap = 0;      // patch vs the original (unconverted) face surface, mm
  double max_pcurve_gap = 0;        // pcurve through patch vs 3D edge curve, in edge tolerances
  double max_shared_gap = 0;        // shared edge seen from two patches, in edge tolerances
  double max_degenerate_spread = 0; // degenerate edge image size, in edge tolerances
  int bad_outer_orientation = 0;    // outer loops with clockwise signed area
  double max_outside_domain = 0;    // pcurve point beyond the patch's (u,v) box, in box sizes
  int shared_edges = 0;             // edge ids used by two different patches
  double model_size = 0;
  std::string worst_pcurve; // "patch P edge E" of max_pcurve_gap
};

/// Samples every patch on a 10 x 10 grid of its domain and every edge use at 9 parameters (at
/// 257 for max_outside_domain).
PatchCheck check_patches(const std::string& cad_path, const io::PatchFile& file, bool sew = false);

} // namespace sg::test
