// sg-quality: grid quality metrics, reports and Makefile gates. The work is in
// quality/quality_report.h (run_quality_report); this file only maps flags to QualityOptions.
#include "surfgrid/core/tool_main.h"
#include "surfgrid/quality/quality_report.h"

#include <iostream>

int main(int argc, char** argv) {
  sg::ToolInfo info;
  info.name = "sg-quality";
  info.usage = "sg-quality GRID.sgrid [GRID2.sgrid ...] [--surface PATCHES.nurbs.json] "
               "[--blocks MODEL.blocks.json] [--json FILE|-] [--csv FILE] [--html FILE] "
               "[--require EXPR ...] [--color-by METRIC] [--worst N] [--summary]";
  info.description =
      "Computes the Verdict (vtkMeshQuality), CFD and conformality metrics of every cell of "
      "each grid, prints a table of their statistics (min, percentiles, max, mean, worst cells) "
      "and optionally writes JSON, per-cell CSV and a self-contained HTML page. Several grids "
      "are compared side by side. Gates (--require) make it a Makefile check.";
  info.epilog =
      "Gate expressions: STAT.METRIC OP NUMBER, STAT one of min max mean p1 p5 p50 p95 p99, OP "
      "one of >= <= > < == !=, or count_folded / count_degenerate / count_cells OP NUMBER, or "
      "(with --blocks) model.FIGURE OP NUMBER, e.g. 'model.unmatched==0'.\n"
      "Example: sg-quality f3.tfi.sgrid f3.ell.sgrid --html q.html --require "
      "'min.scaled_jacobian>=0.3' --require 'count_folded==0'\n"
      "A failed gate exits 3 and names the gate, the grid and by how much it missed.\n"
      "Metrics and the JSON schema: docs/quality-report.md.";
  return sg::run_tool(
      info, argc, argv,
      [](sg::ToolOptions& tool) {
        tool.options.add_options()("grids", sg::po::value<std::vector<std::string>>()->multitoken(),
                                   "grid files (.sgrid), positional")(
            "surface", sg::po::value<std::string>(),
            "patch file (.nurbs.json) the grids lie on: adds surface distances")(
            "blocks", sg::po::value<std::string>(),
            "the blocks file the grids were made from (sg-tfi --blocks): adds the model section "
            "(unmatched interface nodes, holes, spacing jumps across interfaces, growth ratio) "
            "and model.FIGURE gates")("json", sg::po::value<std::string>(),
                                      "write the JSON report to FILE ('-': stdout)")(
            "csv", sg::po::value<std::string>(), "write every cell's metrics to FILE")(
            "html", sg::po::value<std::string>(), "write a self-contained HTML page to FILE")(
            "require", sg::po::value<std::vector<std::string>>()->composing(),
            "a gate, e.g. 'min.scaled_jacobian>=0.3' (repeatable)")(
            "color-by", sg::po::value<std::string>()->default_value("scaled_jacobian"),
            "metric colouring the HTML grid view")("worst", sg::po::value<int>()->default_value(5),
                                                   "worst cells listed per metric")(
            "summary", "print one line per grid (nodes, folded, degenerate, min scaled Jacobian, "
                       "max equiangle skew, mean and max orthogonality deviation, max area "
                       "ratio) instead of the tables");
        tool.positional.add("grids", -1);
      },
      [](const sg::po::variables_map& vm) {
        sg::quality::QualityOptions options;
        if (vm.count("grids")) options.grid_paths = vm["grids"].as<std::vector<std::string>>();
        if (vm.count("surface")) options.surface_path = vm["surface"].as<std::string>();
        if (vm.count("blocks")) options.blocks_path = vm["blocks"].as<std::string>();
        if (vm.count("json")) options.json_path = vm["json"].as<std::string>();
        if (vm.count("csv")) options.csv_path = vm["csv"].as<std::string>();
        if (vm.count("html")) options.html_path = vm["html"].as<std::string>();
        if (vm.count("require")) options.require = vm["require"].as<std::vector<std::string>>();
        options.color_by = vm["color-by"].as<std::string>();
        options.worst = vm["worst"].as<int>();
        options.summary = vm.count("summary") > 0;
        sg::quality::run_quality_report(options, std::cout);
        return 0;
      });
}
