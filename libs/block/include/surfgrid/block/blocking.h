// blocking: the blocks file of a whole CAD model (sg-block; docs/blocking.md, the file format in
// docs/formats.md "Blocks file").
//
// Steps:
// 1. Logical blocks per face: grid::face_region (the corner rule sg-tfi uses: --corner-angle,
//    --corners) gives the four sides of each face as chains of edge uses, a collapsed side for a
//    three-sided face, a periodic block for a face with a seam. Faces with more than four corners
//    are submapped, faces with holes cut into a box around each hole and blocks around it
//    (docs/blocking.md "Faces with holes"), disks become butterflies; a face none of these rules
//    can block is refused, naming the face (or left out with skip_unsupported).
// 2. Vertices: edge ends that meet within the CAD tolerance are one vertex, placed at the end of
//    the lowest edge id (the one point every grid uses there).
// 3. Pieces: an edge is cut where a block side ends inside it (a side split at an arc-length
//    point); each piece has a node count.
// 4. Interval assignment over the whole model (interval_assignment.h, GLPK): opposite sides of
//    every block equal, each piece close to length / spacing, at least min_cells per edge and
//    enough cells that no cell turns by more than max_turn degrees, and enough for a growth of
//    1.3 from a much shorter neighbour (docs/blocking.md section 3, grading bounds).
// 5. One node distribution per edge (arc length, tanh graded towards much shorter neighbours, or
//    --dist EDGE=SPEC with SPEC as in sg-tfi; a tanh's first and last spacings are at the edge's
//    t_first and t_last ends), shared by every block on it; the blocks, interfaces and free
//    sides.
// In:  the patch file (and its path, for the name and hash recorded), BlockOptions.
// Out: io::BlocksFile, and a BlockingReport (deviations beyond 2x of the target with the faces
//      that forced them, faces left out).
// Errors: sg::Error(BadInput) naming the face a block cannot be made of, or the faces whose
//      constraints cannot hold together (infeasible); sg::Error(Usage) for bad options.
#pragma once

#include "surfgrid/grid/boundary_distribution.h"
#include "surfgrid/io/blocks.h"
#include "surfgrid/io/patch.h"

#include <map>
#include <string>
#include <vector>

namespace sg::block {

struct BlockOptions {
  double spacing = 0;                      // H, model units (--spacing)
  int min_cells = 1;                       // per edge (--min-cells)
  double max_turn = 0;                     // degrees per cell, 0: off (--max-turn)
  double corner_angle = 30.0;              // the corner rule of face_region (--corner-angle)
  std::vector<int> patches;                // empty: all (--patches)
  std::map<int, std::vector<int>> corners; // per patch id (--corners ID=LIST)
  std::map<int, grid::Distribution> distributions; // per edge id (--dist EDGE=SPEC)
  bool skip_unsupported = false;    // leave out faces that cannot be blocked (else refuse)
  std::string hole_blocks = "four"; // faces with holes: boxes and blocks around them, or o-grid
};

struct BlockingReport {
  std::vector<std::string> deviations; // one line per edge piece off its target by more than 2x
  int faces = 0, blocks = 0, edges = 0, pieces = 0;
};

io::BlocksFile make_blocks(const io::PatchFile& file, const std::string& patch_path,
                           const BlockOptions& options, BlockingReport* report = nullptr);

} // namespace sg::block
