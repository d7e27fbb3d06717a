// patch_of_grid: the patch a grid was made on, found one way for every tool (sg-smooth,
// sg-quality --surface).
//
// In: a patch file, a grid, and both paths for messages. Out: the patch whose id is the grid's
// patch_id; a grid without a patch id (0) is served by a file with a single patch.
// Errors: sg::Error(BadInput) naming the grid when the file has no such patch, or when the grid
// records a patch hash and the patch's hash (io::patch_hash) differs: the grid was made on
// another version of the patch, and its (u,v) would be wrong on this one.
#pragma once

#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"

#include <string>

namespace sg::io {

const Patch& patch_of_grid(const PatchFile& patches, const Grid& grid, const std::string& grid_path,
                           const std::string& patch_path);

} // namespace sg::io
