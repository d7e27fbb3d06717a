// bench_fit: the sg-fit speed benchmark of issues 8 and 20: scattered points of a height field
// (Franke's, or the chirp, on which parameter correction keeps paying for three rounds; on
// Franke's the loop stops after one or two, when a round improves the RMS by less than 1e-4), a
// bicubic net, plane parametrization. The machine is shared, so every figure is the minimum over
// `repeats` runs, the configurations interleaved, with wall and CPU time side by side and the load
// average
// (`uptime`) printed beside the table.
//
//   bench_fit stages [points=1000000] [ctrl=64] [repeats=3] [threads=0]
//       the stages one by one: plane parametrization, assembly of the normal equations, factor +
//       solve, the warm-started solve of the next round, a converged projection pass (closest
//       points from the fit's parameters: a correction round) and one Newton step per point (the
//       cost of a tangential step).
//   bench_fit table [field=chirp|franke] [ctrl=64] [repeats=3] [threads=0]
//                   [points...=100000 1000000 4000000]
//       whole fit_surface calls, each in a child process (so that its peak resident memory is its
//       own), with correction off (--iterations 0) and on (--iterations 3), per point count.
//   bench_fit tolerance [points=1000000] [ctrl=16] [tolerance=1e-3] [threads=0]
//       --tolerance refinement to tolerance x the bounding-box diagonal: time and net size, and
//       on stderr one line per fit (net, refinements, max against the tolerance).
//   bench_fit one FIELD POINTS CTRL ITERATIONS THREADS [TOLERANCE]: one fit, one result line
//       (internal).
#include "surfgrid/fit/fit_knots.h"
#include "surfgrid/fit/fit_surface.h"
#include "surfgrid/fit/least_squares_fit.h"
#include "surfgrid/fit/plane_parameters.h"
#include "surfgrid/fit/point_distances.h"

#include "fit_test_data.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <string>
#include <thread>
#include <vector>

using namespace sg;
using namespace sg::fit;

namespace {

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}
double peak_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0; // Linux: kilobytes
}
void print_load() {
  std::fflush(stdout);
  if (std::system("uptime") != 0) std::printf("(uptime failed)\n");
}

struct Timing {
  double wall = INFINITY, cpu = INFINITY;
  void add(double w, double c) { wall = std::min(wall, w), cpu = std::min(cpu, c); }
};

template <class F> void timed(Timing& t, F&& f) {
  const double w = wall_now(), c = cpu_now();
  f();
  t.add(wall_now() - w, cpu_now() - c);
}

nurbs::BSplineSurface bicubic_shape(int ctrl) {
  nurbs::BSplineSurface shape;
  shape.degree_u = shape.degree_v = 3;
  shape.poles_u = shape.poles_v = ctrl;
  shape.knots_u = shape.knots_v = uniform_knots(3, ctrl);
  shape.poles.resize(size_t(ctrl) * ctrl);
  return shape;
}

int stages(size_t m, int ctrl, int repeats, int threads) {
  std::printf("bench_fit stages: %zu Franke points, %dx%d bicubic, threads %d (hardware %u), "
              "min of %d interleaved runs\n",
              m, ctrl, ctrl, threads, std::thread::hardware_concurrency(), repeats);
  // In the order of their knot-span cells, as fit_surface orders them before its passes.
  std::vector<Vec3> points = test::franke_points(m, 2024);
  const int spans = ctrl - 3;
  auto cell = [&](const Vec3& p) {
    return std::min(spans - 1, int(p.x * spans)) + spans * std::min(spans - 1, int(p.y * spans));
  };
  std::stable_sort(points.begin(), points.end(),
                   [&](const Vec3& a, const Vec3& b) { return cell(a) < cell(b); });
  const nurbs::BSplineSurface shape = bicubic_shape(ctrl);
  const char* names[] = {"plane parametrization",
                         "normal equations (assembly)",
                         "factor + solve (3 rhs)",
                         "warm solve (CG, previous factor)",
                         "closest points, converged (a round)",
                         "one Newton step per point (~tangential)"};
  const int stages = 6;
  Timing t[stages];
  for (int r = 0; r < repeats; ++r) {
    PlaneParameters plane;
    timed(t[0], [&] { plane = plane_parameters(points); });
    std::unique_ptr<LeastSquaresFit> lsq;
    timed(t[1], [&] {
      lsq = std::make_unique<LeastSquaresFit>(shape, points, plane.parameters,
                                              std::vector<double>{}, threads);
    });
    nurbs::BSplineSurface s;
    timed(t[2], [&] { s = lsq->solve(0); });
    // The pass of a correction round: from the parameters the fit used to the converged feet.
    ClosestPoints cp;
    timed(t[4], [&] { cp = project_points(s, points, plane.parameters, false, threads); });
    // Hinted by the feet themselves, Newton takes one step per point: what Hoschek's tangential
    // step (one first-order update) would cost, without the distance it leaves unconverged.
    timed(t[5], [&] { (void)project_points(s, points, cp.parameters, false, threads); });
    // The refit with the corrected parameters, warm-started from this fit's factor and poles.
    LeastSquaresFit next(shape, points, cp.parameters, {}, threads);
    timed(t[3], [&] { (void)next.solve_near(0, *lsq, s); });
  }
  std::printf("  %-40s %9s %9s %12s\n", "stage", "wall s", "cpu s", "cpu us/point");
  for (int i = 0; i < stages; ++i)
    std::printf("  %-40s %9.3f %9.3f %12.3f\n", names[i], t[i].wall, t[i].cpu,
                1e6 * t[i].cpu / double(m));
  std::printf("  peak resident memory %.1f MB\n", peak_mb());
  print_load();
  return 0;
}

// One fit in this process; prints "RESULT wall cpu peak_mb corrections poles_u poles_v rms max".
double (*field_of(const std::string& name))(double, double) {
  return name == "chirp" ? test::chirp : test::franke;
}

int one(const std::string& field, size_t m, int ctrl, int iterations, int threads,
        double tolerance) {
  PointCloud cloud;
  cloud.points = test::franke_points(m, 2024, 0, nullptr, field_of(field));
  FitOptions o;
  o.ctrl_u = o.ctrl_v = ctrl;
  o.iterations = iterations;
  o.threads = threads;
  if (tolerance > 0) o.tolerance = tolerance * nurbs::bounding_box_diagonal(cloud.points);
  // The refinement's course on stderr (the parent reads only stdout): one line per fit.
  if (tolerance > 0)
    o.on_progress = [&](const FitProgress& f) {
      std::fprintf(stderr,
                   "  fit %d: %dx%d after %d refinements, max %.3g (%.2fx the tolerance), "
                   "rms %.3g, %.1f s\n",
                   f.fits, f.poles_u, f.poles_v, f.refinements, f.max, f.max / o.tolerance, f.rms,
                   f.seconds);
    };
  const double w = wall_now(), c = cpu_now();
  const FitResult r = fit_surface(cloud, o);
  const double wall = wall_now() - w, cpu = cpu_now() - c;
  std::printf("RESULT %.6f %.6f %.3f %d %d %d %.6g %.6g %d\n", wall, cpu, peak_mb(), r.corrections,
              r.surface.poles_u, r.surface.poles_v, r.after.rms, r.after.max, r.refinements);
  return 0;
}

struct ChildResult {
  double wall = 0, cpu = 0, mb = 0, rms = 0, max = 0;
  int corrections = 0, poles_u = 0, poles_v = 0, refinements = 0;
  bool ok = false;
};

ChildResult run_child(const std::string& self, const std::string& args) {
  ChildResult r;
  FILE* f = popen((self + " one " + args).c_str(), "r");
  if (!f) return r;
  char line[512];
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "RESULT %lf %lf %lf %d %d %d %lf %lf %d", &r.wall, &r.cpu, &r.mb,
                    &r.corrections, &r.poles_u, &r.poles_v, &r.rms, &r.max, &r.refinements) == 9)
      r.ok = true;
  pclose(f);
  return r;
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string self_path() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  return n > 0 ? std::string(buf, size_t(n)) : std::string("bench_fit");
}

// With BENCH_FIT_BASELINE=EXE (a bench_fit built from another commit), every configuration also
// runs that executable's "one" mode, interleaved with this one's: a before/after table under the
// same load.
int table(const std::string& field, int ctrl, int repeats, int threads, std::vector<size_t> sizes) {
  std::printf("bench_fit table: %s points, %dx%d bicubic, plane, threads %d (hardware %u), "
              "fit_surface in a child process, min of %d interleaved runs\n",
              field.c_str(), ctrl, ctrl, threads, std::thread::hardware_concurrency(), repeats);
  print_load();
  std::vector<std::pair<std::string, std::string>> codes{{"this", self_path()}};
  if (const char* baseline = std::getenv("BENCH_FIT_BASELINE"))
    codes.insert(codes.begin(), {"baseline", baseline});
  struct Cell {
    Timing t;
    ChildResult last;
    double mb = 0;
  };
  const int iterations[2] = {0, 3};
  auto index = [&](size_t code, size_t s, int it) { return (code * sizes.size() + s) * 2 + it; };
  std::vector<Cell> cells(codes.size() * sizes.size() * 2);
  for (int r = 0; r < repeats; ++r)
    for (size_t s = 0; s < sizes.size(); ++s)
      for (int it = 0; it < 2; ++it)
        for (size_t code = 0; code < codes.size(); ++code) {
          const ChildResult c =
              run_child(codes[code].second,
                        field + " " + std::to_string(sizes[s]) + " " + std::to_string(ctrl) + " " +
                            std::to_string(iterations[it]) + " " + std::to_string(threads));
          Cell& cell = cells[index(code, s, it)];
          if (!c.ok) continue;
          cell.t.add(c.wall, c.cpu);
          cell.mb = std::max(cell.mb, c.mb);
          cell.last = c;
        }
  std::printf("  %-9s %9s %11s %8s %8s %11s %11s %9s %5s %10s\n", "code", "points", "iterations",
              "wall s", "cpu s", "wall us/pt", "cpu us/pt", "peak MB", "corr", "rms");
  for (size_t s = 0; s < sizes.size(); ++s)
    for (int it = 0; it < 2; ++it)
      for (size_t code = 0; code < codes.size(); ++code) {
        const Cell& c = cells[index(code, s, it)];
        std::printf("  %-9s %9zu %11d %8.3f %8.3f %11.3f %11.3f %9.1f %5d %10.3g\n",
                    codes[code].first.c_str(), sizes[s], iterations[it], c.t.wall, c.t.cpu,
                    1e6 * c.t.wall / double(sizes[s]), 1e6 * c.t.cpu / double(sizes[s]), c.mb,
                    c.last.corrections, c.last.rms);
      }
  print_load();
  return 0;
}

int tolerance_run(size_t m, int ctrl, double tol, int threads) {
  std::printf("bench_fit tolerance: %zu Franke points, from %dx%d, --tolerance %.3g x bbox "
              "diagonal, threads %d\n",
              m, ctrl, ctrl, tol, threads);
  print_load();
  const ChildResult c =
      run_child(self_path(), "franke " + std::to_string(m) + " " + std::to_string(ctrl) + " 3 " +
                                 std::to_string(threads) + " " + number(tol));
  if (!c.ok) {
    std::printf("  the fit failed\n");
    return 1;
  }
  std::printf("  wall %.3f s, cpu %.3f s, peak %.1f MB, net %dx%d after %d refinements, "
              "max %.3g, rms %.3g\n",
              c.wall, c.cpu, c.mb, c.poles_u, c.poles_v, c.refinements, c.max, c.rms);
  print_load();
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "stages";
  auto arg = [&](int i, double fallback) { return argc > i ? std::atof(argv[i]) : fallback; };
  if (mode == "one" && argc >= 7)
    return one(argv[2], size_t(arg(3, 0)), int(arg(4, 64)), int(arg(5, 3)), int(arg(6, 0)),
               arg(7, 0));
  if (mode == "stages")
    return stages(size_t(arg(2, 1e6)), int(arg(3, 64)), int(arg(4, 3)), int(arg(5, 0)));
  if (mode == "table") {
    std::vector<size_t> sizes;
    for (int i = 6; i < argc; ++i) sizes.push_back(size_t(std::atof(argv[i])));
    if (sizes.empty()) sizes = {100000, 1000000, 4000000};
    return table(argc > 2 ? argv[2] : "chirp", int(arg(3, 64)), int(arg(4, 3)), int(arg(5, 0)),
                 sizes);
  }
  if (mode == "tolerance")
    return tolerance_run(size_t(arg(2, 1e6)), int(arg(3, 16)), arg(4, 1e-3), int(arg(5, 0)));
  std::fprintf(stderr, "usage: bench_fit stages|table|tolerance [...] (see the source's header)\n");
  return 1;
}
