// sg-block: the blocking of a whole CAD model (blocks file), for watertight multi-block grids.
// Entry header: libs/block/include/surfgrid/block/blocking.h. Options: docs/tools/sg-block.md.
#include "surfgrid/block/blocking.h"
#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/tool_main.h"
#include "surfgrid/io/blocks.h"
#include "surfgrid/io/patch.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace {

int parse_int(const std::string& text, const std::string& option) {
  try {
    size_t used = 0;
    const int v = std::stoi(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  sg::throw_usage(option + ": '" + text + "' is not an integer");
}

// "1,4-7" -> 1 4 5 6 7.
std::vector<int> parse_ids(const std::string& text, const std::string& option) {
  std::vector<int> ids;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t dash = item.find('-', 1);
    if (dash == std::string::npos) {
      ids.push_back(parse_int(item, option));
      continue;
    }
    const int a = parse_int(item.substr(0, dash), option),
              b = parse_int(item.substr(dash + 1), option);
    if (b < a || b - a > 1000000) sg::throw_usage(option + ": bad range '" + item + "'");
    for (int k = a; k <= b; ++k) ids.push_back(k);
  }
  if (ids.empty()) sg::throw_usage(option + ": empty list");
  return ids;
}

// ID=VALUE -> (ID, VALUE).
std::pair<int, std::string> keyed(const std::string& text, const std::string& option) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    sg::throw_usage(option + " '" + text + "': expected ID=VALUE");
  return {parse_int(text.substr(0, eq), option), text.substr(eq + 1)};
}

void write_make_rules(const sg::io::BlocksFile& blocks, const std::string& patches,
                      const std::string& blocks_path, const std::string& path) {
  sg::write_file_atomically(
      path,
      [&](std::ostream& os) {
        os << "# Made by sg-block from " << patches
           << ": one rule per block (docs/tools/sg-block.md).\n"
           << "# Include it in a Makefile; SG_TFI and SG_BLOCK_DIR may be set before.\n"
           << "SG_TFI ?= sg-tfi\nSG_BLOCK_DIR ?= grids\nSG_BLOCKS :=";
        for (const sg::io::Block& b : blocks.blocks) os << " " << b.name;
        os << "\nSG_BLOCK_GRIDS := $(SG_BLOCKS:%=$(SG_BLOCK_DIR)/%.tfi.sgrid)\n";
        for (const sg::io::Block& b : blocks.blocks)
          os << "$(SG_BLOCK_DIR)/" << b.name << ".tfi.sgrid: " << patches << " " << blocks_path
             << "\n\t@mkdir -p $(SG_BLOCK_DIR)\n\t$(SG_TFI) " << patches << " --blocks "
             << blocks_path << " --block " << b.id << " -o $@\n";
      },
      false);
}

} // namespace

int main(int argc, char** argv) {
  sg::ToolInfo info;
  info.name = "sg-block";
  info.usage = "sg-block MODEL.nurbs.json --spacing H -o MODEL.blocks.json [--make-rules FILE]";
  info.description =
      "Block a whole CAD model: every face becomes a logical four-sided block (corners by turning "
      "angle, the rule sg-tfi uses; a three-sided face gets a collapsed side, a face with a seam "
      "one periodic block; a face with more corners is submapped from its reflex corners, a face "
      "with holes a box around each hole and blocks around it, a disk a butterfly of five), every "
      "CAD edge "
      "gets one node distribution shared by all blocks on it, "
      "and the node counts of all edges are chosen at once by an integer program (GLPK) so that "
      "opposite sides of every block agree and each edge is close to length / H (more, graded "
      "with tanh, where a grid line runs into it from a much shorter spacing). Writes the "
      "blocks file (blocks, edges with their node parameters, interfaces, free sides); grid it "
      "with sg-tfi --blocks.";
  info.epilog = "Edges deviating from length / H by more than 2x are reported on stderr with the "
                "faces that forced them.\nExample: sg-block exhaust.nurbs.json --spacing 5 -o "
                "exhaust.blocks.json --make-rules exhaust.mk";
  std::string input, output, patches, make_rules;
  std::vector<std::string> dists, corners;
  sg::block::BlockOptions options;
  return sg::run_tool(
      info, argc, argv,
      [&](sg::ToolOptions& t) {
        t.options.add_options()("input", sg::po::value(&input)->required(),
                                "the patch file (.nurbs.json)")(
            "spacing", sg::po::value(&options.spacing)->required(),
            "target cell size H along edges, model units")(
            "output,o", sg::po::value(&output)->required(), "the blocks file (.blocks.json)")(
            "patches", sg::po::value(&patches), "block only these patches, e.g. 1,4-7")(
            "min-cells", sg::po::value(&options.min_cells)->default_value(1),
            "at least this many cells per edge")(
            "max-turn", sg::po::value(&options.max_turn)->default_value(0.0),
            "refine edges so that no cell turns by more than this (degrees; 0: off)")(
            "corner-angle", sg::po::value(&options.corner_angle)->default_value(30.0),
            "a loop junction turning by more than this (degrees) is a corner")(
            "corners", sg::po::value(&corners)->composing(),
            "PATCH=LIST: that face's corners as sg-tfi --corners, repeatable")(
            "dist", sg::po::value(&dists)->composing(),
            "EDGE=SPEC: that edge's distribution (arc, tanh:first=F,last=L), repeatable")(
            "make-rules", sg::po::value(&make_rules),
            "also write a make fragment, one rule per block")(
            "skip-unsupported", "leave out faces that cannot be blocked (listed in the file)")(
            "hole-blocks", sg::po::value(&options.hole_blocks)->default_value("four"),
            "faces with holes: four (a box and blocks around each hole) or o-grid (one hole)")(
            "verbose,v", "print a summary of the blocking on stdout");
        t.positional.add("input", 1);
      },
      [&](const sg::po::variables_map& vm) {
        if (vm.count("patches")) options.patches = parse_ids(patches, "--patches");
        for (const std::string& c : corners) {
          const auto [id, list] = keyed(c, "--corners");
          options.corners[id] = parse_ids(list, "--corners");
        }
        for (const std::string& d : dists) {
          const auto [id, spec] = keyed(d, "--dist");
          options.distributions[id] = sg::grid::parse_distribution(spec);
        }
        if (!(options.corner_angle > 0 && options.corner_angle < 180))
          sg::throw_usage("--corner-angle must be between 0 and 180 degrees");
        options.skip_unsupported = vm.count("skip-unsupported") > 0;
        if (options.hole_blocks != "four" && options.hole_blocks != "o-grid")
          sg::throw_usage("--hole-blocks: four or o-grid, not '" + options.hole_blocks + "'");
        const sg::io::PatchFile file = sg::io::read_patch_file(input);
        sg::block::BlockingReport report;
        sg::io::BlocksFile blocks = sg::block::make_blocks(file, input, options, &report);
        blocks.generator = std::string("sg-block ") + sg::version_string();
        sg::io::write_blocks_file(blocks, output);
        if (!make_rules.empty()) write_make_rules(blocks, input, output, make_rules);
        for (const std::string& d : report.deviations)
          std::cerr << "sg-block: " << input << ": warning: " << d << "\n";
        for (const sg::io::BlockSkipped& s : blocks.skipped)
          std::cerr << "sg-block: " << input << ": patch " << s.patch << ": left out: " << s.reason
                    << "\n";
        if (vm.count("verbose"))
          std::cout << report.faces << " faces -> " << report.blocks << " blocks, " << report.edges
                    << " edges (" << report.pieces << " pieces), " << blocks.interfaces.size()
                    << " interfaces, " << blocks.free_sides.size() << " free sides, "
                    << blocks.skipped.size() << " faces left out, "
                    << std::count_if(report.deviations.begin(), report.deviations.end(),
                                     [](const std::string& d) { return d.rfind("edge", 0) == 0; })
                    << " edges and "
                    << std::count_if(report.deviations.begin(), report.deviations.end(),
                                     [](const std::string& d) { return d.rfind("cut", 0) == 0; })
                    << " cuts off target by more than 2x\n";
        return 0;
      });
}
