// file_info: what a patch file or a grid file holds, as a JSON summary and as text (sg-info).
//
// In: the path of a .nurbs.json or .sgrid file; the kind is recognised by content (a first line
// naming "surfgrid-grid" is a grid header; anything else must be a patch file), never by the
// file name. Out: an ordered JSON object (members in docs/tools/sg-info.md) whose text rendering
// is file_info_text(); both carry the same facts.
// Errors: sg::Error(BadInput) from the readers (file, place, reason). Cost: the file is read
// once into memory (so pipes work), then parsed and checked completely.
// See also: io/patch.h, io/grid.h.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace sg::info {

enum class FileKind { patch, grid };

/// Recognise a surfgrid file by its first line (not its extension). Reads the file.
FileKind detect_file_kind(const std::string& path);

/// The summary of one file (reads and validates it completely).
nlohmann::ordered_json file_info(const std::string& path);

/// Human-readable rendering of file_info(), several lines, each ending in '\n'.
std::string file_info_text(const nlohmann::ordered_json& info);

} // namespace sg::info
