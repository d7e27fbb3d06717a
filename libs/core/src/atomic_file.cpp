#include "surfgrid/core/atomic_file.h"

#include "surfgrid/core/error.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>     // std::rename, std::remove
#include <cstdlib>    // std::strtol
#include <cstring>    // std::strerror
#include <dirent.h>   // opendir
#include <fcntl.h>    // open, O_TMPFILE
#include <sys/stat.h> // fchmod, umask
#include <unistd.h>   // fsync, getpid, unlink
#include <vector>

namespace sg {
namespace {

constexpr int kSlots = 64;
std::atomic<const char*> removed_on_signal[kSlots]; // read by the handler: atomics only
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void remove_temporaries_and_die(int signal_number) {
  // Only async-signal-safe calls here: unlink, sigaction, raise.
  for (auto& slot : removed_on_signal)
    if (const char* path = slot.load()) ::unlink(path);
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  ::sigaction(signal_number, &default_action, nullptr);
  ::raise(signal_number); // dies of it once the handler returns: the shell sees the signal
}

// On every registration, not once: a signal whose action is the default then gets the handler
// (a forked child that reset its signals too); ignored ones (nohup) and a program's own stay.
void install_handlers() {
  for (int signal_number : kSignals) {
    struct sigaction current {};
    if (::sigaction(signal_number, nullptr, &current) != 0) continue;
    if (current.sa_handler != SIG_DFL) continue;
    struct sigaction action {};
    action.sa_handler = remove_temporaries_and_die;
    sigemptyset(&action.sa_mask);
    ::sigaction(signal_number, &action, nullptr);
  }
}

// The process's umask, from /proc (umask() can only read it by setting it, a race with any
// thread that creates a file meanwhile); 022 where /proc does not say.
mode_t current_umask() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("Umask:", 0) == 0) return mode_t(std::strtol(line.c_str() + 6, nullptr, 8));
  return 022;
}

std::string temporary_name(const std::string& target) {
  static std::atomic<int> counter{0};
  return target + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

} // namespace

RemovedOnSignal::RemovedOnSignal(std::string path) : path_(std::move(path)) {
  install_handlers();
  for (int k = 0; k < kSlots && slot_ < 0; ++k) {
    const char* empty = nullptr;
    if (removed_on_signal[k].compare_exchange_strong(empty, path_.c_str())) slot_ = k;
  }
}

RemovedOnSignal::~RemovedOnSignal() {
  if (slot_ >= 0) removed_on_signal[slot_].store(nullptr);
}

namespace {

// An ostream buffer over a file descriptor (the anonymous file has no name to open a stream on).
class DescriptorBuffer : public std::streambuf {
public:
  explicit DescriptorBuffer(int fd) : fd_(fd), data_(1 << 16) {
    setp(data_.data(), data_.data() + data_.size());
  }
  ~DescriptorBuffer() override { sync(); }

protected:
  int_type overflow(int_type c) override {
    if (sync() != 0) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override {
    for (char* p = pbase(); p < pptr();) {
      const ssize_t n = ::write(fd_, p, size_t(pptr() - p));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return -1;
      p += n;
    }
    setp(data_.data(), data_.data() + data_.size());
    return 0;
  }

private:
  int fd_;
  std::vector<char> data_;
};

std::string directory_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

// TARGET.tmp.PID.N files of processes no longer alive: what a SIGKILL (or a crash) left behind.
void remove_stale_temporaries(const std::string& target) {
  const std::string dir = directory_of(target);
  const std::string prefix = target.substr(target.find_last_of('/') + 1) + ".tmp.";
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.rfind(prefix, 0) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (pid <= 0 || *end != '.') continue;
    if (::kill(pid_t(pid), 0) != 0 && errno == ESRCH) ::unlink((dir + "/" + name).c_str());
  }
  ::closedir(d);
}

} // namespace

AtomicFile::AtomicFile(std::string target_path, bool binary, Naming naming)
    : target_(std::move(target_path)) {
  remove_stale_temporaries(target_);
  if (naming == Naming::anonymous)
    fd_ = ::open(directory_of(target_).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
  if (fd_ >= 0) {
    ::fchmod(fd_, 0666 & ~current_umask());
    buffer_ = std::make_unique<DescriptorBuffer>(fd_);
    out_.rdbuf(buffer_.get());
    return;
  }
  // Named as asked, or the file system has no O_TMPFILE (EOPNOTSUPP, EISDIR on old kernels);
  // a missing directory is reported by the open below.
  open_named(binary);
}

void AtomicFile::open_named(bool binary) {
  temp_ = temporary_name(target_);
  removed_on_signal_ = std::make_unique<RemovedOnSignal>(temp_);
  named_.open(temp_, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                            : std::ios::out | std::ios::trunc);
  if (!named_)
    throw Error(ErrorKind::Output, target_, "",
                std::string("cannot create: ") + std::strerror(errno));
  out_.rdbuf(named_.rdbuf());
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.rdbuf(nullptr);
  buffer_.reset();
  if (fd_ >= 0) ::close(fd_); // the unnamed file goes with its last descriptor
  named_.close();
  if (!temp_.empty()) std::remove(temp_.c_str());
}

// A name for the two system calls that put the file in place.
void AtomicFile::name_anonymous() {
  temp_ = temporary_name(target_);
  removed_on_signal_ = std::make_unique<RemovedOnSignal>(temp_);
  const std::string self = "/proc/self/fd/" + std::to_string(fd_);
  if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, temp_.c_str(), AT_SYMLINK_FOLLOW) != 0) {
    const std::string why = std::strerror(errno);
    temp_.clear();
    throw Error(ErrorKind::Output, target_, "", "cannot name the written file: " + why);
  }
  ::close(fd_);
  fd_ = -1;
}

void AtomicFile::prepare() {
  if (prepared_) return;
  out_.flush();
  if (!out_) throw Error(ErrorKind::Output, target_, "", "write failed");
  // fsync so that a crash after rename cannot leave an empty file under the final name.
  if (fd_ >= 0) {
    if (buffer_->pubsync() != 0 || ::fsync(fd_) != 0)
      throw Error(ErrorKind::Output, target_, "",
                  std::string("write failed: ") + std::strerror(errno));
  } else {
    named_.close();
    if (!named_) throw Error(ErrorKind::Output, target_, "", "write failed");
    int fd = ::open(temp_.c_str(), O_RDONLY);
    if (fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
  }
  prepared_ = true;
}

void AtomicFile::commit() {
  prepare();
  if (fd_ >= 0) name_anonymous();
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
