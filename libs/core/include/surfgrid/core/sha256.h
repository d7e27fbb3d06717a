// sha256_hex: the SHA-256 digest (FIPS 180-4) of bytes or of a file, as 64 lowercase hex digits.
// Used for the source-file hash in patch files and the patch content hash in grid files.
// sha256_file throws sg::Error(BadInput) naming the file when it cannot be read.
#pragma once

#include <string>

namespace sg {

std::string sha256_hex(const void* data, size_t size);
inline std::string sha256_hex(const std::string& bytes) {
  return sha256_hex(bytes.data(), bytes.size());
}
std::string sha256_file(const std::string& path);

} // namespace sg
