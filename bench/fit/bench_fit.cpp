// bench_fit: the sg-fit benchmark of issue 8: 10^6 scattered Franke points, a 64x64 bicubic net,
// plane parametrization, 3 parameter corrections. Prints the time of each stage and of the whole
// fit_surface call, and the peak resident memory (getrusage). Target: < 5 s, < 1 GB.
// Usage: bench_fit [points=1000000] [ctrl=64] [iterations=3] [threads=0]
#include "surfgrid/fit/fit_knots.h"
#include "surfgrid/fit/fit_surface.h"
#include "surfgrid/fit/least_squares_fit.h"
#include "surfgrid/fit/plane_parameters.h"
#include "surfgrid/fit/point_distances.h"

#include "fit_test_data.h"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

using namespace sg;
using namespace sg::fit;

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double peak_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0; // Linux: kilobytes
}
} // namespace

int main(int argc, char** argv) {
  const size_t m = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 1000000;
  const int ctrl = argc > 2 ? std::atoi(argv[2]) : 64;
  const int iterations = argc > 3 ? std::atoi(argv[3]) : 3;
  const int threads = argc > 4 ? std::atoi(argv[4]) : 0;
  std::printf("bench_fit: %zu Franke points, %dx%d bicubic, plane, %d corrections, threads %d "
              "(hardware %u)\n",
              m, ctrl, ctrl, iterations, threads, std::thread::hardware_concurrency());
  double t = now();
  PointCloud cloud;
  cloud.points = test::franke_points(m, 2024);
  std::printf("  %-36s %8.3f s\n", "generate points (not counted)", now() - t);

  // Stages one by one.
  t = now();
  PlaneParameters plane = plane_parameters(cloud.points);
  const double t_plane = now() - t;
  nurbs::BSplineSurface shape;
  shape.degree_u = shape.degree_v = 3;
  shape.poles_u = shape.poles_v = ctrl;
  shape.knots_u = shape.knots_v = uniform_knots(3, ctrl);
  shape.poles.resize(size_t(ctrl) * ctrl);
  t = now();
  LeastSquaresFit lsq(shape, cloud.points, plane.parameters, {}, threads);
  const double t_assemble = now() - t;
  t = now();
  nurbs::BSplineSurface s = lsq.solve(0);
  const double t_solve = now() - t;
  t = now();
  ClosestPoints cp = project_points(s, cloud.points, plane.parameters, false, threads);
  const double t_project = now() - t;
  std::printf("  %-36s %8.3f s\n", "plane parametrization", t_plane);
  std::printf("  %-36s %8.3f s\n", "normal equations (assembly)", t_assemble);
  std::printf("  %-36s %8.3f s\n", "factor + solve (3 rhs)", t_solve);
  std::printf("  %-36s %8.3f s\n", "closest points (one pass)", t_project);

  // The whole tool path.
  FitOptions o;
  o.ctrl_u = o.ctrl_v = ctrl;
  o.iterations = iterations;
  o.threads = threads;
  t = now();
  const FitResult r = fit_surface(cloud, o);
  const double total = now() - t;
  std::printf("  %-36s %8.3f s   (target < 5 s)\n", "fit_surface total", total);
  std::printf("  %-36s %8.1f MB  (target < 1024 MB)\n", "peak resident memory", peak_mb());
  std::printf("  errors: before correction rms %.3g max %.3g; after rms %.3g max %.3g "
              "(%d corrections)\n",
              r.before.rms, r.before.max, r.after.rms, r.after.max, r.corrections);
  return 0;
}
