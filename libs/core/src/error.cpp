#include "surfgrid/core/error.h"

namespace sg {
namespace {
// Length of the valid UTF-8 sequence starting at text[k] (2-4), or 0 if it is not one.
size_t utf8_sequence(const std::string& text, size_t k) {
  const unsigned char lead = static_cast<unsigned char>(text[k]);
  const size_t n = lead >= 0xc2 && lead <= 0xdf   ? 2
                   : lead >= 0xe0 && lead <= 0xef ? 3
                   : lead >= 0xf0 && lead <= 0xf4 ? 4
                                                  : 0;
  if (n == 0 || k + n > text.size()) return 0;
  for (size_t i = 1; i < n; ++i)
    if ((static_cast<unsigned char>(text[k + i]) & 0xc0) != 0x80) return 0;
  return n;
}

// Reasons often quote the input ("unknown side kind \"...\"", a parser's "last read: '...'" of
// a binary file), and a JSON string or a file name may hold a newline: control characters and
// bytes that are not UTF-8 are escaped, so that what() stays one printable line.
std::string one_line(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if (c == '\t')
      out += "\\t";
    else if (u < 0x20 || u == 0x7f)
      out += {'\\', 'x', hex[u >> 4], hex[u & 15]};
    else if (u < 0x80)
      out += c;
    else if (const size_t n = utf8_sequence(text, k)) {
      out.append(text, k, n);
      k += n - 1;
    } else {
      out += {'\\', 'x', hex[u >> 4], hex[u & 15]};
    }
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
