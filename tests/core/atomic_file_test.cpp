#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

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
