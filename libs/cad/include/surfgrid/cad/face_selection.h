// parse_face_selection: the `--faces` list of sg-import, e.g. "1,4-7" -> {1, 4, 5, 6, 7}.
//
// In: text of comma-separated ids and inclusive ranges a-b, ids >= 1. Out: sorted unique ids.
// Errors: sg::Error(Usage) naming the option for anything else (empty items, a > b, 0, junk).
// Whether the ids exist in the model is checked by import_step_iges. Cost: linear in the text.
#pragma once

#include <string>
#include <vector>

namespace sg::cad {

std::vector<int> parse_face_selection(const std::string& text);

} // namespace sg::cad
