#include "surfgrid/core/atomic_file.h"

#include "surfgrid/core/error.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>   // std::rename, std::remove
#include <cstring>  // std::strerror
#include <fcntl.h>  // open
#include <unistd.h> // fsync, getpid, unlink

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

AtomicFile::AtomicFile(std::string target_path, bool binary)
    : target_(std::move(target_path)), temp_(temporary_name(target_)), removed_on_signal_(temp_) {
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
