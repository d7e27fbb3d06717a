// tfi_grid: the algebraic surface grid of Khamayseh & Mastin 1996, §4, on one patch — the entry
// point of sg-tfi and the starting grid of sg-smooth.
//
// Steps (each in its own header):
// 1. face_region.h: the four sides of the region (rectangle, CAD face, periodic, collapsed);
// 2. boundary_distribution.h: ni nodes along jmin and jmax, nj along imin and imax (uniform arc
//    length on the physical boundary by default), placed on the side curves, Eqs. (4.2)-(4.3);
//    the two seam sides of a periodic grid share one distribution, so their nodes coincide in 3D;
// 3. distribution_grid.h: the boundary distributions as normalized 3D arc length (4.4)-(4.5)
//    (parameter steps on a collapsed side), interior (s,t) from straight lines joining opposite
//    boundary points;
// 4. tfi.h: (u,v) by transfinite interpolation of the boundary (u,v) blended with (s,t);
// 5. x,y,z = S(u,v), Eq. (4.6).
// In:  the patch (and its file, for units and the edge table), TfiOptions (ni, nj >= 2 nodes;
//      per-side distributions; region options). Out: io::Grid with u, v, x, y, z (ni*nj, i fastest;
//      x,y,z in the file's units), patch_id, patch_hash, periodic_i/j, units and the four sides
//      (kind line / curves / degenerate / periodic, segments for curves). Every node is S(u,v) as
//      evaluated; boundary nodes lie on the boundary curves.
// Errors: sg::Error(BadInput, exit 2) from face_region (holes, corners); sg::Error(Usage) for a
//      distribution that cannot be met; sg::Error(Numerical, exit 4) if a node is not finite.
// Cost: O(ni + nj) arc-length inversions, one distribution-grid and TFI pass (~30 flops/node), one
//      surface evaluation per node.
// See also: face_region.h, boundary_distribution.h, distribution_grid.h, tfi.h, side_curve.h,
// io/grid_folds.h (TFI of a strongly concave region can fold: counted, not refused).
#pragma once

#include "surfgrid/grid/boundary_distribution.h"
#include "surfgrid/grid/face_region.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"

#include <array>
#include <string>
#include <vector>

namespace sg::grid {

struct TfiOptions {
  int ni = 0, nj = 0;                 // nodes along i and j (--size NIxNJ)
  std::array<Distribution, 4> dist{}; // per side, indexed by io::Side (--dist)
  FaceRegionOptions region;           // --corners, --corner-angle
  // When the default corners give a folded grid, take the best unfolded grid of the other corner
  // choices (face_region.h corner_alternatives), else, on a smooth loop, of other split points
  // (split_alternatives, with corner cells convex beyond rounding); never with named corners or
  // split points.
  bool corner_search = true;
};

/// `path_for_messages`: the patch file's name, put into errors that name no file. `region`, if
/// given, gets the region's description (FaceRegion::description, and the corners the search
/// took, see TfiOptions::corner_search).
io::Grid tfi_grid(const io::PatchFile& file, const io::Patch& patch, const TfiOptions& options,
                  const std::string& path_for_messages = "", std::string* region = nullptr);

/// One patch of a batch run (--all): its grid, or why it was skipped.
struct TfiBatchResult {
  int patch_id = 0;
  bool gridded = false;
  io::Grid grid;      // when gridded
  std::string region; // FaceRegion::description, when gridded
  std::string folds;  // io::describe_folds of the grid, "" when none (or not gridded)
  std::string reason; // when skipped: the error's reason
  int exit_code = 0;  // when skipped: the exit code the error maps to
};

/// Grid every patch of the file with the same options, on `threads` threads (0: all cores).
/// Results are in file order and do not depend on the thread count. Never throws for one
/// patch's failure: that patch is skipped with its reason.
std::vector<TfiBatchResult> tfi_grid_all(const io::PatchFile& file, const TfiOptions& options,
                                         int threads = 0,
                                         const std::string& path_for_messages = "");

} // namespace sg::grid
