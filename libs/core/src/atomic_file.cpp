#include "surfgrid/core/atomic_file.h"

#include "surfgrid/core/error.h"

#include <cerrno>
#include <cstdio>   // std::rename, std::remove
#include <cstring>  // std::strerror
#include <fcntl.h>  // open
#include <unistd.h> // fsync, getpid

namespace sg {

AtomicFile::AtomicFile(std::string target_path, bool binary) : target_(std::move(target_path)) {
  static int counter = 0;
  temp_ = target_ + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  out_.open(temp_, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                          : std::ios::out | std::ios::trunc);
  if (!out_)
    throw Error(ErrorKind::Output, target_, "",
                std::string("cannot create: ") + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(temp_.c_str());
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw Error(ErrorKind::Output, target_, "", "write failed");
  out_.close();
  // fsync so that a crash after rename cannot leave an empty file under the final name.
  int fd = ::open(temp_.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
    std::string why = std::strerror(errno);
    std::remove(temp_.c_str());
    throw Error(ErrorKind::Output, target_, "", "cannot rename into place: " + why);
  }
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                           bool binary) {
  AtomicFile file(path, binary);
  write(file.stream());
  file.commit();
}

} // namespace sg
