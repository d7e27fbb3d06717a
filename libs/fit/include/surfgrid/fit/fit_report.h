// fit_report: what sg-fit writes: the patch file of a fit, the per-point residuals (CSV) and a
// JSON summary.
//
// fit_patch_file: a PatchFile with one Patch (id 1, source_type "fit", domain [0,1]^2, no loops),
// the given units, the source file's base name and SHA-256, generator "sg-fit <version>".
// write_residuals_csv: header "index,x,y,z,u,v,distance,signed_distance,weight", one line per
// point (index from 1, distances in model units, signed by the side of S_u x S_v, weight 1 without
// --robust), doubles with 17 significant digits; written through AtomicFile.
// fit_summary_json: one JSON object: points, poles, degrees, parametrization, knots, lambda
// (and whether chosen by GCV), corrections, robust rounds, refinements, size, and the error
// statistics "before" and "after" (rms, max, mean, p95, also divided by size).
// Errors: Output (exit 5) when a file cannot be written. See also: fit_surface.h.
#pragma once

#include "surfgrid/fit/fit_surface.h"
#include "surfgrid/io/patch.h"

#include <string>

namespace sg::fit {

io::PatchFile fit_patch_file(const FitResult& result, const std::string& source_path,
                             const std::string& units);

void write_residuals_csv(const std::string& path, const PointCloud& cloud, const FitResult& result);

std::string fit_summary_json(const FitResult& result, size_t point_count);

} // namespace sg::fit
