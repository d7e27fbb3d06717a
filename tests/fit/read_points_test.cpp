#include "surfgrid/core/error.h"
#include "surfgrid/fit/read_points.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <fstream>

using namespace sg;
using namespace sg::fit;

namespace {
ErrorKind kind_of(const std::function<void()>& f, std::string* what = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (what) *what = e.what();
    return e.kind();
  }
  return ErrorKind::Output; // "no error" is reported as a kind no reader uses
}
} // namespace

TEST_CASE("read_points parses separators, comments and extra columns", "[fit]") {
  const std::string text =
      "# header comment\n1 2 3 99\n\n4,5,6\n  7\t8;9  \n// more\n+1e-3 -2 3.5\n";
  PointCloud c = parse_points_text(text, "a.txt");
  REQUIRE(c.points.size() == 4);
  CHECK(c.points[1].x == 4);
  CHECK(c.points[2].z == 9);
  CHECK(c.points[3].x == 1e-3);
  CHECK_FALSE(c.structured());
}

TEST_CASE("read_points chooses columns and skips a CSV header", "[fit]") {
  ReadPointsOptions o;
  o.columns = {1, 2, 3};
  PointCloud c = parse_points_text("id,x,y,z\n1,10,20,30\n2,11,21,31\n", "p.csv", o);
  REQUIRE(c.points.size() == 2);
  CHECK(c.points[1].y == 21);
  CHECK(c.points[0].z == 30);
}

TEST_CASE("read_points rejects bad lines with file and line", "[fit]") {
  std::string what;
  CHECK(kind_of([] { parse_points_text("1 2 3\n4 five 6\n", "bad.xyz"); }, &what) ==
        ErrorKind::BadInput);
  CHECK(what.find("bad.xyz") != std::string::npos);
  CHECK(what.find("line 2") != std::string::npos);
  CHECK(kind_of([] { parse_points_text("1 2 3\n4 5 nan\n", "n.xyz"); }, &what) ==
        ErrorKind::BadInput);
  CHECK(what.find("line 2") != std::string::npos);
  CHECK(kind_of([] { parse_points_text("1 2 inf\n", "i.xyz"); }) == ErrorKind::BadInput);
  CHECK(kind_of([] { parse_points_text("1 2\n", "short.xyz"); }, &what) == ErrorKind::BadInput);
  CHECK(what.find("line 1") != std::string::npos);
  CHECK(kind_of([] { parse_points_text("# nothing\n", "empty.xyz"); }) == ErrorKind::BadInput);
  // A header is only skipped in a .csv file, and only on the first line.
  CHECK(kind_of([] { parse_points_text("x y z\n1 2 3\n", "h.xyz"); }) == ErrorKind::BadInput);
  CHECK(kind_of([] { parse_points_text("x,y,z\n1,2,3\nx,y,z\n", "h.csv"); }) ==
        ErrorKind::BadInput);
}

TEST_CASE("read_points ordered grids", "[fit]") {
  ReadPointsOptions o;
  o.ordered_ni = 3, o.ordered_nj = 2;
  PointCloud c = parse_points_text("0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 1\n", "g.txt", o);
  CHECK(c.structured());
  CHECK(c.ni == 3);
  CHECK(c.points[5].z == 1);
  o.ordered_ni = 4;
  CHECK(kind_of([&] {
          parse_points_text("0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 1\n", "g.txt", o);
        }) == ErrorKind::BadInput);
}

TEST_CASE("read_points reads the shared lidar files", "[fit]") {
  PointCloud ground = read_points(test::shared_path("points/autzen_thin_ground.xyz"));
  CHECK(ground.points.size() == 2719);
  PointCloud all = read_points(test::shared_path("points/autzen_thin_all.txt"));
  CHECK(all.points.size() == 10653);
  CHECK(all.points[0].x == Approx(637148.03));
}

TEST_CASE("read_points PLY and OFF through CGAL", "[fit]") {
  test::TempDir dir;
  {
    std::ofstream ply(dir.file("p.ply"));
    ply << "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
           "property double z\nend_header\n0 0 0\n1 0 0.5\n0 1 2\n";
    std::ofstream off(dir.file("p.off"));
    off << "OFF\n4 0 0\n0 0 0\n1 0 0\n1 1 1\n0 1 3\n";
  }
  PointCloud a = read_points(dir.file("p.ply"));
  REQUIRE(a.points.size() == 3);
  CHECK(a.points[2].z == 2);
  PointCloud b = read_points(dir.file("p.off"));
  REQUIRE(b.points.size() == 4);
  CHECK(b.points[3].z == 3);
}
