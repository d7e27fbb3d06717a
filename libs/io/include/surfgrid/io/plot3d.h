// Plot3D grid files: the layout description shared by the writer (export_plot3d.h) and a reader
// that detects the layout by itself (read_plot3d).
//
// The format (NASA PLOT3D, "whole" XYZ grid file, as Chimera Grid Tools and VTK read it):
//   [nblocks]                                   only in the multi-block form
//   ni nj nk   (one triple per block)           all triples in one record
//   x(all nodes) y(all nodes) z(all nodes) [iblank(all nodes)]   one record per block
// Node order i fastest, then j, then k. A surface block is ni x nj x 1 (the Chimera Grid Tools
// convention). Integers are 32-bit; reals 32- or 64-bit; binary files in either byte order, with
// or without Fortran sequential-access record markers (a 32-bit byte count before and after each
// record), or formatted ASCII (whitespace-separated numbers, any line breaks).
//
// read_plot3d in: a path. Out: the blocks (nodes i fastest, coordinates as stored, no units: Plot3D
// has none) and the layout it found. Detection: ASCII if the file is printable text; otherwise
// record markers if the first 4 bytes, read in some byte order, are the length of a record whose
// closing marker matches; the remaining choices (byte order, multi-block, precision, iblank) are
// the unique combination whose header is plausible (positive dimensions) and whose size matches
// the file exactly. It accepts ASCII reals with Fortran D exponents and r*value repeat counts,
// and, with record markers, coordinates split across several records (x, y, z in their own).
// Not supported: 2D files (no nk, no z), 64-bit record markers, Fortran sub-records (> 2 GiB).
// Errors: sg::Error(BadInput) "file: place: reason" for an unreadable, truncated, ambiguous or
// inconsistent file (e.g. "byte 1284: record marker 96 does not match 120"). Cost: reads the
// whole file into memory once; O(file size).
// See also: export_plot3d.h (the writer), tests/export/plot3d_test.cpp.
#pragma once

#include "surfgrid/io/export_block.h"

#include <string>
#include <vector>

namespace sg::io {

enum class Plot3dEncoding { ascii, binary };
/// Whether the file starts with the block count. automatic (writer only): multi-block if there
/// are several blocks, single-block form for one.
enum class Plot3dBlocks { automatic, single, multiple };

/// How a Plot3D file is laid out (options of the writer; what the reader detected).
struct Plot3dLayout {
  Plot3dEncoding encoding = Plot3dEncoding::binary;
  Precision precision = Precision::double_precision;
  ByteOrder byte_order = ByteOrder::little_endian; // binary only
  bool record_markers = false;                     // binary only: Fortran unformatted records
  Plot3dBlocks blocks = Plot3dBlocks::automatic;
  bool iblank = false; // write / found an iblank array (the writer writes 1 = in use everywhere)
};

/// One structured block as read: ni*nj*nk nodes, i fastest, then j, then k.
struct Plot3dBlock {
  int ni = 0, nj = 0, nk = 0;
  std::vector<double> x, y, z;
  std::vector<int> iblank; // empty unless the file had iblank
  size_t node_count() const { return size_t(ni) * size_t(nj) * size_t(nk); }
};

struct Plot3dFile {
  std::vector<Plot3dBlock> blocks;
  Plot3dLayout layout; // as detected (blocks is single or multiple)
};

/// Read a Plot3D grid file of any layout above (detected). Throws sg::Error(BadInput).
Plot3dFile read_plot3d(const std::string& path);

/// The surface grids of a Plot3D file: each block must be ni x nj x 1 with ni, nj >= 2; u,v are set
/// to the index parameters i/(ni-1), j/(nj-1) (Plot3D carries no parameters); units as given.
/// Throws sg::Error(BadInput) naming the block for a volume block.
std::vector<Grid> plot3d_surface_grids(const Plot3dFile& file, const std::string& path,
                                       const std::string& units = "mm");

} // namespace sg::io
