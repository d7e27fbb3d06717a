#include "surfgrid/cad/detect_cad_format.h"

#include <algorithm>
#include <cctype>
#include <cstring>

namespace sg::cad {

DetectedFormat detect_cad_format(const std::string& bytes) noexcept {
  const size_t head = std::min<size_t>(bytes.size(), 4096);
  size_t control = 0;
  for (size_t i = 0; i < head; ++i) {
    const unsigned char c = static_cast<unsigned char>(bytes[i]);
    if (c == 0) return DetectedFormat::binary;
    if (c < 32 && c != '\n' && c != '\r' && c != '\t' && c != '\f') ++control;
  }
  // Text files may carry a stray control character; binary data has many.
  if (head > 0 && control * 20 > head) return DetectedFormat::binary;

  size_t pos = 0;
  if (bytes.compare(0, 3, "\xEF\xBB\xBF") == 0) pos = 3;
  while (pos < head && std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
  static const char kStep[] = "ISO-10303-21";
  const size_t step_length = std::strlen(kStep);
  if (bytes.size() >= pos + step_length) {
    bool match = true;
    for (size_t i = 0; i < step_length && match; ++i)
      match = std::toupper(static_cast<unsigned char>(bytes[pos + i])) == kStep[i];
    if (match) return DetectedFormat::step;
  }

  // IGES: the first record is a Start record, 'S' in column 73 and a sequence number after it.
  // Records are 80 columns, usually one per line; some writers omit the line breaks.
  size_t line_end = bytes.find_first_of("\r\n");
  if (line_end == std::string::npos) line_end = bytes.size();
  if (line_end >= 73 && bytes[72] == 'S') {
    bool digits = true;
    for (size_t i = 73; i < std::min<size_t>(80, line_end); ++i)
      digits = digits && (bytes[i] == ' ' || std::isdigit(static_cast<unsigned char>(bytes[i])));
    if (digits) return DetectedFormat::iges;
  }
  return DetectedFormat::unknown;
}

} // namespace sg::cad
