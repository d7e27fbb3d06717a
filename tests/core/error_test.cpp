#include "surfgrid/core/error.h"
#include "surfgrid/core/tool_main.h"

#include <catch2/catch.hpp>

TEST_CASE("Error what() is file: place: reason", "[core]") {
  sg::Error e(sg::ErrorKind::BadInput, "a.json", "/patches/0/knots_u", "knots decrease");
  CHECK(std::string(e.what()) == "a.json: /patches/0/knots_u: knots decrease");
  CHECK(sg::exit_code(e.kind()) == 2);
  sg::Error no_place(sg::ErrorKind::Output, "b.sgrid", "", "cannot create");
  CHECK(std::string(no_place.what()) == "b.sgrid: cannot create");
  CHECK(sg::exit_code(no_place.kind()) == 5);
}

TEST_CASE("Error what() stays one line when the input it quotes holds control characters",
          "[core]") {
  // fuzz_grid_file: a side kind "deg\nerate" (a JSON string with an escaped newline) made a
  // two-line message.
  sg::Error e(sg::ErrorKind::BadInput, "a\nb.sgrid", "/sides/2/kind",
              "unknown side kind \"deg\nerate\x01\t\"");
  CHECK(std::string(e.what()) ==
        "a\\nb.sgrid: /sides/2/kind: unknown side kind \"deg\\nerate\\x01\\t\"");
  CHECK(e.reason() == "unknown side kind \"deg\nerate\x01\t\""); // the reason itself is kept
}

TEST_CASE("Error what() escapes bytes that are not UTF-8, keeps those that are", "[core]") {
  // A parser quoting a binary file ("last read: '\xf8...'"), next to a name in UTF-8.
  const sg::Error e(sg::ErrorKind::BadInput,
                    "gr\xc3\xb6\xc3\x9f"
                    "e.sgrid",
                    "", "last read: '\xf8\x01\xc3'");
  CHECK(std::string(e.what()) == "gr\xc3\xb6\xc3\x9f"
                                 "e.sgrid: last read: '\\xf8\\x01\\xc3'");
}

TEST_CASE("parse_size accepts NIxNJ and rejects the rest", "[core]") {
  CHECK(sg::parse_size("101x61", "size") == std::pair<int, int>(101, 61));
  CHECK(sg::parse_size("3X4", "size") == std::pair<int, int>(3, 4));
  CHECK_THROWS_AS(sg::parse_size("1x5", "size"), sg::Error);
  CHECK_THROWS_AS(sg::parse_size("10", "size"), sg::Error);
  CHECK_THROWS_AS(sg::parse_size("-3x4", "size"), sg::Error);
  CHECK(sg::parse_size("10000x10000", "size") == std::pair<int, int>(10000, 10000));
  CHECK_THROWS_AS(sg::parse_size("100000x100000", "size"), sg::Error);
}
