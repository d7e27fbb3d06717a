#include "surfgrid/io/grid_patch.h"

#include "surfgrid/core/error.h"

namespace sg::io {

const Patch& patch_of_grid(const PatchFile& patches, const Grid& grid, const std::string& grid_path,
                           const std::string& patch_path) {
  const Patch* patch = patches.find_patch(grid.patch_id);
  if (!patch && grid.patch_id == 0 && patches.patches.size() == 1) patch = &patches.patches[0];
  if (!patch)
    throw_bad_input(grid_path, "header",
                    "the grid was made on patch " + std::to_string(grid.patch_id) + ", which " +
                        patch_path + " does not contain");
  if (!grid.patch_hash.empty() && grid.patch_hash != patch_hash(*patch))
    throw_bad_input(grid_path, "header",
                    "the grid's patch hash does not match patch " + std::to_string(patch->id) +
                        " of " + patch_path +
                        " (the grid was made on a different version of the patch)");
  return *patch;
}

} // namespace sg::io
