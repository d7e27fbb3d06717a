// smooth_model: every block of a model smoothed in one run, the nodes of a CAD edge shared by two
// blocks of the run floating along the edge (sg-smooth --blocks ... --bc shared=floating;
// docs/method.md "Floating shared edges").
//
// Each floating node is one unknown, its edge parameter t, fixed by one equation coupling both
// blocks: the tangential component (along the edge's tangent C'(t)) of x_A1 + x_B1 - 2 C(t)
// vanishes, x_A1, x_B1 its interior neighbours in the two blocks: the second difference of the
// grid line crossing the edge, so that line is smooth there and meets a smooth junction at the
// paper's right angle (Fig. 3). Outer iteration: (1) every block smoothed by elliptic_smooth with
// its shared sides held, with the control functions of the input grids; (2) every floating node
// moved by one relaxed Newton step of its equation (a factor per node), at most 0.4 of the way to
// its edge neighbours (the node order on the edge is kept); repeated until the largest move, and
// the moves still to come at the rate they shrink, are below move_tolerance times the local edge
// spacing; the result is the last (1). A moved node's x, y, z is C(t) (block::edge_node_point, the
// same bits in both grids) and each grid's (u, v) its own edge use's pcurve there. No edge cell
// gets shorter than half its input length, and no node's two edge cells get a ratio beyond the
// larger of 1.3 and their input ratio. The cuts of submapping inside a face move as interior
// lines (floating only): after (1) each cut's strip of both blocks is solved with its border held
// and its middle row put into both (alternating Schwarz, smooth/src/cut_strips.h). Held: an
// edge's end vertices, nodes at a block's corner, a periodic seam (a block with itself), collapsed
// sides, edges one of whose blocks is not in the run, a cut whose strip fails, and creases: edges
// where the grid lines crossing them turn by more than max_turn (not a smooth junction); `held`
// says which. Blocks whose nodes did not move since their last solve are not solved again.
// In:  the patch file, the blocks file, each grid's Block (io::blocks_of_grids), the grids as
//      sg-tfi --blocks made them (a floating node starts from the blocks file's t).
// Out: ModelSmoothResult (below). A block whose solve fails (not converged, folded) stops the
//      run: `failed` is its index, `solves[failed]` says why. Errors: those of elliptic_smooth,
//      sg::Error(BadInput) for a block whose patch is not in the patch file.
#pragma once

#include "surfgrid/io/blocks.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/smooth/elliptic_smooth.h"

#include <functional>
#include <string>
#include <vector>

namespace sg::smooth {

struct ModelSmoothOptions {
  EllipticOptions elliptic; // for every block; shared sides are held in each solve
  bool floating = true;     // false: every shared node held, cuts too (sg-smooth --blocks alone)
  double move_tolerance = 1e-5; // largest move over the local edge spacing to stop at
  int max_outer = 500;          // outer iterations at most
  double max_turn = 30; // degrees: an edge whose crossing grid lines turn more (a crease) is held
  std::function<void(int outer, double max_move)> on_outer; // after each move (-v)
};

struct ModelSmoothResult {
  std::vector<io::Grid> grids;        // in input order
  std::vector<EllipticResult> solves; // the last solve of each block (empty grid: none needed)
  int outer_iterations = 0;
  double max_move = 0; // the last move / local spacing
  bool moves_converged = false;
  int floating_nodes = 0;
  int moving_cuts = 0; // interfaces on cuts inside a face that moved as interior lines to the end
  // The largest |90 deg - angle| between a shared edge (the chord of a node's neighbours on it)
  // and the grid line leaving it into either block, over the nodes interior to an edge shared by
  // two blocks of the run, in the input grids and in the result (degrees).
  double junction_before = 0, junction_after = 0;
  std::vector<std::string> held; // one sentence per shared edge held
  int failed = -1;               // the block whose solve failed, -1: none
  bool ok() const { return failed < 0 && moves_converged; }
};

ModelSmoothResult smooth_model(const io::PatchFile& patches, const io::BlocksFile& blocks,
                               const std::vector<const io::Block*>& block_of_grid,
                               std::vector<io::Grid> grids, const ModelSmoothOptions& options);

} // namespace sg::smooth
