#include "surfgrid/core/error.h"

namespace sg {
namespace {
// Reasons often quote the input ("unknown side kind \"...\""), and a JSON string or a file name
// may hold a newline: control characters are escaped so that what() stays one line.
std::string one_line(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if (c == '\t')
      out += "\\t";
    else if (u < 0x20 || u == 0x7f)
      out += {'\\', 'x', hex[u >> 4], hex[u & 15]};
    else
      out += c;
  }
  return out;
}

std::string join_message(const std::string& file, const std::string& place,
                         const std::string& reason) {
  std::string out;
  for (const std::string* part : {&file, &place}) {
    if (part->empty()) continue;
    out += *part;
    out += ": ";
  }
  return one_line(out + reason);
}
} // namespace

Error::Error(ErrorKind kind, std::string file, std::string place, std::string reason)
    : std::runtime_error(join_message(file, place, reason)), kind_(kind), file_(std::move(file)),
      place_(std::move(place)), reason_(std::move(reason)) {}

void throw_bad_input(const std::string& file, const std::string& place, const std::string& reason) {
  throw Error(ErrorKind::BadInput, file, place, reason);
}
void throw_usage(const std::string& reason) {
  throw Error(ErrorKind::Usage, "", "", reason);
}
void throw_numerical(const std::string& file, const std::string& place, const std::string& reason) {
  throw Error(ErrorKind::Numerical, file, place, reason);
}

} // namespace sg
