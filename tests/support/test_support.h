// Helpers shared by the tests: paths to ../shared data and the built tools, running a tool,
// temporary directories.
#pragma once

#include <string>

namespace sg::test {

/// SG_SHARED_DIR + "/" + relative, e.g. shared_path("cad/exhaust.stp").
std::string shared_path(const std::string& relative);
/// The built tool's path, e.g. tool_path("sg-tfi").
std::string tool_path(const std::string& tool);

struct ToolRun {
  int exit_code = -1;
  std::string out, err;
};
/// Run `command` through /bin/sh, capturing stdout and stderr.
ToolRun run_command(const std::string& command);

/// A fresh empty directory under /tmp, removed when the object goes.
class TempDir {
public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

private:
  std::string path_;
};

bool file_exists(const std::string& path);
/// The whole file as bytes; "" if it cannot be read (the callers compare contents).
std::string read_file(const std::string& path);
/// Write `bytes` to `path` (binary), replacing it.
void write_file(const std::string& path, const std::string& bytes);

} // namespace sg::test
