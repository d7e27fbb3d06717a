// write_plot3d: write grid blocks as one Plot3D XYZ grid file (layout in plot3d.h).
//
// In: blocks (export_block.h; cell fields are ignored: a Plot3D grid file has no place for them),
// each written as ni x nj x 1 (the Chimera Grid Tools convention for a surface block), x,y,z in the
// grid's units, in block order; the layout (ASCII or binary, precision, byte order, Fortran record
// markers, single/multi-block form, optional iblank = 1). Out: the file at `path`, written through
// AtomicFile (nothing is left behind on failure).
// ASCII form: one line with the block count (multi-block form), one line "ni nj nk" per block, then
// for each block x, y, z (and iblank), each starting on a new line, at most 6 values per line,
// single spaces, the shortest decimal text that reads back to the same double (or float in
// single precision), e.g. "0.1", "2", "1e-07".
// Preconditions: validate_export_blocks(); the single-block form with exactly one block; with
// record markers, each record below 2 GiB. Errors: sg::Error(BadInput) for bad blocks or
// layout, sg::Error(Output) if the file cannot be written. Cost: O(nodes), one buffer of one block.
// See also: plot3d.h (read_plot3d reads every layout written here), docs/exports.md.
#pragma once

#include "surfgrid/io/export_block.h"
#include "surfgrid/io/plot3d.h"

#include <string>
#include <vector>

namespace sg::io {

void write_plot3d(const std::vector<ExportBlock>& blocks, const std::string& path,
                  const Plot3dLayout& layout = {});

} // namespace sg::io
