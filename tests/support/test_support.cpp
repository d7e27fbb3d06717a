#include "test_support.h"

#include <array>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace sg::test {

std::string shared_path(const std::string& relative) {
  return std::string(SG_SHARED_DIR) + "/" + relative;
}

std::string tool_path(const std::string& tool) {
  return std::string(SG_TOOL_DIR) + "/" + tool;
}

namespace {
int skips = 0;
}

std::string formatted(const char* format, ...) {
  va_list args;
  va_start(args, format);
  char buffer[1024];
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return buffer;
}

void skip(const std::string& why) {
  ++skips;
  std::fprintf(stderr, "SKIPPED: %s\n", why.c_str());
}

int skipped_count() {
  return skips;
}

bool have_shared(std::initializer_list<const char*> relative) {
  for (const char* r : relative)
    if (!file_exists(shared_path(r))) {
      skip("shared data " + shared_path(r) + " is missing");
      return false;
    }
  return true;
}

bool have_tools(std::initializer_list<const char*> tools) {
  for (const char* t : tools)
    if (!file_exists(tool_path(t))) {
      skip(std::string(t) + " is not built in this build directory");
      return false;
    }
  return true;
}

ToolRun run_command(const std::string& command) {
  TempDir dir;
  const std::string out = dir.file("out"), err = dir.file("err");
  const std::string full = command + " >" + out + " 2>" + err;
  int status = std::system(full.c_str());
  ToolRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  run.out = read_file(out);
  run.err = read_file(err);
  return run;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "sgtest-XXXXXX").string();
  char* made = mkdtemp(tmpl.data());
  path_ = made ? made : tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

bool file_exists(const std::string& path) {
  return std::filesystem::exists(path);
}

} // namespace sg::test
