#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

TEST_CASE("AtomicFile leaves no partial file when not committed", "[core]") {
  sg::test::TempDir dir;
  const std::string target = dir.file("out.dat");
  { std::ofstream(target) << "old"; }
  {
    sg::AtomicFile file(target);
    file.stream() << "new but abandoned";
  }
  std::ifstream in(target);
  std::string content;
  std::getline(in, content);
  CHECK(content == "old");
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path()),
                      std::filesystem::directory_iterator()) == 1);
}

TEST_CASE("AtomicFile prepared on another thread: on disk under no name until committed",
          "[core]") {
  for (const auto naming : {sg::AtomicFile::Naming::anonymous, sg::AtomicFile::Naming::named}) {
    sg::test::TempDir dir;
    const std::string target = dir.file("out.dat");
    { std::ofstream(target) << "old"; }
    auto read = [&] {
      std::ifstream in(target);
      std::string content;
      std::getline(in, content);
      return content;
    };
    {
      sg::AtomicFile file(target, true, naming);
      std::thread([&] {
        file.stream() << "prepared, abandoned";
        file.prepare();
      }).join();
      CHECK(read() == "old");
    }
    CHECK(read() == "old");
    CHECK(std::distance(std::filesystem::directory_iterator(dir.path()),
                        std::filesystem::directory_iterator()) == 1);
    sg::AtomicFile file(target, true, naming);
    std::thread([&] {
      file.stream() << "prepared, committed";
      file.prepare();
    }).join();
    file.commit();
    CHECK(read() == "prepared, committed");
    CHECK(std::distance(std::filesystem::directory_iterator(dir.path()),
                        std::filesystem::directory_iterator()) == 1);
  }
}

TEST_CASE("AtomicFile commit replaces the target", "[core]") {
  sg::test::TempDir dir;
  const std::string target = dir.file("out.dat");
  sg::write_file_atomically(target, [](std::ostream& os) { os << "complete"; });
  std::ifstream in(target);
  std::string content;
  std::getline(in, content);
  CHECK(content == "complete");
}

TEST_CASE("AtomicFile in a missing directory is an output error", "[core]") {
  try {
    sg::AtomicFile file("/nonexistent-dir/x.dat");
    FAIL("no exception");
  } catch (const sg::Error& e) {
    CHECK(e.kind() == sg::ErrorKind::Output);
    CHECK(e.file() == "/nonexistent-dir/x.dat");
  }
}

namespace {

// Runs `body` in a child process and returns how it ended (waitpid status).
template <class Body> int in_child(Body body) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    body();
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

} // namespace

TEST_CASE("AtomicFile's named temporary is removed when the process dies of SIGINT, SIGTERM or "
          "SIGHUP",
          "[core]") {
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    INFO("signal " << signal_number);
    sg::test::TempDir dir;
    const std::string target = dir.file("grid.sgrid");
    const std::string temporary_seen = dir.file("temporary-name");
    const int status = in_child([&] {
      for (int s : {SIGINT, SIGTERM, SIGHUP}) std::signal(s, SIG_DFL); // Catch2 has its own
      sg::AtomicFile file(target, true, sg::AtomicFile::Naming::named);
      file.stream() << "half a grid";
      file.stream().flush();
      std::ofstream(temporary_seen) << file.temporary_path(); // the child's file existed
      ::raise(signal_number);
    });
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == signal_number);
    std::string temporary;
    std::getline(std::ifstream(temporary_seen), temporary);
    CHECK(!temporary.empty());
    CHECK(!std::filesystem::exists(temporary));
    CHECK(!std::filesystem::exists(target));
  }
}

TEST_CASE("RemovedOnSignal leaves an ignored signal ignored", "[core]") {
  sg::test::TempDir dir;
  const std::string path = dir.file("kept.tmp");
  const int status = in_child([&] {
    std::signal(SIGHUP, SIG_IGN); // as under nohup (and not Catch2's handler)
    std::ofstream(path) << "x";
    const sg::RemovedOnSignal removed(path);
    ::raise(SIGHUP); // ignored: the child goes on and exits normally
  });
  CHECK(WIFEXITED(status));
  CHECK(std::filesystem::exists(path));
}

TEST_CASE("AtomicFile killed with SIGKILL while writing leaves nothing but the old target",
          "[core]") {
  for (bool before : {false, true}) {
    INFO("a target before: " << before);
    sg::test::TempDir dir;
    const std::string target = dir.file("grid.sgrid");
    if (before) std::ofstream(target) << "old";
    const int status = in_child([&] {
      sg::AtomicFile file(target); // anonymous: O_TMPFILE
      for (int k = 0; k < 100000; ++k) file.stream() << "half a grid ";
      file.stream().flush();
      ::raise(SIGKILL);
    });
    CHECK(WIFSIGNALED(status));
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir.path()))
      names.push_back(e.path().filename().string());
    CHECK(names == (before ? std::vector<std::string>{"grid.sgrid"} : std::vector<std::string>{}));
    if (before) CHECK(sg::test::read_file(target) == "old");
  }
}

TEST_CASE("AtomicFile removes the named temporaries of dead processes, not of live ones",
          "[core]") {
  sg::test::TempDir dir;
  const std::string target = dir.file("m.cgns");
  // A process id that is not running: a child that has exited and been reaped.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string stale = target + ".tmp." + std::to_string(dead) + ".0";
  const std::string live = target + ".tmp." + std::to_string(::getpid()) + ".7";
  const std::string other = dir.file("n.cgns.tmp." + std::to_string(dead) + ".0");
  for (const std::string& f : {stale, live, other}) std::ofstream(f) << "x";
  {
    sg::AtomicFile file(target, true, sg::AtomicFile::Naming::named);
    file.stream() << "new";
    file.commit();
  }
  CHECK_FALSE(std::filesystem::exists(stale));
  CHECK(std::filesystem::exists(live));  // its process is alive (this one)
  CHECK(std::filesystem::exists(other)); // another target's
  CHECK(sg::test::read_file(target) == "new");
}

TEST_CASE("AtomicFile's output has the mode the umask gives", "[core]") {
  sg::test::TempDir dir;
  const std::string target = dir.file("a.dat");
  sg::write_file_atomically(target, [](std::ostream& o) { o << "x"; });
  struct stat st {};
  REQUIRE(::stat(target.c_str(), &st) == 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  CHECK((st.st_mode & 0777) == (0666 & ~mask));
}
