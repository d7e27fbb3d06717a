// loops_text: the boundary loops of one patch as a table, so that a user can name corners for
// sg-tfi / sg-block --corners: per junction the index --corners takes, the edge use that starts
// there (its index in the loop and its CAD edge id), that use's 3D length and the 3D turning angle
// at its start (signed: + a convex corner, - a reflex one; 180 at a degenerate use).
#pragma once

#include "surfgrid/io/patch.h"

#include <string>

namespace sg::info {

std::string loops_text(const io::PatchFile& file, int patch_id, const std::string& path);

} // namespace sg::info
