// write_cgns: grid blocks as one CGNS file (HDF5, libcgns), the format solvers and ParaView read.
//
// In: blocks (export_block.h), x,y,z in each grid's units, u,v on the patch, optional cell fields.
// Out: `path` holding one base "Base" (CellDimension 2, PhysicalDimension 3) with
//   DataClass Dimensional and DimensionalUnits (length from grid.units: mm -> Millimeter,
//     cm -> Centimeter, m -> Meter, in -> Inch, ft -> Foot; mass, time, temperature, angle Null:
//     a grid has none); a zone whose units differ from the first block's gets its own;
//   one Structured zone per block, named after the block (made unique, at most 32 characters,
//     '/' replaced), VertexSize ni x nj, CellSize (ni-1) x (nj-1);
//   GridCoordinates: CoordinateX, CoordinateY, CoordinateZ (RealDouble or RealSingle);
//     each with DimensionalExponents (length 1);
//   FlowSolution "ParametricCoordinates", GridLocation Vertex, fields "u" and "v", DataClass
//     NondimensionalParameter (they are patch parameters, not lengths);
//   if the block has cell fields: FlowSolution "CellFields", GridLocation CellCenter, one field
//     per cell field (cell (i,j) i fastest, CGNS's own order), DataClass
//     NormalizedByUnknownDimensional (the exporter does not know each metric's dimensions);
//   (DiscreteData_t instead of FlowSolution_t with CgnsFieldsNode::discrete_data, below);
//   a Descriptor "SurfgridSource" with the patch id and hash the grid was made on;
//   the block's interfaces as GridConnectivity1to1_t (PointRange, PointRangeDonor, Transform as
//     SIDS defines them for structured zones of index dimension 2) and its boundaries as BC_t
//     (BCTypeUserDefined, PointRange), names made unique like zone names.
// Written to a temporary file beside `path` (cg_open on AtomicFile's temporary path) and renamed
// over `path` only once cg_close succeeded, so a reader never sees half a file.
// Units other than those five are refused (sg::Error BadInput): CGNS has no other length unit.
// Preconditions: validate_export_blocks(). Errors: sg::Error(BadInput) for bad blocks or units,
// sg::Error(Output) with libcgns's message if writing fails. Cost: O(nodes); in single precision
// one float copy of one array at a time.
// See also: export_block.h, docs/exports.md; tests/export/readers_test.cpp (vtkCGNSReader,
// cgnscheck).
#pragma once

#include "surfgrid/io/export_block.h"

#include <string>
#include <vector>

namespace sg::io {

/// Where u,v and the cell fields go. flow_solution: FlowSolution_t nodes, which vtkCGNSReader,
/// ParaView and solvers read; cgnscheck then warns "not a CGNS data-name identifier" (its
/// level 3, on by default) for every field, as SIDS has no name for surface parameters or grid
/// metrics. discrete_data: DiscreteData_t nodes (SIDS: "data not part of the flow solution"),
/// which cgnscheck accepts without any warning but VTK does not show.
enum class CgnsFieldsNode { flow_solution, discrete_data };

struct CgnsOptions {
  Precision precision = Precision::double_precision; // of coordinates and fields
  CgnsFieldsNode fields_node = CgnsFieldsNode::flow_solution;
};

void write_cgns(const std::vector<ExportBlock>& blocks, const std::string& path,
                const CgnsOptions& options = {});

} // namespace sg::io
