// Private to libs/smooth: the cuts that sg-block makes inside one face (submapping, hole blocks)
// move as interior lines do when both blocks beside a cut are in one smooth_model run (issue 15).
// A cut is not a CAD edge: its nodes are interior nodes of the face, governed by (3.20)-(3.21)
// with stencils that reach into both blocks. Each cut is the middle row of a strip grid made of
// rows of both blocks (half of each block's depth across the cut, at least one row), in the
// patch's own (u,v); smooth_model solves every block with its cuts held and then every strip
// with its border held, and puts the strip's middle row into both blocks: an overlapping
// (alternating) Schwarz iteration, which converges to the solution of the face as one domain
// (docs/method.md "Cuts inside a face").
#pragma once

#include "surfgrid/io/blocks.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/smooth/elliptic_smooth.h"

#include <string>
#include <vector>

namespace sg::smooth::detail {

// One block's rows in a strip: the index steps of the block that the strip's xi (along the cut)
// and eta (across it) take, so the control functions carry over (P goes with xi, Q with eta; a
// reversed step flips the sign, a swapped axis swaps P and Q).
struct StripPart {
  int grid = 0;                         // index into the run's grids
  std::array<int, 2> along{}, across{}; // (di, dj) of the strip's +xi and +eta steps
};

struct CutStrip {
  int edge = 0; // the cut's edge id (for messages)
  StripPart a, b;
  int ni = 0, nj = 0; // along the cut, across it; the cut is row `middle`
  int middle = 0;
  std::vector<int> grid_of, node_of; // per strip node (i fastest): which grid, which node
  std::vector<int> node_b;           // per strip column: the cut node's index in grid b
};

/// The strips of the interfaces on cuts whose two blocks are both in the run (one block twice,
/// a seam: none). A cut the strip cannot carry (one block's indices mirrored against the other's)
/// is left held with one sentence in `held`.
std::vector<CutStrip> cut_strips(const io::BlocksFile& blocks,
                                 const std::vector<const io::Block*>& block_of_grid,
                                 const std::vector<io::Grid>& grids,
                                 std::vector<std::string>& held);

/// Solves each strip one of whose blocks was solved since (`solved[g]`), with its border held
/// and the blocks' control functions carried over, and puts its middle row into both grids
/// (marking them `changed`). A strip whose solve fails is dropped (its cut held from then on, one
/// sentence in `held`). Returns the largest move of a cut node over its distance to the nearer
/// neighbour on the cut.
double move_cuts(const std::vector<const io::Patch*>& patch_of_grid, std::vector<CutStrip>& strips,
                 const EllipticOptions& elliptic, const std::vector<ControlFunctions>& controls,
                 const std::vector<char>& solved, std::vector<io::Grid>& grids,
                 std::vector<char>& changed, std::vector<std::string>& held);

} // namespace sg::smooth::detail
