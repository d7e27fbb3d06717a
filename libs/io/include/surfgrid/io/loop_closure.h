// loop_gaps: where a patch's boundary loops do not close, one rule for every tool that asks
// (sg-import warns, sg-tfi and sg-block refuse such a face).
//
// In: a patch (its loops of edge uses, each run from t_first to t_last, or backwards when
// reversed) and the patch file's edge table (for the CAD tolerances; may be null). A junction
// (the end of use k and the start of use k+1, cyclically) is closed when its (u,v) agree to
// kClosedUvFraction of the domain, or its 3D points S(u,v) to the tolerance: the larger of
// kClosedModelFraction of the patch size (pole bounding box) and kEdgeToleranceFactor times either
// edge's CAD tolerance. Out: every junction that is not closed, with its 3D gap and tolerance.
// Cost: two surface evaluations per junction.
#pragma once

#include "surfgrid/io/patch.h"

#include <vector>

namespace sg::io {

constexpr double kClosedUvFraction = 1e-6;
constexpr double kClosedModelFraction = 1e-6;
constexpr double kEdgeToleranceFactor = 10.0;

struct LoopGap {
  int loop = 0, use = 0;         // the junction after edge use `use` of loop `loop`
  double gap = 0, tolerance = 0; // 3D, model units
};

std::vector<LoopGap> loop_gaps(const Patch& patch, const PatchFile* file);

} // namespace sg::io
