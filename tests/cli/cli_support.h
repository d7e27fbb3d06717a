// Shared by the tests/cli tests: input files made once per test process with the built tools
// (sg-sample, sg-tfi), directory listings, and the refusal check every bad-input case makes.
#pragma once

#include "test_support.h"

#include <set>
#include <string>

namespace sg::test::cli {

/// Inputs made once (in a directory removed at exit): a rocket patch file (3 patches), a
/// concave-convex patch file (other hashes), a 21x11 grid on rocket patch 1 (binary and text;
/// the nose, with a degenerate side), one on patch 2 (the body, which sg-smooth smooths),
/// a point cloud, a STEP file, and their broken variants.
struct Inputs {
  std::string dir;
  std::string patches, other_patches, grid, grid_text, grid_body, points, step;
  std::string truncated_patches, truncated_grid, truncated_grid_text, truncated_step;
  std::string nan_grid_text, inf_patches, nan_points, short_line_points, empty, directory;
  std::string missing; // a path that does not exist
};
const Inputs& inputs();

/// Names in a directory (not recursive).
std::set<std::string> list_dir(const std::string& dir);
/// Quote for /bin/sh.
std::string q(const std::string& s);

/// Run `tool args` (tool: "sg-tfi", args already quoted) in a fresh output directory where
/// OUT stands for a path in it; check the exit code is one of `codes`, stderr is exactly one
/// line starting with "tool: " and containing `mention`, stdout has no "error", and the output
/// directory is still empty (no output, no temporary files). `prefix` goes before the command
/// (e.g. a ulimit). Returns the stderr text.
std::string expect_refusal(const std::string& tool, const std::string& args, std::set<int> codes,
                           const std::string& mention, const std::string& prefix = "");

} // namespace sg::test::cli
