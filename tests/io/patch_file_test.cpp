// Tests of io/patch.h: the .nurbs.json round trip (bit-identical doubles), patch_hash, and every
// rejection the reader promises (docs/formats.md "Patch file").
#include "io_fixtures.h"
#include "surfgrid/core/error.h"
#include "surfgrid/io/patch.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

using Catch::Matchers::Contains;
using nlohmann::json;
using sg::test::same_bits;

namespace {

void check_same_curve(const sg::nurbs::BSplineCurve& a, const sg::nurbs::BSplineCurve& b) {
  CHECK(a.degree == b.degree);
  CHECK(a.periodic == b.periodic);
  CHECK(same_bits(a.knots, b.knots));
  CHECK(same_bits(a.weights, b.weights));
  REQUIRE(a.poles.size() == b.poles.size());
  for (size_t k = 0; k < a.poles.size(); ++k) {
    CHECK(same_bits(a.poles[k].x, b.poles[k].x));
    CHECK(same_bits(a.poles[k].y, b.poles[k].y));
    CHECK(same_bits(a.poles[k].z, b.poles[k].z));
  }
}

void check_same_file(const sg::io::PatchFile& a, const sg::io::PatchFile& b) {
  CHECK(a.units == b.units);
  CHECK(a.source_file == b.source_file);
  CHECK(a.source_sha256 == b.source_sha256);
  CHECK(a.generator == b.generator);
  REQUIRE(a.edges.size() == b.edges.size());
  for (size_t k = 0; k < a.edges.size(); ++k) {
    const sg::io::Edge &ea = a.edges[k], &eb = b.edges[k];
    CHECK(ea.id == eb.id);
    CHECK(ea.degenerate == eb.degenerate);
    CHECK(same_bits(ea.tolerance, eb.tolerance));
    CHECK(same_bits(ea.t_first, eb.t_first));
    CHECK(same_bits(ea.t_last, eb.t_last));
    REQUIRE(ea.curve.has_value() == eb.curve.has_value());
    if (ea.curve) check_same_curve(*ea.curve, *eb.curve);
  }
  REQUIRE(a.patches.size() == b.patches.size());
  for (size_t k = 0; k < a.patches.size(); ++k) {
    const sg::io::Patch &pa = a.patches[k], &pb = b.patches[k];
    CHECK(pa.id == pb.id);
    CHECK(pa.name == pb.name);
    CHECK(pa.source_type == pb.source_type);
    CHECK(pa.reversed == pb.reversed);
    CHECK(same_bits(pa.u_min, pb.u_min));
    CHECK(same_bits(pa.u_max, pb.u_max));
    CHECK(same_bits(pa.v_min, pb.v_min));
    CHECK(same_bits(pa.v_max, pb.v_max));
    const sg::nurbs::BSplineSurface &sa = pa.surface, &sb = pb.surface;
    CHECK(sa.degree_u == sb.degree_u);
    CHECK(sa.degree_v == sb.degree_v);
    CHECK(sa.poles_u == sb.poles_u);
    CHECK(sa.poles_v == sb.poles_v);
    CHECK(sa.periodic_u == sb.periodic_u);
    CHECK(sa.periodic_v == sb.periodic_v);
    CHECK(same_bits(sa.knots_u, sb.knots_u));
    CHECK(same_bits(sa.knots_v, sb.knots_v));
    CHECK(same_bits(sa.weights, sb.weights));
    REQUIRE(sa.poles.size() == sb.poles.size());
    for (size_t q = 0; q < sa.poles.size(); ++q) {
      CHECK(same_bits(sa.poles[q].x, sb.poles[q].x));
      CHECK(same_bits(sa.poles[q].y, sb.poles[q].y));
      CHECK(same_bits(sa.poles[q].z, sb.poles[q].z));
    }
    REQUIRE(pa.loops.size() == pb.loops.size());
    for (size_t l = 0; l < pa.loops.size(); ++l) {
      CHECK(pa.loops[l].outer == pb.loops[l].outer);
      REQUIRE(pa.loops[l].edges.size() == pb.loops[l].edges.size());
      for (size_t e = 0; e < pa.loops[l].edges.size(); ++e) {
        const sg::io::EdgeUse &ua = pa.loops[l].edges[e], &ub = pb.loops[l].edges[e];
        CHECK(ua.edge_id == ub.edge_id);
        CHECK(same_bits(ua.t_first, ub.t_first));
        CHECK(same_bits(ua.t_last, ub.t_last));
        CHECK(ua.reversed == ub.reversed);
        CHECK(ua.seam == ub.seam);
        check_same_curve(ua.pcurve, ub.pcurve);
      }
    }
  }
}

// The sample file as a JSON value the tests can damage.
json sample_json() {
  return json::parse(sg::io::format_patch_file(sg::test::sample_patch_file()));
}

void require_rejected(const std::string& text, const std::string& place,
                      const std::string& reason_part) {
  try {
    sg::io::parse_patch_file(text, "t.nurbs.json");
  } catch (const sg::Error& e) {
    CHECK(e.kind() == sg::ErrorKind::BadInput);
    CHECK(e.file() == "t.nurbs.json");
    CHECK(e.place() == place);
    CHECK_THAT(e.reason(), Contains(reason_part));
    CHECK_THAT(std::string(e.what()), Contains("t.nurbs.json: "));
    return;
  }
  FAIL("accepted a bad patch file, expected '" << reason_part << "' at " << place);
}

void require_rejected(const json& j, const std::string& place, const std::string& reason_part) {
  require_rejected(j.dump(), place, reason_part);
}

} // namespace

TEST_CASE("write_patch_file / read_patch_file round trip is bit-identical", "[io]") {
  sg::test::TempDir dir;
  const sg::io::PatchFile original = sg::test::sample_patch_file(7);
  const std::string path = dir.file("a.nurbs.json");
  sg::io::write_patch_file(original, path);
  const sg::io::PatchFile back = sg::io::read_patch_file(path);
  check_same_file(original, back);
  // Writing what we read gives the same bytes.
  const std::string path2 = dir.file("b.nurbs.json");
  sg::io::write_patch_file(back, path2);
  CHECK(sg::test::read_file(path) == sg::test::read_file(path2));
}

TEST_CASE("format_patch_file round-trips thousands of awkward doubles bit for bit", "[io]") {
  // Poles carry subnormals, -0.0, 0.1-style decimals, extremes and random bit patterns.
  const std::vector<double> values = sg::test::awkward_doubles(3 * 2000, 99);
  sg::io::PatchFile f;
  sg::io::Patch p;
  p.id = 1;
  p.surface.degree_u = p.surface.degree_v = 1;
  p.surface.poles_u = 50;
  p.surface.poles_v = 40;
  for (int k = 0; k < 52; ++k) p.surface.knots_u.push_back(k < 2 ? 0.0 : k > 49 ? 1.0 : k / 51.0);
  for (int k = 0; k < 42; ++k) p.surface.knots_v.push_back(k < 2 ? 0.0 : k > 39 ? 1.0 : k / 41.0);
  for (size_t k = 0; k < 2000; ++k)
    p.surface.poles.push_back({values[3 * k], values[3 * k + 1], values[3 * k + 2]});
  p.u_max = p.v_max = 1;
  f.patches.push_back(p);
  const sg::io::PatchFile back = sg::io::parse_patch_file(sg::io::format_patch_file(f), "mem");
  check_same_file(f, back);
  // -0.0 keeps its sign.
  CHECK(std::signbit(back.patches[0].surface.poles[1].z)); // values[5] == -0.0
}

TEST_CASE("write_patch_file refuses NaN and Inf and leaves no file", "[io]") {
  sg::test::TempDir dir;
  const std::string path = dir.file("nan.nurbs.json");
  sg::io::PatchFile f = sg::test::sample_patch_file();
  f.patches[0].surface.poles[3].y = std::numeric_limits<double>::quiet_NaN();
  try {
    sg::io::write_patch_file(f, path);
    FAIL("wrote NaN");
  } catch (const sg::Error& e) {
    CHECK(e.kind() == sg::ErrorKind::Output);
    CHECK(e.file() == path);
    CHECK(e.place() == "/patches/0/surface/poles/10");
    CHECK_THAT(e.reason(), Contains("not finite"));
  }
  CHECK_FALSE(sg::test::file_exists(path));

  f = sg::test::sample_patch_file();
  f.edges[1].tolerance = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(sg::io::write_patch_file(f, path), sg::Error);
  CHECK_FALSE(sg::test::file_exists(path));

  f = sg::test::sample_patch_file();
  f.patches[0].loops[0].edges[2].pcurve.poles[1].z = 1; // a pcurve is 2D
  try {
    sg::io::write_patch_file(f, path);
    FAIL("wrote a 3D pcurve");
  } catch (const sg::Error& e) {
    CHECK(e.kind() == sg::ErrorKind::Output);
    CHECK(e.file() == path);
    CHECK(e.place() == "/patches/0/loops/0/edges/2/pcurve/poles/2");
    CHECK_THAT(e.reason(), Contains("z != 0"));
  }
  CHECK_FALSE(sg::test::file_exists(path));
}

TEST_CASE("patch_hash is stable across write and read and sees one ulp", "[io]") {
  sg::test::TempDir dir;
  const sg::io::PatchFile f = sg::test::sample_patch_file(3);
  sg::io::write_patch_file(f, dir.file("h.nurbs.json"));
  const sg::io::PatchFile back = sg::io::read_patch_file(dir.file("h.nurbs.json"));
  const std::string h = sg::io::patch_hash(f.patches[0]);
  CHECK(h.size() == 64);
  CHECK(sg::io::patch_hash(back.patches[0]) == h);
  CHECK(sg::io::patch_hash(f.patches[1]) != h);

  sg::io::Patch p = f.patches[0];
  p.surface.poles[7].x = std::nextafter(p.surface.poles[7].x, 1e300);
  CHECK(sg::io::patch_hash(p) != h);
  p = f.patches[0];
  p.v_max = std::nextafter(p.v_max, 0.0);
  CHECK(sg::io::patch_hash(p) != h);
  p = f.patches[0];
  p.loops[1].edges[0].pcurve.poles[1].y += 1e-9;
  CHECK(sg::io::patch_hash(p) != h);
  p = f.patches[0];
  p.loops[0].edges[1].seam = false;
  CHECK(sg::io::patch_hash(p) != h);
  // Name and source type are not geometry.
  p = f.patches[0];
  p.name = "renamed";
  p.source_type = "other";
  CHECK(sg::io::patch_hash(p) == h);
}

TEST_CASE("PatchFile find_patch and find_edge", "[io]") {
  const sg::io::PatchFile f = sg::test::sample_patch_file();
  REQUIRE(f.find_patch(2) != nullptr);
  CHECK(f.find_patch(2)->name == "plane");
  CHECK(f.find_patch(9) == nullptr);
  REQUIRE(f.find_edge(3) != nullptr);
  CHECK(f.find_edge(3)->degenerate);
  CHECK_FALSE(f.find_edge(3)->curve.has_value());
  CHECK(f.find_edge(0) == nullptr);
}

TEST_CASE("read_patch_file names a missing file", "[io]") {
  try {
    sg::io::read_patch_file("/nonexistent/x.nurbs.json");
    FAIL("read a missing file");
  } catch (const sg::Error& e) {
    CHECK(e.kind() == sg::ErrorKind::BadInput);
    CHECK(e.file() == "/nonexistent/x.nurbs.json");
    CHECK_THAT(e.reason(), Contains("cannot open"));
  }
}

TEST_CASE("read_patch_file rejects a truncated file", "[io]") {
  const std::string text = sg::io::format_patch_file(sg::test::sample_patch_file());
  for (size_t cut : {text.size() - 2, text.size() / 2, size_t(1)}) {
    CAPTURE(cut);
    try {
      sg::io::parse_patch_file(text.substr(0, cut), "t.nurbs.json");
      FAIL("accepted a truncated file");
    } catch (const sg::Error& e) {
      CHECK(e.kind() == sg::ErrorKind::BadInput);
      CHECK_THAT(e.reason(), Contains("truncated"));
      CHECK_THAT(e.place(), Contains("line "));
    }
  }
  require_rejected(std::string(), "line 1, column 1", "truncated");
}

TEST_CASE("read_patch_file rejects what is not JSON", "[io]") {
  try {
    sg::io::parse_patch_file("{\"format\": \"surfgrid-nurbs\",\n  oops }", "t.nurbs.json");
    FAIL("accepted bad JSON");
  } catch (const sg::Error& e) {
    CHECK_THAT(e.reason(), Contains("not valid JSON"));
    CHECK_THAT(e.place(), Contains("line 2"));
  }
  require_rejected(json::array({1, 2}), "/", "expected an object");
}

TEST_CASE("read_patch_file rejects a wrong format name or version", "[io]") {
  json j = sample_json();
  j["format"] = "surfgrid-grid"; // recognised: the message says what the file is
  require_rejected(j, "", "is a grid file (.sgrid), where a patch file (.nurbs.json) is expected");
  j["format"] = "surfgrid-nurb";
  require_rejected(j, "/format", "is not \"surfgrid-nurbs\"");
  j = sample_json();
  j.erase("format");
  require_rejected(j, "/", "missing member \"format\"");
  j = sample_json();
  j["version"] = 2;
  require_rejected(j, "/version", "unsupported version 2");
  j["version"] = 0;
  require_rejected(j, "/version", "unsupported version 0");
  j["version"] = 1.0;
  require_rejected(j, "/version", "expected an integer");
  j["version"] = "1";
  require_rejected(j, "/version", "expected an integer");
}

TEST_CASE("read_patch_file rejects wrong array lengths", "[io]") {
  json j = sample_json();
  j["patches"][0]["surface"]["poles"].erase(0);
  require_rejected(j, "/patches/0/surface/poles", "59 numbers, expected 60");
  j = sample_json();
  j["patches"][0]["surface"]["knots_u"].push_back(1.0);
  require_rejected(j, "/patches/0/surface/knots_u", "10 numbers, expected 9");
  j = sample_json();
  j["patches"][0]["surface"]["weights"].erase(3);
  require_rejected(j, "/patches/0/surface/weights", "19 numbers, expected 20");
  j = sample_json();
  j["patches"][0]["surface"]["poles_v"] = 5; // the counts disagree with the arrays
  require_rejected(j, "/patches/0/surface/knots_v", "expected 8");
  j = sample_json();
  j["patches"][0]["loops"][0]["edges"][1]["pcurve"]["poles"].push_back(0.5);
  require_rejected(j, "/patches/0/loops/0/edges/1/pcurve/poles", "not a multiple of 2");
  j = sample_json();
  j["edges"][0]["curve"]["knots"].erase(0);
  require_rejected(j, "/edges/0/curve/knots", "8 numbers, expected 9");
}

TEST_CASE("read_patch_file rejects NaN, Inf and null", "[io]") {
  json j = sample_json();
  j["patches"][0]["surface"]["poles"][3] = nullptr; // what a JSON writer makes of NaN
  require_rejected(j, "/patches/0/surface/poles/3", "null where a number is expected");
  j = sample_json();
  j["patches"][0]["domain"]["u_max"] = nullptr;
  require_rejected(j, "/patches/0/domain/u_max", "null");
  j = sample_json();
  j["edges"][1]["tolerance"] = "NaN";
  require_rejected(j, "/edges/1/tolerance", "expected a number, found a string");
  // An overflowing literal would read as Inf.
  std::string text = sample_json().dump();
  const size_t at = text.find("\"tolerance\":") + 12;
  text.replace(at, text.find(',', at) - at, "1e999");
  try {
    sg::io::parse_patch_file(text, "t.nurbs.json");
    FAIL("accepted 1e999");
  } catch (const sg::Error& e) {
    CHECK(e.kind() == sg::ErrorKind::BadInput);
    CHECK_THAT(e.reason(), Contains("1e999"));
  }
}

TEST_CASE("read_patch_file rejects knots out of order via nurbs::validate", "[io]") {
  json j = sample_json();
  auto& knots = j["patches"][0]["surface"]["knots_v"];
  std::swap(knots[3], knots[4]); // 1/3 after 0.7
  require_rejected(j, "/patches/0/surface", "knots in v decrease at index 4");
  j = sample_json();
  j["patches"][0]["loops"][1]["edges"][0]["pcurve"]["knots"][1] = 0.5; // 0, 0.5, 1, 1 -> fine
  j["patches"][0]["loops"][1]["edges"][0]["pcurve"]["knots"][2] = 0.25;
  require_rejected(j, "/patches/0/loops/1/edges/0/pcurve", "decrease at index 2");
  j = sample_json();
  j["patches"][0]["surface"]["weights"][2] = -1.0;
  require_rejected(j, "/patches/0/surface", "weight 2 is not finite and positive");
  j = sample_json();
  j["patches"][0]["surface"]["degree_u"] = 0;
  require_rejected(j, "/patches/0/surface/degree_u", "< 1");
}

TEST_CASE("read_patch_file rejects dangling and duplicate ids", "[io]") {
  json j = sample_json();
  j["patches"][0]["loops"][0]["edges"][2]["edge"] = 42;
  require_rejected(j, "/patches/0/loops/0/edges/2/edge", "dangling edge id 42");
  j = sample_json();
  j["edges"][4]["id"] = 1;
  require_rejected(j, "/edges/4/id", "duplicate edge id 1");
  j = sample_json();
  j["patches"][1]["id"] = 1;
  require_rejected(j, "/patches/1/id", "duplicate patch id 1");
  j = sample_json();
  j["edges"][0].erase("curve");
  require_rejected(j, "/edges/0", "only a degenerate edge");
}

TEST_CASE("read_patch_file rejects missing members and wrong types", "[io]") {
  json j = sample_json();
  j["patches"][0].erase("domain");
  require_rejected(j, "/patches/0", "missing member \"domain\"");
  j = sample_json();
  j["patches"][0]["domain"]["v_min"] = 0.7;
  require_rejected(j, "/patches/0/domain", "v_min >= v_max");
  j = sample_json();
  j["patches"][0]["surface"]["periodic_u"] = 1;
  require_rejected(j, "/patches/0/surface/periodic_u", "expected true or false");
  j = sample_json();
  j["patches"] = json::object();
  require_rejected(j, "/patches", "expected an array");
  j = sample_json();
  j["patches"][0]["loops"][0]["edges"] = json::array();
  require_rejected(j, "/patches/0/loops/0/edges", "at least one edge use");
}

TEST_CASE("read_patch_file accepts minimal files and ignores unknown members", "[io]") {
  json j = sample_json();
  j.erase("edges");
  j.erase("source");
  j.erase("generator");
  j["patches"].erase(0);
  j["patches"][0].erase("loops");
  j["patches"][0].erase("name");
  j["future_member"] = {1, 2, 3};
  const sg::io::PatchFile f = sg::io::parse_patch_file(j.dump(), "t.nurbs.json");
  REQUIRE(f.patches.size() == 1);
  CHECK(f.patches[0].id == 2);
  CHECK(f.patches[0].loops.empty());
  CHECK(f.edges.empty());
  CHECK(f.source_file.empty());
}
