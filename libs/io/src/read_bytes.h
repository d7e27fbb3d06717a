// read_bytes: the whole content of a file as a string (internal to libs/io).
// Throws sg::Error(BadInput) naming the file when it cannot be opened or read, or is a directory.
#pragma once

#include <string>

namespace sg::io::detail {

std::string read_bytes(const std::string& path);

} // namespace sg::io::detail
