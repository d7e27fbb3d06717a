// sg-export: grid files to Plot3D, VTK or CGNS (the work is in io/export_grids.h); patch files to
// STEP or IGES through cad/export_step_iges.h when this build has it.
#include "surfgrid/core/error.h"
#include "surfgrid/core/read_bytes.h"
#include "surfgrid/core/sha256.h"
#include "surfgrid/core/tool_main.h"
#include "surfgrid/io/block_grids.h"
#include "surfgrid/io/block_orientation.h"
#include "surfgrid/io/export_connectivity.h"
#include "surfgrid/io/export_grids.h"
#include "surfgrid/io/grid.h"
#ifdef SG_HAVE_QUALITY
#include "surfgrid/quality/cell_metric_fields.h"
#endif
#ifdef SG_HAVE_CAD_EXPORT
#include "surfgrid/cad/export_step_iges.h"
#include "surfgrid/io/patch.h"
#endif

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

// A patch file is JSON naming the format "surfgrid-nurbs" (DESIGN.md); decided by content.
bool is_patch_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(&head[0], std::streamsize(head.size()));
  head.resize(size_t(in.gcount()));
  return head.find("\"surfgrid-nurbs\"") != std::string::npos;
}

// "dir/f3.ell.sgrid" -> "f3.ell": the block name.
std::string block_name(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  const size_t dot = name.rfind(".sgrid");
  if (dot != std::string::npos && dot > 0 && dot + 6 == name.size()) name.resize(dot);
  return name;
}

sg::io::ExportOptions export_options(const sg::po::variables_map& vm) {
  sg::io::ExportOptions options;
  options.format = sg::io::parse_export_format(vm["format"].as<std::string>());
  if (vm.count("ascii") && vm.count("binary"))
    sg::throw_usage("--ascii and --binary exclude each other");
  options.ascii = vm.count("ascii") > 0;
  const std::string precision = vm["precision"].as<std::string>();
  if (precision == "single")
    options.precision = sg::io::Precision::single_precision;
  else if (precision != "double")
    sg::throw_usage("--precision: '" + precision + "' is not double or single");
  if (vm.count("byte-order")) {
    const std::string order = vm["byte-order"].as<std::string>();
    if (order == "little")
      options.byte_order = sg::io::ByteOrder::little_endian;
    else if (order == "big")
      options.byte_order = sg::io::ByteOrder::big_endian;
    else
      sg::throw_usage("--byte-order: '" + order + "' is not little or big");
  }
  options.record_markers = vm.count("record-markers") > 0;
  options.multi_block = vm.count("multi-block") > 0;
  options.iblank = vm.count("iblank") > 0;
  options.base64 = vm.count("base64") > 0;
  if (vm.count("cgns-fields")) {
    const std::string node = vm["cgns-fields"].as<std::string>();
    if (node == "flow-solution")
      options.cgns_fields = sg::io::CgnsFieldsNode::flow_solution;
    else if (node == "discrete-data")
      options.cgns_fields = sg::io::CgnsFieldsNode::discrete_data;
    else
      sg::throw_usage("--cgns-fields: '" + node + "' is not flow-solution or discrete-data");
  }
  return options;
}

int export_patches(const std::vector<std::string>& inputs, const std::string& format,
                   const std::string& output) {
#ifdef SG_HAVE_CAD_EXPORT
  if (inputs.size() != 1) sg::throw_usage("--format " + format + " exports one patch file");
  sg::cad::export_step_iges(sg::io::read_patch_file(inputs[0]), output,
                            format == "step" ? sg::cad::CadFormat::step : sg::cad::CadFormat::iges);
  return 0;
#else
  (void)inputs, (void)output;
  sg::throw_usage("--format " + format + ": this build of sg-export has no STEP/IGES export");
#endif
}

// Plot3D readers (hyperbolic marchers) march along i x j: every block turned so that its normal
// agrees with its neighbours' across each interface and points out of a closed model.
void orient_for_plot3d(const sg::io::BlocksFile& file, const std::string& path,
                       const std::string& hash, std::vector<sg::io::Grid>& grids) {
  std::vector<const sg::io::Grid*> pointers;
  std::vector<std::string> names;
  for (const auto& g : grids) pointers.push_back(&g), names.push_back(g.block_name);
  const auto of = sg::io::blocks_of_grids(file, path, hash, pointers, names);
  const sg::io::BlockTurns turns = sg::io::orient_blocks(file, of, pointers);
  if (turns.conflicts)
    std::fprintf(stderr,
                 "sg-export: warning: %s: %d interfaces cannot be oriented consistently (a "
                 "non-orientable set of blocks)\n",
                 path.c_str(), turns.conflicts);
  for (size_t k = 0; k < grids.size(); ++k)
    if (turns.turn[k]) grids[k] = sg::io::reversed_in_i(grids[k]);
}

} // namespace

int main(int argc, char** argv) {
  sg::ToolInfo info;
  info.name = "sg-export";
  info.usage = "sg-export GRID.sgrid [GRID2.sgrid ...] --format plot3d|vts|vtm|cgns -o OUT "
               "[options]\n       sg-export PATCHES.nurbs.json --format step|iges -o OUT";
  info.description =
      "Write grid files in the formats solvers and viewers read: Plot3D (one multi-block file for "
      "several grids; each block ni x nj x 1), VTK XML (.vts for one grid, .vtm plus one .vts per "
      "grid beside it) or CGNS (one zone per grid). Coordinates in the grids' units, u,v as point "
      "fields, with --quality the cell metrics of sg-quality as cell fields. A patch file "
      "(recognised by content) exports to STEP or IGES. Every file is written atomically.";
  info.epilog = "Examples:\n"
                "  sg-export f3.ell.sgrid --format plot3d --record-markers -o f3.xyz\n"
                "  sg-export f1.sgrid f2.sgrid --format vtm --quality -o model.vtm\n"
                "  sg-export f3.ell.sgrid --format cgns --precision single -o f3.cgns\n"
                "  sg-export --blocks m.blocks.json grids/*.sgrid --format cgns -o m.cgns\n"
                "Formats in detail: docs/exports.md.";
  return sg::run_tool(
      info, argc, argv,
      [](sg::ToolOptions& tool) {
        tool.options.add_options()(
            "format", sg::po::value<std::string>()->required(),
            "plot3d, vts, vtm or cgns for grid files; step or iges for a patch file")(
            "output,o", sg::po::value<std::string>()->required(), "the output file")(
            "binary", "binary data (the default): Plot3D unformatted, VTK raw appended")(
            "ascii", "text: Plot3D formatted, VTK format=\"ascii\" (not CGNS)")(
            "precision", sg::po::value<std::string>()->default_value("double"),
            "double or single: the width of coordinates and fields")(
            "byte-order", sg::po::value<std::string>(),
            "little (default) or big: byte order of binary Plot3D and VTK")(
            "record-markers", "binary Plot3D with Fortran record markers (unformatted sequential)")(
            "multi-block", "Plot3D: write the block count even for one grid")(
            "iblank", "Plot3D: add an iblank array (all 1)")(
            "base64", "VTK: inline base64 data instead of raw appended data")(
            "cgns-fields", sg::po::value<std::string>(),
            "CGNS: where u,v and cell fields go: flow-solution (default; VTK/ParaView read it) "
            "or discrete-data (no cgnscheck style warnings)")(
            "quality", "add the cell metrics of sg-quality as cell fields (vts, vtm, cgns)")(
            "blocks", sg::po::value<std::string>(),
            "the blocks file the grids were made from (sg-block, sg-tfi --blocks): CGNS gets its "
            "1-to-1 interfaces, seams and free sides as GridConnectivity1to1_t and BC_t")(
            "input", sg::po::value<std::vector<std::string>>()->required(),
            "grid files (.sgrid) or one patch file (positional)");
        tool.positional.add("input", -1);
      },
      [](const sg::po::variables_map& vm) {
        const auto inputs = vm["input"].as<std::vector<std::string>>();
        const std::string output = vm["output"].as<std::string>();
        const std::string format = vm["format"].as<std::string>();
        if (format == "step" || format == "iges") return export_patches(inputs, format, output);
        if (format != "plot3d" && format != "vts" && format != "vtm" && format != "cgns")
          sg::throw_usage("--format: unknown format '" + format +
                          "' (plot3d, vts, vtm, cgns for grid files; step, iges for a patch file)");
        const sg::io::ExportOptions options = export_options(vm);
        const bool quality = vm.count("quality") > 0;
        sg::io::check_export_options(options, inputs.size(), quality);
#ifndef SG_HAVE_QUALITY
        if (quality) sg::throw_usage("--quality: this build of sg-export has no libs/quality");
#endif
        std::vector<sg::io::Grid> grids;
        grids.reserve(inputs.size());
        for (const std::string& input : inputs) {
          if (is_patch_file(input))
            sg::throw_bad_input(input, "",
                                "is a patch file; plot3d, vts, vtm and cgns export grid files "
                                "(.sgrid), patches export with --format step or iges");
          grids.push_back(sg::io::read_grid(input));
        }
        std::vector<sg::io::ExportBlock> blocks;
        for (size_t b = 0; b < grids.size(); ++b) {
          sg::io::ExportBlock block{&grids[b], block_name(inputs[b]), {}, {}, {}};
#ifdef SG_HAVE_QUALITY
          if (quality)
            for (auto& [name, values] : sg::quality::cell_metric_fields(grids[b]))
              block.cell_fields.push_back({name, std::move(values)});
#endif
          blocks.push_back(std::move(block));
        }
        if (vm.count("blocks")) {
          const std::string path = vm["blocks"].as<std::string>();
          const std::string bytes = sg::read_file_bytes(path);
          const sg::io::BlocksFile file = sg::io::parse_blocks_file(bytes, path);
          const std::string hash = sg::sha256_hex(bytes);
          sg::io::add_block_connectivity(file, path, hash, blocks);
          if (options.format == sg::io::ExportFormat::plot3d)
            orient_for_plot3d(file, path, hash, grids);
        }
        sg::io::export_grids(blocks, output, options);
        return 0;
      });
}
