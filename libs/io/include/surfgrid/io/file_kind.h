// file_kind: what a file is, from its first bytes (not its name), so that a reader handed the
// wrong file says what it got and what it wanted ("x.sgrid: is a grid file (.sgrid), where a patch
// file (.nurbs.json) is expected") instead of a parser's complaint about its bytes.
//
// sniff_file_kind(head): the surfgrid formats by the "format" their JSON names (a grid file's
// header line, a patch, blocks or quality file's top-level member), STEP (ISO-10303-21), IGES (an
// 80-column record with S in column 73), HDF5 (CGNS), VTK XML, LAS point clouds, other JSON, other
// text, binary data (a NUL or mostly bytes outside printable text), empty. `head` is the file's
// first bytes (4 KiB is plenty). describe(kind): "a grid file (.sgrid)", ... for messages.
// expect_file_kind(path, head, wanted): throws sg::Error(BadInput) naming the file, what it is
// and what was wanted, when the file is recognisably of another kind; returns quietly for the
// wanted kind and for files it cannot tell (empty, other JSON or text: the reader's own checks
// speak).
#pragma once

#include <string>

namespace sg::io {

enum class FileKind {
  patch,
  grid,
  blocks,
  quality_report,
  step,
  iges,
  hdf5,
  vtk_xml,
  las,
  other_json,
  text,
  binary,
  empty
};

FileKind sniff_file_kind(const std::string& head);
const char* describe(FileKind kind);
void expect_file_kind(const std::string& path, const std::string& head, FileKind wanted);

} // namespace sg::io
