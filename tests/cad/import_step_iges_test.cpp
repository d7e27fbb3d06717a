// import_step_iges: patch counts over every file of ../shared/cad, geometry against
// OpenCASCADE, errors for broken input.
#include "cad_test_support.h"
#include "surfgrid/cad/import_step_iges.h"
#include "surfgrid/cad/occt_reference.h"
#include "surfgrid/core/error.h"
#include "surfgrid/nurbs/evaluate.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>

#include <dirent.h>

#include <fstream>
#include <set>

using namespace sg;

namespace {

std::vector<std::string> cad_files() {
  std::vector<std::string> names;
  DIR* dir = opendir(test::shared_path("cad").c_str());
  REQUIRE(dir != nullptr);
  while (dirent* e = readdir(dir)) {
    const std::string n = e->d_name;
    if (n.size() > 4 && (n.substr(n.size() - 4) == ".igs" || n.substr(n.size() - 4) == ".stp"))
      names.push_back(n);
  }
  closedir(dir);
  std::sort(names.begin(), names.end());
  return names;
}

// The files that take seconds to read (OCCT's STEP reader on > 1000 entities per face set).
const std::set<std::string> kSlow = {
    "linkrods_occt.stp",  "soapbox.stp",           "turbine.stp",      "s1_revolutions.stp",
    "k1_alias_nurbs.stp", "as1_ideas_bspline.stp", "bearing_occt.igs", "cornetta.stp"};

// What the data set says OCCT's transfer gives, adjusted where import is meant to differ.
int expected_patches(const std::string& name, const std::map<std::string, int>& counts) {
  const size_t pygeo = name.find("_pygeo.igs");
  if (pygeo != std::string::npos && counts.count(name.substr(0, pygeo) + "_pygeo_fixed.igs") &&
      counts.at(name) == 0) // the column-65 files: repaired, as many as the fixed copy
    return counts.at(name.substr(0, pygeo) + "_pygeo_fixed.igs");
  return counts.at(name);
}

void check_counts(bool slow) {
  const auto counts = test::sources_face_counts();
  const auto names = cad_files();
  REQUIRE(names.size() == 41);
  REQUIRE(counts.size() == 41);
  for (const auto& name : names) {
    if ((kSlow.count(name) > 0) != slow) continue;
    INFO(name);
    const std::string path = test::shared_path("cad/" + name);
    const int expected = expected_patches(name, counts);
    if (name == "disc_nonewline.igs") {
      REQUIRE(expected == 0);
      REQUIRE_THROWS_WITH(cad::import_step_iges(path),
                          Catch::Contains("no faces") && Catch::Contains("2D drawing"));
      continue;
    }
    const cad::ImportResult r = cad::import_step_iges(path);
    CHECK(r.model_face_count == expected);
    if (name == "corrupted.stp") {
      // One face of the damaged file has an empty V range and cannot become a patch.
      CHECK(int(r.patches.patches.size()) == expected - 1);
      bool named = false;
      for (const auto& w : r.warnings)
        named = named || w.find("face 78: skipped") != std::string::npos;
      CHECK(named);
    } else {
      CHECK(int(r.patches.patches.size()) == expected);
    }
    // Ids in model order, every edge id resolvable, every surface valid.
    int last = 0;
    for (const auto& p : r.patches.patches) {
      CHECK(p.id > last);
      last = p.id;
      CHECK_NOTHROW(nurbs::validate(p.surface));
      for (const auto& l : p.loops)
        for (const auto& u : l.edges) REQUIRE(r.patches.find_edge(u.edge_id) != nullptr);
    }
    if (!slow && name.find("_pygeo") == std::string::npos && name != "disc_nonewline.igs")
      CHECK(cad::bare_transfer_face_count(path) == expected);
  }
}

} // namespace

TEST_CASE("import_step_iges patch counts match OCCT's transfer, small files", "[cad]") {
  check_counts(false);
}

TEST_CASE("import_step_iges patch counts match OCCT's transfer, large files", "[cad][.slow]") {
  check_counts(true);
}

TEST_CASE("import_step_iges repairs column-65 IGES to the same patches as the fixed copies",
          "[cad]") {
  for (const std::string stem : {"wing_c172", "blade", "bwb"}) {
    INFO(stem);
    const auto broken = cad::import_step_iges(test::shared_path("cad/" + stem + "_pygeo.igs"));
    const auto fixed = cad::import_step_iges(test::shared_path("cad/" + stem + "_pygeo_fixed.igs"));
    REQUIRE(!broken.warnings.empty());
    CHECK(broken.warnings[0].find("column 65") != std::string::npos);
    CHECK(fixed.warnings.empty());
    REQUIRE(broken.patches.patches.size() == fixed.patches.patches.size());
    REQUIRE(cad::bare_transfer_face_count(test::shared_path("cad/" + stem + "_pygeo.igs")) == 0);
    for (size_t i = 0; i < fixed.patches.patches.size(); ++i) {
      const auto& a = broken.patches.patches[i].surface;
      const auto& b = fixed.patches.patches[i].surface;
      CHECK(a.knots_u == b.knots_u);
      CHECK(a.knots_v == b.knots_v);
      REQUIRE(a.poles.size() == b.poles.size());
      for (size_t k = 0; k < a.poles.size(); ++k) CHECK(distance(a.poles[k], b.poles[k]) == 0.0);
    }
  }
}

namespace {

void check_geometry(const std::string& name, int expected_shared_min, bool sew = false) {
  INFO(name << (sew ? " sewn" : ""));
  const std::string path = test::shared_path("cad/" + name);
  cad::ImportOptions options;
  options.sew = sew;
  const cad::ImportResult r = cad::import_step_iges(path, options);
  const test::PatchCheck c = test::check_patches(path, r.patches, sew);
  INFO("size " << c.model_size << " converted " << c.max_converted_gap << " original "
               << c.max_original_gap << " pcurve " << c.max_pcurve_gap << " (" << c.worst_pcurve
               << ") shared " << c.max_shared_gap << " degenerate " << c.max_degenerate_spread
               << " outside " << c.max_outside_domain);
  CHECK(c.max_converted_gap <= 1e-7 * c.model_size);
  CHECK(c.max_original_gap <= 1e-7 * c.model_size);
  CHECK(c.max_pcurve_gap <= 1.0);
  CHECK(c.max_shared_gap <= 1.0);
  CHECK(c.max_degenerate_spread <= 2.0);
  CHECK(c.bad_outer_orientation == 0);
  CHECK(c.max_outside_domain <= 1e-9);
  CHECK(c.shared_edges >= expected_shared_min);
}

} // namespace

TEST_CASE("import_step_iges patches agree with OpenCASCADE's faces", "[cad]") {
  // IGES trimmed (144) and bounded (143) surfaces come as separate faces, each with its own
  // edges: OpenCASCADE's transfer does not sew them, so they share no edge ids (0 below).
  check_geometry("screw_occt.stp", 10);        // solid: planes, cylinder, cones, tori, seams
  check_geometry("hammer_occt.igs", 0);        // trimmed B-spline IGES with holes
  check_geometry("deflector_msbo.igs", 10);    // IGES B-rep solid (186/514/510): shared edges
  check_geometry("cone_sphere_catia.stp", 10); // spheres and cones, apex and poles
  check_geometry("torus_face.stp", 0);         // torus, periodic both ways
  check_geometry("fuselage_sw_pygeo.igs", 0);  // surfaces of revolution (IGES 120)
  check_geometry("tube_rev_sw.igs", 0);        // revolutions with a hole and a collapsed edge
  check_geometry("torus_bspline.igs", 0);      // periodic B-spline in u and v
  check_geometry("spheres_unbound.stp", 0);    // full spheres, seam and two poles
  check_geometry("cone_rev_catia.igs", 0);     // revolved line from the axis: apex
  check_geometry("bounded143.igs", 0);         // IGES 143 on planes and extrusions (122)
  check_geometry("plate_holes.stp", 20);       // cylinders and planes with holes
  check_geometry("cones_tori_holes.stp", 10);  // periodic faces bounded by two loops
  check_geometry("wing_c172_pygeo.igs", 0);    // repaired column-65 IGES
}

TEST_CASE("import_step_iges --sew: neighbouring IGES trimmed faces share edge ids", "[cad]") {
  // Unsewn, hammer_occt.igs's 45 trimmed faces share no edge (0 above); sewn, 103 of its 105
  // edges bound two faces, and the geometry checks hold on the sewn model.
  check_geometry("hammer_occt.igs", 100, true);
  check_geometry("wing_c172_pygeo_fixed.igs", 10, true);
  cad::ImportOptions options;
  options.sew = true;
  const auto r = cad::import_step_iges(test::shared_path("cad/hammer_occt.igs"), options);
  CHECK(r.patches.patches.size() == 45);
}

TEST_CASE("import_step_iges offset surfaces", "[cad]") {
  check_geometry("tube_offset.igs", 0);
}

TEST_CASE("import_step_iges patches agree with OpenCASCADE's faces, large files", "[cad][.slow]") {
  check_geometry("linkrods_occt.stp", 40);     // rational B-splines, tori, holes
  check_geometry("as1_ideas_bspline.stp", 40); // assembly: instanced solids, closed B-splines
}

TEST_CASE("import_step_iges domains cover narrow excursions of the trimming curves", "[cad]") {
  // s1_revolutions.stp face 106: a degree-8 pcurve dips 0.024 below u = pi within 2e-5 of its
  // parameter range (1e-5 of the curve), between the samples of any per-span sampling.
  cad::ImportOptions options;
  options.faces = {106};
  const auto r = cad::import_step_iges(test::shared_path("cad/s1_revolutions.stp"), options);
  REQUIRE(r.patches.patches.size() == 1);
  const io::Patch& p = r.patches.patches[0];
  double lowest = 1e300;
  for (const io::Loop& loop : p.loops)
    for (const io::EdgeUse& use : loop.edges)
      for (int k = 0; k <= 400000; ++k) {
        const double t = use.t_first + (use.t_last - use.t_first) * k / 400000.0;
        lowest = std::min(lowest, nurbs::curve_point(use.pcurve, t).x);
      }
  INFO("u_min " << p.u_min << " lowest sampled pcurve u " << lowest);
  CHECK(lowest < M_PI - 0.02); // the dip is there
  CHECK(p.u_min <= lowest);    // and inside the domain
  CHECK(p.u_min >= lowest - 1e-4);
}

TEST_CASE("import_step_iges shares edge ids between the faces of a closed solid", "[cad]") {
  const auto r = cad::import_step_iges(test::shared_path("cad/screw_occt.stp"));
  std::map<int, int> patches_per_edge; // distinct patches using each edge
  for (const auto& p : r.patches.patches) {
    std::set<int> here;
    for (const auto& l : p.loops)
      for (const auto& u : l.edges) here.insert(u.edge_id);
    for (int id : here) ++patches_per_edge[id];
  }
  for (const auto& e : r.patches.edges) {
    INFO("edge " << e.id);
    bool seam_only = true;
    for (const auto& p : r.patches.patches)
      for (const auto& l : p.loops)
        for (const auto& u : l.edges)
          if (u.edge_id == e.id && !u.seam) seam_only = false;
    if (e.degenerate || seam_only) continue;
    CHECK(patches_per_edge[e.id] == 2); // a closed 2-manifold: every edge bounds two faces
  }
}

TEST_CASE("import_step_iges flags seams twice per loop and degenerate edges without curves",
          "[cad]") {
  const auto r = cad::import_step_iges(test::shared_path("cad/spheres_unbound.stp"));
  REQUIRE(r.patches.patches.size() == 2);
  for (const auto& p : r.patches.patches) {
    int seams = 0, degenerate = 0;
    for (const auto& l : p.loops)
      for (const auto& u : l.edges) {
        seams += u.seam;
        const io::Edge* e = r.patches.find_edge(u.edge_id);
        if (e->degenerate) {
          ++degenerate;
          CHECK(!e->curve);
        }
      }
    CHECK(seams == 2);
    CHECK(degenerate == 2);
    CHECK(p.source_type == "sphere");
    CHECK((p.surface.periodic_u || p.surface.periodic_v));
  }
}

TEST_CASE("import_step_iges converts units and records the source", "[cad]") {
  const std::string path = test::shared_path("cad/screw_occt.stp");
  cad::ImportOptions metres;
  metres.unit = "m";
  const auto mm = cad::import_step_iges(path);
  const auto m = cad::import_step_iges(path, metres);
  CHECK(m.patches.units == "m");
  CHECK(mm.patches.source_file == "screw_occt.stp");
  CHECK(mm.patches.source_sha256 ==
        "4b3649a4f5c4f05c7a06a402a91fe2fd7e3cba1615520fbd8c62a62610ad3e69");
  REQUIRE(m.patches.patches.size() == mm.patches.patches.size());
  for (size_t i = 0; i < m.patches.patches.size(); ++i) {
    const auto& a = mm.patches.patches[i];
    const auto& b = m.patches.patches[i];
    const Vec3 pa = nurbs::surface_point(a.surface, a.u_min, a.v_min);
    const Vec3 pb = nurbs::surface_point(b.surface, b.u_min, b.v_min);
    CHECK(distance(pa * 1e-3, pb) <= 1e-12 * (1 + norm(pa)));
  }
  CHECK(m.patches.edges[0].tolerance == Approx(mm.patches.edges[0].tolerance * 1e-3));
  metres.unit = "furlong";
  CHECK_THROWS_AS(cad::import_step_iges(path, metres), Error);
}

TEST_CASE("import_step_iges keeps model ids for a face selection", "[cad]") {
  cad::ImportOptions options;
  options.faces = {2, 5, 6};
  const auto r = cad::import_step_iges(test::shared_path("cad/screw_occt.stp"), options);
  REQUIRE(r.patches.patches.size() == 3);
  CHECK(r.patches.patches[0].id == 2);
  CHECK(r.patches.patches[2].id == 6);
  const auto all = cad::import_step_iges(test::shared_path("cad/screw_occt.stp"));
  CHECK(r.patches.patches[1].surface.poles.size() == all.patches.patches[4].surface.poles.size());
  options.faces = {11};
  CHECK_THROWS_WITH(cad::import_step_iges(test::shared_path("cad/screw_occt.stp"), options),
                    Catch::Contains("face 11 does not exist"));
}

TEST_CASE("import_step_iges rejects broken input with one clear line", "[cad]") {
  test::TempDir dir;
  auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir.file(name), std::ios::binary) << bytes;
    return dir.file(name);
  };
  std::ifstream in(test::shared_path("cad/screw_occt.stp"), std::ios::binary);
  const std::string step((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string garbage(5000, '\0');
  for (size_t i = 0; i < garbage.size(); ++i) garbage[i] = char((i * 7919 + 13) % 256);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {write("empty.stp", ""), "empty file"},
      {dir.file("missing.stp"), "cannot open"},
      {dir.path(), "is a directory"},
      {write("garbage.igs", garbage), "binary data"},
      {write("half.stp", step.substr(0, step.size() / 2)), "truncated STEP file"},
      {write("text.step", "hello, this is not CAD\n"), "not an IGES or STEP file"},
      {write("header_only.stp", "ISO-10303-21;\nHEADER;\nENDSEC;\nEND-ISO-10303-21;\n"),
       "without a DATA section"},
      {write("nodata.stp", "ISO-10303-21;\nHEADER;\nENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n"),
       "cannot parse"},
  };
  for (const auto& [path, reason] : cases) {
    INFO(path);
    try {
      cad::import_step_iges(path);
      FAIL("no error");
    } catch (const Error& e) {
      CHECK(e.kind() == ErrorKind::BadInput);
      CHECK(std::string(e.what()).find(reason) != std::string::npos);
      CHECK(std::string(e.what()).find('\n') == std::string::npos);
      CHECK(e.file() == path);
    }
  }
}

TEST_CASE("import_step_iges warns of loops that do not close, naming the face and the gap",
          "[cad]") {
  // s1_revolutions.stp faces 71, 72, 94, 95: an edge is missing, 0.15 apart where the tolerance
  // is 4e-5 (sg-tfi refuses them); face 70 beside them closes. Of the 41 files these four are
  // the only open loops.
  cad::ImportOptions options;
  options.faces = {70, 71, 72, 94, 95};
  const auto r = cad::import_step_iges(test::shared_path("cad/s1_revolutions.stp"), options);
  std::vector<std::string> open;
  for (const std::string& w : r.warnings)
    if (w.find("is open") != std::string::npos) open.push_back(w);
  REQUIRE(open.size() == 4);
  for (const char* face : {"face 71:", "face 72:", "face 94:", "face 95:"}) {
    INFO(face);
    CHECK(std::any_of(open.begin(), open.end(), [&](const std::string& w) {
      return w.rfind(face, 0) == 0 && w.find("0.15064 apart") != std::string::npos &&
             w.find("an edge is missing") != std::string::npos;
    }));
  }
}
