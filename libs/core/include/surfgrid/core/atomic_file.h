// AtomicFile: write an output file so that readers see either the old file or the whole new one,
// and a process killed at any moment (SIGKILL included) leaves nothing else behind.
//
// Anonymous (the default): the data goes to an unnamed file in the target's directory
// (O_TMPFILE); commit() fsyncs it, gives it a temporary name (linkat) and renames that over the
// target, so a name exists only for those two system calls. Named (for a library that opens the
// file by its name, such as libcgns), or where the file system has no O_TMPFILE: a temporary
// TARGET.tmp.PID.N beside the target, renamed over it by commit(). Either way, opening a target
// first removes the TARGET.tmp.PID.N files of processes that are no longer alive (what a SIGKILL
// left), and an interrupted process (SIGINT, SIGTERM, SIGHUP: Ctrl-C in make, a killed job)
// removes its named temporaries before it dies of the signal (RemovedOnSignal). If commit() is
// never called (an exception, a failed check), nothing is left: no partial output.
// Errors opening, writing or renaming throw sg::Error of kind Output naming the target file.
#pragma once

#include <fstream>
#include <functional>
#include <memory>
#include <string>

namespace sg {

/// While it lives, the file at `path` is unlinked if the process is terminated by SIGINT,
/// SIGTERM or SIGHUP (the handler, installed on first use where the signal's action is the
/// default, removes every registered path, then re-raises the signal with the default action).
/// For temporary files: AtomicFile's own, and the ones OpenCASCADE's readers and writers need.
/// Up to 64 at a time; beyond that a path is simply not removed.
class RemovedOnSignal {
public:
  explicit RemovedOnSignal(std::string path);
  ~RemovedOnSignal();
  RemovedOnSignal(const RemovedOnSignal&) = delete;
  RemovedOnSignal& operator=(const RemovedOnSignal&) = delete;

private:
  std::string path_; // its c_str() is what the signal handler reads
  int slot_ = -1;
};

class AtomicFile {
public:
  enum class Naming { anonymous, named };
  explicit AtomicFile(std::string target_path, bool binary = true,
                      Naming naming = Naming::anonymous);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& target_path() const { return target_; }
  /// The named temporary (Naming::named, or the fallback); empty while anonymous.
  const std::string& temporary_path() const { return temp_; }
  /// Flush and fsync what was written (the file still has no name, or its temporary one): the
  /// slow part of commit(), which may run on another thread first (nothing may be written after
  /// it). Throws sg::Error(Output) on failure.
  void prepare();
  /// prepare() if not done, then rename over the target. Throws sg::Error(Output) on failure.
  void commit();

private:
  std::string target_, temp_;
  std::unique_ptr<RemovedOnSignal> removed_on_signal_;
  std::unique_ptr<std::streambuf> buffer_; // the anonymous file's descriptor, buffered
  std::ofstream named_;
  std::ostream out_{nullptr};
  int fd_ = -1; // the anonymous file
  bool prepared_ = false, committed_ = false;
  void open_named(bool binary);
  void name_anonymous();
};

/// One-shot: write(stream) into an AtomicFile for path, then commit.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                           bool binary = true);

} // namespace sg
