// sg-tfi: algebraic surface grid by transfinite interpolation in (u,v) (paper §4).
// Entry header: libs/grid/include/surfgrid/grid/tfi_grid.h. Options: docs/tools/sg-tfi.md.
#include "surfgrid/block/block_grid.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/parallel.h"
#include "surfgrid/core/read_bytes.h"
#include "surfgrid/core/sha256.h"
#include "surfgrid/core/tool_main.h"
#include "surfgrid/grid/tfi_grid.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/grid_folds.h"
#include "surfgrid/io/patch.h"

#include <filesystem> // create_directories
#include <iostream>
#include <sstream>
#include <type_traits>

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

// A comma-separated list of numbers with from..to entries; anything else is a usage error that
// quotes `option`, the text and what was expected.
template <class T>
std::vector<T> parse_list(const std::string& option, const std::string& text, size_t from,
                          size_t to, const std::string& expected) {
  const std::string error = option + " '" + text + "': expected " + expected;
  std::vector<T> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      const T value = std::is_integral_v<T> ? T(std::stoi(item, &used)) : T(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
      values.push_back(value);
    } catch (const std::exception&) {
      sg::throw_usage(error);
    }
  }
  if (values.size() < from || values.size() > to) sg::throw_usage(error);
  return values;
}

std::vector<int> parse_corners(const std::string& text) {
  return parse_list<int>("--corners", text, 3, 4, "3 or 4 edge-use indices, e.g. 0,2,3,5");
}

std::vector<double> parse_split_at(const std::string& text) {
  return parse_list<double>("--split-at", text, 1, 4,
                            "1 to 4 fractions of the loop's length, e.g. 0.3125,0.5625");
}

void make_directory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw sg::Error(sg::ErrorKind::Output, dir, "", "cannot create the directory");
}

// sg-tfi --blocks: grid one block (--block K) or all of them (--all) from the blocks file.
int grid_blocks(const std::string& input, const std::string& blocks_path, bool all, int block_id,
                const std::string& output, sg::io::GridEncoding encoding, int threads) {
  const sg::io::PatchFile file = sg::io::read_patch_file(input);
  const std::string bytes = sg::read_file_bytes(blocks_path);
  const sg::io::BlocksFile blocks = sg::io::parse_blocks_file(bytes, blocks_path);
  if (blocks.patch_sha256 != sg::sha256_file(input))
    sg::throw_bad_input(blocks_path, "/patch_file",
                        "made from another patch file than " + input + " (" + blocks.patch_file +
                            ", SHA-256 differs): run sg-block again");
  const std::string name = std::filesystem::path(blocks_path).filename().string();
  const std::string hash = sg::sha256_hex(bytes);
  auto grid_one = [&](const sg::io::Block& b) {
    try {
      return sg::block::block_grid(file, blocks, b, name, hash);
    } catch (const sg::Error& e) {
      if (!e.file().empty()) throw;
      throw sg::Error(e.kind(), blocks_path, e.place(), e.reason());
    }
  };
  auto warn_folded = [&](const sg::block::BlockGrid& r) {
    if (!r.folds.empty())
      std::cerr << "sg-tfi: " << blocks_path << ": block " << r.grid.block_id
                << ": warning: " << r.folds << "\n";
  };
  if (!all) {
    const sg::io::Block* b = blocks.find_block(block_id);
    if (!b)
      sg::throw_bad_input(blocks_path, "--block " + std::to_string(block_id),
                          "no such block (the file has " + std::to_string(blocks.blocks.size()) +
                              ")");
    const sg::block::BlockGrid r = grid_one(*b);
    sg::io::write_grid(r.grid, output, encoding);
    warn_folded(r);
    return 0;
  }
  make_directory(output);
  const int count = int(blocks.blocks.size());
  std::vector<sg::block::BlockGrid> results(static_cast<size_t>(count));
  // A watertight model needs every block: the first block's error (by index) stops the run.
  sg::parallel_for(results.size(), threads,
                   [&](size_t k) { results[k] = grid_one(blocks.blocks[k]); });
  double gap = 0;
  for (const sg::block::BlockGrid& r : results) {
    const std::string path = output + "/" + r.grid.block_name + ".tfi.sgrid";
    sg::io::write_grid(r.grid, path, encoding);
    warn_folded(r);
    gap = std::max(gap, r.max_edge_gap);
  }
  std::cout << "gridded " << count << " blocks into " << output
            << "; largest distance between a face's S(u,v) and its edge points: " << gap << " "
            << file.units << "\n";
  return 0;
}

// sg-tfi --patch N: grid one patch; a folded grid is written with a warning.
int grid_patch(const sg::io::PatchFile& file, const std::string& input, int patch_id,
               const sg::grid::TfiOptions& options, const std::string& output,
               sg::io::GridEncoding encoding, bool verbose) {
  const sg::io::Patch* patch = file.find_patch(patch_id);
  if (!patch)
    sg::throw_bad_input(input, "--patch " + std::to_string(patch_id),
                        "no such patch (the file has " + std::to_string(file.patches.size()) +
                            " patches)");
  std::string region;
  const sg::io::Grid grid = sg::grid::tfi_grid(file, *patch, options, input, &region);
  sg::io::write_grid(grid, output, encoding);
  if (verbose)
    std::cerr << "sg-tfi: " << input << ": patch " << patch_id << ": gridded " << grid.ni << "x"
              << grid.nj << " (" << region << ") -> " << output << "\n";
  const std::string folds = sg::io::describe_folds(sg::io::grid_folds(grid), grid);
  if (!folds.empty())
    std::cerr << "sg-tfi: " << input << ": patch " << patch_id << ": warning: " << folds
              << "; smooth or choose other corners\n";
  return 0;
}

// sg-tfi --all: grid every patch that can be gridded into DIR/patch-N.sgrid, one line per patch;
// bad input when none can.
int grid_all_patches(const sg::io::PatchFile& file, const std::string& input,
                     const sg::grid::TfiOptions& options, const std::string& output,
                     sg::io::GridEncoding encoding, int threads) {
  make_directory(output);
  const auto results = sg::grid::tfi_grid_all(file, options, threads, input);
  int gridded = 0;
  for (const auto& r : results) {
    if (r.gridded) {
      const std::string path = output + "/patch-" + std::to_string(r.patch_id) + ".sgrid";
      sg::io::write_grid(r.grid, path, encoding);
      ++gridded;
      std::cout << "patch " << r.patch_id << ": gridded " << r.grid.ni << "x" << r.grid.nj << " ("
                << r.region << ")";
      if (!r.folds.empty()) std::cout << ", " << r.folds;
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
}

} // namespace

int main(int argc, char** argv) {
  sg::ToolInfo info;
  info.name = "sg-tfi";
  info.usage = "sg-tfi PATCHES.nurbs.json --patch N --size NIxNJ -o GRID.sgrid [--dist ...] "
               "[--corners ...] [--split-at ...]\n       sg-tfi PATCHES.nurbs.json --all --size "
               "NIxNJ -o DIR\n"
               "       sg-tfi PATCHES.nurbs.json --blocks B.blocks.json (--block K -o GRID.sgrid | "
               "--all -o DIR)";
  info.description =
      "Build the algebraic surface grid of one patch (or of every patch, --all) by transfinite "
      "interpolation in the patch's (u,v): boundary distribution, distribution grid (s,t), TFI, "
      "surface evaluation (Khamayseh & Mastin 1996, section 4). i runs along the first side "
      "(u on a parametric rectangle); periodic faces are gridded all the way round, periodic in "
      "i. Faces with holes are refused (exit 2). Where the default corners of a CAD face give a "
      "folded grid, the other admissible corner choices (on a loop of fewer than 3 corners, other "
      "split points) are tried and the best unfolded grid is taken (-v names them).";
  info.epilog = "--dist SPEC sets all sides; i=SPEC the two sides along i (jmin, jmax); j=SPEC "
                "those along j;\nimin=, imax=, jmin=, jmax= one side. SPEC: arc (default), param, "
                "tanh:first=F, tanh:last=L,\ntanh:first=F,last=L (spacings in model units). "
                "Later --dist options override earlier ones.\n"
                "Example: sg-tfi wing.nurbs.json --patch 2 --size 121x41 --dist "
                "j=tanh:first=0.01 -o w2.sgrid";
  std::string input, output, size, corners, split_at, blocks;
  std::vector<std::string> dists;
  int patch_id = 0, block_id = 0, threads = 0;
  double corner_angle = 30.0;
  return sg::run_tool(
      info, argc, argv,
      [&](sg::ToolOptions& t) {
        t.options.add_options()("input", sg::po::value(&input)->required(),
                                "the patch file (.nurbs.json)")("patch", sg::po::value(&patch_id),
                                                                "the id of the patch to grid")(
            "all", "grid every patch; -o names a directory (DIR/patch-N.sgrid)")(
            "size", sg::po::value(&size), "nodes NIxNJ, e.g. 101x61 (not with --blocks)")(
            "blocks", sg::po::value(&blocks),
            "grid the blocks of this blocks file (sg-block): --block K or --all "
            "(DIR/block-K.tfi.sgrid)")("block", sg::po::value(&block_id),
                                       "with --blocks: the id of the block to grid")(
            "output,o", sg::po::value(&output)->required(), "the grid file (or directory, --all)")(
            "dist", sg::po::value(&dists)->composing(),
            "boundary distribution [SIDE=]SPEC, repeatable (see below)")(
            "corners", sg::po::value(&corners),
            "CAD faces: outer-loop use indices of the corners of nodes (0,0), (ni-1,0), "
            "(ni-1,nj-1)[, (0,nj-1)], e.g. 0,2,3,5")(
            "split-at", sg::po::value(&split_at),
            "CAD faces with fewer than 3 corners: where to split the loop into four sides, as "
            "fractions of its arc length counter-clockwise from corner 0, e.g. 0.3125,0.5625")(
            "corner-angle", sg::po::value(&corner_angle)->default_value(30.0),
            "a loop junction turning by more than this (degrees) is a corner")(
            "threads", sg::po::value(&threads)->default_value(0),
            "--all: threads to use (0: all cores); results do not depend on it")(
            "text", "write the grid as text instead of binary doubles")(
            "verbose,v", "--patch: print the region (its corners) on stderr");
        t.positional.add("input", 1);
      },
      [&](const sg::po::variables_map& vm) {
        const bool all = vm.count("all") > 0;
        const auto encoding =
            vm.count("text") ? sg::io::GridEncoding::text : sg::io::GridEncoding::binary;
        if (vm.count("blocks")) {
          if (all == (vm.count("block") > 0))
            sg::throw_usage("--blocks: give exactly one of --block K and --all");
          for (const char* o : {"patch", "size", "dist", "corners", "split-at"})
            if (vm.count(o))
              sg::throw_usage(std::string("--") + o +
                              " does not apply with --blocks (the blocks file sets it)");
          return grid_blocks(input, blocks, all, block_id, output, encoding, threads);
        }
        if (vm.count("block")) sg::throw_usage("--block needs --blocks");
        if (size.empty()) sg::throw_usage("--size is required (without --blocks)");
        if (all == (vm.count("patch") > 0))
          sg::throw_usage("give exactly one of --patch N and --all");
        sg::grid::TfiOptions options;
        std::tie(options.ni, options.nj) = sg::parse_size(size, "size", 2);
        apply_distributions(dists, options);
        if (vm.count("corners")) options.region.corners = parse_corners(corners);
        if (vm.count("split-at")) {
          if (all) sg::throw_usage("--split-at names one face's points: give it with --patch N");
          options.region.split_at = parse_split_at(split_at);
        }
        if (!(corner_angle > 0 && corner_angle < 180))
          sg::throw_usage("--corner-angle must be between 0 and 180 degrees");
        options.region.corner_angle = corner_angle;
        const sg::io::PatchFile file = sg::io::read_patch_file(input);

        if (!all)
          return grid_patch(file, input, patch_id, options, output, encoding,
                            vm.count("verbose") > 0);
        return grid_all_patches(file, input, options, output, encoding, threads);
      });
}
