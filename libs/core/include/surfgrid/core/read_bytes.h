// read_file_bytes: the whole content of a file, in one place for every tool and library (patch,
// grid, Plot3D, point and CAD files). Pipes and other non-regular files (sg-info <(...)) are read
// like regular ones; callers that need a path OpenCASCADE can open twice check that themselves.
#pragma once

#include <string>

namespace sg {

/// The bytes of the file at `path`. Throws sg::Error(BadInput) naming the file when it is a
/// directory ("is a directory, not a file") or cannot be opened or read (with strerror).
std::string read_file_bytes(const std::string& path);

} // namespace sg
