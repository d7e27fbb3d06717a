// sg-smooth --blocks: every grid of a model smoothed in one run (smooth/model_smooth.h), each
// written atomically into out_dir under its own file name, all of them or, on a failure of any
// block (exit 4), none unless keep_failed (docs/tools/sg-smooth.md "Blocks of a model").
#pragma once

#include "surfgrid/smooth/elliptic_smooth.h"

#include <string>
#include <vector>

struct ModelRun {
  std::string patch_path, blocks_path, out_dir;
  std::vector<std::string> grid_paths;
  sg::smooth::EllipticOptions options;
  bool floating = false, verbose = false, keep_failed = false;
  double move_tolerance = 1e-5;
  int max_outer = 500;
  double max_turn = 30;
};

void run_model(const ModelRun& run);
/// A solve that is not ok() is exit 4 with the reason (the fold, or what the solver did) and
/// `kept` (what was written) appended.
void refuse_failed(const sg::smooth::EllipticResult& result, const std::string& grid_path,
                   double tolerance, const std::string& kept);
