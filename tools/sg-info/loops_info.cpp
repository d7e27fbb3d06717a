#include "loops_info.h"

#include "surfgrid/core/error.h"
#include "surfgrid/grid/face_region.h"
#include "surfgrid/grid/side_path.h"

#include <cstdio>

namespace sg::info {

std::string loops_text(const io::PatchFile& file, int patch_id, const std::string& path) {
  const io::Patch* patch = file.find_patch(patch_id);
  if (!patch)
    throw_bad_input(path, "--patch " + std::to_string(patch_id),
                    "no such patch (the file has " + std::to_string(file.patches.size()) + ")");
  if (patch->loops.empty())
    return "patch " + std::to_string(patch_id) +
           ": no boundary loops (a parametric rectangle: corners are its four domain corners)\n";
  std::string out;
  char line[160];
  for (int l = 0; l < int(patch->loops.size()); ++l) {
    grid::OuterLoop loop;
    try {
      loop = grid::loop_counter_clockwise(*patch, l, &file);
    } catch (const Error& e) {
      throw Error(e.kind(), path, e.place(), e.reason());
    }
    const int m = int(loop.uses.size());
    // The file's order runs counter-clockwise unless the uses come back reversed.
    const bool ccw = m < 2 || loop.uses[1].use == (loop.uses[0].use + 1) % m;
    std::snprintf(line, sizeof line, "patch %d loop %d (%s): %d edge uses, counter-clockwise\n",
                  patch_id, l, patch->loops[size_t(l)].outer ? "outer" : "hole", m);
    out += line;
    out += "  corner  use   edge      length   turn (deg)  kind\n";
    for (int p = 0; p < m; ++p) {
      const grid::OuterLoopUse& u = loop.uses[size_t(p)];
      const io::EdgeUse& use = patch->loops[size_t(l)].edges[size_t(u.use)];
      const double length = grid::SidePath::curves(*patch, {{l, u.use, u.t_from, u.t_to}}).length();
      std::snprintf(line, sizeof line, "  %6d %4d %6d %11.5g %+12.2f  %s\n", ccw ? p : (m - p) % m,
                    u.use, use.edge_id, length, loop.turn[size_t(p)],
                    u.degenerate ? "degenerate"
                    : u.seam     ? "seam"
                                 : "");
      out += line;
    }
  }
  return out;
}

} // namespace sg::info
