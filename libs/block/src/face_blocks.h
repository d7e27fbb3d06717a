// Internal to libs/block: a face's logical blocks as runs of edges (CAD edges or cuts) per side.
#pragma once

#include "surfgrid/grid/side_path.h"
#include "surfgrid/io/patch.h"

#include <array>
#include <optional>
#include <vector>

namespace sg::block {

// One run of an edge on a block side, in side order, as edge parameters a -> b. A cut (loop and
// use -1) runs along its straight (u,v) line, parameter 0 at its start, 1 at its end.
struct SideRun {
  int loop = 0, use = 0, edge = 0;
  double a = 0, b = 0;
};

struct FaceBlock {
  const io::Patch* patch = nullptr;
  std::array<std::vector<SideRun>, 4> runs; // empty: a point side
  bool periodic_i = false, periodic_j = false;
};

// A cut of submapping: the straight (u,v) segment from `from` to `to` on a patch, an edge of its
// own shared by the two blocks on either side. It starts at a corner (a vertex) and ends on the
// boundary, at a vertex or inside an edge. Its end points are those of CAD edges, so that the
// nodes there are the edges' own: start_edge's curve at start_t, end_edge's at end_t (edge 0:
// S(u,v) of the end).
struct Cut {
  int id = 0;
  const io::Patch* patch = nullptr;
  grid::UV from, to;
  int start_edge = 0, end_edge = 0;
  double start_t = 0, end_t = 0;
};

// A run of a loop for a piece of a face: use `use` of the face's loop `loop` between pcurve
// parameters t_from -> t_to (direction of travel), or a cut (loop -1, use its index in cuts).
struct PieceRun {
  int loop = 0, use = 0;
  double t_from = 0, t_to = 0;
};

/// The loop of a piece of `face` (submapping's pieces, a face with several holes cut into pieces
/// of one hole): each run an edge use of the face on its own pcurve, limited to the run's
/// parameters; a cut a straight (u,v) pcurve on [0, 1] whose edge id is the cut's.
io::Loop piece_loop(const io::Patch& face, const std::vector<Cut>& cuts,
                    const std::vector<PieceRun>& runs);

/// A piece of `face` (its loop `runs`, counter-clockwise in (u,v), no hole) as one block:
/// grid::face_region on a patch whose loop is the piece, with the named corners (indices into
/// runs; three: the last collapses). Throws sg::Error(BadInput) naming the face when the block's
/// opposite sides would differ by more than 4x in 3D length, or face_region refuses the piece.
FaceBlock piece_region_block(const io::PatchFile& file, const io::Patch& face,
                             const std::vector<Cut>& cuts, const std::vector<PieceRun>& runs,
                             const std::vector<int>& corners, double corner_angle);

/// Submapping: the face's outer loop (more than four corners, none named) cut from its reflex
/// corners into regions of three or four corners, each one block. New cuts are appended to `cuts`
/// with ids from next_cut_id on. A cut that would end within `snap` (3D, at most a quarter of
/// the run it meets) of a vertex ends at that vertex. Throws sg::Error(BadInput) naming the patch
/// when the corners do not allow it (convex minus reflex corners other than 4, a cut that finds
/// no boundary).
std::vector<FaceBlock> submap_face(const io::PatchFile& file, const io::Patch& patch,
                                   double corner_angle, double snap, int& next_cut_id,
                                   std::vector<Cut>& cuts);

} // namespace sg::block

namespace sg::block {

/// A face with one hole as one O-grid block (docs/blocking.md "Faces with holes"): periodic in
/// i around the hole, jmin the hole, jmax the outer loop, imin = imax a cut in (u,v) from the hole
/// vertex to the outer vertex nearest to it in 3D (the branch cut). Throws sg::Error(BadInput)
/// naming the patch for other faces (more holes, seams, poles, a cut that leaves the face).
std::vector<FaceBlock> o_grid_face(const io::PatchFile& file, const io::Patch& patch,
                                   int& next_cut_id, std::vector<Cut>& cuts);

} // namespace sg::block

namespace sg::block {

/// A face with one hole as four blocks around it: cuts from the outer loop's four corners to the
/// nearest points of the hole (docs/blocking.md "Faces with holes"). Throws sg::Error(BadInput)
/// naming the patch when the outer loop has not exactly four corners beyond corner_angle.
std::vector<FaceBlock> four_block_hole_face(const io::PatchFile& file, const io::Patch& patch,
                                            double corner_angle, int& next_cut_id,
                                            std::vector<Cut>& cuts);

} // namespace sg::block

namespace sg::block {

/// A face with holes (docs/blocking.md "Faces with holes"): a box in (u,v) around each hole,
/// four blocks between it and the hole, and blocks between the boxes and the outer loop (with
/// several holes: the x-lines midway between them, of constant u or v, along which the holes lie
/// apart); where a box or a piece does not fit (a piece without four corners, a box leaving the
/// face), one hole: four_block_hole_face; several: the face cut along the x-lines into pieces of
/// one hole, four blocks around each. Throws sg::Error(BadInput) naming the patch when neither
/// fits (holes overlapping in u and in v, a line crossing the outer loop other than twice or at
/// a sharp angle, no four corners).
std::vector<FaceBlock> holes_face(const io::PatchFile& file, const io::Patch& patch,
                                  double corner_angle, int& next_cut_id, std::vector<Cut>& cuts);

} // namespace sg::block

namespace sg::block {

/// A face whose outer loop has fewer than three corners and no hole (a disk, a cap) as a
/// butterfly: a centre block and four around it (docs/blocking.md "Disks"). A quarter point
/// within `snap` (3D length along the loop, at most a sixteenth of it) of a vertex moves to that
/// vertex, so that no edge piece shorter than a cell is left. Throws sg::Error(BadInput) naming
/// the patch for other faces.
std::vector<FaceBlock> butterfly_face(const io::PatchFile& file, const io::Patch& patch,
                                      double snap, int& next_cut_id, std::vector<Cut>& cuts);

} // namespace sg::block
