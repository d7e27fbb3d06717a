// export_step_iges: write the patches of a patch file to a STEP or IGES file through OpenCASCADE.
//
// Each patch becomes a face: its B-spline surface, bounded by its loops' edges (3D curves and
// pcurves) when it has loops, or by its parametric domain when it has none. Faces sharing an edge
// id share the edge. With `sew`, faces whose boundaries coincide (within 1e-6 of the model size)
// are sewn into one shell first (BRepBuilderAPI_Sewing), so that patches without loops that touch
// (the sample rocket's nose, body and skirt) come back from sg-import sharing their edges. The
// file is written atomically (temporary file, then rename); units as in the patch file. Throws
// sg::Error(Output) when OpenCASCADE cannot write it.
#pragma once

#include "surfgrid/io/patch.h"

#include <string>

namespace sg::cad {

enum class CadFormat { step, iges };

void export_step_iges(const io::PatchFile& patches, const std::string& path, CadFormat format,
                      bool sew = false);

} // namespace sg::cad
