// docs/formats.md is meant to be enough to write a reader: formats_crosscheck.py is such a reader
// (Python, written from the document alone). It must see the same doubles, bit for bit, and the
// same patch hashes as the C++ code.
#include "io_fixtures.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sstream>

using nlohmann::json;

TEST_CASE("formats.md: an independent Python reader agrees with read/write", "[io]") {
  const std::string python = "/usr/bin/python3";
  if (!sg::test::file_exists(python)) {
    sg::test::skip("no " + python + ": cross-check skipped");
    return;
  }
  sg::test::TempDir dir;
  const sg::io::PatchFile patches = sg::test::sample_patch_file(5);
  const sg::io::Grid grid = sg::test::sample_grid(7, 4, 9);
  sg::io::write_patch_file(patches, dir.file("p.nurbs.json"));
  sg::io::write_grid(grid, dir.file("b.sgrid"), sg::io::GridEncoding::binary);
  sg::io::write_grid(grid, dir.file("t.sgrid"), sg::io::GridEncoding::text);
  const auto run = sg::test::run_command(
      python + " " + std::string(SG_SOURCE_DIR) + "/tests/io/formats_crosscheck.py " +
      dir.file("p.nurbs.json") + " " + dir.file("b.sgrid") + " " + dir.file("t.sgrid"));
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  std::istringstream lines(run.out);
  std::string line;

  REQUIRE(std::getline(lines, line));
  const json p = json::parse(line);
  REQUIRE(p["hashes"].size() == patches.patches.size());
  for (size_t k = 0; k < patches.patches.size(); ++k)
    CHECK(p["hashes"][k] == sg::io::patch_hash(patches.patches[k]));

  for (const char* encoding : {"binary-le", "text"}) {
    REQUIRE(std::getline(lines, line));
    const json g = json::parse(line);
    CHECK(g["encoding"] == encoding);
    CHECK(g["ni"] == 7);
    CHECK(g["nj"] == 4);
    const json& values = g["values"];
    REQUIRE(values.size() == 5 * grid.node_count());
    const std::vector<double>* fields[5] = {&grid.u, &grid.v, &grid.x, &grid.y, &grid.z};
    // Field by field, i fastest; Python's repr and nlohmann both keep every bit.
    for (size_t f = 0; f < 5; ++f)
      for (size_t k = 0; k < grid.node_count(); ++k)
        CHECK(
            sg::test::same_bits(values[f * grid.node_count() + k].get<double>(), (*fields[f])[k]));
  }
}
