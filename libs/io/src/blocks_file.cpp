// The blocks file (.blocks.json): docs/formats.md "Blocks file".
//
// Written like the patch file (ordered JSON, checked by the reader's own code before it is
// printed, doubles printed to round-trip exactly), read with the same typed accessors.
#include "surfgrid/io/blocks.h"

#include "find_by_id.h"
#include "surfgrid/io/file_kind.h"
#include "surfgrid/io/grid.h"

#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/read_bytes.h"

#include "json_support.h"

#include <cstdlib>
#include <map>
#include <set>

namespace sg::io {
namespace {

using json_support::Json;

constexpr const char* kFormatName = "surfgrid-blocks";
constexpr int kVersion = 1;

int side_index(const std::string& name) {
  for (int k = 0; k < 4; ++k)
    if (name == side_name(Side(k))) return k;
  return -1;
}

class Reader : public json_support::JsonReader {
public:
  using JsonReader::JsonReader;

  int side_at(const Json& obj, const char* key, const std::string& place) const {
    const std::string name = string_at(obj, key, place);
    const int k = side_index(name);
    if (k < 0) fail(place + "/" + key, "unknown side \"" + name + "\" (imin, imax, jmin, jmax)");
    return k;
  }

  BlockEdge edge(const Json& j, const std::string& place, const std::set<int>& vertices) const {
    BlockEdge e;
    e.id = integer_at(j, "id", place);
    if (e.id < 1) fail(place + "/id", "edge id " + std::to_string(e.id) + " < 1");
    const Json& v = array(member(j, "vertices", place), place + "/vertices");
    if (v.size() != 2) fail(place + "/vertices", "expected [start, end] vertex ids");
    e.start_vertex = integer(v[0], place + "/vertices/0");
    e.end_vertex = integer(v[1], place + "/vertices/1");
    for (int k = 0; k < 2; ++k)
      if (!vertices.count(k ? e.end_vertex : e.start_vertex))
        fail(place + "/vertices/" + std::to_string(k), "dangling vertex id");
    e.length = number_at(j, "length", place);
    if (e.length < 0) fail(place + "/length", "negative length");
    e.distribution = string_at(j, "distribution", place);
    e.t = numbers(member(j, "t", place), place + "/t", -1, "");
    if (e.t.size() < 2) fail(place + "/t", "an edge needs at least 2 nodes");
    for (size_t k = 1; k < e.t.size(); ++k)
      if (!(e.t[k] > e.t[k - 1]))
        fail(place + "/t/" + std::to_string(k), "node parameters must increase strictly");
    const Json& b = array(member(j, "breaks", place), place + "/breaks");
    for (size_t k = 0; k < b.size(); ++k) e.breaks.push_back(integer(b[k], place + "/breaks"));
    if (e.breaks.size() < 2 || e.breaks.front() != 0 || e.breaks.back() != e.cells())
      fail(place + "/breaks", "must start at node 0 and end at the last node");
    for (size_t k = 1; k < e.breaks.size(); ++k)
      if (e.breaks[k] <= e.breaks[k - 1]) fail(place + "/breaks", "breaks must increase");
    if (const Json* c = optional_member(j, "cut", place)) {
      const std::string here = place + "/cut";
      e.cut = true;
      e.cut_patch = integer_at(*c, "patch", here);
      const std::vector<double> a = numbers(member(*c, "from", here), here + "/from", 2, "u, v");
      const std::vector<double> b = numbers(member(*c, "to", here), here + "/to", 2, "u, v");
      e.cut_from = {a[0], a[1], 0}, e.cut_to = {b[0], b[1], 0};
      if (e.t.front() < 0 || e.t.back() > 1) fail(place + "/t", "a cut's parameters lie in [0, 1]");
    }
    return e;
  }

  BlockSide side(const Json& j, const std::string& place,
                 const std::map<int, const BlockEdge*>& edges,
                 const std::set<int>& vertices) const {
    BlockSide s;
    const std::string kind = string_at(j, "kind", place);
    if (kind == "point") {
      s.kind = BlockSideKind::point;
      s.vertex = integer_at(j, "vertex", place);
      if (!vertices.count(s.vertex)) fail(place + "/vertex", "dangling vertex id");
      return s;
    }
    if (kind != "edges") fail(place + "/kind", "unknown side kind \"" + kind + "\" (edges, point)");
    const Json& segs = array(member(j, "segments", place), place + "/segments");
    if (segs.empty()) fail(place + "/segments", "a side of kind \"edges\" needs a segment");
    for (size_t k = 0; k < segs.size(); ++k) {
      const std::string here = place + "/segments/" + std::to_string(k);
      BlockSegment g;
      g.loop = integer_at(segs[k], "loop", here);
      g.use = integer_at(segs[k], "use", here);
      g.edge = integer_at(segs[k], "edge", here);
      const auto it = edges.find(g.edge);
      if (it == edges.end()) fail(here + "/edge", "dangling edge id " + std::to_string(g.edge));
      if (it->second->cut ? (g.loop != -1 || g.use != -1) : (g.loop < 0 || g.use < 0))
        fail(here, "loop and use must be -1 on a cut and >= 0 on a CAD edge");
      g.from = integer_at(segs[k], "from", here);
      g.to = integer_at(segs[k], "to", here);
      const int last = it->second->cells();
      if (g.from < 0 || g.from > last || g.to < 0 || g.to > last || g.from == g.to)
        fail(here, "node range " + std::to_string(g.from) + ".." + std::to_string(g.to) +
                       " is empty or outside the edge's nodes 0.." + std::to_string(last));
      s.segments.push_back(g);
    }
    return s;
  }

  Block block(const Json& j, const std::string& place, const std::map<int, const BlockEdge*>& edges,
              const std::set<int>& vertices) const {
    Block b;
    b.id = integer_at(j, "id", place);
    if (b.id < 1) fail(place + "/id", "block id " + std::to_string(b.id) + " < 1");
    b.name = string_at(j, "name", place);
    b.patch = integer_at(j, "patch", place);
    b.ni = integer_at(j, "ni", place);
    b.nj = integer_at(j, "nj", place);
    if (b.ni < 2 || b.nj < 2) fail(place, "ni and nj must be at least 2");
    b.periodic_i = boolean_at(j, "periodic_i", place);
    b.periodic_j = boolean_at(j, "periodic_j", place);
    const Json& sides = array(member(j, "sides", place), place + "/sides");
    if (sides.size() != 4) fail(place + "/sides", "expected 4 sides (imin, imax, jmin, jmax)");
    for (int k = 0; k < 4; ++k) {
      const std::string here = place + "/sides/" + std::to_string(k);
      b.sides[k] = side(sides[k], here, edges, vertices);
      const int want = k < 2 ? b.nj : b.ni, have = b.sides[k].nodes();
      if (have != 0 && have != want)
        fail(here, "the side has " + std::to_string(have) + " nodes, the block's " +
                       (k < 2 ? "nj" : "ni") + " is " + std::to_string(want));
    }
    return b;
  }

  void range(const Json& j, const char* b, const char* e, const std::string& place,
             const Block& block, int side, int& begin, int& end) const {
    begin = integer_at(j, b, place);
    end = integer_at(j, e, place);
    const int n = side < 2 ? block.nj : block.ni;
    if (begin < 0 || end < 0 || begin >= n || end >= n || begin == end)
      fail(place, std::string("node range ") + b + ".." + e + " outside the side's 0.." +
                      std::to_string(n - 1) + " or empty");
  }

  const Block& block_of(const Json& j, const char* key, const std::string& place,
                        const std::map<int, const Block*>& blocks) const {
    const int id = integer_at(j, key, place);
    const auto it = blocks.find(id);
    if (it == blocks.end()) fail(place + "/" + key, "dangling block id " + std::to_string(id));
    return *it->second;
  }

  BlockInterface interface(const Json& j, const std::string& place,
                           const std::map<int, const Block*>& blocks) const {
    BlockInterface f;
    const Block& a = block_of(j, "block", place, blocks);
    const Block& d = block_of(j, "donor", place, blocks);
    f.block = a.id, f.donor = d.id;
    f.side = side_at(j, "side", place);
    f.donor_side = side_at(j, "donor_side", place);
    range(j, "begin", "end", place, a, f.side, f.begin, f.end);
    range(j, "donor_begin", "donor_end", place, d, f.donor_side, f.donor_begin, f.donor_end);
    if (f.begin > f.end) fail(place, "begin must be below end (the donor range may run down)");
    if (std::abs(f.end - f.begin) != std::abs(f.donor_end - f.donor_begin))
      fail(place, "the two node ranges differ in length");
    const std::string o = string_at(j, "orientation", place);
    if (o != "same" && o != "reversed")
      fail(place + "/orientation", "unknown orientation \"" + o + "\" (same, reversed)");
    f.reversed = o == "reversed";
    if (f.reversed != (f.donor_begin > f.donor_end))
      fail(place + "/orientation", "disagrees with the donor range's direction");
    f.edge = integer_at(j, "edge", place);
    return f;
  }

  BlocksFile file(const Json& root) const {
    expect_object(root, "");
    const std::string format = string(member(root, "format", ""), "/format");
    if (format != kFormatName)
      fail("/format", "format \"" + format + "\" is not \"" + kFormatName + "\"");
    const int version = integer(member(root, "version", ""), "/version");
    if (version != kVersion)
      fail("/version", "unsupported version " + std::to_string(version) + " (this reader reads " +
                           std::to_string(kVersion) + ")");
    BlocksFile f;
    const Json& pf = member(root, "patch_file", "");
    f.patch_file = string_at(pf, "name", "/patch_file");
    f.patch_sha256 = string_at(pf, "sha256", "/patch_file");
    f.units = string_at(root, "units", "");
    if (f.units.empty()) fail("/units", "empty units");
    f.generator = string_at(root, "generator", "", std::string());
    const Json& o = member(root, "options", "");
    f.spacing = number_at(o, "spacing", "/options");
    if (!(f.spacing > 0)) fail("/options/spacing", "the spacing must be positive");
    f.min_cells = integer_at(o, "min_cells", "/options");
    f.max_turn = number_at(o, "max_turn", "/options");
    f.corner_angle = number_at(o, "corner_angle", "/options");

    std::set<int> vertex_ids;
    const Json& vs = array(member(root, "vertices", ""), "/vertices");
    for (size_t k = 0; k < vs.size(); ++k) {
      const std::string here = "/vertices/" + std::to_string(k);
      BlockVertex v;
      v.id = integer_at(vs[k], "id", here);
      const std::vector<double> p =
          numbers(member(vs[k], "point", here), here + "/point", 3, "x, y, z");
      v.point = {p[0], p[1], p[2]};
      if (!vertex_ids.insert(v.id).second) fail(here + "/id", "duplicate vertex id");
      f.vertices.push_back(v);
    }
    const Json& es = array(member(root, "edges", ""), "/edges");
    for (size_t k = 0; k < es.size(); ++k)
      f.edges.push_back(edge(es[k], "/edges/" + std::to_string(k), vertex_ids));
    std::map<int, const BlockEdge*> edges;
    for (size_t k = 0; k < f.edges.size(); ++k)
      if (!edges.emplace(f.edges[k].id, &f.edges[k]).second)
        fail("/edges/" + std::to_string(k) + "/id", "duplicate edge id");
    const Json& bs = array(member(root, "blocks", ""), "/blocks");
    for (size_t k = 0; k < bs.size(); ++k)
      f.blocks.push_back(block(bs[k], "/blocks/" + std::to_string(k), edges, vertex_ids));
    std::map<int, const Block*> blocks;
    for (size_t k = 0; k < f.blocks.size(); ++k)
      if (!blocks.emplace(f.blocks[k].id, &f.blocks[k]).second)
        fail("/blocks/" + std::to_string(k) + "/id", "duplicate block id");
    const Json& is = array(member(root, "interfaces", ""), "/interfaces");
    for (size_t k = 0; k < is.size(); ++k)
      f.interfaces.push_back(interface(is[k], "/interfaces/" + std::to_string(k), blocks));
    const Json& fs = array(member(root, "free_sides", ""), "/free_sides");
    for (size_t k = 0; k < fs.size(); ++k) {
      const std::string here = "/free_sides/" + std::to_string(k);
      BlockFreeSide s;
      const Block& b = block_of(fs[k], "block", here, blocks);
      s.block = b.id;
      s.side = side_at(fs[k], "side", here);
      range(fs[k], "begin", "end", here, b, s.side, s.begin, s.end);
      if (s.begin > s.end) fail(here, "begin must be below end");
      s.edge = integer_at(fs[k], "edge", here);
      f.free_sides.push_back(s);
    }
    if (const Json* sk = optional_member(root, "skipped", "")) {
      array(*sk, "/skipped");
      for (size_t k = 0; k < sk->size(); ++k) {
        const std::string here = "/skipped/" + std::to_string(k);
        f.skipped.push_back(
            {integer_at((*sk)[k], "patch", here), string_at((*sk)[k], "reason", here)});
      }
    }
    return f;
  }
};

Json file_json(const BlocksFile& f) {
  Json root;
  root["format"] = kFormatName;
  root["version"] = kVersion;
  root["patch_file"] = {{"name", f.patch_file}, {"sha256", f.patch_sha256}};
  root["units"] = f.units;
  root["generator"] = f.generator;
  root["options"] = {{"spacing", f.spacing},
                     {"min_cells", f.min_cells},
                     {"max_turn", f.max_turn},
                     {"corner_angle", f.corner_angle}};
  Json vertices = Json::array();
  for (const BlockVertex& v : f.vertices)
    vertices.push_back({{"id", v.id}, {"point", {v.point.x, v.point.y, v.point.z}}});
  root["vertices"] = std::move(vertices);
  Json edges = Json::array();
  for (const BlockEdge& e : f.edges) {
    Json j;
    j["id"] = e.id;
    j["vertices"] = {e.start_vertex, e.end_vertex};
    j["length"] = e.length;
    j["cells"] = e.cells();
    j["distribution"] = e.distribution;
    j["breaks"] = e.breaks;
    if (e.cut)
      j["cut"] = {{"patch", e.cut_patch},
                  {"from", {e.cut_from.x, e.cut_from.y}},
                  {"to", {e.cut_to.x, e.cut_to.y}}};
    j["t"] = e.t;
    edges.push_back(std::move(j));
  }
  root["edges"] = std::move(edges);
  Json blocks = Json::array();
  for (const Block& b : f.blocks) {
    Json j;
    j["id"] = b.id;
    j["name"] = b.name;
    j["patch"] = b.patch;
    j["ni"] = b.ni;
    j["nj"] = b.nj;
    j["periodic_i"] = b.periodic_i;
    j["periodic_j"] = b.periodic_j;
    Json sides = Json::array();
    for (int k = 0; k < 4; ++k) {
      const BlockSide& s = b.sides[k];
      Json sj;
      sj["side"] = side_name(Side(k));
      if (s.kind == BlockSideKind::point) {
        sj["kind"] = "point";
        sj["vertex"] = s.vertex;
      } else {
        sj["kind"] = "edges";
        Json segs = Json::array();
        for (const BlockSegment& g : s.segments)
          segs.push_back(
              {{"loop", g.loop}, {"use", g.use}, {"edge", g.edge}, {"from", g.from}, {"to", g.to}});
        sj["segments"] = std::move(segs);
      }
      sides.push_back(std::move(sj));
    }
    j["sides"] = std::move(sides);
    blocks.push_back(std::move(j));
  }
  root["blocks"] = std::move(blocks);
  Json interfaces = Json::array();
  for (const BlockInterface& i : f.interfaces)
    interfaces.push_back({{"block", i.block},
                          {"side", side_name(Side(i.side))},
                          {"begin", i.begin},
                          {"end", i.end},
                          {"donor", i.donor},
                          {"donor_side", side_name(Side(i.donor_side))},
                          {"donor_begin", i.donor_begin},
                          {"donor_end", i.donor_end},
                          {"orientation", i.reversed ? "reversed" : "same"},
                          {"edge", i.edge}});
  root["interfaces"] = std::move(interfaces);
  Json free_sides = Json::array();
  for (const BlockFreeSide& s : f.free_sides)
    free_sides.push_back({{"block", s.block},
                          {"side", side_name(Side(s.side))},
                          {"begin", s.begin},
                          {"end", s.end},
                          {"edge", s.edge}});
  root["free_sides"] = std::move(free_sides);
  Json skipped = Json::array();
  for (const BlockSkipped& s : f.skipped)
    skipped.push_back({{"patch", s.patch}, {"reason", s.reason}});
  root["skipped"] = std::move(skipped);
  return root;
}

} // namespace

int BlockSide::nodes() const {
  if (kind == BlockSideKind::point) return 0;
  int n = 1;
  for (const BlockSegment& g : segments) n += std::abs(g.to - g.from);
  return n;
}

const Block* BlocksFile::find_block(int id) const {
  return find_by_id(blocks, id);
}
const BlockEdge* BlocksFile::find_edge(int id) const {
  return find_by_id(edges, id);
}
const BlockVertex* BlocksFile::find_vertex(int id) const {
  return find_by_id(vertices, id);
}

BlocksFile parse_blocks_file(const std::string& text, const std::string& path_for_messages) {
  expect_file_kind(path_for_messages, text, FileKind::blocks);
  const Json root = json_support::parse_document(text, path_for_messages);
  return Reader(path_for_messages).file(root);
}

BlocksFile read_blocks_file(const std::string& path) {
  return parse_blocks_file(read_file_bytes(path), path);
}

std::string format_blocks_file(const BlocksFile& file) {
  const Json root = file_json(file);
  try {
    Reader("").file(root); // never write what we would refuse to read
  } catch (const Error& e) {
    throw Error(ErrorKind::Output, "", e.place(), "refusing to write: " + e.reason());
  }
  std::string out;
  json_support::print(root, out, 0);
  out += "\n";
  return out;
}

void write_blocks_file(const BlocksFile& file, const std::string& path) {
  std::string text;
  try {
    text = format_blocks_file(file);
  } catch (const Error& e) {
    throw Error(e.kind(), path, e.place(), e.reason());
  }
  write_file_atomically(path, [&](std::ostream& os) { os << text; });
}

} // namespace sg::io
