// param_folded_cells: how many cells of a grid are folded in the patch's (u,v) — the property the
// elliptic smoother needs of its starting grid (param_jacobian > 0, docs/method.md).
//
// In:  a grid (ni x nj nodes, u,v on the patch). Out: the number of cells whose diagonals
//      (u,v)(i+1,j+1) - (u,v)(i,j) and (u,v)(i,j+1) - (u,v)(i+1,j) have a cross product <= 0, i.e.
//      cells that are inverted or flat in (u,v); of (ni-1)(nj-1) cells. The diagonal form stays
//      positive on the triangular cells next to a collapsed side.
// TFI of a strongly concave region can fold; sg-tfi reports it (a warning, the grid is written).
// Pure, noexcept. Cost: ~6 flops per cell.
// See also: tfi_grid.h, quality/cell_metrics.h (3D metrics of the same cells).
#pragma once

#include "surfgrid/io/grid.h"

namespace sg::grid {

int param_folded_cells(const io::Grid& grid) noexcept;

} // namespace sg::grid
