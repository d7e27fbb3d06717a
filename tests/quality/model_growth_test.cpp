// sg-quality --blocks on a real model: ../shared/cad/exhaust.stp through sg-import, sg-block
// (spacing 8 mm) and sg-tfi --blocks. Every cell's growth_ratio in the CSV must be the larger of
// its growth inside its grid (cell_metrics) and the size ratio to the cell across each declared
// interface, the latter recomputed here from the grid files and the blocks file alone.
// SKIPPED (exit 77) when the shared data or a tool is missing.
#include "surfgrid/io/block_grids.h"
#include "surfgrid/io/blocks.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/quality/cell_metrics.h"

#include "test_support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>
#include <sstream>

using namespace sg;

namespace {

// The size across the side of the cell beside side nodes k and k+1: the mean of the two grid
// line steps from those nodes into the grid.
double size_across(const io::Grid& g, io::Side side, int k) {
  const auto in = io::side_inward(side);
  auto step = [&](int n) {
    const auto ij = io::side_node(g, side, n);
    return g.point(ij[0] + in[0], ij[1] + in[1]) - g.point(ij[0], ij[1]);
  };
  return norm(0.5 * (step(k) + step(k + 1)));
}

// "grid i j" -> growth_ratio, from the CSV report.
std::map<std::string, double> csv_growth(const std::string& text) {
  std::istringstream csv(text);
  std::string line, cell;
  std::getline(csv, line);
  std::vector<std::string> columns;
  for (std::istringstream h(line); std::getline(h, cell, ',');) columns.push_back(cell);
  const size_t at =
      size_t(std::find(columns.begin(), columns.end(), "growth_ratio") - columns.begin());
  REQUIRE(at < columns.size());
  std::map<std::string, double> out;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    for (std::istringstream r(line); std::getline(r, cell, ',');) cells.push_back(cell);
    REQUIRE(cells.size() > at);
    out[cells[0] + " " + cells[1] + " " + cells[2]] = std::stod(cells[at]);
  }
  return out;
}

} // namespace

TEST_CASE("sg-quality --blocks: exhaust.stp, growth ratio across every interface",
          "[quality][cli]") {
  if (!test::have_shared({"cad/exhaust.stp"}) ||
      !test::have_tools({"sg-import", "sg-block", "sg-tfi", "sg-quality"}))
    return;
  test::TempDir dir;
  const std::string patches = dir.file("e.nurbs.json"), blocks = dir.file("e.blocks.json"),
                    grids = dir.file("grids");
  for (const std::string& command :
       {test::tool_path("sg-import") + " " + test::shared_path("cad/exhaust.stp") + " -o " +
            patches,
        test::tool_path("sg-block") + " " + patches + " --spacing 8 -o " + blocks,
        test::tool_path("sg-tfi") + " " + patches + " --blocks " + blocks + " --all -o " + grids}) {
    const auto r = test::run_command(command);
    INFO(command << "\n" << r.err);
    REQUIRE(r.exit_code == 0);
  }
  const io::BlocksFile bf = io::read_blocks_file(blocks);
  std::map<int, io::Grid> grid_of;
  std::map<int, std::string> name_of;
  std::string paths;
  for (const io::Block& b : bf.blocks) {
    name_of[b.id] = grids + "/" + b.name + ".tfi.sgrid";
    grid_of[b.id] = io::read_grid(name_of[b.id]);
    paths += " " + name_of[b.id];
  }
  const auto run = test::run_command(test::tool_path("sg-quality") + " --blocks " + blocks + paths +
                                     " --csv " + dir.file("q.csv") + " --json -");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const auto growth = csv_growth(test::read_file(dir.file("q.csv")));

  // Expected: inside each grid, raised by every interface the cell lies on.
  std::map<std::string, double> expected;
  for (const auto& [id, g] : grid_of) {
    const quality::CellMetrics m = quality::cell_metrics(g);
    for (int j = 0; j < m.cells_j; ++j)
      for (int i = 0; i < m.cells_i; ++i)
        expected[name_of[id] + " " + std::to_string(i) + " " + std::to_string(j)] =
            m.growth_ratio[size_t(m.cell_index(i, j))];
  }
  int raised = 0;
  double largest_across = 1;
  for (const io::BlockInterface& f : bf.interfaces) {
    const io::Grid &a = grid_of.at(f.block), &b = grid_of.at(f.donor);
    const int step = f.donor_end > f.donor_begin ? 1 : -1;
    for (int k = f.begin; k < f.end; ++k) {
      const int kb = f.donor_begin + step * (k - f.begin), kb_low = std::min(kb, kb + step);
      const double ha = size_across(a, io::Side(f.side), k),
                   hb = size_across(b, io::Side(f.donor_side), kb_low);
      const double ratio = std::max(ha, hb) / std::min(ha, hb);
      largest_across = std::max(largest_across, ratio);
      auto cell_key = [&](int id, const io::Grid& g, int side, int n) {
        const auto ij = io::side_node(g, io::Side(side), n);
        return name_of[id] + " " + std::to_string(std::min(ij[0], g.ni - 2)) + " " +
               std::to_string(std::min(ij[1], g.nj - 2));
      };
      for (const std::string& key :
           {cell_key(f.block, a, f.side, k), cell_key(f.donor, b, f.donor_side, kb_low)}) {
        if (ratio > expected.at(key) * (1 + 1e-9)) ++raised;
        expected[key] = std::max(expected[key], ratio);
      }
    }
  }
  REQUIRE(growth.size() == expected.size());
  for (const auto& [key, value] : expected) {
    INFO(key);
    REQUIRE(growth.count(key) == 1);
    CHECK(growth.at(key) == Approx(value).epsilon(1e-12));
  }
  CHECK(raised > 0); // some cells beside an interface grow more across it than inside
  const auto j = nlohmann::json::parse(run.out);
  double largest_grid = 1;
  for (const auto& g : j["grids"])
    largest_grid = std::max(largest_grid, g["metrics"]["growth_ratio"]["max"].get<double>());
  CHECK(j["model"]["max_growth_ratio"].get<double>() == largest_grid);
  CHECK(largest_grid >= largest_across * (1 - 1e-12));
  WARN(test::formatted("exhaust.stp at 8 mm: %zu blocks, %d interface cells raised, largest "
                       "growth across an interface %.4g, model max growth %.4g, max jump %.4g",
                       bf.blocks.size(), raised, largest_across, largest_grid,
                       j["model"]["max_interface_jump"].get<double>()));
}
