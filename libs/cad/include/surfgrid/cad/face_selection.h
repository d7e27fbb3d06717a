// parse_face_selection: the `--faces` list of sg-import, e.g. "1,4-7" -> {1, 4, 5, 6, 7}.
//
// In: text of comma-separated ids and inclusive ranges a-b, ids >= 1. Out: sorted unique ids.
// Errors: sg::Error(Usage) naming the option for anything else (empty items, a > b, 0, junk).
// Cost: linear in the text.
//
// checked_face_ids: the faces an import or a listing works on: `requested` (1-based ids in the
// model's face order, kept in their order), or 1..face_count when it is empty. Errors:
// sg::Error(BadInput) naming `path` and the first id the model does not have. Cost: O(ids).
#pragma once

#include <string>
#include <vector>

namespace sg::cad {

std::vector<int> parse_face_selection(const std::string& text);

std::vector<int> checked_face_ids(const std::string& path, const std::vector<int>& requested,
                                  int face_count);

} // namespace sg::cad
