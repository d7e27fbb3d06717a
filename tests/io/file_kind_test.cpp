// file_kind: files recognised by their first bytes, and a reader handed another kind says what
// it got and what it wanted, never the parser's view of its bytes.
#include "io_fixtures.h"
#include "surfgrid/core/error.h"
#include "surfgrid/io/file_kind.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"

#include <catch2/catch.hpp>

using namespace sg;
using namespace sg::io;

TEST_CASE("sniff_file_kind tells the surfgrid formats, CAD, HDF5, VTK and binary apart", "[io]") {
  CHECK(sniff_file_kind(format_patch_file(test::sample_patch_file())) == FileKind::patch);
  CHECK(sniff_file_kind("{\"format\":\"surfgrid-grid\",\"version\":1}\n\x01\x02") ==
        FileKind::grid);
  CHECK(sniff_file_kind("{\n  \"format\": \"surfgrid-blocks\"") == FileKind::blocks);
  CHECK(sniff_file_kind("{\"format\": \"surfgrid-quality\"}") == FileKind::quality_report);
  CHECK(sniff_file_kind("ISO-10303-21;\nHEADER;") == FileKind::step);
  CHECK(sniff_file_kind(std::string(72, ' ') + "S      1\n") == FileKind::iges);
  CHECK(sniff_file_kind(std::string("\x89HDF\r\n\x1a\n", 8) + "rest") == FileKind::hdf5);
  CHECK(sniff_file_kind("<?xml version=\"1.0\"?>\n<VTKFile") == FileKind::vtk_xml);
  CHECK(sniff_file_kind("LASF\x01\x02") == FileKind::las);
  CHECK(sniff_file_kind(std::string("\xf8\x00\x13\x07", 4)) == FileKind::binary);
  CHECK(sniff_file_kind("1 2 3\n4 5 6\n") == FileKind::text);
  CHECK(sniff_file_kind("{\"a\": 1}") == FileKind::other_json);
  CHECK(sniff_file_kind("") == FileKind::empty);
}

TEST_CASE("readers say what they were handed instead of what the parser saw", "[io]") {
  const std::string patches = format_patch_file(test::sample_patch_file());
  // sg-smooth GRID PATCHES (swapped), sg-tfi on a STEP file, sg-quality on binary data.
  CHECK_THROWS_WITH(parse_patch_file("{\"format\":\"surfgrid-grid\"}\n", "g.sgrid"),
                    "g.sgrid: is a grid file (.sgrid), where a patch file (.nurbs.json) is "
                    "expected");
  CHECK_THROWS_WITH(parse_patch_file("ISO-10303-21;\n", "m.stp"),
                    Catch::Contains("is a STEP file (import it with sg-import)"));
  CHECK_THROWS_WITH(parse_grid(std::string("\xf8\x01\x00\x02", 4), "x.bin"),
                    "x.bin: is binary data, where a grid file (.sgrid) is expected");
  CHECK_THROWS_WITH(parse_grid(patches, "p.nurbs.json"),
                    Catch::Contains("is a patch file (.nurbs.json), where a grid file"));
  // The wanted kind, and files it cannot tell, go on to the reader's own checks.
  CHECK_NOTHROW(expect_file_kind("p", patches, FileKind::patch));
  CHECK_NOTHROW(expect_file_kind("t", "1 2 3\n", FileKind::grid));
}
