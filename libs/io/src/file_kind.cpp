#include "surfgrid/io/file_kind.h"

#include "surfgrid/core/error.h"

#include <algorithm>

namespace sg::io {
namespace {

// The value of the first "format" member in the text, if it looks like one.
std::string format_named(const std::string& head) {
  const size_t key = head.find("\"format\"");
  if (key == std::string::npos) return "";
  const size_t open = head.find('"', head.find(':', key));
  const size_t close = open == std::string::npos ? open : head.find('"', open + 1);
  return close == std::string::npos ? "" : head.substr(open + 1, close - open - 1);
}

bool looks_like_iges(const std::string& head) {
  const size_t end = head.find('\n');
  const std::string first = head.substr(0, end == std::string::npos ? head.size() : end);
  return first.size() >= 73 && (first[72] == 'S' || first[72] == 's');
}

bool binary(const std::string& head) {
  size_t odd = 0;
  for (unsigned char c : head) {
    if (c == 0) return true;
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t') ++odd;
  }
  return odd * 20 > head.size(); // over 5% control bytes
}

} // namespace

FileKind sniff_file_kind(const std::string& head) {
  if (head.empty()) return FileKind::empty;
  if (head.compare(0, 8, "\x89HDF\r\n\x1a\n") == 0) return FileKind::hdf5;
  if (head.compare(0, 4, "LASF") == 0) return FileKind::las;
  const size_t start = head.find_first_not_of(" \t\r\n");
  if (start == std::string::npos) return FileKind::text;
  if (head.compare(start, 12, "ISO-10303-21") == 0) return FileKind::step;
  if (head[start] == '{') {
    const std::string format = format_named(head);
    if (format == "surfgrid-grid") return FileKind::grid;
    if (format == "surfgrid-nurbs") return FileKind::patch;
    if (format == "surfgrid-blocks") return FileKind::blocks;
    if (format == "surfgrid-quality") return FileKind::quality_report;
    return FileKind::other_json;
  }
  if (head.compare(start, 5, "<?xml") == 0 || head.compare(start, 8, "<VTKFile") == 0)
    return FileKind::vtk_xml;
  if (looks_like_iges(head)) return FileKind::iges;
  return binary(head) ? FileKind::binary : FileKind::text;
}

const char* describe(FileKind kind) {
  switch (kind) {
  case FileKind::patch:
    return "a patch file (.nurbs.json)";
  case FileKind::grid:
    return "a grid file (.sgrid)";
  case FileKind::blocks:
    return "a blocks file (.blocks.json)";
  case FileKind::quality_report:
    return "a quality report (sg-quality --json)";
  case FileKind::step:
    return "a STEP file (import it with sg-import)";
  case FileKind::iges:
    return "an IGES file (import it with sg-import)";
  case FileKind::hdf5:
    return "an HDF5 file (CGNS?)";
  case FileKind::vtk_xml:
    return "a VTK XML file";
  case FileKind::las:
    return "a LAS point cloud (convert it to x y z text for sg-fit)";
  case FileKind::other_json:
    return "JSON of another kind";
  case FileKind::text:
    return "text";
  case FileKind::binary:
    return "binary data";
  case FileKind::empty:
    return "an empty file";
  }
  return "a file";
}

void expect_file_kind(const std::string& path, const std::string& head, FileKind wanted) {
  const FileKind kind = sniff_file_kind(head.substr(0, std::min<size_t>(head.size(), 4096)));
  // Files it cannot tell, and empty ones, are left to the reader's own messages.
  if (kind == wanted || kind == FileKind::other_json || kind == FileKind::text ||
      kind == FileKind::empty)
    return;
  throw_bad_input(path, "",
                  std::string("is ") + describe(kind) + ", where " + describe(wanted) +
                      " is expected");
}

} // namespace sg::io
