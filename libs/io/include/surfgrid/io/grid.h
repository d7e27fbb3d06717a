// Grid: one structured surface grid block, as a .sgrid file holds it (docs/formats.md "Grid file").
//
// Storage: ni x nj nodes, i fastest: node (i,j) is at index i + ni * j, for each of the fields
// u, v (parameters on the patch) and x, y, z (model units). i runs along xi, j along eta.
// Sides are numbered imin (i = 0), imax (i = ni-1), jmin (j = 0), jmax (j = nj-1).
// A grid periodic in i has its first and last columns at the same points (the seam); likewise j.
#pragma once

#include "surfgrid/core/vec3.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace sg {
class AtomicFile;
}

namespace sg::io {

enum class Side { imin = 0, imax = 1, jmin = 2, jmax = 3 };

/// "imin", "imax", "jmin" or "jmax": how files, messages and options name a side.
inline const char* side_name(Side side) noexcept {
  constexpr const char* names[4] = {"imin", "imax", "jmin", "jmax"};
  return names[int(side)];
}

/// How a side of the grid lies on the patch, so that the smoother can slide nodes along it.
enum class SideKind {
  polyline,   // unknown: only the side's own nodes describe it
  line,       // a straight segment in (u,v) between its end nodes (e.g. an isoparametric line)
  curves,     // a chain of edge uses of the patch's outer loop (segments below)
  degenerate, // all nodes at one point (pole, apex); fixed
  periodic,   // the seam of a periodic grid: not a boundary
};

struct SideSegment {
  int loop = 0;                // index into Patch::loops
  int use = 0;                 // index into Loop::edges
  double t_from = 0, t_to = 0; // the pcurve parameter range the side covers, in side order
};

struct GridSide {
  SideKind kind = SideKind::polyline;
  std::vector<SideSegment> segments; // for kind == curves
  // Node ranges [first, last] (inclusive, along the side) shared with another block of a blocks
  // file: their x, y, z are the CAD edge's points, which later tools keep as they are.
  std::vector<std::array<int, 2>> shared;
};

struct Grid {
  int ni = 0, nj = 0;
  std::vector<double> u, v, x, y, z; // ni * nj each, i fastest
  int patch_id = 0;                  // the patch it lies on (0: none)
  std::string patch_hash;            // patch_hash() of that patch, empty if none
  bool periodic_i = false, periodic_j = false;
  std::string units = "mm";
  std::array<GridSide, 4> sides{}; // indexed by Side
  // A grid made from a blocks file (sg-tfi --blocks): the block and the file (base name, SHA-256
  // of its bytes). block_id 0: not made from a blocks file.
  int block_id = 0;
  std::string block_name, blocks_file, blocks_hash;

  int index(int i, int j) const { return i + ni * j; }
  size_t node_count() const { return size_t(ni) * size_t(nj); }
  Vec3 point(int i, int j) const { return point_at(index(i, j)); }
  Vec3 point_at(int k) const { return {x[size_t(k)], y[size_t(k)], z[size_t(k)]}; } // by index
  /// Set the size and make every field ni * nj NaN ("not computed": write_grid refuses a NaN
  /// node, naming it). Keeps the patch, periodicity, units and sides.
  void resize(int ni_, int nj_);
};

enum class GridEncoding { binary, text };

/// Read a grid file; throws sg::Error(BadInput) with the file, the place (header field, byte
/// offset, line) and the reason: truncated data, wrong format name, unknown version, sizes that
/// disagree with the header, NaN or Inf.
Grid read_grid(const std::string& path);
/// The same from the file's bytes in memory; path_for_messages names it in errors.
Grid parse_grid(const std::string& bytes, const std::string& path_for_messages);

/// Write atomically. Binary little-endian doubles by default; text on request (%.17g, which
/// reads back bit-identically). Throws sg::Error(Output) naming the node (i,j) and field for a
/// NaN or Inf value (Grid::resize leaves every node NaN), and for sizes < 2 or field vectors not
/// ni * nj long. Cost (bench/io, 1000x1000 nodes, 2 heavily loaded cores): binary write ~0.12 s,
/// read ~0.2 s (the reader asks for huge pages: 4 KiB page faults on the 40 MB of fresh field
/// vectors had cost 0.5 s); text write ~1.3 s, read ~1.6 s.
void write_grid(const Grid& grid, const std::string& path,
                GridEncoding encoding = GridEncoding::binary);
/// write_grid in two steps: the file written and on disk under no name (AtomicFile::prepare),
/// then put in place by the caller's commit(); destroyed uncommitted, it leaves nothing. The
/// same checks and errors as write_grid.
std::unique_ptr<AtomicFile> stage_grid(const Grid& grid, const std::string& path,
                                       GridEncoding encoding = GridEncoding::binary);

} // namespace sg::io
