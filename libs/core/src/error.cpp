#include "surfgrid/core/error.h"

namespace sg {
namespace {
std::string join_message(const std::string& file, const std::string& place,
                         const std::string& reason) {
  std::string out;
  for (const std::string* part : {&file, &place}) {
    if (part->empty()) continue;
    out += *part;
    out += ": ";
  }
  return out + reason;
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
