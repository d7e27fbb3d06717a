// write_plot3d and read_plot3d: hand-written expected ASCII files, every binary layout round-trips
// through our reader (and its layout is detected), byte-level header checks, bad input.
#include "export_test_grids.h"
#include "surfgrid/core/error.h"
#include "surfgrid/io/export_plot3d.h"
#include "surfgrid/io/plot3d.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <cstdint>
#include <fstream>
#include <iterator>

using namespace sg;
using namespace sg::io;

namespace {

// Every file these tests read back must exist: an empty string would compare equal to nothing.
std::string slurp(const std::string& path) {
  REQUIRE(test::file_exists(path));
  return test::read_file(path);
}

std::string source_data(const std::string& name) {
  return std::string(SG_SOURCE_DIR) + "/tests/export/data/" + name;
}

double as_stored(double value, Precision precision) {
  return precision == Precision::double_precision ? value : double(float(value));
}

// Binary files give back the stored value exactly; an ASCII single-precision file holds the
// shortest text of the float, which reads (as a double) back to that float.
void require_same_block(const Plot3dBlock& block, const Grid& g, Precision precision,
                        bool text = false) {
  const auto same = [&](double read, double written) {
    return text && precision == Precision::single_precision ? float(read) == float(written)
                                                            : read == as_stored(written, precision);
  };
  REQUIRE(block.ni == g.ni);
  REQUIRE(block.nj == g.nj);
  REQUIRE(block.nk == 1);
  REQUIRE(block.x.size() == g.node_count());
  for (size_t n = 0; n < g.node_count(); ++n) {
    REQUIRE(same(block.x[n], g.x[n]));
    REQUIRE(same(block.y[n], g.y[n]));
    REQUIRE(same(block.z[n], g.z[n]));
  }
}

} // namespace

TEST_CASE("write_plot3d ASCII matches the hand-written expected files", "[export][plot3d]") {
  test::TempDir dir;
  const Grid a = test::simple_grid(4, 2), b = test::simple_grid(2, 2);

  Plot3dLayout layout;
  layout.encoding = Plot3dEncoding::ascii;
  write_plot3d(export_blocks({a}), dir.file("a.xyz"), layout);
  CHECK(slurp(dir.file("a.xyz")) == slurp(source_data("plot3d_4x2_double.xyz")));

  layout.precision = Precision::single_precision;
  layout.iblank = true;
  write_plot3d(export_blocks({a, b}), dir.file("ab.xyz"), layout);
  CHECK(slurp(dir.file("ab.xyz")) == slurp(source_data("plot3d_multi_single_iblank.xyz")));
}

TEST_CASE("read_plot3d reads the hand-written files", "[export][plot3d]") {
  const Plot3dFile one = read_plot3d(source_data("plot3d_4x2_double.xyz"));
  REQUIRE(one.blocks.size() == 1);
  CHECK(one.layout.encoding == Plot3dEncoding::ascii);
  CHECK(one.layout.blocks == Plot3dBlocks::single);
  require_same_block(one.blocks[0], test::simple_grid(4, 2), Precision::double_precision);

  const Plot3dFile two = read_plot3d(source_data("plot3d_multi_single_iblank.xyz"));
  REQUIRE(two.blocks.size() == 2);
  CHECK(two.layout.blocks == Plot3dBlocks::multiple);
  CHECK(two.layout.iblank);
  require_same_block(two.blocks[0], test::simple_grid(4, 2), Precision::single_precision, true);
  require_same_block(two.blocks[1], test::simple_grid(2, 2), Precision::single_precision, true);
  CHECK(two.blocks[1].iblank == std::vector<int>{1, 1, 1, 1});

  // Fortran list-directed output: D exponents, commas, repeat counts, a leading '+'.
  const Plot3dFile fortran = read_plot3d(source_data("fortran_style.xyz"));
  REQUIRE(fortran.blocks.size() == 1);
  CHECK(fortran.blocks[0].x == std::vector<double>{0, 0.5, 0, 0});
  CHECK(fortran.blocks[0].y == std::vector<double>{0, 0, 0.25, 0.25});
  CHECK(fortran.blocks[0].z == std::vector<double>{1, 1, 1, 1});
}

TEST_CASE("write_plot3d -> read_plot3d round-trips every layout", "[export][plot3d]") {
  test::TempDir dir;
  const Grid a = test::wavy_grid(7, 5), b = test::wavy_grid(3, 9, 1e3, 12.5);
  int variants = 0;
  for (Plot3dEncoding encoding : {Plot3dEncoding::ascii, Plot3dEncoding::binary})
    for (Precision precision : {Precision::double_precision, Precision::single_precision})
      for (ByteOrder order : {ByteOrder::little_endian, ByteOrder::big_endian})
        for (bool markers : {false, true})
          for (bool iblank : {false, true})
            for (int nblocks : {1, 2}) {
              if (encoding == Plot3dEncoding::ascii && (order == ByteOrder::big_endian || markers))
                continue; // byte order and markers mean nothing in text
              for (Plot3dBlocks form : {Plot3dBlocks::single, Plot3dBlocks::multiple}) {
                if (form == Plot3dBlocks::single && nblocks == 2) continue;
                Plot3dLayout layout{encoding, precision, order, markers, form, iblank};
                std::vector<Grid> grids = {a};
                if (nblocks == 2) grids.push_back(b);
                const std::string path = dir.file("g" + std::to_string(variants++) + ".xyz");
                write_plot3d(export_blocks(grids), path, layout);
                INFO("variant " << variants << " ascii " << (encoding == Plot3dEncoding::ascii)
                                << " single " << (precision == Precision::single_precision)
                                << " big " << (order == ByteOrder::big_endian) << " markers "
                                << markers << " iblank " << iblank << " blocks " << nblocks);
                const Plot3dFile file = read_plot3d(path);
                CHECK(file.layout.encoding == encoding);
                CHECK(file.layout.blocks == form);
                CHECK(file.layout.iblank == iblank);
                if (encoding == Plot3dEncoding::binary) {
                  CHECK(file.layout.precision == precision);
                  CHECK(file.layout.byte_order == order);
                  CHECK(file.layout.record_markers == markers);
                }
                REQUIRE(file.blocks.size() == grids.size());
                for (size_t g = 0; g < grids.size(); ++g) {
                  require_same_block(file.blocks[g], grids[g], precision,
                                     encoding == Plot3dEncoding::ascii);
                  if (iblank)
                    CHECK(file.blocks[g].iblank == std::vector<int>(grids[g].node_count(), 1));
                }
              }
            }
  CHECK(variants ==
        12 + 48); // ASCII: 2 precisions x 2 iblank x 3 forms; binary: x 2 orders x 2 markers
}

TEST_CASE("write_plot3d binary bytes: markers, byte order, sizes", "[export][plot3d]") {
  test::TempDir dir;
  const Grid a = test::simple_grid(4, 2), b = test::simple_grid(2, 2);
  Plot3dLayout layout;
  layout.byte_order = ByteOrder::big_endian;
  layout.record_markers = true;
  write_plot3d(export_blocks({a, b}), dir.file("be.xyz"), layout);
  const std::string be = slurp(dir.file("be.xyz"));
  // [4] 2 [4] [24] 4 2 1 2 2 1 [24] [192] x y z of 8 nodes [192] [96] ... [96]
  REQUIRE(be.size() == size_t(12 + 32 + (192 + 8) + (96 + 8)));
  CHECK(be.substr(0, 12) == std::string("\0\0\0\4\0\0\0\2\0\0\0\4", 12));
  CHECK(be.substr(12, 8) == std::string("\0\0\0\x18\0\0\0\4", 8));
  CHECK(be.substr(44, 4) == std::string("\0\0\0\xc0", 4));
  // x of node 1 is 0.5 = 0x3FE0000000000000, big-endian.
  CHECK(be.substr(48 + 8, 8) == std::string("\x3f\xe0\0\0\0\0\0\0", 8));

  layout = Plot3dLayout{};
  layout.precision = Precision::single_precision;
  write_plot3d(export_blocks({a}), dir.file("le.xyz"), layout);
  const std::string le = slurp(dir.file("le.xyz"));
  REQUIRE(le.size() == size_t(12 + 8 * 3 * 4));
  CHECK(le.substr(0, 12) == std::string("\4\0\0\0\2\0\0\0\1\0\0\0", 12));
  CHECK(le.substr(12 + 4, 4) == std::string("\0\0\0\x3f", 4)); // 0.5f = 0x3F000000
}

TEST_CASE("plot3d_surface_grids gives ni x nj grids with index parameters", "[export][plot3d]") {
  test::TempDir dir;
  const Grid a = test::wavy_grid(5, 4);
  write_plot3d(export_blocks({a}), dir.file("a.xyz"));
  const std::vector<Grid> grids = plot3d_surface_grids(read_plot3d(dir.file("a.xyz")), "a.xyz");
  REQUIRE(grids.size() == 1);
  CHECK(grids[0].ni == 5);
  CHECK(grids[0].nj == 4);
  CHECK(grids[0].x == a.x);
  CHECK(grids[0].z == a.z);
  CHECK(grids[0].u == a.u);
  CHECK(grids[0].v == a.v);

  test::write_file(dir.file("volume.xyz"),
                   "2 2 2\n0 1 0 1 0 1 0 1\n0 0 1 1 0 0 1 1\n0 0 0 0 1 1 1 1\n");
  const Plot3dFile volume = read_plot3d(dir.file("volume.xyz"));
  CHECK(volume.blocks[0].nk == 2);
  CHECK_THROWS_WITH(plot3d_surface_grids(volume, "volume.xyz"),
                    Catch::Contains("block 1") && Catch::Contains("2x2x2"));
}

TEST_CASE("read_plot3d rejects bad files with the reason", "[export][plot3d]") {
  test::TempDir dir;
  const Grid a = test::wavy_grid(5, 4);
  Plot3dLayout layout;
  layout.record_markers = true;
  write_plot3d(export_blocks({a}), dir.file("a.xyz"), layout);
  std::string bytes = slurp(dir.file("a.xyz"));

  test::write_file(dir.file("truncated.xyz"), bytes.substr(0, bytes.size() - 9));
  CHECK_THROWS_AS(read_plot3d(dir.file("truncated.xyz")), Error);
  CHECK_THROWS_WITH(read_plot3d(dir.file("truncated.xyz")),
                    Catch::Contains("truncated.xyz") &&
                        Catch::Contains("matches no Plot3D layout"));

  bytes[bytes.size() - 1] ^= 1; // closing marker no longer matches the opening one
  test::write_file(dir.file("marker.xyz"), bytes);
  CHECK_THROWS_AS(read_plot3d(dir.file("marker.xyz")), Error);

  test::write_file(dir.file("short.xyz"), "3 3 1\n0 1 2\n");
  CHECK_THROWS_WITH(read_plot3d(dir.file("short.xyz")), Catch::Contains("6 numbers"));
  test::write_file(dir.file("word.xyz"), "2 2 1\n0 1 zero 1\n");
  CHECK_THROWS_WITH(read_plot3d(dir.file("word.xyz")),
                    Catch::Contains("line 2") && Catch::Contains("'zero'"));
  test::write_file(dir.file("empty.xyz"), "");
  CHECK_THROWS_WITH(read_plot3d(dir.file("empty.xyz")), Catch::Contains("empty"));
  CHECK_THROWS_AS(read_plot3d(dir.file("missing.xyz")), Error);
}

TEST_CASE("write_plot3d refuses bad blocks and layouts", "[export][plot3d]") {
  test::TempDir dir;
  const Grid a = test::wavy_grid(5, 4);
  Grid broken = a;
  broken.z.pop_back();
  CHECK_THROWS_WITH(write_plot3d(export_blocks({broken}), dir.file("b.xyz")),
                    Catch::Contains("field z has 19 values"));
  Plot3dLayout single;
  single.blocks = Plot3dBlocks::single;
  CHECK_THROWS_WITH(write_plot3d(export_blocks({a, a}), dir.file("c.xyz"), single),
                    Catch::Contains("single-block"));
  CHECK_THROWS_AS(write_plot3d({}, dir.file("d.xyz")), Error);
  // Nothing half-written is left behind.
  CHECK_FALSE(test::file_exists(dir.file("b.xyz")));
  CHECK_THROWS_AS(write_plot3d(export_blocks({a}), dir.file("no/such/dir/e.xyz")), Error);
}

TEST_CASE("read_plot3d survives every truncation and byte flip", "[export][plot3d]") {
  test::TempDir dir;
  const Grid a = test::wavy_grid(3, 2), b = test::wavy_grid(2, 2);
  int parsed = 0, refused = 0;
  for (bool markers : {false, true})
    for (Plot3dEncoding encoding : {Plot3dEncoding::binary, Plot3dEncoding::ascii}) {
      Plot3dLayout layout;
      layout.encoding = encoding;
      layout.record_markers = markers && encoding == Plot3dEncoding::binary;
      write_plot3d(export_blocks({a, b}), dir.file("good.xyz"), layout);
      const std::string good = slurp(dir.file("good.xyz"));
      std::vector<std::string> bad;
      for (size_t n = 0; n < good.size(); ++n) bad.push_back(good.substr(0, n));
      for (size_t n = 0; n < good.size(); n += 3) {
        std::string flipped = good;
        flipped[n] = char(flipped[n] ^ 0x5a);
        bad.push_back(flipped);
      }
      for (const std::string& data : bad) {
        test::write_file(dir.file("bad.xyz"), data);
        try {
          const Plot3dFile file = read_plot3d(dir.file("bad.xyz"));
          // Whatever parsed must be self-consistent.
          for (const Plot3dBlock& block : file.blocks) {
            REQUIRE(block.x.size() == block.node_count());
            REQUIRE(block.z.size() == block.node_count());
          }
          ++parsed;
        } catch (const Error& e) {
          REQUIRE(e.kind() == ErrorKind::BadInput);
          ++refused;
        }
      }
    }
  CHECK(refused > 0);
  CHECK(parsed > 0); // e.g. a flipped coordinate byte is still a valid file
}
