// sg-fit: scattered or structured points -> a least-squares B-spline patch.
// Entry: surfgrid/fit/fit_surface.h (steps listed there); output: fit/fit_report.h.
#include "surfgrid/core/error.h"
#include "surfgrid/core/progress.h"
#include "surfgrid/core/tool_main.h"
#include "surfgrid/core/units.h"
#include "surfgrid/fit/fit_report.h"
#include "surfgrid/fit/fit_surface.h"
#include "surfgrid/io/file_kind.h"
#include "surfgrid/io/patch.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

using namespace sg;

namespace {

fit::Parametrization parse_param(const std::string& s) {
  if (s == "plane") return fit::Parametrization::Plane;
  if (s == "surface") return fit::Parametrization::Surface;
  if (s == "mesh") return fit::Parametrization::Mesh;
  if (s == "chord") return fit::Parametrization::Chord;
  if (s == "centripetal") return fit::Parametrization::Centripetal;
  if (s == "uniform") return fit::Parametrization::Uniform;
  if (s == "auto") return fit::Parametrization::Auto;
  throw_usage("--param: expected plane, surface, mesh, chord, centripetal or uniform, got '" + s +
              "'");
}

fit::KnotPlacement parse_knots(const std::string& s) {
  if (s == "uniform") return fit::KnotPlacement::Uniform;
  if (s == "data") return fit::KnotPlacement::Data;
  if (s == "base") return fit::KnotPlacement::Base;
  throw_usage("--knots: expected uniform, data or base, got '" + s + "'");
}

std::array<int, 3> parse_columns(const std::string& s) {
  std::array<int, 3> c{};
  char sep1 = 0, sep2 = 0;
  std::istringstream in(s);
  if (!(in >> c[0] >> sep1 >> c[1] >> sep2 >> c[2]) || sep1 != ',' || sep2 != ',' || !in.eof() ||
      c[0] < 1 || c[1] < 1 || c[2] < 1)
    throw_usage("--columns: expected three 1-based field numbers like 1,2,3, got '" + s + "'");
  return {c[0] - 1, c[1] - 1, c[2] - 1};
}

void print_stats(const char* label, const fit::ErrorStats& s, double size) {
  std::fprintf(stderr, "  %-18s rms %.6g  max %.6g  p95 %.6g  (max/size %.3g)\n", label, s.rms,
               s.max, s.p95, size > 0 ? s.max / size : 0.0);
}

// A file that is recognisably not points (a LAS cloud, CAD, a patch or grid file) is refused
// saying what it is, before the text reader reports its first line.
void check_points_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(&head[0], std::streamsize(head.size()));
  head.resize(size_t(in.gcount()));
  const io::FileKind kind = io::sniff_file_kind(head);
  if (kind != io::FileKind::text && kind != io::FileKind::binary && kind != io::FileKind::empty &&
      kind != io::FileKind::other_json)
    throw_bad_input(path, "",
                    std::string("is ") + io::describe(kind) +
                        ", where points (x y z text, .ply, .off or Plot3D) are expected");
}

// What --robust did: the points it took as outliers (weight below 1/2) and how close the
// surface is to the others. The RMS over all points can rise (the fit stops chasing outliers),
// which alone reads as worse.
void print_robust(const fit::FitResult& r) {
  if (r.weights.empty()) return;
  size_t outliers = 0, kept = 0;
  double sum = 0;
  for (size_t k = 0; k < r.weights.size(); ++k) {
    if (r.weights[k] < 0.5) {
      ++outliers;
      continue;
    }
    ++kept;
    sum += r.closest.distance[k] * r.closest.distance[k];
  }
  std::fprintf(stderr,
               "  robust (%d rounds):  %zu of %zu points weighted below 1/2 (taken as outliers); "
               "rms of the other points %.6g\n",
               r.robust_rounds, outliers, r.weights.size(), kept ? std::sqrt(sum / kept) : 0.0);
}

void declare_options(ToolOptions& t) {
  t.options.add_options()                                                       //
      ("points", po::value<std::string>()->required(), "input points file")     //
      ("output,o", po::value<std::string>()->required(), "output patch file")   //
      ("degree", po::value<std::string>()->default_value("3x3"), "degrees PxQ") //
      ("ctrl", po::value<std::string>()->default_value("24x24"), "poles NUxNV") //
      ("param", po::value<std::string>()->default_value("auto"),
       "plane|surface|mesh|chord|centripetal|uniform (auto: plane, chord if ordered)")      //
      ("base", po::value<std::string>(), "base patch file (--param surface, --knots base)") //
      ("patch", po::value<int>()->default_value(1), "patch id in --base")                   //
      ("knots", po::value<std::string>()->default_value("uniform"), "uniform|data|base")    //
      ("fair", po::value<std::string>()->default_value("0"), "LAMBDA or auto (GCV)")        //
      ("iterations", po::value<int>()->default_value(3), "parameter corrections")           //
      ("robust", po::value<std::string>()->implicit_value("tukey"),
       "IRLS with tukey (default) or huber weights")                                        //
      ("tolerance", po::value<double>(), "refine until max distance <= T (model units)")    //
      ("max-ctrl", po::value<std::string>(), "refinement limit NUxNV (default 4x --ctrl)")  //
      ("ordered", po::value<std::string>(), "the points form an NIxNJ grid, i fastest")     //
      ("columns", po::value<std::string>(), "1-based x,y,z fields of a text file")          //
      ("format", po::value<std::string>()->default_value("auto"), "auto|text|plot3d")       //
      ("units", po::value<std::string>()->default_value("mm"), "length unit of the points") //
      ("residuals", po::value<std::string>(), "write per-point distances (CSV)")            //
      ("json", "print a JSON summary on stdout")                                            //
      ("threads", po::value<int>()->default_value(0), "threads (0 = all cores)");
  t.positional.add("points", 1);
}

// --columns, --format, --ordered.
fit::ReadPointsOptions read_options(const po::variables_map& vm) {
  fit::ReadPointsOptions read;
  if (vm.count("columns")) read.columns = parse_columns(vm["columns"].as<std::string>());
  const std::string format = vm["format"].as<std::string>();
  if (format == "text")
    read.format = fit::PointsFormat::Text;
  else if (format == "plot3d")
    read.format = fit::PointsFormat::Plot3d;
  else if (format != "auto")
    throw_usage("--format: expected auto, text or plot3d");
  if (vm.count("ordered")) {
    auto [ni, nj] = parse_size(vm["ordered"].as<std::string>(), "ordered", 2);
    read.ordered_ni = ni, read.ordered_nj = nj;
  }
  return read;
}

// --fair LAMBDA|auto, --robust [tukey|huber], --tolerance, --max-ctrl.
void fairing_robust_refinement(const po::variables_map& vm, fit::FitOptions& options) {
  const std::string fair = vm["fair"].as<std::string>();
  if (fair == "auto") {
    options.fair_auto = true;
  } else {
    char* end = nullptr;
    options.fair = std::strtod(fair.c_str(), &end);
    if (end == fair.c_str() || *end || !(options.fair >= 0) || !std::isfinite(options.fair))
      throw_usage("--fair: expected a number >= 0 or 'auto', got '" + fair + "'");
  }
  options.iterations = vm["iterations"].as<int>();
  if (options.iterations < 0) throw_usage("--iterations must be >= 0");
  if (vm.count("robust")) {
    const std::string r = vm["robust"].as<std::string>();
    if (r == "tukey")
      options.robust = fit::RobustLoss::Tukey;
    else if (r == "huber")
      options.robust = fit::RobustLoss::Huber;
    else
      throw_usage("--robust: expected tukey or huber, got '" + r + "'");
  }
  if (vm.count("tolerance")) {
    options.tolerance = vm["tolerance"].as<double>();
    if (!(options.tolerance > 0)) throw_usage("--tolerance must be > 0");
  }
  if (vm.count("max-ctrl"))
    std::tie(options.max_ctrl_u, options.max_ctrl_v) =
        parse_size(vm["max-ctrl"].as<std::string>(), "max-ctrl", 2);
}

fit::FitOptions fit_options(const po::variables_map& vm, const std::string& path) {
  fit::FitOptions options;
  options.source = path;
  std::tie(options.degree_u, options.degree_v) =
      parse_size(vm["degree"].as<std::string>(), "degree", 1);
  std::tie(options.ctrl_u, options.ctrl_v) = parse_size(vm["ctrl"].as<std::string>(), "ctrl", 2);
  options.param = parse_param(vm["param"].as<std::string>());
  options.knots = parse_knots(vm["knots"].as<std::string>());
  fairing_robust_refinement(vm, options);
  options.threads = vm["threads"].as<int>();
  options.signed_distances = vm.count("residuals") > 0;
  return options;
}

// --base PATCHES --patch N.
std::optional<fit::FitBase> read_base(const po::variables_map& vm) {
  if (!vm.count("base")) return std::nullopt;
  const std::string base_path = vm["base"].as<std::string>();
  const io::PatchFile file = io::read_patch_file(base_path);
  const int id = vm["patch"].as<int>();
  const io::Patch* patch = file.find_patch(id);
  if (!patch) throw_bad_input(base_path, "patch " + std::to_string(id), "no such patch");
  return fit::FitBase{patch->surface, patch->u_min, patch->u_max, patch->v_min, patch->v_max};
}

// fit_surface with a progress line on stderr (only when it is a terminal) for fits longer than a
// second.
fit::FitResult fit_with_progress(const fit::PointCloud& cloud, fit::FitOptions options,
                                 const fit::FitBase* base) {
  Progress progress("sg-fit");
  options.on_progress = [&](const fit::FitProgress& f) {
    if (f.seconds < 1) return;
    char line[160];
    std::snprintf(line, sizeof line,
                  "fit %d (%dx%d), %d correction(s), %d IRLS, %d refinement(s): rms %.3g "
                  "max %.3g, %.1f s",
                  f.fits, f.poles_u, f.poles_v, f.corrections, f.robust_rounds, f.refinements,
                  f.rms, f.max, f.seconds);
    progress.update(line);
  };
  fit::FitResult result = fit::fit_surface(cloud, options, base);
  progress.done();
  return result;
}

// The patch file, --residuals, --json, and the summary on stderr.
void write_results(const po::variables_map& vm, const std::string& path,
                   const fit::PointCloud& cloud, const fit::FitResult& result) {
  io::write_patch_file(fit::fit_patch_file(result, path, vm["units"].as<std::string>()),
                       vm["output"].as<std::string>());
  if (vm.count("residuals"))
    fit::write_residuals_csv(vm["residuals"].as<std::string>(), cloud, result);
  if (vm.count("json")) std::cout << fit::fit_summary_json(result, cloud.points.size()) << "\n";
  std::fprintf(stderr, "sg-fit: %zu points, %dx%d poles, lambda %.3g%s, %d correction(s)\n",
               cloud.points.size(), result.surface.poles_u, result.surface.poles_v, result.lambda,
               result.lambda_auto ? " (GCV)" : "", result.corrections);
  print_stats("before correction:", result.before, result.size);
  print_stats("after correction:", result.after, result.size);
  print_robust(result);
}

int fit_points(const po::variables_map& vm) {
  const std::string path = vm["points"].as<std::string>();
  millimetres_per_unit(vm["units"].as<std::string>()); // refused before any work
  const fit::ReadPointsOptions read = read_options(vm);
  const fit::FitOptions options = fit_options(vm, path);
  const std::optional<fit::FitBase> base = read_base(vm);
  check_points_file(path);
  const fit::PointCloud cloud = fit::read_points(path, read);
  const fit::FitResult result = fit_with_progress(cloud, options, base ? &*base : nullptr);
  write_results(vm, path, cloud, result);
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  ToolInfo info;
  info.name = "sg-fit";
  info.usage = "sg-fit POINTS -o FIT.nurbs.json [options]";
  info.description =
      "Fit a non-rational B-spline patch to scattered points (.xyz .txt .csv .ply .off) or to an "
      "ordered point grid by least squares with thin-plate fairing, parameter correction, "
      "optional robust reweighting and knot refinement. Writes a patch file with one patch on "
      "the domain [0,1]^2.";
  info.epilog = "Bad input (exit 2): a non-numeric line, NaN/Inf, too few or collinear points; "
                "numerical failure (exit 4): an ill-conditioned fit (add --fair).\n"
                "Details: docs/tools/sg-fit.md";
  return run_tool(info, argc, argv, declare_options, fit_points);
}
