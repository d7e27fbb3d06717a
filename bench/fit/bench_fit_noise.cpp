// bench_fit_noise: accuracy of sg-fit's defaults on noisy synthetic clouds (issue 20), measured as
// the distance of the fitted surface from the TRUE surface (the clean twins of the noisy points,
// closest-point projection), not from the noisy data. Cases: Franke's function and a tilted wave
// (height fields, vertical noise sigma 0.01) and a 200-degree cylinder segment of radius 1
// (radial noise sigma 0.01, --param mesh). Configurations: plain least squares with the points'
// own (x,y) as parameters (height fields only), the defaults, the defaults without correction
// (--iterations 0), the Hoschek tangential step, the raw closest-point step, and --fair auto.
// Usage: bench_fit_noise [points=20000] [ctrl=24] [seeds=3] [cylinder points=10000] [cases=fwc]
#include "surfgrid/fit/fit_knots.h"
#include "surfgrid/fit/fit_surface.h"
#include "surfgrid/fit/least_squares_fit.h"

#include "fit_test_data.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>

using namespace sg;
using namespace sg::fit;

namespace {

// RMS and max closest-point distance of the clean points to a surface.
ErrorStats to_truth(const nurbs::BSplineSurface& s, const std::vector<Vec3>& clean,
                    const PointParameters& hints) {
  return error_stats(project_points(s, clean, hints).distance);
}

struct Row {
  double rms = 0, max = 0, corrections = 0;
  int n = 0;
  void add(const ErrorStats& e, int c) { rms += e.rms, max += e.max, corrections += c, ++n; }
};

} // namespace

int main(int argc, char** argv) {
  const size_t m = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 20000;
  const int ctrl = argc > 2 ? std::atoi(argv[2]) : 24;
  const int seeds = argc > 3 ? std::atoi(argv[3]) : 3;
  const size_t m_cylinder = argc > 4 ? std::strtoul(argv[4], nullptr, 10) : 10000;
  const std::string cases = argc > 5 ? argv[5] : "fwc";
  const double sigma = 0.01;
  std::printf("bench_fit_noise: %zu points, %dx%d bicubic, sigma %.3g, mean over %d seeds; "
              "distance of the fit from the true surface (clean points, closest point)\n",
              m, ctrl, ctrl, sigma, seeds);
  std::printf("  %-10s %-34s %10s %10s %6s\n", "case", "configuration", "rms", "max", "corr");
  struct Config {
    const char* name;
    std::function<void(FitOptions&)> set;
  };
  const std::vector<Config> configs = {
      {"defaults", [](FitOptions&) {}},
      {"--iterations 0", [](FitOptions& o) { o.iterations = 0; }},
      {"--iterations 10", [](FitOptions& o) { o.iterations = 10; }},
      {"--fair auto", [](FitOptions& o) { o.fair_auto = true; }},
      {"--fair auto --iterations 0", [](FitOptions& o) { o.fair_auto = true, o.iterations = 0; }},
  };
  for (const char* name : {"franke", "wave", "cylinder"}) {
    const std::string c = name;
    if (cases.find(c[0]) == std::string::npos) continue;
    std::vector<Row> rows(configs.size() + 1);
    for (int seed = 1; seed <= seeds; ++seed) {
      std::vector<Vec3> clean;
      PointCloud cloud;
      if (c == "cylinder")
        cloud.points = test::cylinder_points(m_cylinder, unsigned(seed), nullptr, sigma, &clean);
      else
        cloud.points = test::franke_points(m, unsigned(seed), sigma, &clean,
                                           c == "franke" ? test::franke : test::wave);
      if (c != "cylinder") {
        // Plain least squares with (x,y) as parameters, uniform knots, no fairing.
        PointParameters xy;
        for (const Vec3& p : cloud.points) xy.u.push_back(p.x), xy.v.push_back(p.y);
        nurbs::BSplineSurface shape;
        shape.degree_u = shape.degree_v = 3;
        shape.poles_u = shape.poles_v = ctrl;
        shape.knots_u = shape.knots_v = uniform_knots(3, ctrl);
        shape.poles.resize(size_t(ctrl) * ctrl);
        LeastSquaresFit lsq(shape, cloud.points, xy);
        rows[0].add(to_truth(lsq.solve(0), clean, xy), 0);
      }
      for (size_t i = 0; i < configs.size(); ++i) {
        FitOptions o;
        o.ctrl_u = o.ctrl_v = ctrl;
        if (c == "cylinder") o.param = Parametrization::Mesh;
        configs[i].set(o);
        FitResult r;
        try {
          r = fit_surface(cloud, o);
        } catch (const std::exception& e) { // --param mesh on a noisy cloud may find no disk
          std::printf("  %-10s seed %d %s: %s\n", name, seed, configs[i].name, e.what());
          continue;
        }
        rows[i + 1].add(to_truth(r.surface, clean, r.parameters), r.corrections);
      }
    }
    for (size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].n == 0) continue;
      const char* label = i == 0 ? "plain LS, (x,y) parameters" : configs[i - 1].name;
      std::printf("  %-10s %-34s %10.3e %10.3e %6.1f\n", name, label, rows[i].rms / rows[i].n,
                  rows[i].max / rows[i].n, rows[i].corrections / rows[i].n);
    }
  }
  return 0;
}
