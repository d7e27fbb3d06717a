// The blocks file (docs/formats.md "Blocks file"): exact round trip and the reader's refusals.
#include "surfgrid/core/error.h"
#include "surfgrid/io/blocks.h"

#include <catch2/catch.hpp>

#include <regex>

using namespace sg;

namespace {

// Two blocks sharing edge 2 (block 1's imax runs along it, block 2's imin against it).
io::BlocksFile two_blocks() {
  io::BlocksFile f;
  f.patch_file = "two.nurbs.json";
  f.patch_sha256 = std::string(64, 'a');
  f.spacing = 0.1;
  f.min_cells = 2;
  f.max_turn = 15;
  f.corner_angle = 30;
  for (int k = 1; k <= 6; ++k) f.vertices.push_back({k, {0.1 * k, 1.0 / 3.0, -0.0}});
  auto edge = [](int id, int a, int b, int cells) {
    io::BlockEdge e;
    e.id = id, e.start_vertex = a, e.end_vertex = b, e.length = 1.0 / 7.0;
    for (int k = 0; k <= cells; ++k) e.t.push_back(k / double(cells));
    e.breaks = {0, cells};
    return e;
  };
  f.edges = {edge(1, 1, 2, 3), edge(2, 2, 3, 4), edge(3, 4, 3, 3),
             edge(4, 1, 4, 4), edge(5, 3, 5, 3), edge(6, 2, 6, 3)};
  auto seg = [](int edge, int from, int to) { return io::BlockSegment{0, 0, edge, from, to}; };
  io::Block a;
  a.id = 1, a.name = "block-1", a.patch = 1, a.ni = 4, a.nj = 5;
  a.sides[0].segments = {seg(4, 0, 4)};
  a.sides[1].segments = {seg(2, 0, 4)};
  a.sides[2].segments = {seg(1, 0, 3)};
  a.sides[3].segments = {seg(3, 0, 3)};
  io::Block b = a;
  b.id = 2, b.name = "block-2", b.patch = 2;
  b.sides[0].segments = {seg(2, 4, 0)};
  b.sides[1].kind = io::BlockSideKind::point;
  b.sides[1].segments.clear();
  b.sides[1].vertex = 5;
  b.sides[2].segments = {seg(5, 0, 3)};
  b.sides[3].segments = {seg(6, 3, 0)};
  f.blocks = {a, b};
  f.interfaces.push_back({1, 1, 0, 4, 2, 0, 4, 0, true, 2});
  f.free_sides.push_back({1, 0, 0, 4, 4});
  f.skipped.push_back({3, "the face has 1 hole"});
  return f;
}

void refused(const std::string& text, const std::string& pattern) {
  try {
    io::parse_blocks_file(text, "x.blocks.json");
    FAIL("accepted: " << pattern);
  } catch (const Error& e) {
    INFO(e.what());
    CHECK(e.kind() == ErrorKind::BadInput);
    CHECK(std::regex_search(std::string(e.what()), std::regex(pattern)));
  }
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

} // namespace

TEST_CASE("blocks file: written and read back identically", "[block][io]") {
  const io::BlocksFile f = two_blocks();
  const std::string text = io::format_blocks_file(f);
  const io::BlocksFile g = io::parse_blocks_file(text, "x");
  CHECK(io::format_blocks_file(g) == text);
  CHECK(g.vertices[2].point.y == 1.0 / 3.0); // doubles exact
  CHECK(std::signbit(g.vertices[0].point.z));
  CHECK(g.edges[1].t == f.edges[1].t);
  CHECK(g.blocks[1].sides[1].kind == io::BlockSideKind::point);
  CHECK(g.blocks[1].sides[1].vertex == 5);
  CHECK(g.interfaces[0].reversed);
  CHECK(g.interfaces[0].donor_begin == 4);
  CHECK(g.skipped[0].reason == "the face has 1 hole");
}

TEST_CASE("blocks file: the reader refuses what does not match the format", "[block][io]") {
  const std::string text = io::format_blocks_file(two_blocks());
  refused(replaced(text, "\"surfgrid-blocks\"", "\"surfgrid-grid\""),
          "x.blocks.json: is a grid file \\(.sgrid\\), where a blocks file");
  refused(replaced(text, "\"surfgrid-blocks\"", "\"surfgrid-block\""), "/format: format");
  refused(replaced(text, "\"version\": 1", "\"version\": 2"), "/version: unsupported version 2");
  refused(replaced(text, "\"edge\": 5", "\"edge\": 9"), "dangling edge id 9");
  refused(replaced(text, "\"vertex\": 5", "\"vertex\": 99"), "/vertex: dangling vertex id");
  refused(replaced(text, "\"ni\": 4", "\"ni\": 5"), "the side has 4 nodes, the block's ni is 5");
  refused(replaced(text, "\"to\": 4", "\"to\": 7"), "outside the edge's nodes 0..4");
  refused(replaced(text, "\"orientation\": \"reversed\"", "\"orientation\": \"same\""),
          "disagrees with the donor range");
  refused(replaced(text, "\"spacing\": 0.1", "\"spacing\": -1"), "spacing must be positive");
  refused(text.substr(0, text.size() / 2), "truncated");
}

TEST_CASE("blocks file: the writer refuses what the reader would", "[block][io]") {
  io::BlocksFile f = two_blocks();
  f.blocks[0].nj = 9;
  CHECK_THROWS_AS(io::format_blocks_file(f), Error);
}
