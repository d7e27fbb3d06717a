// detect_cad_format: tell IGES from STEP by the file's content (not its extension).
//
// STEP (ISO 10303-21): after optional blanks and a UTF-8 byte order mark the text starts with
// "ISO-10303-21;" (any letter case). IGES: the first record has 'S' in column 73 (a Start record),
// whether records are separated by line breaks or not. Binary data (NUL bytes or many control
// characters in the first 4 KiB) is neither.
// In: the file's bytes (or a prefix of at least 4 KiB). Out: the format, or unknown.
// noexcept. Cost: looks at the first 4 KiB only.
#pragma once

#include <string>

namespace sg::cad {

enum class DetectedFormat { unknown, binary, step, iges };

DetectedFormat detect_cad_format(const std::string& bytes) noexcept;

} // namespace sg::cad
