// BlocksFile: what a .blocks.json file holds (docs/formats.md "Blocks file"): the blocking of a
// whole CAD model into logical four-sided blocks whose shared CAD edges carry one node
// distribution each, so that every grid made from it is watertight. libs/block computes it,
// sg-tfi --blocks grids it; sg-quality and sg-export can read it without libs/block.
//
// Conventions:
// - An edge's nodes are its parameters `t` on the patch file's edge curve, ascending from the
//   edge's t_first to its t_last (node 0 and the last node are the edge's start and end
//   vertices). `breaks` are the node indices where the edge is cut into pieces (a side of one
//   block may end inside an edge); the first break is 0, the last t.size() - 1.
// - A block side runs in increasing grid index (imin, imax along j; jmin, jmax along i), as in
//   the grid file. It is a chain of segments, each a run of one edge's nodes from node `from` to
//   node `to` (from > to: against the edge), or a single vertex (kind "point": the collapsed side
//   of a three-sided face).
// - Interfaces and free sides give node ranges along a block side, inclusive, begin < end; an
//   interface's donor range runs donor_begin -> donor_end node for node with begin -> end.
#pragma once

#include "surfgrid/core/vec3.h"

#include <array>
#include <string>
#include <vector>

namespace sg::io {

struct BlockVertex {
  int id = 0; // >= 1
  Vec3 point; // the one position every grid puts at this vertex, model units
};

struct BlockEdge {
  int id = 0;                           // the patch file's edge id
  int start_vertex = 0, end_vertex = 0; // BlockVertex ids at node 0 and at the last node
  double length = 0;                    // 3D arc length, model units
  std::string distribution = "arc";     // as given to --dist (arc, tanh:first=F,last=L)
  std::vector<double> t;                // node parameters, strictly increasing, >= 2
  std::vector<int> breaks;              // node indices 0 = first < ... < last = t.size() - 1
  // A cut of submapping instead of a CAD edge: the straight (u,v) segment from cut_from to
  // cut_to (u, v in x, y) on patch cut_patch, node k at (u,v) = from + t[k] (to - from), t in
  // [0, 1]. Its id is above every CAD edge id.
  bool cut = false;
  int cut_patch = 0;
  Vec3 cut_from, cut_to;
  int cells() const { return int(t.size()) - 1; }
};

struct BlockSegment {
  // The edge use in the block's patch (loop index, index in the loop); -1, -1 on a cut.
  int loop = 0, use = 0;
  int edge = 0;         // its edge id
  int from = 0, to = 0; // node indices into the edge's t, in side order
};

enum class BlockSideKind { edges, point };

struct BlockSide {
  BlockSideKind kind = BlockSideKind::edges;
  std::vector<BlockSegment> segments; // kind edges: at least one, consecutive nodes shared
  int vertex = 0;                     // kind point: the vertex all its nodes are at
  int nodes() const; // 1 + sum |to - from| (edges), 0 for a point (it takes the opposite's count)
};

struct Block {
  int id = 0; // >= 1, unique
  std::string name;
  int patch = 0; // the patch id it lies on
  int ni = 0, nj = 0;
  bool periodic_i = false, periodic_j = false;
  std::array<BlockSide, 4> sides; // imin, imax, jmin, jmax (io::Side order)
};

struct BlockInterface {
  int block = 0, side = 0, begin = 0, end = 0; // side: io::Side as int
  int donor = 0, donor_side = 0, donor_begin = 0, donor_end = 0;
  bool reversed = false; // donor_begin > donor_end
  int edge = 0;          // the CAD edge they share
};

struct BlockFreeSide {
  int block = 0, side = 0, begin = 0, end = 0;
  int edge = 0; // the CAD edge (a boundary condition names it)
};

struct BlockSkipped {
  int patch = 0;
  std::string reason;
};

struct BlocksFile {
  std::string patch_file;   // base name of the patch file it was made from
  std::string patch_sha256; // SHA-256 of that file's bytes
  std::string units = "mm";
  std::string generator;
  double spacing = 0; // the target spacing H, model units
  int min_cells = 1;
  double max_turn = 0;     // degrees per cell, 0: no refinement by turning
  double corner_angle = 0; // degrees
  std::vector<BlockVertex> vertices;
  std::vector<BlockEdge> edges;
  std::vector<Block> blocks;
  std::vector<BlockInterface> interfaces;
  std::vector<BlockFreeSide> free_sides;
  std::vector<BlockSkipped> skipped; // faces left out (--skip-unsupported), with the reason

  const Block* find_block(int id) const;
  const BlockEdge* find_edge(int id) const;
  const BlockVertex* find_vertex(int id) const;
};

/// Read a blocks file; throws sg::Error(BadInput) with the file, a JSON pointer and the reason
/// for anything that does not match docs/formats.md (wrong format or version, missing members,
/// dangling vertex/edge/block ids, node indices out of range, ni/nj that disagree with sides).
BlocksFile read_blocks_file(const std::string& path);
BlocksFile parse_blocks_file(const std::string& text, const std::string& path_for_messages);
/// Write atomically; refuses (sg::Error Output) what the reader would refuse.
void write_blocks_file(const BlocksFile& file, const std::string& path);
std::string format_blocks_file(const BlocksFile& file);

} // namespace sg::io
