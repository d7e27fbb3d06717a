#include "model_run.h"

#include "surfgrid/core/error.h"
#include "surfgrid/core/read_bytes.h"
#include "surfgrid/core/sha256.h"
#include "surfgrid/io/block_grids.h"
#include "surfgrid/io/grid_patch.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/smooth/model_smooth.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

namespace {

std::string file_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

void make_directory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw sg::Error(sg::ErrorKind::Output, dir, "", "cannot create the directory");
}

void print_model_summary(const ModelRun& run, const sg::smooth::ModelSmoothResult& r,
                         double seconds) {
  for (size_t g = 0; g < r.grids.size(); ++g) {
    const sg::smooth::EllipticResult& s = r.solves[g];
    if (s.grid.ni == 0) continue;
    std::fprintf(stderr, "sg-smooth: %s: %dx%d nodes, last solve %s after %d iterations, %s\n",
                 run.grid_paths[g].c_str(), s.grid.ni, s.grid.nj,
                 sg::smooth::stop_reason_name(s.stop), s.iterations, s.fold.describe().c_str());
  }
  std::fprintf(stderr,
               "sg-smooth: %zu blocks, %d floating edge nodes, %d cuts moving: %s after %d outer "
               "iterations, "
               "largest last move %.3e of the local spacing, %.3f s; junction angles off 90 "
               "deg by at most %.3f (input) -> %.3f\n",
               r.grids.size(), r.floating_nodes, r.moving_cuts,
               r.ok()          ? "converged"
               : r.failed >= 0 ? "a block failed"
                               : "not converged",
               r.outer_iterations, r.max_move, seconds, r.junction_before, r.junction_after);
}

} // namespace

// A result that is not ok() is exit 4 with the reason: the fold, or what the solver did.
void refuse_failed(const sg::smooth::EllipticResult& result, const std::string& grid_path,
                   double tolerance, const std::string& kept) {
  const std::string where = "iteration " + std::to_string(result.iterations);
  if (result.fold.folded && result.fold.jacobian == "not_finite")
    sg::throw_numerical(grid_path, where, "numerical failure: " + result.fold.describe() + kept);
  if (result.fold.folded) sg::throw_numerical(grid_path, where, result.fold.describe() + kept);
  if (result.stop == sg::smooth::StopReason::diverged)
    sg::throw_numerical(grid_path, where,
                        "the solver diverged (relative residual " +
                            std::to_string(result.relative_residual) + " of the initial residual)" +
                            kept);
  if (result.stop != sg::smooth::StopReason::converged) {
    char text[300];
    std::snprintf(text, sizeof text,
                  "not converged: %s after %d iterations at relative residual %.3e "
                  "(tolerance %.1e)",
                  sg::smooth::stop_reason_name(result.stop), result.iterations,
                  result.relative_residual, tolerance);
    if (result.iterations_needed > 0) {
      const size_t used = std::strlen(text);
      std::snprintf(text + used, sizeof text - used,
                    "; at the rate of its last sweeps it needed ~%.2g more, beyond the cap",
                    result.iterations_needed);
    }
    sg::throw_numerical(grid_path, where, text + kept);
  }
}

void run_model(const ModelRun& run) {
  std::set<std::string> names;
  for (const std::string& p : run.grid_paths)
    if (!names.insert(file_name(p)).second)
      sg::throw_usage("two grids named " + file_name(p) + ": their outputs would be one file");
  const sg::io::PatchFile patches = sg::io::read_patch_file(run.patch_path);
  const std::string bytes = sg::read_file_bytes(run.blocks_path);
  const sg::io::BlocksFile blocks = sg::io::parse_blocks_file(bytes, run.blocks_path);
  std::vector<sg::io::Grid> grids;
  for (const std::string& p : run.grid_paths) {
    grids.push_back(sg::io::read_grid(p));
    sg::io::patch_of_grid(patches, grids.back(), p, run.patch_path);
  }
  std::vector<const sg::io::Grid*> of;
  for (const sg::io::Grid& g : grids) of.push_back(&g);
  const std::vector<const sg::io::Block*> block_of_grid =
      sg::io::blocks_of_grids(blocks, run.blocks_path, sg::sha256_hex(bytes), of, run.grid_paths);

  sg::smooth::ModelSmoothOptions opt;
  opt.elliptic = run.options;
  opt.floating = run.floating;
  opt.move_tolerance = run.move_tolerance;
  opt.max_outer = run.max_outer;
  opt.max_turn = run.max_turn;
  if (run.verbose)
    opt.on_outer = [](int outer, double move) {
      std::fprintf(stderr, "sg-smooth: outer iteration %d: largest move %.3e of the spacing\n",
                   outer, move);
    };
  const auto start = std::chrono::steady_clock::now();
  sg::smooth::ModelSmoothResult r;
  try {
    r = sg::smooth::smooth_model(patches, blocks, block_of_grid, std::move(grids), opt);
  } catch (sg::Error& e) {
    throw sg::Error(e.kind(), e.file().empty() ? run.blocks_path : e.file(), e.place(), e.reason());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (run.verbose) {
    for (const std::string& h : r.held) std::fprintf(stderr, "sg-smooth: %s\n", h.c_str());
    print_model_summary(run, r, seconds);
  }
  if (r.ok() || run.keep_failed) {
    make_directory(run.out_dir);
    for (size_t g = 0; g < r.grids.size(); ++g)
      sg::io::write_grid(
          r.grids[g], (std::filesystem::path(run.out_dir) / file_name(run.grid_paths[g])).string());
  }
  const std::string where = "outer iteration " + std::to_string(r.outer_iterations);
  if (r.failed >= 0) {
    const std::string path = run.grid_paths[size_t(r.failed)];
    refuse_failed(r.solves[size_t(r.failed)], path, run.options.tolerance,
                  run.keep_failed ? "; every grid written anyway (--keep-failed)"
                                  : "; no grid of the run written");
  }
  if (!r.moves_converged) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "the floating edge nodes did not settle in %d outer iterations (largest move "
                  "%.3e of the local spacing, tolerance %.1e)",
                  r.outer_iterations, r.max_move, run.move_tolerance);
    sg::throw_numerical(run.blocks_path, where,
                        std::string(text) + (run.keep_failed ? "; written anyway (--keep-failed)"
                                                             : "; no grid written"));
  }
}
