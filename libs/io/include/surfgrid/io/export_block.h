// ExportBlock: one grid block handed to an exporter (Plot3D, VTK, CGNS), with optional cell fields,
// and the precision / byte-order choices the exporters share.
//
// In: a Grid (ni x nj nodes, i fastest, x,y,z in grid.units, u,v on the patch) and any number of
// named cell fields, each (ni-1) x (nj-1) values, i fastest (cell (i,j) has the nodes (i,j),
// (i+1,j), (i,j+1), (i+1,j+1)). The exporters are generic over the fields: libs/io does not know
// which metrics libs/quality computes (DESIGN.md: io never depends on quality).
// Optional connectivity, for exporters that record it (CGNS): 1-to-1 interfaces to other blocks
// (or to the block itself across a periodic seam) and named boundary ranges (free sides, poles).
// A SideRange counts nodes along its side in increasing grid index (imin, imax: j; jmin, jmax: i),
// begin < end inclusive; an interface's donor range pairs donor.begin with begin and donor.end
// with end, so donor.begin > donor.end when the two sides run against each other.
// Preconditions, checked by validate_export_blocks(): at least one block; ni, nj >= 2; the five
// node fields have ni*nj values; every cell field has (ni-1)*(nj-1) values and a non-empty name
// unique within its block; every range lies on its side, begin < end; an interface's donor is a
// block of the list, its range as many nodes long. Errors: sg::Error(BadInput) naming the block
// and the problem.
// Cost: O(nodes) to validate. See also: export_plot3d.h, export_vtk.h, export_cgns.h.
#pragma once

#include "surfgrid/io/grid.h"

#include <array>
#include <string>
#include <vector>

namespace sg::io {

/// A named per-cell scalar field, (ni-1)*(nj-1) values, i fastest.
struct CellField {
  std::string name;           // e.g. "scaled_jacobian"
  std::vector<double> values; // (ni-1)*(nj-1), i fastest
};

/// Nodes begin..end (inclusive) along one side, counted in increasing grid index along it.
struct SideRange {
  Side side = Side::imin;
  int begin = 0, end = 0;
};

/// A 1-to-1 (point-matched) interface of a block with `donor` (an index into the block list).
struct ExportInterface {
  std::string name; // e.g. "edge12"
  SideRange range;
  size_t donor = 0;
  SideRange donor_range; // donor.begin pairs with range.begin; may run backwards
};

/// A named range of a side that abuts no block: a free CAD edge, a pole.
struct ExportBoundary {
  std::string name; // e.g. "edge7", "pole3"
  SideRange range;
};

struct ExportBlock {
  const Grid* grid = nullptr;              // not owned; must outlive the export call
  std::string name;                        // block / zone name, e.g. the input file's stem
  std::vector<CellField> cell_fields;      // optional (e.g. the metrics of sg-quality)
  std::vector<ExportInterface> interfaces; // optional connectivity (CGNS writes it)
  std::vector<ExportBoundary> boundaries;
};

/// Floating-point width of the coordinates (and fields) in the output.
enum class Precision { double_precision, single_precision };
/// Byte order of binary output.
enum class ByteOrder { little_endian, big_endian };

/// The byte order of the machine we run on.
ByteOrder native_byte_order();

/// Throws sg::Error(BadInput) if the blocks break the preconditions above; `output` names the
/// file being written, for the message.
void validate_export_blocks(const std::vector<ExportBlock>& blocks, const std::string& output);

/// Blocks with the grids and no cell fields, named "block1", "block2", ...
std::vector<ExportBlock> export_blocks(const std::vector<Grid>& grids);

} // namespace sg::io
