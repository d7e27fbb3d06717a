// No partial output: a tool killed with SIGKILL while it writes a large grid leaves the previous
// output byte-identical (or, with none before, no output at all), and nothing else: AtomicFile
// writes into an unnamed file (O_TMPFILE) that goes with the process. The kill comes once the
// tool's output file, seen through /proc/PID/fd (it has no name in the directory), or a new
// file in the directory holds a megabyte.
#include "cli_support.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace sg::test;
using namespace sg::test::cli;

namespace {

// Whether process `pid` holds an unnamed file (O_TMPFILE: "/dir/#123 (deleted)") in `dir` of
// at least `min_bytes`.
bool writes_unnamed_file(pid_t pid, const std::string& dir, uintmax_t min_bytes) {
  const std::string fds = "/proc/" + std::to_string(pid) + "/fd";
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(fds, ec)) {
    const auto target = std::filesystem::read_symlink(entry.path(), ec).string();
    if (ec || target.rfind(dir + "/", 0) != 0 || target.find("(deleted)") == std::string::npos)
      continue;
    struct stat st {};
    if (::stat(entry.path().c_str(), &st) == 0 && uintmax_t(st.st_size) >= min_bytes) return true;
  }
  return false;
}

struct KillResult {
  bool caught_writing = false; // a temporary file was growing when the kill came
  int status = 0;
};

// Start argv, wait until a file other than `keep` in `dir` holds at least `min_bytes`, then
// send it `signal_number`. Gives up (and kills) after `limit_s` seconds.
KillResult kill_while_writing(const std::vector<std::string>& args, const std::string& dir,
                              const std::set<std::string>& keep, uintmax_t min_bytes,
                              double limit_s, int signal_number = SIGKILL) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    // The tool under test gets the default actions, as from a terminal, whatever the runner set
    // up: an ignored signal (a background job of a non-interactive shell ignores SIGINT) would
    // stay ignored across exec.
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    execv(argv[0], argv.data());
    _exit(127);
  }
  KillResult result;
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
         limit_s) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) { // finished before we could kill it
      result.status = status;
      return result;
    }
    for (const auto& name : list_dir(dir)) {
      if (keep.count(name)) continue;
      std::error_code ec;
      if (std::filesystem::file_size(dir + "/" + name, ec) >= min_bytes && !ec)
        result.caught_writing = true;
    }
    result.caught_writing = result.caught_writing || writes_unnamed_file(pid, dir, min_bytes);
    if (result.caught_writing) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, result.caught_writing ? signal_number : SIGKILL);
  waitpid(pid, &result.status, 0);
  return result;
}

// After a SIGKILL the directory holds what it held before, and nothing else.
void check_no_leftovers(const std::string& dir, const std::set<std::string>& expected) {
  CHECK(list_dir(dir) == expected);
}

} // namespace

TEST_CASE("sg-tfi killed while writing a 3000x3000 grid leaves the previous grid intact",
          "[cli][kill]") {
  TempDir dir;
  const std::string patches = dir.file("rocket.nurbs.json"), grid = dir.file("g.sgrid");
  REQUIRE(run_command(q(tool_path("sg-sample")) + " rocket -o " + q(patches)).exit_code == 0);
  REQUIRE(run_command(q(tool_path("sg-tfi")) + " " + q(patches) + " --patch 2 --size 31x21 -o " +
                      q(grid))
              .exit_code == 0);
  const std::string before = read_file(grid);
  REQUIRE(before.size() > 1000);
  const std::set<std::string> keep = {"rocket.nurbs.json", "g.sgrid"};
  const KillResult r = kill_while_writing(
      {tool_path("sg-tfi"), patches, "--patch", "2", "--size", "3000x3000", "-o", grid}, dir.path(),
      keep, 1 << 20, 120);
  INFO("the kill must come while the temporary file is being written");
  REQUIRE(r.caught_writing);
  CHECK(WIFSIGNALED(r.status));
  CHECK(read_file(grid) == before); // byte-identical
  check_no_leftovers(dir.path(), keep);
}

TEST_CASE("sg-tfi killed while writing, with no previous grid, leaves no grid", "[cli][kill]") {
  TempDir dir;
  const std::string patches = dir.file("rocket.nurbs.json"), grid = dir.file("g.sgrid");
  REQUIRE(run_command(q(tool_path("sg-sample")) + " rocket -o " + q(patches)).exit_code == 0);
  const std::set<std::string> keep = {"rocket.nurbs.json"};
  const KillResult r = kill_while_writing(
      {tool_path("sg-tfi"), patches, "--patch", "2", "--size", "3000x3000", "--text", "-o", grid},
      dir.path(), keep, 1 << 20, 120);
  REQUIRE(r.caught_writing);
  CHECK(!file_exists(grid));
  check_no_leftovers(dir.path(), keep);
}

TEST_CASE("sg-tfi interrupted while writing (SIGINT, SIGTERM) removes its temporary file",
          "[cli][kill]") {
  // Ctrl-C in make, or a job killed by a scheduler: unlike SIGKILL, nothing is left behind, and
  // the tool still dies of the signal (make sees it and stops).
  TempDir dir;
  const std::string patches = dir.file("rocket.nurbs.json"), grid = dir.file("g.sgrid");
  REQUIRE(run_command(q(tool_path("sg-sample")) + " rocket -o " + q(patches)).exit_code == 0);
  const std::set<std::string> keep = {"rocket.nurbs.json"};
  for (int signal_number : {SIGINT, SIGTERM}) {
    INFO("signal " << signal_number);
    const KillResult r = kill_while_writing(
        {tool_path("sg-tfi"), patches, "--patch", "2", "--size", "2000x2000", "--text", "-o", grid},
        dir.path(), keep, 1 << 20, 120, signal_number);
    REQUIRE(r.caught_writing);
    CHECK(WIFSIGNALED(r.status));
    CHECK(WTERMSIG(r.status) == signal_number);
    CHECK(list_dir(dir.path()) == keep);
  }
}

TEST_CASE("sg-smooth killed while writing leaves the previous grid intact", "[cli][kill]") {
  TempDir dir;
  const std::string patches = dir.file("rocket.nurbs.json"), tfi = dir.file("tfi.sgrid"),
                    out = dir.file("ell.sgrid");
  REQUIRE(run_command(q(tool_path("sg-sample")) + " rocket -o " + q(patches)).exit_code == 0);
  REQUIRE(run_command(q(tool_path("sg-tfi")) + " " + q(patches) +
                      " --patch 2 --size 1500x1500 -o " + q(tfi))
              .exit_code == 0);
  REQUIRE(run_command(q(tool_path("sg-tfi")) + " " + q(patches) + " --patch 2 --size 31x21 -o " +
                      q(out))
              .exit_code == 0);
  const std::string before = read_file(out);
  const std::set<std::string> keep = {"rocket.nurbs.json", "tfi.sgrid", "ell.sgrid"};
  // One iteration, so the run reaches its output soon; a 1500x1500 grid is 90 MB of doubles.
  const KillResult r = kill_while_writing(
      {tool_path("sg-smooth"), patches, tfi, "-o", out, "--max-iterations", "1", "--keep-failed"},
      dir.path(), keep, 1 << 20, 120);
  if (!r.caught_writing) WARN("sg-smooth finished or never wrote before the kill");
  if (r.caught_writing) CHECK(read_file(out) == before);
  check_no_leftovers(dir.path(), keep);
}
