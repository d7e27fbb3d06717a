// Issue 16 regression tests: sg-smooth with its defaults on real CAD faces (../shared/cad) and on
// the samples, through the tools as a user runs them (sg-import, sg-tfi, sg-smooth): never worse
// than the TFI start (max equiangle skew above 1.05 x TFI + 0.01, or min scaled Jacobian below
// TFI / 1.05 - 0.01, cells with a collapsed edge left out), converged or refused, poles smoothed.
// The whole-model sweep behind these faces is bench/smooth/real_cad_sweep. Exits 77 (ctest:
// skipped) when the shared data or a tool is missing.
#include "smooth_test_support.h"
#include "surfgrid/grid/tfi_grid.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/grid_folds.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/quality/cell_metrics.h"
#include "surfgrid/sample/sample_geometry.h"
#include "surfgrid/smooth/elliptic_smooth.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace sg;
using namespace sg::smooth;

namespace {

// Every case here needs the data: the binary stops, reported to ctest as skipped.
void require_or_skip(const std::string& path) {
  if (sg::test::file_exists(path)) return;
  sg::test::skip(path + " is missing");
  std::exit(sg::test::kSkipExitCode);
}

std::string tool(const std::string& name) {
  const std::string path = sg::test::tool_path(name);
  require_or_skip(path);
  return path;
}

struct Figures {
  double min_scaled_jacobian = HUGE_VAL, max_skew = 0;
};

// Over the cells without a collapsed edge (quality's degenerate cells), as sg-quality reports.
Figures figures(const io::Grid& g) {
  const quality::CellMetrics m = quality::cell_metrics(g);
  std::vector<char> degenerate(m.cell_count(), 0);
  for (const quality::CellIndex& c : m.degenerate_cells) degenerate[m.cell_index(c.i, c.j)] = 1;
  Figures f;
  for (size_t c = 0; c < m.cell_count(); ++c) {
    if (degenerate[c]) continue;
    if (std::isfinite(m.scaled_jacobian[c]))
      f.min_scaled_jacobian = std::min(f.min_scaled_jacobian, m.scaled_jacobian[c]);
    if (std::isfinite(m.equiangle_skew[c])) f.max_skew = std::max(f.max_skew, m.equiangle_skew[c]);
  }
  return f;
}

bool worse(const Figures& tfi, const Figures& ell) {
  return ell.max_skew > 1.05 * tfi.max_skew + 0.01 ||
         ell.min_scaled_jacobian < tfi.min_scaled_jacobian / 1.05 - 0.01;
}

// One model imported into a temporary directory.
struct Model {
  sg::test::TempDir dir;
  std::string patches;
  explicit Model(const std::string& cad) : patches(dir.file("model.nurbs.json")) {
    const std::string file = sg::test::shared_path("cad/" + cad);
    require_or_skip(file);
    const auto r = sg::test::run_command(tool("sg-import") + " " + file + " -o " + patches);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
  }
  // sg-tfi of one face; `dist` is passed as is ("" for arc length).
  std::string tfi(int face, const std::string& size, const std::string& dist = "") const {
    const std::string out = dir.file("f" + std::to_string(face) + ".tfi.sgrid");
    const auto r =
        sg::test::run_command(tool("sg-tfi") + " " + patches + " --patch " + std::to_string(face) +
                              " --size " + size + " " + dist + " -o " + out);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    return out;
  }
  // sg-smooth with `options`; the exit code and stderr.
  sg::test::ToolRun smooth(const std::string& grid, const std::string& out,
                           const std::string& options = "") const {
    return sg::test::run_command(tool("sg-smooth") + " " + patches + " " + grid + " -o " + out +
                                 " -v " + options);
  }
};

// Smooths face `face` of `m` with the defaults and checks: exit 0 (converged), not worse. Returns
// sg-smooth's stderr.
std::string check_not_worse(const Model& m, int face, const std::string& size,
                            const std::string& dist = "") {
  const std::string tfi = m.tfi(face, size, dist), out = m.dir.file("o.sgrid");
  const auto r = m.smooth(tfi, out);
  INFO("face " << face << " " << dist << ": " << r.err);
  REQUIRE(r.exit_code == 0);
  const Figures a = figures(io::read_grid(tfi)), b = figures(io::read_grid(out));
  WARN(sg::test::formatted("face %d %s: max skew %.3f -> %.3f, min scaled Jacobian %.3f -> %.3f",
                           face, dist.c_str(), a.max_skew, b.max_skew, a.min_scaled_jacobian,
                           b.min_scaled_jacobian));
  CHECK_FALSE(worse(a, b));
  return r.err;
}

} // namespace

TEST_CASE("issue 16: the worst faces of the harmonic default come out at least as good as TFI",
          "[smooth][data]") {
  // Before (P = Q = 0): cone_sphere 11-12 skew 0.025 -> 0.51, k1_alias 19-20 0.026 -> 0.62,
  // exhaust's periodic faces 28, 30, 42, 44 0.006 -> 0.11-0.20.
  {
    const Model m("cone_sphere_catia.stp");
    for (int face : {11, 12}) check_not_worse(m, face, "41x31");
  }
  {
    const Model m("k1_alias_nurbs.stp");
    for (int face : {19, 20}) check_not_worse(m, face, "41x31");
  }
  {
    const Model m("exhaust.stp");
    for (int face : {28, 30, 42, 44}) check_not_worse(m, face, "41x31");
  }
}

TEST_CASE("issue 16: turbine face 14 converges and is not worse than its TFI", "[smooth][data]") {
  // Before: "stagnated after 3415 iterations, relative residual 9.1e-01" written with exit 0,
  // max skew 0.35 -> 0.65. Its parametrization varies at the scale of the cells; the retry in
  // parameters of uniform mean speed with the initial grid's controls converges (warned; until
  // 2026-12-18 the Beltramians averaged over the cells, max skew 0.348 -> 0.354, now 0.344).
  const Model m("turbine.stp");
  check_not_worse(m, 14, "41x31");
  // With tanh sides (first = last = 1/50 and 1/200 of the mean edge of the arc-length TFI) every
  // multigrid solve fails: the cycles diverge around the clustered grid (its C1 knot rows 10-11
  // and 19-20), in (u,v) and in parameters of uniform mean speed, averaged or not. Gauss-Seidel
  // sweeps in those parameters with the initial grid's controls converge (the last retry; before:
  // exit 4 both; docs/method.md "The last retry: Gauss-Seidel").
  const double h = io::mean_edge_length(io::read_grid(m.tfi(14, "41x31")));
  for (const double ratio : {50.0, 200.0}) {
    const std::string err = check_not_worse(
        m, 14, "41x31",
        sg::test::formatted("--dist tanh:first=%.6g,last=%.6g", h / ratio, h / ratio));
    INFO("t" << ratio << ": " << err);
    CHECK(err.find("Gauss-Seidel") != std::string::npos);
  }
}

TEST_CASE("issue 16: poles of real CAD smooth with the defaults and all=orthogonal",
          "[smooth][data]") {
  // fuselage_bare faces 1-4 (the paper's rocket case on real CAD, a nose pole on jmax): before,
  // "param_jacobian <= 0 at cell (0,0)" with every option, from the C0 knot at u = 2. With
  // all=orthogonal faces 1-2 stagnated at 3.8e-3 after ~4900 iterations (exit 4): the C1 knot
  // line u = 1 (nose to cylinder, S_uu jumps) between rows 23 and 24, without the knot
  // correction's growth in the Newton diagonal, grew the residual 1.5x per cycle from cycle 4.
  const Model m("fuselage_bare.stp");
  for (int face : {1, 2, 3, 4}) {
    const std::string tfi = m.tfi(face, "41x31");
    for (const std::string options : {"", "--bc all=orthogonal"}) {
      const std::string out = m.dir.file("o.sgrid");
      const auto r = m.smooth(tfi, out, options);
      INFO("face " << face << " " << options << ": " << r.err);
      CHECK(r.exit_code == 0);
      CHECK(r.err.find(": converged after") != std::string::npos);
      if (r.exit_code != 0) continue;
      const io::Grid g = io::read_grid(out);
      CHECK_FALSE(
          smooth::find_folded_cell(io::read_patch_file(m.patches).find_patch(face)->surface, g)
              .folded);
      const Figures a = figures(io::read_grid(tfi)), b = figures(g);
      WARN(sg::test::formatted("face %d %s: max skew %.3f -> %.3f, min scaled Jacobian %.3f -> "
                               "%.3f",
                               face, options.c_str(), a.max_skew, b.max_skew, a.min_scaled_jacobian,
                               b.min_scaled_jacobian));
      CHECK_FALSE(worse(a, b));
    }
  }
}

TEST_CASE("issue 16: a C0 knot line beside clustered cells (fuselage_bare face 5, tanh sides)",
          "[smooth][data]") {
  // |S_u| halves across the triple knot u = 1; with tanh sides (first = last = 1/50 of the mean
  // edge of the arc-length TFI) the node beside the line sits 0.04 of a cell from it. Before (the
  // controls holding the line): max skew 0.166 -> 0.782, min scaled Jacobian 0.966 -> 0.334.
  const Model m("fuselage_bare.stp");
  check_not_worse(m, 5, "41x31", "--dist tanh:first=5.28388,last=5.28388");
}

TEST_CASE("issue 16: a failed run is solved in parameters of uniform mean speed (fuselage_bare "
          "face 3, t200 tanh sides)",
          "[smooth][data]") {
  // The nose cap's C0 line u = 2 beside the clustered rows: the pointwise Beltramians act as a
  // control of up to 6.9 per index step at the TFI (row 17), 1.8 in parameters of uniform mean
  // speed. Before: diverged after 6 iterations, the averaged retry then gave max skew 0.071 ->
  // 0.524, min scaled Jacobian 0.994 -> 0.680 (docs/method.md "Parameters of uniform mean
  // speed").
  const Model m("fuselage_bare.stp");
  const std::string err = check_not_worse(m, 3, "41x31", "--dist tanh:first=4.18876,last=4.18876");
  INFO(err);
  CHECK(err.find("uniform mean speed") != std::string::npos);
}

TEST_CASE("issue 16: the sample rocket's nose smooths with the defaults and all=orthogonal",
          "[smooth][data]") {
  sg::test::TempDir dir;
  const std::string step = dir.file("rocket.step");
  REQUIRE(sg::test::run_command(tool("sg-sample") + " rocket -o " + step).exit_code == 0);
  const std::string patches = dir.file("rocket.nurbs.json");
  REQUIRE(sg::test::run_command(tool("sg-import") + " " + step + " -o " + patches).exit_code == 0);
  const std::string tfi = dir.file("nose.sgrid");
  REQUIRE(
      sg::test::run_command(tool("sg-tfi") + " " + patches + " --patch 1 --size 41x31 -o " + tfi)
          .exit_code == 0);
  for (const std::string options : {"", "--bc all=orthogonal"}) {
    const auto r = sg::test::run_command(tool("sg-smooth") + " " + patches + " " + tfi + " -o " +
                                         dir.file("o.sgrid") + " -v " + options);
    INFO(options << ": " << r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.err.find(": converged after") != std::string::npos);
  }
}

TEST_CASE("issue 16: a clustered boundary is kept (wing_c172 face 5, first cell 0.001)",
          "[smooth][data]") {
  // Before: the default turned the 0.001 first cell into 0.11 (median along the side).
  const Model m("wing_c172_pygeo_fixed.igs");
  const std::string tfi = m.tfi(5, "81x41", "--dist j=tanh:first=0.001");
  const std::string out = m.dir.file("o.sgrid");
  const auto r = m.smooth(tfi, out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const io::Grid g = io::read_grid(out);
  std::vector<double> first;
  for (int i = 1; i + 1 < g.ni; ++i) first.push_back(distance(g.point(i, 1), g.point(i, 0)));
  std::nth_element(first.begin(), first.begin() + first.size() / 2, first.end());
  const double median = first[first.size() / 2];
  WARN(sg::test::formatted("wing_c172 face 5: median first cell along jmin %.5f (TFI 0.001)",
                           median));
  CHECK(median > 0.0008);
  CHECK(median < 0.0013);
  check_not_worse(m, 5, "81x41", "--dist j=tanh:first=0.001");
}

TEST_CASE("issue 16: the badly parametrized sample comes out near-Cartesian by default",
          "[smooth][data]") {
  sg::test::TempDir dir;
  const std::string step = dir.file("bp.step"), patches = dir.file("bp.nurbs.json");
  REQUIRE(sg::test::run_command(tool("sg-sample") + " badly-parametrized -o " + step).exit_code ==
          0);
  REQUIRE(sg::test::run_command(tool("sg-import") + " " + step + " -o " + patches).exit_code == 0);
  // Before: with the clustered sides the default folded (exit 4).
  for (const std::string dist : {"", "--dist tanh:first=0.002,last=0.02"}) {
    const std::string tfi = dir.file("t.sgrid"), out = dir.file("o.sgrid");
    REQUIRE(sg::test::run_command(tool("sg-tfi") + " " + patches + " --patch 1 --size 61x41 " +
                                  dist + " -o " + tfi)
                .exit_code == 0);
    const auto r =
        sg::test::run_command(tool("sg-smooth") + " " + patches + " " + tfi + " -o " + out + " -v");
    INFO(dist << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    const Figures a = figures(io::read_grid(tfi)), b = figures(io::read_grid(out));
    WARN(sg::test::formatted(
        "badly-parametrized %s: max skew %.3f -> %.3f, min scaled Jacobian %.3f -> %.3f",
        dist.c_str(), a.max_skew, b.max_skew, a.min_scaled_jacobian, b.min_scaled_jacobian));
    CHECK(b.min_scaled_jacobian > 0.9);
    CHECK(b.max_skew < 0.2);
  }
}

TEST_CASE("issue 16: a start that is not converged within the cap is refused (exit 4)",
          "[smooth][cli]") {
  sg::test::TempDir dir;
  const std::string step = dir.file("bp.step"), patches = dir.file("bp.nurbs.json");
  REQUIRE(sg::test::run_command(tool("sg-sample") + " badly-parametrized -o " + step).exit_code ==
          0);
  REQUIRE(sg::test::run_command(tool("sg-import") + " " + step + " -o " + patches).exit_code == 0);
  const std::string tfi = dir.file("t.sgrid"), out = dir.file("o.sgrid");
  REQUIRE(
      sg::test::run_command(tool("sg-tfi") + " " + patches + " --patch 1 --size 61x41 -o " + tfi)
          .exit_code == 0);
  const std::string base = tool("sg-smooth") + " " + patches + " " + tfi + " -o " + out;
  const auto r = sg::test::run_command(base + " --max-iterations 3");
  INFO(r.err);
  CHECK(r.exit_code == 4);
  CHECK(r.err.find("not converged: max-iterations after 3 iterations") != std::string::npos);
  CHECK_FALSE(sg::test::file_exists(out));
  const auto k = sg::test::run_command(base + " --max-iterations 3 --keep-failed");
  CHECK(k.exit_code == 4);
  CHECK(sg::test::file_exists(out));
}

TEST_CASE("issue 16: the default keeps an orthogonal TFI beside a pole (synthetic revolution)",
          "[smooth]") {
  // The sample rocket's nose (a surface of revolution with its pole on a side), gridded in memory
  // as sg-tfi does: meridians and parallels, orthogonal. The default must keep it so.
  const io::PatchFile file = sample::make_sample("rocket");
  const io::Patch* patch = file.find_patch(1);
  REQUIRE(patch);
  grid::TfiOptions t;
  t.ni = 41, t.nj = 31;
  io::Grid g = grid::tfi_grid(file, *patch, t);
  g.patch_id = 1;
  EllipticOptions o;
  o.threads = 2;
  const EllipticResult r = elliptic_smooth(*patch, g, o);
  INFO(stop_reason_name(r.stop) << " after " << r.iterations << "; " << r.fold.describe());
  REQUIRE(r.ok());
  auto max_deviation = [](const io::Grid& q) {
    const quality::CellMetrics m = quality::cell_metrics(q);
    double worst = 0;
    for (double d : m.node_orthogonality)
      if (std::isfinite(d)) worst = std::max(worst, d);
    return worst;
  };
  const double before = max_deviation(g), after = max_deviation(r.grid);
  WARN(sg::test::formatted(
      "rocket nose 41x31: max orthogonality deviation TFI %.3f deg, default %.3f deg", before,
      after));
  CHECK(after <= 1.05 * before + 0.05);
  // The sphere cap of the solver tests (pole on jmax, parallels and meridians): the same.
  const io::Patch cap = smooth::test::cap_patch();
  const io::Grid c = smooth::test::cap_start(cap, 33);
  const EllipticResult rc = elliptic_smooth(cap, c, o);
  REQUIRE(rc.ok());
  const double cap_before = max_deviation(c), cap_after = max_deviation(rc.grid);
  WARN(sg::test::formatted(
      "sphere cap 33^2: max orthogonality deviation TFI %.4f deg, default %.4f deg", cap_before,
      cap_after));
  CHECK(cap_after <= 1.05 * cap_before + 0.05);
}

TEST_CASE("issue 16: a stall just above the tolerance is convergence (Autzen ground 81x81)",
          "[smooth][data]") {
  // Before: the cycles stalled at 1.4e-10 in 12 cycles, then the SOR fallback ran 3000 sweeps
  // that raised it to 6.7e-10 (3.4 s), written with a "not converged" warning.
  sg::test::TempDir dir;
  const std::string points = sg::test::shared_path("points/autzen_thin_ground.xyz");
  require_or_skip(points);
  const std::string patches = dir.file("autzen.nurbs.json"), tfi = dir.file("t.sgrid");
  REQUIRE(sg::test::run_command(tool("sg-fit") + " " + points + " --ctrl 16x16 --fair auto -o " +
                                patches)
              .exit_code == 0);
  REQUIRE(
      sg::test::run_command(tool("sg-tfi") + " " + patches + " --patch 1 --size 81x81 -o " + tfi)
          .exit_code == 0);
  for (const std::string options : {"", "--control none"}) {
    const auto r = sg::test::run_command(tool("sg-smooth") + " " + patches + " " + tfi + " -o " +
                                         dir.file("o.sgrid") + " -v " + options);
    INFO(options << ": " << r.err);
    CHECK(r.exit_code == 0);
    const size_t at = r.err.find(": converged after ");
    REQUIRE(at != std::string::npos);
    CHECK(std::atoi(r.err.c_str() + at + 18) <= 30);
  }
}

TEST_CASE("issue 16: sg-smooth writes no grid that sg-quality calls folded (k1_alias face 2)",
          "[smooth][data]") {
  // With --control initial its result was "not folded" by the solver's Jacobians against the
  // surface normal at each cell's centre and had 4 folded cells by io::grid_folds (min scaled
  // Jacobian -0.51 beside the sides): now one definition decides.
  const Model m("k1_alias_nurbs.stp");
  const std::string tfi = m.tfi(2, "41x31"), out = m.dir.file("o.sgrid");
  const auto r = m.smooth(tfi, out, "--control initial");
  INFO(r.err);
  if (r.exit_code == 0) {
    CHECK(io::grid_folds(io::read_grid(out)).folded.empty());
  } else {
    CHECK(r.exit_code == 4);
    CHECK_FALSE(sg::test::file_exists(out));
  }
}

TEST_CASE("issue 16: a singular point of the surface inside a cell is no fold (turbine face 38)",
          "[smooth][data]") {
  // turbine.stp face 38 has a pleat at its side imin: at u < 0.02, v = 13.301..13.308, S_u and S_v
  // are parallel to within 1 degree and S_u x S_v turns over within 0.006 in v, a sixth of a
  // cell. A grid whose cell (0,25) holds it (the converged harmonic grid of --solver sor
  // --sor-omega 0.5 --control none had its nodes (1,25), (1,26) there) is a valid quad, which
  // sg-quality counts unfolded, but the surface Jacobian against the normal at the cell's centre
  // called it folded (-9.4e-4 at node (0,25)): the corners' mean normal decides there.
  const Model m("turbine.stp");
  io::Grid g = io::read_grid(m.tfi(38, "41x31"));
  const io::PatchFile patches = io::read_patch_file(m.patches);
  const io::Patch& patch = *patches.find_patch(38);
  auto place = [&](int i, int j, double u, double v) {
    const int k = g.index(i, j);
    g.u[k] = u, g.v[k] = v;
    const Vec3 p = nurbs::surface_point(patch.surface, u, v);
    g.x[k] = p.x, g.y[k] = p.y, g.z[k] = p.z;
  };
  place(1, 25, 0.0100, 13.2774);
  place(1, 26, 0.0121, 13.3375);
  auto unit_normal = [&](double u, double v) {
    const nurbs::SurfaceDerivatives d = nurbs::evaluate_surface(patch.surface, u, v);
    const Vec3 n = cross(d.s_u, d.s_v);
    return n / norm(n);
  };
  // The precondition: the centre's normal is turned away from the corners'.
  double uc = 0, vc = 0;
  Vec3 corners{0, 0, 0};
  for (const auto& [i, j] : {std::pair{0, 25}, {1, 25}, {1, 26}, {0, 26}}) {
    const int k = g.index(i, j);
    uc += 0.25 * g.u[k], vc += 0.25 * g.v[k];
    corners = corners + unit_normal(g.u[k], g.v[k]);
  }
  REQUIRE(dot(unit_normal(uc, vc), corners / norm(corners)) < 0.5);
  CHECK(io::grid_folds(g).folded.empty());
  const FoldReport report = find_folded_cell(patch.surface, g);
  INFO(report.describe());
  CHECK_FALSE(report.folded);
  // A true fold there is still one: node (1,26) below row 25.
  place(1, 26, 0.0121, 13.2600);
  CHECK(find_folded_cell(patch.surface, g).folded);
}

TEST_CASE("issue 16: a singular point of the parametrization beside a side (turbine faces 38 "
          "and 40) smooths with the defaults",
          "[smooth][data][surface_form]") {
  // The NURBS of faces 38 and 40 (a fillet, degree 2 x 10) folds over a sliver at side imin (u <
  // ~0.015, v = 13.3015..13.3075 on face 38: S_u x S_v turned over, S_u parallel to S_v at its
  // edges) where the side's curve bends by ~50 degrees and back within 0.05 of its 1.76; |S_v|
  // falls 7x there. The Beltramians act as a control of up to 5.4 per index step beside it and
  // every solve in (u,v) or (s,t) diverged or folded (exit 4, all three starts). The surface form
  // (differences in space, no Beltramian) converges with the initial grid's controls, the last
  // retry (docs/method.md "The surface form").
  const Model m("turbine.stp");
  for (int face : {38, 40}) {
    const std::string err = check_not_worse(m, face, "41x31");
    INFO(err);
    CHECK(err.find("surface form") != std::string::npos);
  }
  // all=orthogonal, arc-length sides: the sides slide in the surface form too (before: diverged
  // and folded, exit 4). Max skew 0.603 -> 0.549, mean cell orthogonality deviation 12.3 -> 2.9
  // degrees. (With tanh sides it still fails: docs/method.md "Missing".)
  const std::string tfi = m.tfi(38, "41x31"), out = m.dir.file("o38.sgrid");
  const auto r = m.smooth(tfi, out, "--bc all=orthogonal");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("surface form") != std::string::npos);
  const Figures a = figures(io::read_grid(tfi)), b = figures(io::read_grid(out));
  WARN(sg::test::formatted("face 38 all=orthogonal: max skew %.3f -> %.3f, min scaled Jacobian "
                           "%.3f -> %.3f",
                           a.max_skew, b.max_skew, a.min_scaled_jacobian, b.min_scaled_jacobian));
  CHECK_FALSE(worse(a, b));
}

TEST_CASE("issue 16: a wavy side keeps its TFI (turbine face 10) and a folded start is unfolded "
          "(turbine face 6, tanh sides)",
          "[smooth][data]") {
  // Face 10: its side jmin turns by 9-46 degrees at every node; the blend's weight goes 1 -> 0 ->
  // 1 within three cells, and with two 1-2-1 passes of it the mixed controls gave max skew 0.722
  // -> 0.751, min scaled Jacobian 0.422 -> 0.382 (worse); with one pass 0.740, 0.397.
  const Model m("turbine.stp");
  check_not_worse(m, 10, "41x31");
  // Face 6 with tanh sides (first = last = 1/50 of the mean edge of its arc-length TFI): the TFI
  // has folded cells (min scaled Jacobian -0.29); with two passes the result kept one and was
  // refused, with one it is written unfolded. (Its corners named: sg-tfi's own default takes
  // others that do not fold, docs/tools/sg-tfi.md "Regions".)
  const std::string corners = "--corners 6,8,1,2";
  const double h = io::mean_edge_length(io::read_grid(m.tfi(6, "41x31", corners))) / 50;
  const std::string tfi =
      m.tfi(6, "41x31", sg::test::formatted("--dist tanh:first=%.6g,last=%.6g ", h, h) + corners);
  REQUIRE_FALSE(io::grid_folds(io::read_grid(tfi)).folded.empty());
  const std::string out = m.dir.file("o6.sgrid");
  const auto r = m.smooth(tfi, out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const io::Grid g = io::read_grid(out);
  CHECK(io::grid_folds(g).folded.empty());
  const Figures a = figures(io::read_grid(tfi)), b = figures(g);
  WARN(sg::test::formatted("face 6 t50: max skew %.3f -> %.3f, min scaled Jacobian %.3f -> %.3f",
                           a.max_skew, b.max_skew, a.min_scaled_jacobian, b.min_scaled_jacobian));
  CHECK(b.min_scaled_jacobian > 0);
  CHECK_FALSE(worse(a, b));
}

TEST_CASE("issue 16: a side bent at a junction inside it keeps its TFI (s1_revolutions face 130)",
          "[smooth][data]") {
  // sg-tfi grids face 130 (a U around a slot) with the U's four convex corners, so side imin
  // bends by 83 degrees at the slot's two junctions. The blend's corner rule did not explain the
  // start's skew beside them and took the boundary controls: min scaled Jacobian 0.511 -> 0.277
  // (arc), 0.582 -> 0.526 (t200); the boundary's own interpolation explains it.
  const Model m("s1_revolutions.stp");
  check_not_worse(m, 130, "41x31");
  const double h = io::mean_edge_length(io::read_grid(m.tfi(130, "41x31"))) / 200;
  check_not_worse(m, 130, "41x31", sg::test::formatted("--dist tanh:first=%.6g,last=%.6g", h, h));
}

TEST_CASE("issue 16: a side bent into the face is smoothed, not refused (turbine face 6, arc)",
          "[smooth][data]") {
  // sg-tfi's corner search grids face 6 with side imin bent by 140 degrees into the face at node
  // (0,23) (a wedge of 40 degrees); the TFI's lines beside it cross within 3-20 degrees of
  // parallel (min scaled Jacobian 0.053), and so do the boundary interpolation's. Taken as an
  // angle to keep, the blend kept the start's controls there and the grid folded at cell (0,23)
  // with every retry (exit 4).
  const Model m("turbine.stp");
  const std::string err = check_not_worse(m, 6, "41x31");
  CHECK(err.find("not folded") != std::string::npos);
}

TEST_CASE("issue 16: multigrid that stalls is followed by SOR before the Beltramians are averaged "
          "(fuselage_bare face 7, 65x49)",
          "[smooth][data]") {
  // The multigrid cycles stall after 16 iterations with the Beltramians at the nodes; averaged
  // over the cells the equations changed and max skew went 0.167 -> 0.213 ("worse"); SOR sweeps
  // with them at the nodes converge to 0.167.
  const Model m("fuselage_bare.stp");
  const std::string err = check_not_worse(m, 7, "65x49");
  CHECK(err.find("solved by SOR sweeps") != std::string::npos);
}
