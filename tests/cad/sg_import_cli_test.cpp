// sg-import, the tool: exit codes, one-line errors, --list, --faces, no partial output.
#include "surfgrid/io/patch.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>

#include <fstream>

using namespace sg;

namespace {
std::string q(const std::string& s) {
  return "'" + s + "'";
}
int lines(const std::string& s) {
  return int(std::count(s.begin(), s.end(), '\n'));
}
} // namespace

TEST_CASE("sg-import writes a patch file that reads back", "[cad]") {
  test::TempDir dir;
  const std::string out = dir.file("screw.nurbs.json");
  const auto run = test::run_command(q(test::tool_path("sg-import")) + " " +
                                     q(test::shared_path("cad/screw_occt.stp")) + " -o " + q(out));
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(run.out.empty());
  const io::PatchFile file = io::read_patch_file(out);
  CHECK(file.patches.size() == 10);
  CHECK(file.units == "mm");
  CHECK(file.source_file == "screw_occt.stp");
}

TEST_CASE("sg-import --list prints one row per face and writes nothing", "[cad]") {
  test::TempDir dir;
  const auto run =
      test::run_command("cd " + q(dir.path()) + " && " + q(test::tool_path("sg-import")) + " " +
                        q(test::shared_path("cad/screw_occt.stp")) + " --list");
  REQUIRE(run.exit_code == 0);
  CHECK(lines(run.out) == 12); // header, 10 faces, summary
  CHECK(run.out.find("torus") != std::string::npos);
  const auto json = test::run_command(q(test::tool_path("sg-import")) + " " +
                                      q(test::shared_path("cad/spheres_unbound.stp")) +
                                      " --list --json --faces 2");
  REQUIRE(json.exit_code == 0);
  CHECK(json.out.find("\"degenerate_edges\": 2") != std::string::npos);
  CHECK(json.out.find("\"id\": 2") != std::string::npos);
}

TEST_CASE("sg-import --faces keeps the model's ids", "[cad]") {
  test::TempDir dir;
  const std::string out = dir.file("part.nurbs.json");
  const auto run = test::run_command(q(test::tool_path("sg-import")) + " " +
                                     q(test::shared_path("cad/screw_occt.stp")) +
                                     " --faces 1,4-5 --unit m -o " + q(out));
  REQUIRE(run.exit_code == 0);
  const io::PatchFile file = io::read_patch_file(out);
  REQUIRE(file.patches.size() == 3);
  CHECK(file.patches[1].id == 4);
  CHECK(file.units == "m");
}

TEST_CASE("sg-import fails with exit code 2 and one line, leaving no output", "[cad]") {
  test::TempDir dir;
  std::ofstream(dir.file("empty.igs")).close();
  const std::vector<std::string> inputs = {test::shared_path("cad/disc_nonewline.igs"),
                                           dir.file("empty.igs"), dir.file("missing.stp"),
                                           dir.path()};
  for (const auto& in : inputs) {
    INFO(in);
    const std::string out = dir.file("out.nurbs.json");
    const auto run =
        test::run_command(q(test::tool_path("sg-import")) + " " + q(in) + " -o " + q(out));
    CHECK(run.exit_code == 2);
    CHECK(lines(run.err) == 1);
    CHECK(run.err.rfind("sg-import: ", 0) == 0);
    CHECK(!test::file_exists(out));
  }
  // Usage errors: exit 1.
  const auto usage = test::run_command(q(test::tool_path("sg-import")) + " " +
                                       q(test::shared_path("cad/screw_occt.stp")));
  CHECK(usage.exit_code == 1);
  const auto unit = test::run_command(q(test::tool_path("sg-import")) + " " +
                                      q(test::shared_path("cad/screw_occt.stp")) +
                                      " --unit parsec -o " + q(dir.file("x.json")));
  CHECK(unit.exit_code == 1);
  const auto faces = test::run_command(q(test::tool_path("sg-import")) + " " +
                                       q(test::shared_path("cad/screw_occt.stp")) +
                                       " --faces 3-1 -o " + q(dir.file("x.json")));
  CHECK(faces.exit_code == 1);
  // Output that cannot be written: exit 5.
  const auto output = test::run_command(q(test::tool_path("sg-import")) + " " +
                                        q(test::shared_path("cad/screw_occt.stp")) + " -o " +
                                        q(dir.file("no/such/dir/x.json")));
  CHECK(output.exit_code == 5);
}

TEST_CASE("sg-import warns on stderr for the repaired column-65 IGES", "[cad]") {
  test::TempDir dir;
  const auto run = test::run_command(q(test::tool_path("sg-import")) + " " +
                                     q(test::shared_path("cad/blade_pygeo.igs")) + " -o " +
                                     q(dir.file("b.json")) + " --json");
  REQUIRE(run.exit_code == 0);
  CHECK(run.err.find("warning: parameter data run into column 65") != std::string::npos);
  CHECK(run.out.find("\"patches\": 4") != std::string::npos);
}
