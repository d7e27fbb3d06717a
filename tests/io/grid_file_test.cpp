// Tests of io/grid.h: the .sgrid round trip (binary and text, bit-identical), the documented byte
// layout checked by an independent decoder, and every rejection (docs/formats.md "Grid file").
#include "io_fixtures.h"
#include "surfgrid/core/error.h"
#include "surfgrid/io/grid.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

using Catch::Matchers::Contains;
using nlohmann::json;
using sg::test::same_bits;

namespace {

void check_same_grid(const sg::io::Grid& a, const sg::io::Grid& b) {
  CHECK(a.ni == b.ni);
  CHECK(a.nj == b.nj);
  CHECK(same_bits(a.u, b.u));
  CHECK(same_bits(a.v, b.v));
  CHECK(same_bits(a.x, b.x));
  CHECK(same_bits(a.y, b.y));
  CHECK(same_bits(a.z, b.z));
  CHECK(a.patch_id == b.patch_id);
  CHECK(a.patch_hash == b.patch_hash);
  CHECK(a.periodic_i == b.periodic_i);
  CHECK(a.periodic_j == b.periodic_j);
  CHECK(a.units == b.units);
  for (int s = 0; s < 4; ++s) {
    CHECK(a.sides[s].kind == b.sides[s].kind);
    REQUIRE(a.sides[s].segments.size() == b.sides[s].segments.size());
    for (size_t k = 0; k < a.sides[s].segments.size(); ++k) {
      CHECK(a.sides[s].segments[k].loop == b.sides[s].segments[k].loop);
      CHECK(a.sides[s].segments[k].use == b.sides[s].segments[k].use);
      CHECK(same_bits(a.sides[s].segments[k].t_from, b.sides[s].segments[k].t_from));
      CHECK(same_bits(a.sides[s].segments[k].t_to, b.sides[s].segments[k].t_to));
    }
  }
}

// A good file's bytes, for the rejection tests to damage.
std::string good_bytes(sg::io::GridEncoding encoding, int ni = 4, int nj = 3) {
  sg::test::TempDir dir;
  sg::io::write_grid(sg::test::sample_grid(ni, nj), dir.file("g.sgrid"), encoding);
  return sg::test::read_file(dir.file("g.sgrid"));
}

std::string header_of(const std::string& bytes) {
  return bytes.substr(0, bytes.find('\n'));
}
std::string data_of(const std::string& bytes) {
  return bytes.substr(bytes.find('\n') + 1);
}
std::string with_header(const json& header, const std::string& data) {
  return header.dump() + "\n" + data;
}

void require_rejected(const std::string& bytes, const std::string& place_part,
                      const std::string& reason_part) {
  try {
    sg::io::parse_grid(bytes, "t.sgrid");
  } catch (const sg::Error& e) {
    CHECK(e.kind() == sg::ErrorKind::BadInput);
    CHECK(e.file() == "t.sgrid");
    CHECK_THAT(e.place(), Contains(place_part));
    CHECK_THAT(e.reason(), Contains(reason_part));
    return;
  }
  FAIL("accepted a bad grid file, expected '" << reason_part << "'");
}

double read_le_double(const std::string& bytes, size_t offset) {
  std::uint64_t u = 0;
  for (int k = 7; k >= 0; --k) u = (u << 8) | (unsigned char)bytes[offset + size_t(k)];
  double d;
  std::memcpy(&d, &u, 8);
  return d;
}

} // namespace

TEST_CASE("write_grid / read_grid round trip is bit-identical, binary and text", "[io]") {
  sg::test::TempDir dir;
  const sg::io::Grid g = sg::test::sample_grid(37, 23, 5);
  for (auto encoding : {sg::io::GridEncoding::binary, sg::io::GridEncoding::text}) {
    const std::string path = dir.file("g.sgrid");
    sg::io::write_grid(g, path, encoding);
    const sg::io::Grid back = sg::io::read_grid(path);
    check_same_grid(g, back);
    // Writing what we read gives the same bytes.
    sg::io::write_grid(back, dir.file("h.sgrid"), encoding);
    CHECK(sg::test::read_file(path) == sg::test::read_file(dir.file("h.sgrid")));
  }
  // Written through AtomicFile: overwriting leaves exactly the two targets, no temporary files.
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path()),
                      std::filesystem::directory_iterator()) == 2);
}

TEST_CASE("write_grid binary layout matches docs/formats.md", "[io]") {
  const sg::io::Grid g = sg::test::sample_grid(5, 4, 11);
  const std::string bytes = good_bytes(sg::io::GridEncoding::binary, 5, 4);
  const json h = json::parse(header_of(bytes));
  CHECK(h["format"] == "surfgrid-grid");
  CHECK(h["version"] == 1);
  CHECK(h["ni"] == 5);
  CHECK(h["nj"] == 4);
  CHECK(h["patch"]["id"] == 1);
  CHECK(h["patch"]["hash"] == std::string(64, 'f'));
  CHECK(h["periodic_i"] == true);
  CHECK(h["periodic_j"] == false);
  CHECK(h["units"] == "in");
  CHECK(h["fields"] == json({"u", "v", "x", "y", "z"}));
  CHECK(h["encoding"] == "binary-le");
  REQUIRE(h["sides"].size() == 4);
  CHECK(h["sides"][0]["kind"] == "periodic");
  CHECK(h["sides"][2]["kind"] == "curves");
  CHECK(h["sides"][2]["segments"][1]["use"] == 2);
  CHECK(h["sides"][3]["kind"] == "degenerate");
  const std::string data = data_of(bytes);
  REQUIRE(data.size() == 5 * 20 * 8);
  // Field by field, i fastest, little-endian: decoded byte by byte, independent of the host.
  const sg::io::Grid expect = sg::test::sample_grid(5, 4, 2);
  const std::vector<double>* fields[5] = {&expect.u, &expect.v, &expect.x, &expect.y, &expect.z};
  for (int f = 0; f < 5; ++f)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i)
        CHECK(same_bits(read_le_double(data, 8 * (size_t(f) * 20 + size_t(i + 5 * j))),
                        (*fields[f])[size_t(i + 5 * j)]));
  (void)g;
}

TEST_CASE("write_grid text layout is one %.17g number per line", "[io]") {
  const std::string bytes = good_bytes(sg::io::GridEncoding::text, 4, 3);
  CHECK(json::parse(header_of(bytes))["encoding"] == "text");
  const sg::io::Grid expect = sg::test::sample_grid(4, 3);
  std::string lines;
  char buffer[64];
  for (const auto* f : {&expect.u, &expect.v, &expect.x, &expect.y, &expect.z})
    for (double d : *f) {
      std::snprintf(buffer, sizeof buffer, "%.17g\n", d);
      lines += buffer;
    }
  CHECK(data_of(bytes) == lines);
}

TEST_CASE("Grid::resize marks every node unset and write_grid refuses it", "[io]") {
  sg::io::Grid g;
  g.resize(3, 2);
  CHECK(g.node_count() == 6);
  CHECK(g.u.size() == 6);
  CHECK(g.z.size() == 6);
  CHECK(std::isnan(g.x[5]));
  CHECK(g.index(2, 1) == 5);
  for (auto* f : {&g.u, &g.v, &g.x, &g.y, &g.z})
    for (double& d : *f) d = 1;
  g.y[g.index(1, 1)] = std::numeric_limits<double>::quiet_NaN();
  sg::test::TempDir dir;
  const std::string path = dir.file("nan.sgrid");
  try {
    sg::io::write_grid(g, path);
    FAIL("wrote NaN");
  } catch (const sg::Error& e) {
    CHECK(e.kind() == sg::ErrorKind::Output);
    CHECK(e.file() == path);
    CHECK(e.place() == "node (1,1), field y");
  }
  CHECK_FALSE(sg::test::file_exists(path));
  g.y[g.index(1, 1)] = 0;
  g.x.pop_back();
  CHECK_THROWS_AS(sg::io::write_grid(g, path), sg::Error);
  g.x.push_back(0);
  g.sides[1].kind = sg::io::SideKind::curves; // without segments: the reader would refuse it
  try {
    sg::io::write_grid(g, path);
    FAIL("wrote a curves side without segments");
  } catch (const sg::Error& e) {
    CHECK(e.kind() == sg::ErrorKind::Output);
    CHECK(e.place() == "header /sides/1/segments");
  }
  g.sides[1].kind = sg::io::SideKind::line;
  g.patch_hash = "not a hash";
  CHECK_THROWS_AS(sg::io::write_grid(g, path), sg::Error);
  sg::io::Grid tiny;
  tiny.resize(1, 5);
  CHECK_THROWS_AS(sg::io::write_grid(tiny, path), sg::Error);
  CHECK_FALSE(sg::test::file_exists(path));
}

TEST_CASE("read_grid rejects truncated data", "[io]") {
  std::string b = good_bytes(sg::io::GridEncoding::binary);
  require_rejected(b.substr(0, b.size() - 1), "data", "truncated");
  require_rejected(header_of(b) + "\n", "data", "truncated");
  require_rejected(header_of(b), "header", "truncated: no end of the header line");
  require_rejected(b.substr(0, 20), "header", "truncated");
  require_rejected("", "header", "empty file");
  std::string t = good_bytes(sg::io::GridEncoding::text);
  const size_t last = t.rfind('\n', t.size() - 2);
  require_rejected(t.substr(0, last + 1), "line 61", "truncated: 59 of 60 numbers");
  require_rejected(t.substr(0, t.size() / 2 + 3), "line", "truncated");
  // Missing only the final newline is fine.
  CHECK(sg::io::parse_grid(t.substr(0, t.size() - 1), "t.sgrid").ni == 4);
}

TEST_CASE("read_grid rejects trailing garbage", "[io]") {
  const std::string b = good_bytes(sg::io::GridEncoding::binary);
  require_rejected(b + "x", "byte " + std::to_string(b.size()), "trailing data: 1 bytes");
  const std::string t = good_bytes(sg::io::GridEncoding::text);
  require_rejected(t + "0.5\n", "line 62", "trailing data");
  require_rejected(t + "\n", "line 62", "trailing data");
  std::string t2 = t;
  t2.insert(t2.find('\n', t2.find('\n') + 1), " 7");
  require_rejected(t2, "line 2", "unexpected characters");
  std::string t3 = t;
  t3.replace(t3.find('\n') + 1, 1, "q");
  require_rejected(t3, "line 2", "not a number");
}

TEST_CASE("read_grid rejects a wrong format name or version", "[io]") {
  const std::string b = good_bytes(sg::io::GridEncoding::binary);
  const std::string data = data_of(b);
  json h = json::parse(header_of(b));
  h["format"] = "surfgrid-nurbs"; // recognised: the message says what the file is
  require_rejected(with_header(h, data), "", "is a patch file (.nurbs.json), where a grid file");
  h["format"] = "surfgrid-grd";
  require_rejected(with_header(h, data), "header /format", "is not \"surfgrid-grid\"");
  h = json::parse(header_of(b));
  h["version"] = 2;
  require_rejected(with_header(h, data), "header /version", "unsupported version 2");
  h = json::parse(header_of(b));
  h.erase("version");
  require_rejected(with_header(h, data), "header", "missing member \"version\"");
  require_rejected("{\"format\": \n" + data, "header", "not a JSON header");
  require_rejected("P3D\n" + data, "", "is binary data, where a grid file (.sgrid) is expected");
  require_rejected("P3D\n1 2 3\n", "header", "not a JSON header");
}

TEST_CASE("read_grid rejects bad and absurd sizes", "[io]") {
  const std::string b = good_bytes(sg::io::GridEncoding::binary);
  const std::string data = data_of(b);
  json h = json::parse(header_of(b));
  h["ni"] = 1;
  require_rejected(with_header(h, data), "header /ni", "ni = 1 < 2");
  h["ni"] = -4;
  require_rejected(with_header(h, data), "header /ni", "< 2");
  h["ni"] = 4.0;
  require_rejected(with_header(h, data), "header /ni", "expected an integer");
  h["ni"] = 2147483647;
  h["nj"] = 2147483647; // 40 * ni * nj overflows 64 bits
  require_rejected(with_header(h, data), "data", "truncated: the header says");
  h["ni"] = 8; // twice the data present
  h["nj"] = 3;
  require_rejected(with_header(h, data), "data", "truncated");
  h["ni"] = 2; // half of it: the rest is trailing
  require_rejected(with_header(h, data), "byte", "trailing data");
  h["ni"] = 1e12;
  require_rejected(with_header(h, data), "header /ni", "expected an integer");
  h["ni"] = 4000000000LL;
  require_rejected(with_header(h, data), "header /ni", "out of range");
  json ht = json::parse(header_of(good_bytes(sg::io::GridEncoding::text)));
  ht["ni"] = 100000;
  ht["nj"] = 100000;
  require_rejected(with_header(ht, data_of(good_bytes(sg::io::GridEncoding::text))), "data",
                   "truncated: the header says");
}

TEST_CASE("read_grid rejects NaN and Inf naming the node and field", "[io]") {
  std::string b = good_bytes(sg::io::GridEncoding::binary);
  const size_t start = b.find('\n') + 1;
  // Node (2,1) of field y (index 3): value 3 * 12 + (2 + 4 * 1) = 42.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(&b[start + 8 * 42], &nan, 8);
  require_rejected(b, "byte " + std::to_string(start + 8 * 42), "node (2,1), field y is NaN");
  std::string t = good_bytes(sg::io::GridEncoding::text);
  // Line 2 + 4 * 12 + 1 = 51: node (1,0) of field z.
  size_t at = 0;
  for (int line = 1; line < 51; ++line) at = t.find('\n', at) + 1;
  t.replace(at, t.find('\n', at) - at, "-inf");
  require_rejected(t, "line 51", "node (1,0), field z is infinite");
  t.replace(at, t.find('\n', at) - at, "nan");
  require_rejected(t, "line 51", "NaN");
  json h = json::parse(header_of(b));
  h["sides"][2]["segments"][0]["t_to"] = nullptr;
  require_rejected(with_header(h, data_of(good_bytes(sg::io::GridEncoding::binary))),
                   "header /sides/2/segments/0/t_to", "null");
}

TEST_CASE("read_grid rejects unknown fields, encodings and side kinds", "[io]") {
  const std::string b = good_bytes(sg::io::GridEncoding::binary);
  const std::string data = data_of(b);
  json h = json::parse(header_of(b));
  h["fields"] = {"u", "v", "x", "y", "w"};
  require_rejected(with_header(h, data), "header /fields/4", "unknown field w");
  h["fields"] = {"u", "v", "x", "y", "z", "t"};
  require_rejected(with_header(h, data), "header /fields/5", "unknown field t");
  h["fields"] = {"u", "v", "x", "y"};
  require_rejected(with_header(h, data), "header /fields", "4 fields");
  h = json::parse(header_of(b));
  h["encoding"] = "binary-be";
  require_rejected(with_header(h, data), "header /encoding", "unknown encoding");
  h = json::parse(header_of(b));
  h["sides"][1]["kind"] = "spline";
  require_rejected(with_header(h, data), "header /sides/1/kind", "unknown side kind");
  h = json::parse(header_of(b));
  h["sides"].erase(3);
  require_rejected(with_header(h, data), "header /sides", "4 sides");
  h = json::parse(header_of(b));
  h["patch"]["hash"] = "abc";
  require_rejected(with_header(h, data), "header /patch/hash", "SHA-256");
}

TEST_CASE("read_grid names a missing file", "[io]") {
  CHECK_THROWS_WITH(sg::io::read_grid("/nonexistent/g.sgrid"),
                    Contains("/nonexistent/g.sgrid") && Contains("cannot open"));
}

TEST_CASE("read_grid from a file rejects the same damage as parse_grid", "[io]") {
  // read_grid reads binary data straight from the file: check its own size and header paths.
  sg::test::TempDir dir;
  const std::string path = dir.file("d.sgrid");
  const std::string b = good_bytes(sg::io::GridEncoding::binary);
  const std::string big_header = "{\"pad\":\"" + std::string(100000, 'p') + "\"," + b.substr(1);
  struct Case {
    std::string bytes, place, reason;
  };
  const Case cases[] = {
      {b.substr(0, b.size() - 3), "data", "truncated"},
      {b + "zz", "byte " + std::to_string(b.size()), "trailing data: 2 bytes"},
      {"", "header", "empty file"},
      {header_of(b), "header", "no end of the header line"},
      {std::string(20000, 'a'), "header", "no end of the header line"},
      {big_header.substr(0, big_header.size() - 1), "data", "truncated"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.reason);
    sg::test::write_file(path, c.bytes);
    try {
      sg::io::read_grid(path);
      FAIL("accepted");
    } catch (const sg::Error& e) {
      CHECK(e.kind() == sg::ErrorKind::BadInput);
      CHECK(e.file() == path);
      CHECK_THAT(e.place(), Contains(c.place));
      CHECK_THAT(e.reason(), Contains(c.reason));
    }
  }
  // A long header (segments, padding) needs several prefix reads; the data still reads exactly.
  sg::test::write_file(path, big_header);
  check_same_grid(sg::io::read_grid(path), sg::test::sample_grid(4, 3));
}
