// Helpers shared by the tests: paths to ../shared data and the built tools, running a tool,
// temporary directories.
#pragma once

#include <initializer_list>
#include <string>

namespace sg::test {

/// SG_SHARED_DIR + "/" + relative, e.g. shared_path("cad/exhaust.stp").
std::string shared_path(const std::string& relative);
/// The built tool's path, e.g. tool_path("sg-tfi").
std::string tool_path(const std::string& tool);

/// printf-style text, for measured figures reported through Catch2 (WARN, INFO) rather than
/// printed past the test runner.
std::string formatted(const char* format, ...) __attribute__((format(printf, 1, 2)));

/// ctest's SKIP_RETURN_CODE for every test binary (tests/CMakeLists.txt).
constexpr int kSkipExitCode = 77;
/// Marks this test binary as skipped: it exits with kSkipExitCode when nothing failed, so ctest
/// reports it as skipped, not passed. Says why on stderr; the caller then returns from its case.
void skip(const std::string& why);
int skipped_count();
/// False, after skip() naming what is missing, unless every one of these exists: shared data
/// ("cad/exhaust.stp", relative to ../shared) or built tools ("sg-import").
bool have_shared(std::initializer_list<const char*> relative);
bool have_tools(std::initializer_list<const char*> tools);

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
