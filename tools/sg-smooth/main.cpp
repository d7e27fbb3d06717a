// sg-smooth: the elliptic surface grid (Khamayseh & Mastin 1996 §3-§4) from an initial grid.
// The work is in smooth/elliptic_smooth.h; this file parses flags, checks that the grid belongs to
// the patch, and writes the result (docs/tools/sg-smooth.md).
#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/progress.h"
#include "surfgrid/core/tool_main.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/grid_patch.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/smooth/elliptic_smooth.h"

#include "model_run.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace {

sg::smooth::EllipticOptions options_from(const sg::po::variables_map& vm, const std::string& bc) {
  sg::smooth::EllipticOptions opt;
  opt.control = sg::smooth::parse_control_mode(vm["control"].as<std::string>());
  opt.control_weight = vm["control-weight"].as<double>();
  opt.boundary = sg::smooth::parse_boundary_conditions(bc);
  opt.tolerance = vm["tolerance"].as<double>();
  opt.max_iterations = vm["max-iterations"].as<int>();
  opt.solver = sg::smooth::parse_solver_kind(vm["solver"].as<std::string>());
  if (vm.count("sor-omega")) opt.sor_omega = vm["sor-omega"].as<double>();
  opt.threads = vm["threads"].as<int>();
  opt.validate();
  return opt;
}

void write_history(const std::string& path, const sg::smooth::EllipticResult& result) {
  sg::write_file_atomically(
      path,
      [&](std::ostream& o) {
        o << "iteration,relative_residual,rounding_floor,seconds\n";
        char line[128];
        for (const auto& r : result.history) {
          std::snprintf(line, sizeof line, "%d,%.6e,%.3e,%.6f\n", r.iteration, r.relative_residual,
                        r.rounding_floor, r.seconds);
          o << line;
        }
      },
      false);
}

void print_summary(const sg::io::Grid& grid, const sg::io::Patch& patch,
                   const sg::smooth::EllipticOptions& opt,
                   const sg::smooth::EllipticResult& result) {
  const double seconds = result.history.empty() ? 0.0 : result.history.back().seconds;
  std::fprintf(stderr,
               "sg-smooth: %dx%d nodes, patch %d, %s solver (%d levels): %s after %d "
               "iterations, relative residual %.3e%s, %.3f s; %s\n",
               grid.ni, grid.nj, patch.id,
               opt.solver == sg::smooth::SolverKind::sor ? "sor" : "multigrid", result.levels,
               sg::smooth::stop_reason_name(result.stop), result.iterations,
               result.relative_residual,
               result.at_rounding_floor ? " (stagnated at its rounding floor)"
               : result.near_tolerance
                   ? " (stalled within 10x of the tolerance, against ||R0|| or the terms' size)"
                   : "",
               seconds, result.fold.describe().c_str());
}

// sg-smooth --blocks MODEL.blocks.json GRIDS... -o OUTDIR (model_run.h).
ModelRun model_run_of(const sg::po::variables_map& vm, const sg::smooth::EllipticOptions& opt,
                      bool floating) {
  if (vm.count("history")) sg::throw_usage("--history is for one grid, not with --blocks");
  ModelRun run;
  run.patch_path = vm["patches"].as<std::string>();
  run.blocks_path = vm["blocks"].as<std::string>();
  run.out_dir = vm["output"].as<std::string>();
  run.grid_paths = vm["grid"].as<std::vector<std::string>>();
  run.options = opt;
  run.floating = floating;
  run.verbose = vm.count("verbose") > 0;
  run.keep_failed = vm.count("keep-failed") > 0;
  run.move_tolerance = vm["move-tolerance"].as<double>();
  run.max_outer = vm["max-outer"].as<int>();
  run.max_turn = vm["max-turn"].as<double>();
  if (!(run.move_tolerance > 0) || run.max_outer < 1 || !(run.max_turn >= 0))
    sg::throw_usage("--move-tolerance must be > 0, --max-outer >= 1, --max-turn >= 0");
  return run;
}

// Without --blocks: exactly one grid, and no floating shared sides.
std::string one_grid(const sg::po::variables_map& vm, bool floating) {
  if (floating)
    sg::throw_usage("--bc shared=floating needs --blocks MODEL.blocks.json and the grids of the "
                    "blocks on the shared edges, smoothed in one run");
  const auto grids = vm["grid"].as<std::vector<std::string>>();
  if (grids.size() != 1)
    sg::throw_usage("one grid, or --blocks MODEL.blocks.json with several grids of a model");
  return grids[0];
}

void declare_options(sg::ToolOptions& t) {
  t.options.add_options()("patches", sg::po::value<std::string>()->required(),
                          "patch file (.nurbs.json)")(
      "grid", sg::po::value<std::vector<std::string>>()->required()->multitoken(),
      "initial grid (.sgrid); with --blocks: every grid of the run")(
      "output,o", sg::po::value<std::string>()->required(),
      "output grid (.sgrid); with --blocks: the directory of the outputs")(
      "blocks", sg::po::value<std::string>(),
      "the model's blocks file: smooth all the grids given, blocks of it, in one run "
      "(--bc shared=floating: shared CAD edges' nodes move along the edge)")(
      "move-tolerance", sg::po::value<double>()->default_value(1e-5),
      "--bc shared=floating: stop when the edge nodes move less than this times the "
      "local edge spacing")(
      "max-turn", sg::po::value<double>()->default_value(30),
      "--bc shared=floating: hold an edge where the grid lines crossing it turn by more "
      "than this (degrees; a crease, not a smooth junction)")(
      "max-outer", sg::po::value<int>()->default_value(500),
      "--bc shared=floating: at most this many outer iterations (exit 4 beyond)")(
      "control", sg::po::value<std::string>()->default_value("blend"),
      "control functions: blend | none | initial | boundary")(
      "control-weight", sg::po::value<double>()->default_value(1.0),
      "multiply the control functions by this weight in [0,1]")(
      "bc", sg::po::value<std::string>()->default_value(""),
      "boundary conditions, e.g. all=orthogonal or imin=dirichlet,jmax=dirichlet-"
      "orthogonal:0.01 (kinds: dirichlet, orthogonal, dirichlet-orthogonal:SPACING; "
      "default dirichlet; periodic and degenerate sides are automatic)")(
      "tolerance", sg::po::value<double>()->default_value(1e-8), "stop at this relative residual")(
      "max-iterations", sg::po::value<int>()->default_value(0),
      "at most this many iterations in all, multigrid cycles and any fallback sweeps "
      "together (0: 200, 1000 with sliding sides / 100000 SOR sweeps); reaching it "
      "unconverged is exit 4")("solver", sg::po::value<std::string>()->default_value("multigrid"),
                               "multigrid (FAS) | sor")(
      "sor-omega", sg::po::value<double>(), "SOR relaxation factor (default 2/(1+sin(pi/(n-1))))")(
      "threads", sg::po::value<int>()->default_value(0),
      "threads (0: all cores); the result does not depend on it")(
      "history", sg::po::value<std::string>(),
      "write the residual history as CSV "
      "(iteration,relative_residual,rounding_floor,seconds)")(
      "keep-failed", "write the output even if the grid folded or the solver diverged")(
      "verbose,v", "print a summary on stderr");
  t.positional.add("patches", 1).add("grid", -1);
}

// One grid on its patch: the elliptic solve, the shared sides kept, the result written or
// refused.
int smooth_one_grid(const sg::po::variables_map& vm, sg::smooth::EllipticOptions opt,
                    bool floating) {
  const std::string patch_path = vm["patches"].as<std::string>();
  const std::string out_path = vm["output"].as<std::string>();
  const bool verbose = vm.count("verbose") > 0;
  const std::string grid_path = one_grid(vm, floating);
  // The run's heap, ~350 B a node at its peak (257²-513²), in huge pages before the grid is
  // read: ~9x a binary grid file's 40 B a node (a text file's estimate is larger: address space).
  std::error_code no_size;
  const std::uintmax_t grid_bytes = std::filesystem::file_size(grid_path, no_size);
  if (!no_size) sg::reserve_heap(10 * std::size_t(grid_bytes));
  const sg::io::PatchFile patches = sg::io::read_patch_file(patch_path);
  const sg::io::Grid grid = sg::io::read_grid(grid_path);
  const sg::io::Patch* patch = &sg::io::patch_of_grid(patches, grid, grid_path, patch_path);

  // A block one cell across (a narrow face of a model) has no interior node: no unknown,
  // so the solution is the grid itself. Written as it is, so a model's make goes on.
  if (grid.ni < 3 || grid.nj < 3) {
    if (verbose)
      std::fprintf(stderr, "sg-smooth: %dx%d nodes: no interior node, nothing to solve\n", grid.ni,
                   grid.nj);
    sg::io::write_grid(grid, out_path);
    return 0;
  }

  // A side shared with another block keeps its nodes, or the model would open there.
  for (sg::io::Side side : sg::smooth::hold_shared_sides(grid, opt.boundary))
    if (verbose)
      std::fprintf(stderr, "sg-smooth: side %s is shared with another block: held\n",
                   sg::io::side_name(side));

  sg::Progress progress("sg-smooth");
  opt.on_iteration = [&](const sg::smooth::IterationRecord& r) {
    char line[128];
    std::snprintf(line, sizeof line, "iteration %d, relative residual %.3e, %.1f s", r.iteration,
                  r.relative_residual, r.seconds);
    progress.update(line);
  };
  // The output is written beside the fold check when nothing is left to change in it here (no
  // shared side to restore, the patch's id and hash already the grid's); committed below if the
  // result is written at all.
  bool shared = false;
  for (const sg::io::GridSide& side : grid.sides) shared = shared || !side.shared.empty();
  const std::string hash = sg::io::patch_hash(*patch);
  if (!shared && grid.patch_id == patch->id && grid.patch_hash == hash)
    opt.stage_output = [&](const sg::io::Grid& g) -> std::shared_ptr<sg::AtomicFile> {
      return sg::io::stage_grid(g, out_path);
    };
  sg::smooth::EllipticResult result;
  try {
    result = sg::smooth::elliptic_smooth(*patch, grid, opt);
  } catch (sg::Error& e) {
    throw sg::Error(e.kind(), e.file().empty() ? grid_path : e.file(), e.place(), e.reason());
  }
  progress.done();
  sg::smooth::keep_shared_nodes(grid, result.grid);

  if (vm.count("history")) write_history(vm["history"].as<std::string>(), result);
  if (verbose) print_summary(grid, *patch, opt, result);
  for (const std::string& w : result.warnings)
    std::fprintf(stderr, "sg-smooth: warning: %s: %s\n", grid_path.c_str(), w.c_str());
  const bool failed = !result.ok();
  if (!failed || vm.count("keep-failed")) {
    result.grid.patch_id = patch->id;
    result.grid.patch_hash = hash;
    if (result.staged_output)
      result.staged_output->commit();
    else
      sg::io::write_grid(result.grid, out_path);
  }
  refuse_failed(result, grid_path, opt.tolerance,
                vm.count("keep-failed") ? "; written anyway (--keep-failed)"
                                        : "; no output written");
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  sg::ToolInfo info;
  info.name = "sg-smooth";
  info.usage = "sg-smooth PATCHES.nurbs.json GRID.sgrid -o OUT.sgrid [options]\n"
               "       sg-smooth PATCHES.nurbs.json --blocks MODEL.blocks.json GRIDS... -o OUTDIR "
               "[--bc shared=floating] [options]";
  info.description =
      "Smooths a structured surface grid with the elliptic system of Khamayseh & Mastin (1996),\n"
      "Eqs. (3.20)-(3.21), solved for the parameters (u,v) so that the nodes stay on the NURBS\n"
      "surface. The grid must have been made on the patch (its patch id and hash are checked).";
  info.epilog =
      "Examples:\n"
      "  sg-smooth model.nurbs.json f3.tfi.sgrid -o f3.ell.sgrid\n"
      "  sg-smooth model.nurbs.json f3.tfi.sgrid -o f3.ell.sgrid --bc all=orthogonal\n"
      "  sg-smooth m.nurbs.json g.sgrid -o h.sgrid --control initial --bc "
      "jmin=dirichlet-orthogonal:0.01\n"
      "  sg-smooth m.nurbs.json --blocks m.blocks.json grids/*.tfi.sgrid -o ell --bc "
      "shared=floating\n"
      "Exit code 4 (and no output unless --keep-failed) if the solver diverges, does not\n"
      "converge (a stall within 10x of the tolerance or at the rounding floor counts as\n"
      "converged) or the grid folds.";
  return sg::run_tool(info, argc, argv, declare_options, [](const sg::po::variables_map& vm) {
    std::string bc = vm["bc"].as<std::string>();
    const bool floating = sg::smooth::take_shared_floating(bc);
    sg::smooth::EllipticOptions opt = options_from(vm, bc);
    if (vm.count("blocks")) {
      run_model(model_run_of(vm, opt, floating));
      return 0;
    }
    return smooth_one_grid(vm, opt, floating);
  });
}
