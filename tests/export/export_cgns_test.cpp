// write_cgns: the node layout read back through libcgns (base dimensions, units, zone names and
// sizes, solution locations, data classes), atomic output, refused units.
#include "cgns_connectivity_check.h"
#include "export_test_grids.h"
#include "surfgrid/core/error.h"
#include "surfgrid/io/export_cgns.h"
#include "surfgrid/io/export_connectivity.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <cgnslib.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

using namespace sg;
using namespace sg::io;

namespace {

struct ReadFile {
  int fn = -1;
  explicit ReadFile(const std::string& path) {
    REQUIRE(cg_open(path.c_str(), CG_MODE_READ, &fn) == CG_OK);
  }
  ~ReadFile() { cg_close(fn); }
};

} // namespace

TEST_CASE("write_cgns writes one 2D-in-3D base, one structured zone per block", "[export][cgns]") {
  test::TempDir dir;
  std::vector<Grid> grids = {test::wavy_grid(6, 4), test::wavy_grid(3, 5), test::wavy_grid(4, 4)};
  grids[1].units = "in";
  grids[0].patch_id = 7;
  grids[0].patch_hash = "abc123";
  std::vector<ExportBlock> blocks = export_blocks(grids);
  blocks[0].name = "nose/cap";                               // '/' is not allowed in CGNS names
  blocks[1].name = "a_very_long_block_name_that_exceeds_32"; // longer than 32 characters
  blocks[2].name = "a_very_long_block_name_that_exceeds_32"; // and the same again
  blocks[0].cell_fields = {{"skewness", std::vector<double>(15, 0.25)}};
  const std::string path = dir.file("out.cgns");
  write_cgns(blocks, path);
  // Only the target remains: the temporary file was renamed over it.
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    (void)entry;
    ++files;
  }
  CHECK(files == 1);

  ReadFile file(path);
  int nbases = 0, cell_dim = 0, phys_dim = 0;
  char name[33];
  REQUIRE(cg_nbases(file.fn, &nbases) == CG_OK);
  REQUIRE(nbases == 1);
  REQUIRE(cg_base_read(file.fn, 1, name, &cell_dim, &phys_dim) == CG_OK);
  CHECK(cell_dim == 2);
  CHECK(phys_dim == 3);
  REQUIRE(cg_goto(file.fn, 1, "end") == CG_OK);
  CGNS_ENUMT(DataClass_t) data_class;
  REQUIRE(cg_dataclass_read(&data_class) == CG_OK);
  CHECK(data_class == CGNS_ENUMV(Dimensional));
  CGNS_ENUMT(MassUnits_t) mass;
  CGNS_ENUMT(LengthUnits_t) length;
  CGNS_ENUMT(TimeUnits_t) time;
  CGNS_ENUMT(TemperatureUnits_t) temperature;
  CGNS_ENUMT(AngleUnits_t) angle;
  REQUIRE(cg_units_read(&mass, &length, &time, &temperature, &angle) == CG_OK);
  CHECK(length == CGNS_ENUMV(Millimeter));

  int nzones = 0;
  REQUIRE(cg_nzones(file.fn, 1, &nzones) == CG_OK);
  REQUIRE(nzones == 3);
  // libcgns numbers zones in name order (vtkCGNSReader keeps the order of writing).
  const std::string expected_names[] = {"nose_cap", "a_very_long_block_name_that_exce",
                                        "a_very_long_block_name_that_ex_2"};
  std::vector<std::string> zone_names;
  for (int z = 1; z <= 3; ++z) {
    cgsize_t size[6];
    REQUIRE(cg_zone_read(file.fn, 1, z, name, size) == CG_OK);
    zone_names.push_back(name);
  }
  CHECK(zone_names ==
        std::vector<std::string>{expected_names[2], expected_names[1], expected_names[0]});
  for (int z = 1; z <= 3; ++z) {
    cgsize_t size[6];
    REQUIRE(cg_zone_read(file.fn, 1, z, name, size) == CG_OK);
    const size_t b = size_t(std::find(expected_names, expected_names + 3, name) - expected_names);
    REQUIRE(b < 3);
    CGNS_ENUMT(ZoneType_t) type;
    REQUIRE(cg_zone_type(file.fn, 1, z, &type) == CG_OK);
    CHECK(type == CGNS_ENUMV(Structured));
    const Grid& g = grids[b];
    CHECK(size[0] == g.ni);
    CHECK(size[1] == g.nj);
    CHECK(size[2] == g.ni - 1);
    CHECK(size[3] == g.nj - 1);
    int nsols = 0;
    REQUIRE(cg_nsols(file.fn, 1, z, &nsols) == CG_OK);
    CHECK(nsols == (b == 0 ? 2 : 1));
    CGNS_ENUMT(GridLocation_t) location;
    REQUIRE(cg_sol_info(file.fn, 1, z, 1, name, &location) == CG_OK);
    CHECK(std::string(name) == "ParametricCoordinates");
    CHECK(location == CGNS_ENUMV(Vertex));
    // u read back exactly
    std::vector<double> u(g.node_count());
    cgsize_t first[2] = {1, 1}, last[2] = {g.ni, g.nj};
    REQUIRE(cg_field_read(file.fn, 1, z, 1, "u", CGNS_ENUMV(RealDouble), first, last, u.data()) ==
            CG_OK);
    CHECK(u == g.u);
    if (b == 0) {
      REQUIRE(cg_sol_info(file.fn, 1, z, 2, name, &location) == CG_OK);
      CHECK(std::string(name) == "CellFields");
      CHECK(location == CGNS_ENUMV(CellCenter));
      REQUIRE(cg_goto(file.fn, 1, "Zone_t", z, "end") == CG_OK);
      char descriptor_name[33];
      char* text = nullptr;
      REQUIRE(cg_descriptor_read(1, descriptor_name, &text) == CG_OK);
      CHECK(std::string(descriptor_name) == "SurfgridSource");
      CHECK(std::string(text).find("patch id 7, patch hash abc123") != std::string::npos);
      cg_free(text);
    }
    if (b == 1) { // inches: the zone carries its own units
      REQUIRE(cg_goto(file.fn, 1, "Zone_t", z, "end") == CG_OK);
      REQUIRE(cg_units_read(&mass, &length, &time, &temperature, &angle) == CG_OK);
      CHECK(length == CGNS_ENUMV(Inch));
    }
  }
}

TEST_CASE("write_cgns refuses units CGNS cannot record and leaves nothing behind",
          "[export][cgns]") {
  test::TempDir dir;
  std::vector<Grid> grids = {test::wavy_grid(3, 3)};
  grids[0].units = "furlong";
  CHECK_THROWS_WITH(write_cgns(export_blocks(grids), dir.file("a.cgns")),
                    Catch::Contains("units 'furlong'"));
  CHECK_FALSE(test::file_exists(dir.file("a.cgns")));
  grids[0].units = "mm";
  try {
    write_cgns(export_blocks(grids), dir.file("missing/a.cgns"));
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::Output);
  }
}

TEST_CASE("write_cgns connectivity: 1-to-1 interfaces and boundaries read back node for node",
          "[export][cgns]") {
  test::TempDir dir;
  test::ConnectedBlocks connected;
  std::vector<ExportBlock>& blocks = connected.blocks;
  const std::string path = dir.file("connected.cgns");
  write_cgns(blocks, path);

  const auto summary = test::check_cgns_connectivity(path);
  CHECK(summary.interfaces == 4);
  CHECK(summary.boundaries == 4);
  CHECK(summary.unmatched_nodes == 0);
  CHECK(summary.matched_nodes == 5 + 5 + 3 + 3);

  // A wrong pairing (B's range not reversed) puts nodes on other points: the check sees it.
  blocks[0].interfaces = {{"edge12", {Side::imax, 0, 4}, 1, {Side::jmin, 0, 4}}};
  blocks[1].interfaces.clear();
  blocks[2].interfaces.clear();
  write_cgns(blocks, path);
  CHECK(test::check_cgns_connectivity(path).unmatched_nodes == 4); // all but the middle node
}

TEST_CASE("write_cgns refuses connectivity that does not fit its blocks", "[export][cgns]") {
  test::TempDir dir;
  std::vector<Grid> grids = {test::wavy_grid(4, 3), test::wavy_grid(5, 3)};
  std::vector<ExportBlock> blocks = export_blocks(grids);
  blocks[0].interfaces = {{"e", {Side::imax, 0, 3}, 1, {Side::imin, 0, 2}}};
  CHECK_THROWS_WITH(write_cgns(blocks, dir.file("a.cgns")),
                    Catch::Contains("block 1") && Catch::Contains("not a range of side imax"));
  blocks[0].interfaces = {{"e", {Side::imax, 0, 2}, 1, {Side::jmin, 0, 4}}};
  CHECK_THROWS_WITH(write_cgns(blocks, dir.file("a.cgns")), Catch::Contains("another node count"));
  blocks[0].interfaces = {{"e", {Side::imax, 0, 2}, 7, {Side::imin, 0, 2}}};
  CHECK_THROWS_WITH(write_cgns(blocks, dir.file("a.cgns")), Catch::Contains("donor 8"));
  blocks[0].interfaces.clear();
  blocks[1].boundaries = {{"b", {Side::jmax, 3, 3}}};
  CHECK_THROWS_WITH(write_cgns(blocks, dir.file("a.cgns")), Catch::Contains("boundary 'b'"));
  CHECK_FALSE(test::file_exists(dir.file("a.cgns")));
}

TEST_CASE("add_block_connectivity: a blocks file's interfaces, seams and poles for CGNS",
          "[export][cgns]") {
  // The blocks of test::ConnectedBlocks as a blocks file: A-B share edge 12 (once in the file),
  // C is periodic in i with a collapsed jmax side (a pole), A's imin is the free edge 1.
  test::ConnectedBlocks connected;
  BlocksFile file;
  for (int id : {1, 2, 3}) {
    Block b;
    b.id = id;
    b.ni = connected.grids[size_t(id - 1)].ni, b.nj = connected.grids[size_t(id - 1)].nj;
    file.blocks.push_back(b);
  }
  file.blocks[2].periodic_i = true;
  file.blocks[2].sides[size_t(Side::jmax)].kind = BlockSideKind::point;
  file.blocks[2].sides[size_t(Side::jmax)].vertex = 9;
  BlockInterface f;
  f.block = 1, f.side = int(Side::imax), f.begin = 0, f.end = 4;
  f.donor = 2, f.donor_side = int(Side::jmin), f.donor_begin = 4, f.donor_end = 0;
  f.reversed = true, f.edge = 12;
  file.interfaces = {f};
  file.free_sides = {{1, int(Side::imin), 0, 4, 1}};
  std::vector<ExportBlock> blocks = export_blocks(connected.grids);
  for (int id : {1, 2, 3}) {
    connected.grids[size_t(id - 1)].block_id = id;
    connected.grids[size_t(id - 1)].blocks_hash = "h";
  }
  add_block_connectivity(file, "m.blocks.json", "h", blocks);

  REQUIRE(blocks[0].interfaces.size() == 1);
  REQUIRE(blocks[1].interfaces.size() == 1);
  CHECK(blocks[1].interfaces[0].name == "edge12");
  CHECK(blocks[1].interfaces[0].donor == 0);
  CHECK(blocks[1].interfaces[0].range.begin == 0); // the donor's view, ascending
  CHECK(blocks[1].interfaces[0].donor_range.begin == 4);
  REQUIRE(blocks[2].interfaces.size() == 2); // the seam, from both sides
  CHECK(blocks[2].interfaces[0].donor == 2);
  REQUIRE(blocks[2].boundaries.size() == 1);
  CHECK(blocks[2].boundaries[0].name == "pole9");
  REQUIRE(blocks[0].boundaries.size() == 1);
  CHECK(blocks[0].boundaries[0].name == "edge1");

  test::TempDir dir;
  const std::string path = dir.file("m.cgns");
  write_cgns(blocks, path);
  const auto summary = test::check_cgns_connectivity(path);
  CHECK(summary.interfaces == 4);
  CHECK(summary.unmatched_nodes == 0);

  // Without B, edge 12 is an open edge of A; a grid of another blocking is refused.
  std::vector<ExportBlock> part = {export_blocks(connected.grids)[0]};
  add_block_connectivity(file, "m.blocks.json", "h", part);
  CHECK(part[0].interfaces.empty());
  CHECK(part[0].boundaries.size() == 2);
  connected.grids[0].blocks_hash = "other";
  std::vector<ExportBlock> foreign = {export_blocks(connected.grids)[0]};
  CHECK_THROWS_WITH(add_block_connectivity(file, "m.blocks.json", "h", foreign),
                    Catch::Contains("another blocks file"));
}
