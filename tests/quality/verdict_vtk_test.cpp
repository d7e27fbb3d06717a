// verdict_quad against VTK: for realistic curved grids (non-planar, stretched, sheared cells, a
// collapsed apex row and a folded cell), vtkMeshQuality's value of every Verdict quad metric on
// every cell agrees with ours to 1e-9 (relative to max(1, |value|)). The grid goes to a text dump
// that tests/quality/vtk_quad_quality.py (run with /usr/bin/python3, python3-vtk9) reads into a
// vtkStructuredGrid.
#include "surfgrid/io/grid.h"
#include "surfgrid/quality/cell_metrics.h"
#include "surfgrid/quality/verdict_quad.h"

#include "grid_fixtures.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

using namespace sg;
using namespace sg::quality;

namespace {

void write_dump(const io::Grid& g, const std::string& path) {
  std::ofstream out(path);
  out << g.ni << " " << g.nj << "\n" << std::setprecision(17);
  for (size_t k = 0; k < g.node_count(); ++k)
    out << g.x[k] << " " << g.y[k] << " " << g.z[k] << "\n";
}

// vtk_file: a .vts that VTK reads itself (sg-export's), or empty: a text dump of g is written.
void compare_with_vtk(const io::Grid& g, std::string vtk_file = "") {
  test::TempDir dir;
  if (vtk_file.empty()) {
    vtk_file = dir.file("grid.txt");
    write_dump(g, vtk_file);
  }
  const auto run = test::run_command(
      "/usr/bin/python3 " SG_SOURCE_DIR "/tests/quality/vtk_quad_quality.py " + vtk_file);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const CellMetrics m = cell_metrics(g);
  const std::vector<double>* ours[] = {&m.jacobian,     &m.scaled_jacobian, &m.skew,
                                       &m.aspect_ratio, &m.taper,           &m.warpage,
                                       &m.stretch,      &m.condition,       &m.area};
  const char* names[] = {"jacobian", "scaled_jacobian", "skew",      "aspect_ratio", "taper",
                         "warpage",  "stretch",         "condition", "area"};
  // cell_metrics leaves the Jacobian and angle metrics of degenerate cells out (NaN): there the
  // Verdict functions themselves are compared with VTK.
  std::vector<char> degenerate(m.cell_count(), 0);
  for (const CellIndex& d : m.degenerate_cells) degenerate[size_t(m.cell_index(d.i, d.j))] = 1;
  auto verdict = [&](size_t c, int k) {
    const int i = int(c) % m.cells_i, j = int(c) / m.cells_i;
    const QuadCorners p = {g.point(i, j), g.point(i + 1, j), g.point(i + 1, j + 1),
                           g.point(i, j + 1)};
    switch (k) {
    case 0:
      return quad_jacobian(p);
    case 1:
      return quad_scaled_jacobian(p);
    case 2:
      return quad_skew(p);
    case 7:
      return quad_condition(p);
    }
    return (*ours[k])[c];
  };
  std::istringstream lines(run.out);
  size_t cells = 0, mismatches = 0;
  double worst = 0;
  for (size_t c = 0; c < m.cell_count(); ++c) {
    for (int k = 0; k < 9; ++k) {
      double vtk_value = NAN;
      REQUIRE(lines >> vtk_value);
      const double our = degenerate[c] ? verdict(c, k) : (*ours[k])[c];
      if (degenerate[c] && (k == 0 || k == 1 || k == 2 || k == 7)) CHECK(std::isnan((*ours[k])[c]));
      const double error = std::fabs(our - vtk_value) / std::max(1.0, std::fabs(vtk_value));
      worst = std::max(worst, error);
      if (!(error <= 1e-9)) {
        ++mismatches;
        std::ostringstream what;
        what << std::setprecision(17) << "cell (" << c % m.cells_i << "," << c / m.cells_i << ") "
             << names[k] << ": ours " << our << ", VTK " << vtk_value;
        FAIL_CHECK(what.str());
      }
    }
    ++cells;
  }
  CHECK(cells == m.cell_count());
  CHECK(mismatches == 0);
  double extra = 0;
  CHECK_FALSE(lines >> extra); // VTK had exactly as many cells
  WARN("compared " << cells << " cells x 9 metrics, largest relative difference " << worst);
}

} // namespace

TEST_CASE("verdict_quad agrees with vtkMeshQuality on a curved surface grid", "[quality][vtk]") {
  compare_with_vtk(test::curved_grid(41, 23));
}

TEST_CASE("verdict_quad agrees with vtkMeshQuality on an apex and a fold", "[quality][vtk]") {
  // A cone to its apex (the last row of cells collapses: p3 == p2), one node pushed through.
  auto g = test::make_grid(13, 9, [](double s, double t) {
    const double a = 1.7 * M_PI * s * s, r = 2 * (1 - t);
    return Vec3{r * std::cos(a), r * std::sin(a), 1.5 * t + 0.2 * (1 - t) * std::sin(5 * a)};
  });
  test::set_point(g, 6, 4, g.point(7, 5) + Vec3{0.05, 0.02, 0.1});
  const auto m = cell_metrics(g);
  CHECK(m.folded_cells.size() > 0);
  CHECK(m.degenerate_cells.size() == 12);
  compare_with_vtk(g);
}

TEST_CASE("verdict_quad agrees with vtkMeshQuality on a real smoothed CAD grid (.vts)",
          "[quality][vtk][pipeline]") {
  // The real pipeline: a wing face of wing_c172_pygeo_fixed.igs imported, gridded by TFI with
  // clustering, smoothed by the elliptic system, exported as .vts; VTK reads that file itself.
  for (const char* t : {"sg-import", "sg-tfi", "sg-smooth", "sg-export"})
    if (!test::file_exists(test::tool_path(t))) {
      test::skip(std::string(t) +
                 " not built: the pipeline cross-check is skipped (build all tools)");
      return;
    }
  if (!test::have_shared({"cad/wing_c172_pygeo_fixed.igs"})) return;
  test::TempDir dir;
  const std::string patches = dir.file("wing.nurbs.json"), tfi = dir.file("w1.tfi.sgrid"),
                    ell = dir.file("w1.ell.sgrid"), vts = dir.file("w1.ell.vts");
  const std::string steps[] = {
      test::tool_path("sg-import") + " " + test::shared_path("cad/wing_c172_pygeo_fixed.igs") +
          " -o " + patches,
      test::tool_path("sg-tfi") + " " + patches +
          " --patch 1 --size 61x25 --dist j=tanh:first=5 -o " + tfi,
      test::tool_path("sg-smooth") + " " + patches + " " + tfi + " -o " + ell,
      test::tool_path("sg-export") + " " + ell + " --format vts -o " + vts};
  for (const auto& step : steps) {
    const auto run = test::run_command(step);
    INFO(step << "\n" << run.err);
    REQUIRE(run.exit_code == 0);
  }
  const io::Grid grid = io::read_grid(ell);
  CHECK(grid.ni == 61);
  CHECK(cell_metrics(grid).folded_cells.empty());
  compare_with_vtk(grid, vts);
}
