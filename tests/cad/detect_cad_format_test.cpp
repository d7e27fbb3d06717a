#include "surfgrid/cad/detect_cad_format.h"
#include "surfgrid/cad/face_selection.h"
#include "surfgrid/cad/repair_iges_columns.h"
#include "surfgrid/core/error.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <sstream>

using namespace sg;
using cad::DetectedFormat;

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The parameter tokens of the P section, in order, with the records' layout removed.
std::vector<std::string> p_tokens(const std::string& text) {
  std::string joined;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line))
    if (line.size() >= 73 && line[72] == 'P') joined += line.substr(0, 65);
  std::vector<std::string> tokens;
  std::string token;
  for (char c : joined) {
    if (c == ',' || c == ';') {
      tokens.push_back(token);
      token.clear();
    } else if (c != ' ') {
      token += c;
    }
  }
  return tokens;
}
} // namespace

TEST_CASE("detect_cad_format tells STEP from IGES by content", "[cad]") {
  CHECK(cad::detect_cad_format(slurp(test::shared_path("cad/screw_occt.stp"))) ==
        DetectedFormat::step);
  CHECK(cad::detect_cad_format(slurp(test::shared_path("cad/lowercase_end.stp"))) ==
        DetectedFormat::step);
  CHECK(cad::detect_cad_format(slurp(test::shared_path("cad/hammer_occt.igs"))) ==
        DetectedFormat::iges);
  CHECK(cad::detect_cad_format(slurp(test::shared_path("cad/disc_nonewline.igs"))) ==
        DetectedFormat::iges);
  CHECK(cad::detect_cad_format("\xEF\xBB\xBF  iso-10303-21;\n") == DetectedFormat::step);
  CHECK(cad::detect_cad_format(std::string("ab\0cd", 5)) == DetectedFormat::binary);
  CHECK(cad::detect_cad_format("solid cube\nfacet normal 0 0 1\n") == DetectedFormat::unknown);
  CHECK(cad::detect_cad_format("") == DetectedFormat::unknown);
}

TEST_CASE("repair_iges_columns re-wraps the pyGeo files to the tokens of the fixed copies",
          "[cad]") {
  for (const std::string stem : {"wing_c172", "blade", "bwb"}) {
    INFO(stem);
    const std::string broken = slurp(test::shared_path("cad/" + stem + "_pygeo.igs"));
    const std::string fixed = slurp(test::shared_path("cad/" + stem + "_pygeo_fixed.igs"));
    CHECK(cad::iges_has_column65_data(broken));
    CHECK(!cad::iges_has_column65_data(fixed));
    const auto repaired = cad::repair_iges_columns(broken);
    REQUIRE(repaired);
    CHECK(!cad::iges_has_column65_data(*repaired));
    CHECK(p_tokens(*repaired) == p_tokens(fixed));
    // Every record 80 columns, sequence numbers consecutive per section.
    std::stringstream ss(*repaired);
    std::string line;
    std::map<char, int> seq;
    while (std::getline(ss, line)) {
      REQUIRE(line.size() == 80);
      CHECK(std::stoi(line.substr(73)) == ++seq[line[72]]);
    }
    CHECK(seq['T'] == 1);
  }
  CHECK(!cad::repair_iges_columns(slurp(test::shared_path("cad/hammer_occt.igs"))));
}

TEST_CASE("parse_face_selection reads ids and ranges", "[cad]") {
  CHECK(cad::parse_face_selection("1,4-7") == std::vector<int>{1, 4, 5, 6, 7});
  CHECK(cad::parse_face_selection(" 3 , 2,3 ") == std::vector<int>{2, 3});
  CHECK(cad::parse_face_selection("5-5") == std::vector<int>{5});
  for (const char* bad : {"", "0", "1,,2", "7-4", "a", "1-", "-3", "1.5"}) {
    INFO(bad);
    CHECK_THROWS_AS(cad::parse_face_selection(bad), Error);
  }
}

TEST_CASE("checked_face_ids defaults to every face and names the first missing one", "[cad]") {
  CHECK(cad::checked_face_ids("m.stp", {}, 3) == std::vector<int>{1, 2, 3});
  CHECK(cad::checked_face_ids("m.stp", {3, 1}, 3) == std::vector<int>{3, 1});
  CHECK(cad::checked_face_ids("m.stp", {}, 0).empty());
  try {
    cad::checked_face_ids("m.stp", {2, 5, 0}, 4);
    FAIL("face 5 of 4 accepted");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::BadInput);
    CHECK(e.file() == "m.stp");
    CHECK(e.reason() == "face 5 does not exist (the model has 4 faces)");
  }
  CHECK_THROWS_AS(cad::checked_face_ids("m.stp", {0}, 4), Error);
}
