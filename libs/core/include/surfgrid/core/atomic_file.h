// AtomicFile: write an output file so that readers see either the old file or the whole new one.
//
// The data goes to a temporary file beside the target (same directory, so rename() is atomic);
// commit() flushes, fsyncs and renames it over the target. If commit() is never called (an
// exception, a failed check), the destructor removes the temporary file: no partial output.
// Errors opening, writing or renaming throw sg::Error of kind Output naming the target file.
// Interrupted (SIGINT, SIGTERM, SIGHUP: Ctrl-C in make, a killed job), the process removes its
// temporary files before it dies of the signal (RemovedOnSignal); only SIGKILL leaves one.
#pragma once

#include <fstream>
#include <functional>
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
  explicit AtomicFile(std::string target_path, bool binary = true);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& target_path() const { return target_; }
  const std::string& temporary_path() const { return temp_; }
  /// Flush, fsync and rename over the target. Throws sg::Error(Output) on failure.
  void commit();

private:
  std::string target_, temp_;
  RemovedOnSignal removed_on_signal_;
  std::ofstream out_;
  bool committed_ = false;
};

/// One-shot: write(stream) into an AtomicFile for path, then commit.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                           bool binary = true);

} // namespace sg
