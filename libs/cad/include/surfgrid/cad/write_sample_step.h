// write_sample_step: write the project's own sample geometry (free-form, revolution or torus
// surfaces given as nurbs::BSplineSurface) to a STEP file, one face per surface bounded by the
// surface's whole parametric domain; for sg-sample.
//
// In: surfaces (each valid per nurbs::validate; periodic ones in the unwrapped form), optional
// names (empty, or one per surface), the length unit of the poles (as in a patch file), the
// output path. Out: the STEP file, written atomically; re-importing it with import_step_iges
// gives the same surfaces at the same (u,v) (to 1e-9 of the model size).
// Names: not written yet (STEP product/face names need OpenCASCADE's XDE toolkits, which the
// build does not link); they are checked for count only.
// Errors: sg::Error(BadInput) for an invalid surface or a name count mismatch, sg::Error(Output)
// when the file cannot be written. Cost: one OpenCASCADE face per surface.
// See also: export_step_iges.h (which does the work).
#pragma once

#include "surfgrid/nurbs/bspline.h"

#include <string>
#include <vector>

namespace sg::cad {

void write_sample_step(const std::vector<nurbs::BSplineSurface>& surfaces,
                       const std::vector<std::string>& names, const std::string& path,
                       const std::string& unit = "mm");

} // namespace sg::cad
