// face_region: the four sides of the region of a patch that one structured grid covers (the
// parametric rectangle of paper §4, Eqs. (4.2)-(4.3), or a CAD face's outer loop cut into four).
//
// Cases (docs/tools/sg-tfi.md "Regions"):
// - no loops (untrimmed or fitted patch): the rectangle [u_min,u_max] x [v_min,v_max], i along u.
//   A direction in which the surface is closed (periodic flag, or S equal on opposite sides to
//   1e-9 of the model size) becomes periodic: sides of kind `periodic`; if only v is closed, i runs
//   along v (j along -u) so that the grid is periodic in i. A side whose 3D points coincide is
//   `degenerate` (pole, apex).
// - a CAD face whose outer loop has a seam (an edge used twice): the two seam uses are the sides
//   imin and imax (kind `periodic`, the grid is periodic in i: branch cut, paper Fig. 5), the edges
//   between them are jmin and jmax (a degenerate edge there, e.g. a cone apex, gives a
//   `degenerate` side; no edge at all gives a degenerate side at the vertex). Two seam edges (a
//   full torus): periodic in i and j.
// - other CAD faces: corners are the four edge junctions when the loop has exactly four edge uses,
//   else the junctions where the boundary turns by more than `corner_angle` degrees in 3D, plus
//   both ends of a degenerate edge (which is then one side of its own). Four corners give four
//   sides (a side may hold several edges); three give a three-sided face whose sharpest corner
//   becomes a collapsed side (`degenerate`, all its nodes at the corner). Sides are of kind
//   `curves` (segments: the pcurves in side order). By default a degenerate side is put at jmax,
//   otherwise jmin is the side that runs most nearly along +u; `corners` overrides: the vertices
//   (loop-use indices: corner K = where outer-loop use K starts) of nodes (0,0), (ni-1,0),
//   (ni-1,nj-1) and, if four are named, (0,nj-1); three name a three-sided face collapsed at the
//   third. A loop with fewer than 3 corners is cut into four sides at 3D arc-length midpoints of
//   its longest side, or at the named `split_at` points.
// Orientation: the loop is taken counter-clockwise in (u,v) (reversed if its signed area is
// negative), so the grid has param_jacobian > 0 when i runs along jmin and j along imin.
// In:  the patch, options. Out: FaceRegion: per side (imin, imax, jmin, jmax, each running in
//      increasing index) the io::GridSide to record and the SidePath to place nodes on.
// Errors: sg::Error(BadInput) (exit 2) naming the patch: a face with holes (inner loops), a loop
//      that is not closed in (u,v), fewer than 3 or more than 4 corners (with the count and the
//      hint to name them with --corners), corner indices out of range or not in loop order;
//      sg::Error(Usage) for `split_at` on a loop that is not smooth, of the wrong count, outside
//      [0,1) or on a corner or another split point.
// Cost: a few hundred surface evaluations per edge (arc-length tables).
// See also: side_path.h, tfi_grid.h.
#pragma once

#include "surfgrid/grid/side_path.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"

#include <array>
#include <string>
#include <vector>

namespace sg::grid {

struct FaceRegionOptions {
  double corner_angle = 30.0; // degrees: a junction turning by more is a corner (--corner-angle)
  std::vector<int> corners;   // empty, or 3 or 4 outer-loop use indices (--corners)
  // A smooth loop (fewer than 3 corners by corner_angle): its split points, as fractions in
  // [0,1) of the outer loop's 3D arc length, counter-clockwise in (u,v) from where use 0 starts;
  // 4 minus the corner count of them (--split-at). Empty: the default's arc-length midpoints.
  std::vector<double> split_at;
};

struct RegionSide {
  io::GridSide side; // what the grid file records (kind, segments)
  SidePath path;     // where its nodes go (also for periodic and degenerate sides)
};

struct FaceRegion {
  std::array<RegionSide, 4> sides; // indexed by io::Side: imin, imax, jmin, jmax
  bool periodic_i = false, periodic_j = false;
  std::string description; // e.g. "rectangle", "4 sides from 7 edges", "periodic face (seam)"
};

/// `file`, if given, supplies the edge table (degenerate flags); without it an edge is degenerate
/// when its pcurve has no 3D extent on the surface.
FaceRegion face_region(const io::Patch& patch, const FaceRegionOptions& options = {},
                       const io::PatchFile* file = nullptr);

/// The other admissible corner choices of a CAD face (tfi_grid tries them when the default grid
/// folds), each as a `corners` list (--corners order: the corners of nodes (0,0), (ni-1,0),
/// (ni-1,nj-1)[, (0,nj-1)], outer-loop use indices in file order), oriented by the default rule
/// (a collapsed side at jmax, else jmin most nearly along +u; sets of four also turned by one
/// side, i along the other pair): the sets of four, then of three with each corner collapsed in
/// turn, of the convex junctions turning by more than `corner_angle` (half of it on a smooth
/// loop, which has fewer than 3 corners by it; the 8 that turn most), by the sum of their turns
/// within a size, the default's own set left out. Empty for a parametric rectangle, a periodic
/// face, a face with a degenerate edge, and when `corners` are named. Errors as face_region (a
/// face face_region refuses).
std::vector<std::vector<int>> corner_alternatives(const io::Patch& patch,
                                                  const FaceRegionOptions& options = {},
                                                  const io::PatchFile* file = nullptr);

/// Other split points of a smooth loop (fewer than 3 corners by corner_angle, which the default
/// cuts at arc-length midpoints), each as a `split_at` list (tfi_grid tries them when the default
/// grid folds and no corner choice unfolds it): every way of sharing the 4 - k points among the
/// loop's k sides between its corners (the whole loop when k = 0), at equal arc-length fractions
/// of their side, then the same moved along their sides by 1/128, 1/64, 1/32, 1/16 and 1/8 of
/// the side both ways;
/// fractions rounded to 4 decimals. Empty unless the default is such a loop, and with `corners`
/// or `split_at` named.
std::vector<std::vector<double>> split_alternatives(const io::Patch& patch,
                                                    const FaceRegionOptions& options = {},
                                                    const io::PatchFile* file = nullptr);

/// The outer loop of a CAD face as face_region sees it, for submapping (libs/block): the uses
/// counter-clockwise in (u,v), and at each vertex p (where uses[p] starts) the 3D turning angle
/// from uses[p-1] into uses[p], signed: positive turning left about S_u x S_v (a convex corner,
/// interior angle 180 - turn), negative turning right (a reflex corner, 180 + |turn|); 180 at
/// either end of a degenerate use. Errors as face_region (holes, a loop not closed).
struct OuterLoopUse {
  int use = 0;                 // index in the loop
  double t_from = 0, t_to = 0; // pcurve parameters in counter-clockwise order
  bool degenerate = false, seam = false;
};
struct OuterLoop {
  int loop = 0; // index into Patch::loops
  std::vector<OuterLoopUse> uses;
  std::vector<double> turn; // degrees, signed, per vertex
};
OuterLoop outer_loop(const io::Patch& patch, const io::PatchFile* file = nullptr);
/// The same for any loop of the patch (a hole too), counter-clockwise in (u,v); no hole check.
OuterLoop loop_counter_clockwise(const io::Patch& patch, int loop,
                                 const io::PatchFile* file = nullptr);

} // namespace sg::grid
