// write_vts / write_vtm: grid blocks as VTK XML files (StructuredGrid .vts, MultiBlock .vtm) that
// VTK's own readers (vtkXMLStructuredGridReader, vtkXMLMultiBlockDataReader, ParaView) read.
//
// write_vts in: one block (export_block.h). Out: `path`, a VTKFile type="StructuredGrid" version
// 1.0 with WholeExtent 0..ni-1, 0..nj-1, 0..0 (a surface: one node layer); Points x,y,z (model
// units, i fastest as VTK wants); PointData "u" and "v" (the patch parameters); CellData, one
// array per cell field (cell (i,j) i fastest, as VTK numbers the cells of a structured grid).
// Encoding: ascii (shortest round-trip decimal text), base64 (format="binary" inline, one
// base64 stream of the UInt64 byte count followed by the values, no compression) or raw
// (format="appended", one AppendedData section, encoding="raw"). Binary data in byte order
// `byte_order` (declared in the file's byte_order attribute); reals Float64 or Float32.
// write_vtm in: several blocks; out: `path` (a vtkMultiBlockDataSet listing one DataSet per block)
// and, beside it in the same directory, one .vts per block named <stem>_<k>.vts (k = 0, 1, ...,
// the DataSet index; the DataSet's name attribute is the block name), referenced by a relative
// file name so the set can be moved as a whole.
// Every file goes through AtomicFile; the .vts files are written before the .vtm that names them.
// Preconditions: validate_export_blocks(). Errors: sg::Error(BadInput) for bad blocks,
// sg::Error(Output) if a file cannot be written. Cost: O(nodes); one buffer per array.
// See also: export_block.h, docs/exports.md, tests/export/check_vtk.py.
#pragma once

#include "surfgrid/io/export_block.h"

#include <string>
#include <vector>

namespace sg::io {

enum class VtkEncoding { ascii, base64, raw };

struct VtkOptions {
  VtkEncoding encoding = VtkEncoding::raw;
  Precision precision = Precision::double_precision; // of points, u, v and the cell fields
  ByteOrder byte_order = ByteOrder::little_endian;   // binary encodings only
};

void write_vts(const ExportBlock& block, const std::string& path, const VtkOptions& options = {});

/// Returns the paths of the .vts files written (in block order).
std::vector<std::string> write_vtm(const std::vector<ExportBlock>& blocks, const std::string& path,
                                   const VtkOptions& options = {});

} // namespace sg::io
