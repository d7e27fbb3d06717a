// sg-tfi: algebraic surface grid by transfinite interpolation in (u,v) (paper §4).
// Entry header: libs/grid/include/surfgrid/grid/tfi_grid.h. Options: docs/tools/sg-tfi.md.
#include "surfgrid/core/error.h"
#include "surfgrid/core/tool_main.h"
#include "surfgrid/grid/param_folded_cells.h"
#include "surfgrid/grid/tfi_grid.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"

#include <filesystem> // create_directories
#include <iostream>
#include <sstream>

namespace {

// --dist SPEC | i=SPEC | j=SPEC | imin=SPEC | imax=SPEC | jmin=SPEC | jmax=SPEC, in order.
void apply_distributions(const std::vector<std::string>& values, sg::grid::TfiOptions& options) {
  using sg::io::Side;
  const std::vector<std::pair<std::string, std::vector<Side>>> targets = {
      {"imin=", {Side::imin}}, {"imax=", {Side::imax}},          {"jmin=", {Side::jmin}},
      {"jmax=", {Side::jmax}}, {"i=", {Side::jmin, Side::jmax}}, {"j=", {Side::imin, Side::imax}}};
  for (const std::string& value : values) {
    std::vector<Side> sides = {Side::imin, Side::imax, Side::jmin, Side::jmax};
    std::string spec = value;
    for (const auto& [prefix, which] : targets)
      if (value.compare(0, prefix.size(), prefix) == 0) {
        sides = which;
        spec = value.substr(prefix.size());
        break;
      }
    const sg::grid::Distribution d = sg::grid::parse_distribution(spec);
    for (Side s : sides) options.dist[int(s)] = d;
  }
}

std::vector<int> parse_corners(const std::string& text) {
  std::vector<int> corners;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      const int c = std::stoi(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
      corners.push_back(c);
    } catch (const std::exception&) {
      sg::throw_usage("--corners '" + text + "': expected 3 or 4 edge-use indices, e.g. 0,2,3,5");
    }
  }
  if (corners.size() != 3 && corners.size() != 4)
    sg::throw_usage("--corners '" + text + "': expected 3 or 4 edge-use indices, e.g. 0,2,3,5");
  return corners;
}

} // namespace

int main(int argc, char** argv) {
  sg::ToolInfo info;
  info.name = "sg-tfi";
  info.usage = "sg-tfi PATCHES.nurbs.json --patch N --size NIxNJ -o GRID.sgrid [--dist ...] "
               "[--corners ...]\n       sg-tfi PATCHES.nurbs.json --all --size NIxNJ -o DIR";
  info.description =
      "Build the algebraic surface grid of one patch (or of every patch, --all) by transfinite "
      "interpolation in the patch's (u,v): boundary distribution, distribution grid (s,t), TFI, "
      "surface evaluation (Khamayseh & Mastin 1996, section 4). i runs along the first side "
      "(u on a parametric rectangle); periodic faces are gridded all the way round, periodic in "
      "i. Faces with holes are refused (exit 2).";
  info.epilog = "--dist SPEC sets all sides; i=SPEC the two sides along i (jmin, jmax); j=SPEC "
                "those along j;\nimin=, imax=, jmin=, jmax= one side. SPEC: arc (default), param, "
                "tanh:first=F, tanh:last=L,\ntanh:first=F,last=L (spacings in model units). "
                "Later --dist options override earlier ones.\n"
                "Example: sg-tfi wing.nurbs.json --patch 2 --size 121x41 --dist "
                "j=tanh:first=0.01 -o w2.sgrid";
  std::string input, output, size, corners;
  std::vector<std::string> dists;
  int patch_id = 0, threads = 0;
  double corner_angle = 30.0;
  return sg::run_tool(
      info, argc, argv,
      [&](sg::ToolOptions& t) {
        t.options.add_options()("input", sg::po::value(&input)->required(),
                                "the patch file (.nurbs.json)")("patch", sg::po::value(&patch_id),
                                                                "the id of the patch to grid")(
            "all", "grid every patch; -o names a directory (DIR/patch-N.sgrid)")(
            "size", sg::po::value(&size)->required(), "nodes NIxNJ, e.g. 101x61")(
            "output,o", sg::po::value(&output)->required(), "the grid file (or directory, --all)")(
            "dist", sg::po::value(&dists)->composing(),
            "boundary distribution [SIDE=]SPEC, repeatable (see below)")(
            "corners", sg::po::value(&corners),
            "CAD faces: outer-loop use indices of the corners of nodes (0,0), (ni-1,0), "
            "(ni-1,nj-1)[, (0,nj-1)], e.g. 0,2,3,5")(
            "corner-angle", sg::po::value(&corner_angle)->default_value(30.0),
            "a loop junction turning by more than this (degrees) is a corner")(
            "threads", sg::po::value(&threads)->default_value(0),
            "--all: threads to use (0: all cores); results do not depend on it")(
            "text", "write the grid as text instead of binary doubles");
        t.positional.add("input", 1);
      },
      [&](const sg::po::variables_map& vm) {
        const bool all = vm.count("all") > 0;
        if (all == (vm.count("patch") > 0))
          sg::throw_usage("give exactly one of --patch N and --all");
        sg::grid::TfiOptions options;
        std::tie(options.ni, options.nj) = sg::parse_size(size, "size", 2);
        apply_distributions(dists, options);
        if (vm.count("corners")) options.region.corners = parse_corners(corners);
        if (!(corner_angle > 0 && corner_angle < 180))
          sg::throw_usage("--corner-angle must be between 0 and 180 degrees");
        options.region.corner_angle = corner_angle;
        const auto encoding =
            vm.count("text") ? sg::io::GridEncoding::text : sg::io::GridEncoding::binary;
        const sg::io::PatchFile file = sg::io::read_patch_file(input);

        if (!all) {
          const sg::io::Patch* patch = file.find_patch(patch_id);
          if (!patch)
            sg::throw_bad_input(input, "--patch " + std::to_string(patch_id),
                                "no such patch (the file has " +
                                    std::to_string(file.patches.size()) + " patches)");
          const sg::io::Grid grid = sg::grid::tfi_grid(file, *patch, options, input);
          sg::io::write_grid(grid, output, encoding);
          if (const int folded = sg::grid::param_folded_cells(grid))
            std::cerr << "sg-tfi: " << input << ": patch " << patch_id << ": warning: " << folded
                      << " of " << (grid.ni - 1) * (grid.nj - 1)
                      << " cells folded in (u,v); smooth or choose other corners\n";
          return 0;
        }
        std::error_code ec;
        std::filesystem::create_directories(output, ec);
        if (ec || !std::filesystem::is_directory(output))
          throw sg::Error(sg::ErrorKind::Output, output, "", "cannot create the directory");
        const auto results = sg::grid::tfi_grid_all(file, options, threads, input);
        int gridded = 0;
        for (const auto& r : results) {
          if (r.gridded) {
            const std::string path = output + "/patch-" + std::to_string(r.patch_id) + ".sgrid";
            sg::io::write_grid(r.grid, path, encoding);
            ++gridded;
            std::cout << "patch " << r.patch_id << ": gridded " << r.grid.ni << "x" << r.grid.nj
                      << " (" << r.region << ")";
            if (r.folded_cells) std::cout << ", " << r.folded_cells << " cells folded in (u,v)";
            std::cout << " -> " << path << "\n";
          } else {
            std::cout << "patch " << r.patch_id << ": skipped: " << r.reason << "\n";
          }
        }
        std::cout << "gridded " << gridded << " of " << results.size() << " patches, skipped "
                  << results.size() - gridded << "\n";
        if (gridded == 0)
          sg::throw_bad_input(input, "--all", "no patch could be gridded (see the list above)");
        return 0;
      });
}
