#include "surfgrid/core/read_bytes.h"

#include "surfgrid/core/error.h"

#include <cerrno>
#include <cstdio>  // std::fopen, std::fread
#include <cstring> // std::strerror
#include <memory>
#include <sys/stat.h> // stat, S_ISDIR

namespace sg {

std::string read_file_bytes(const std::string& path) {
  // fopen() succeeds on a directory and ftell() then reports a huge size: refuse it by name.
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode))
    throw_bad_input(path, "", "is a directory, not a file");
  // stdio with one sized read: a 40 MB grid file reads in one call, no stream overhead.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                       &std::fclose);
  if (!file) throw_bad_input(path, "", std::string("cannot open: ") + std::strerror(errno));
  std::string bytes;
  if (std::fseek(file.get(), 0, SEEK_END) == 0) {
    const long size = std::ftell(file.get());
    if (size > 0) bytes.reserve(size_t(size));
    std::fseek(file.get(), 0, SEEK_SET);
  }
  char buffer[1 << 16];
  for (;;) {
    const size_t got = std::fread(buffer, 1, sizeof buffer, file.get());
    bytes.append(buffer, got);
    if (got < sizeof buffer) break;
  }
  if (std::ferror(file.get()))
    throw_bad_input(path, "", std::string("cannot read: ") + std::strerror(errno));
  return bytes;
}

} // namespace sg
