// Surface D2 throughput (S, S_u, S_v, S_uu, S_uv, S_vv) over a 256 x 256 grid of parameters:
// SurfaceGridEvaluator::evaluate_grid (evaluate_batch.h) against our point-by-point
// evaluate_surface and SurfaceGridEvaluator::evaluate_points, and OpenCASCADE's
// Geom_BSplineSurface::D2 and GeomAdaptor_Surface::D2 called point by point, for a bicubic 8x8
// non-rational and a bicubic 8x8 rational surface. Prints ns per evaluation (best of 10 interleaved
// rounds of >= 0.05 s of thread CPU time per method), the speed-up against GeomAdaptor_Surface::D2
// and the largest difference from Geom_BSplineSurface::D2 (relative to the pole bounding box for S,
// to the largest magnitude of each derivative for the derivatives). Target (issue 2): batched >= 3x
// GeomAdaptor, diff <= 1e-12. Then closest-point projection (project.h) against
// GeomAPI_ProjectPointOnSurf. Usage: bench_nurbs_surface_d2 [grid size, default 256]
#include "nurbs_test_shapes.h"
#include "occt_convert.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/evaluate_batch.h"
#include "surfgrid/nurbs/project.h"

#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <GeomAdaptor_Surface.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

using namespace sg;
using namespace sg::nurbs;

namespace {

volatile double g_sink = 0; // keeps the evaluations from being optimised away

// CPU time of this thread, s: the machine is shared (2 cores, several builds), and wall time
// would charge us for other processes' time slices.
double thread_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Time of one round of `sweep` calls (one sweep = `count` evaluations) lasting >= 0.05 s of
// thread CPU time, in ns per evaluation.
double ns_per_eval(const std::function<double()>& sweep, std::size_t count) {
  int sweeps = 0;
  const double start = thread_seconds();
  double elapsed = 0;
  do {
    g_sink = g_sink + sweep();
    ++sweeps;
    elapsed = thread_seconds() - start;
  } while (elapsed < 0.05);
  return elapsed * 1e9 / (double(sweeps) * count);
}

struct Row {
  std::string method;
  std::function<double()> sweep;
  double diff;       // < 0: not compared
  double ns = 1e300; // best round
};

void run(const char* name, const BSplineSurface& s, int grid) {
  Handle(Geom_BSplineSurface) occt = test::to_occt(s);
  GeomAdaptor_Surface adaptor(occt);
  std::vector<double> u(grid), v(grid);
  for (int i = 0; i < grid; ++i) u[i] = s.u_first() + (s.u_last() - s.u_first()) * i / (grid - 1);
  for (int j = 0; j < grid; ++j) v[j] = s.v_first() + (s.v_last() - s.v_first()) * j / (grid - 1);
  const std::size_t count = std::size_t(grid) * grid;
  std::vector<double> us(count), vs(count);
  for (int j = 0; j < grid; ++j)
    for (int i = 0; i < grid; ++i)
      us[i + std::size_t(grid) * j] = u[i], vs[i + std::size_t(grid) * j] = v[j];

  // Reference values from Geom_BSplineSurface::D2 and the scales of each quantity.
  std::vector<SurfaceDerivatives> ref(count);
  double scale[6] = {bounding_box_diagonal(s.poles), 0, 0, 0, 0, 0};
  auto vec = [](const gp_XYZ& p) { return Vec3{p.X(), p.Y(), p.Z()}; };
  for (std::size_t k = 0; k < count; ++k) {
    gp_Pnt P;
    gp_Vec Du, Dv, Duu, Dvv, Duv;
    occt->D2(us[k], vs[k], P, Du, Dv, Duu, Dvv, Duv);
    ref[k] = {vec(P.XYZ()),   vec(Du.XYZ()),  vec(Dv.XYZ()),
              vec(Duu.XYZ()), vec(Duv.XYZ()), vec(Dvv.XYZ())};
    const Vec3 q[6] = {ref[k].s, ref[k].s_u, ref[k].s_v, ref[k].s_uu, ref[k].s_uv, ref[k].s_vv};
    for (int c = 1; c < 6; ++c) scale[c] = std::max(scale[c], norm(q[c]));
  }
  auto diff = [&](const std::function<SurfaceDerivatives(std::size_t)>& get) {
    double e = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const SurfaceDerivatives d = get(k);
      const Vec3 a[6] = {d.s, d.s_u, d.s_v, d.s_uu, d.s_uv, d.s_vv};
      const Vec3 b[6] = {ref[k].s, ref[k].s_u, ref[k].s_v, ref[k].s_uu, ref[k].s_uv, ref[k].s_vv};
      for (int c = 0; c < 6; ++c) e = std::max(e, norm(a[c] - b[c]) / scale[c]);
    }
    return e;
  };

  const SurfaceGridEvaluator eval(s);
  SurfaceDerivativeArrays out(count);
  const SurfaceDerivativeBuffers buffers = out.buffers();
  auto grid_sweep = [&] {
    eval.evaluate_grid(u, v, buffers);
    return out.x_uv[count / 2];
  };
  auto points_sweep = [&] {
    eval.evaluate_points(us.data(), vs.data(), count, buffers);
    return out.x_uv[count / 2];
  };
  auto single_sweep = [&] {
    double sum = 0;
    for (std::size_t k = 0; k < count; ++k) sum += evaluate_surface(s, us[k], vs[k]).s_uv.x;
    return sum;
  };
  auto occt_sweep = [&] {
    double sum = 0;
    gp_Pnt P;
    gp_Vec Du, Dv, Duu, Dvv, Duv;
    for (std::size_t k = 0; k < count; ++k) {
      occt->D2(us[k], vs[k], P, Du, Dv, Duu, Dvv, Duv);
      sum += Duv.X();
    }
    return sum;
  };
  auto adaptor_sweep = [&] {
    double sum = 0;
    gp_Pnt P;
    gp_Vec Du, Dv, Duu, Dvv, Duv;
    for (std::size_t k = 0; k < count; ++k) {
      adaptor.D2(us[k], vs[k], P, Du, Dv, Duu, Dvv, Duv);
      sum += Duv.X();
    }
    return sum;
  };
  // Differences first (each batched call overwrites `out`).
  grid_sweep();
  const double grid_diff = diff([&](std::size_t k) { return out.at(k); });
  points_sweep();
  const double points_diff = diff([&](std::size_t k) { return out.at(k); });
  const double single_diff = diff([&](std::size_t k) { return evaluate_surface(s, us[k], vs[k]); });
  std::vector<Row> rows = {
      {"ours: SurfaceGridEvaluator::evaluate_grid", grid_sweep, grid_diff},
      {"ours: SurfaceGridEvaluator::evaluate_points", points_sweep, points_diff},
      {"ours: evaluate_surface (point by point)", single_sweep, single_diff},
      {"OCCT: Geom_BSplineSurface::D2", occt_sweep, 0.0},
      {"OCCT: GeomAdaptor_Surface::D2", adaptor_sweep, -1},
  };
  // Interleaved rounds, best per method: the machine is shared, and interleaving gives every
  // method the same mix of quiet and busy moments. The first round is a warm-up.
  for (int round = 0; round < 11; ++round)
    for (Row& r : rows) {
      const double ns = ns_per_eval(r.sweep, count);
      if (round > 0) r.ns = std::min(r.ns, ns);
    }
  const double adaptor_ns = rows.back().ns;
  std::printf("\n%s, %d x %d poles, degrees (%d,%d), %s; grid %d x %d = %zu evaluations of S + 5 "
              "derivatives\n",
              name, s.poles_u, s.poles_v, s.degree_u, s.degree_v,
              s.rational() ? "rational" : "non-rational", grid, grid, count);
  std::printf("  %-46s %10s %16s %22s\n", "method", "ns/eval", "GeomAdaptor/this",
              "max rel diff vs D2");
  for (const Row& r : rows) {
    char d[32] = "(reference)";
    if (r.diff < 0)
      std::snprintf(d, sizeof d, "-");
    else if (r.method.rfind("ours", 0) == 0)
      std::snprintf(d, sizeof d, "%.2e", r.diff);
    std::printf("  %-46s %10.1f %15.2fx %22s\n", r.method.c_str(), r.ns, adaptor_ns / r.ns, d);
  }
}

// Closest-point projection (project.h) of 32 x 32 points offset from the surface along its normal
// by 1% of its size, visited row by row: robust start every time, hinted by the previous answer
// (tracking), and OpenCASCADE's GeomAPI_ProjectPointOnSurf (initialised once per surface).
void run_projection(const char* name, const BSplineSurface& s) {
  Handle(Geom_BSplineSurface) occt = test::to_occt(s);
  const double size = bounding_box_diagonal(s.poles);
  std::vector<Vec3> points;
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i) {
      const double u = s.u_first() + (s.u_last() - s.u_first()) * (i + 0.5) / 32;
      const double v = s.v_first() + (s.v_last() - s.v_first()) * (j + 0.5) / 32;
      const SurfaceDerivatives d = evaluate_surface(s, u, v);
      const Vec3 n = cross(d.s_u, d.s_v);
      points.push_back(d.s + 0.01 * size * n / norm(n));
    }
  std::vector<double> ours_robust(points.size()), ours_hinted(points.size()), theirs(points.size());
  auto robust = [&] {
    for (std::size_t k = 0; k < points.size(); ++k)
      ours_robust[k] = project_point(s, points[k]).distance;
    return ours_robust[0];
  };
  auto hinted = [&] {
    SurfaceProjection prev = project_point(s, points[0]);
    for (std::size_t k = 0; k < points.size(); ++k) {
      prev = project_point(s, points[k], prev.u, prev.v);
      ours_hinted[k] = prev.distance;
    }
    return ours_hinted[0];
  };
  GeomAPI_ProjectPointOnSurf projector;
  projector.Init(occt, s.u_first(), s.u_last(), s.v_first(), s.v_last());
  auto occt_sweep = [&] {
    for (std::size_t k = 0; k < points.size(); ++k) {
      projector.Perform(gp_Pnt(points[k].x, points[k].y, points[k].z));
      theirs[k] = projector.NbPoints() > 0 ? projector.LowerDistance() : 1e300;
    }
    return theirs[0];
  };
  std::vector<Row> rows = {{"ours: project_point (robust start)", robust, 0},
                           {"ours: project_point (hinted, tracking)", hinted, 0},
                           {"OCCT: GeomAPI_ProjectPointOnSurf", occt_sweep, -1}};
  for (int round = 0; round < 4; ++round)
    for (Row& r : rows) {
      const double ns = ns_per_eval(r.sweep, points.size());
      if (round > 0) r.ns = std::min(r.ns, ns);
    }
  double worst_robust = -1e300, worst_hinted = -1e300;
  for (std::size_t k = 0; k < points.size(); ++k) {
    worst_robust = std::max(worst_robust, (ours_robust[k] - theirs[k]) / size);
    worst_hinted = std::max(worst_hinted, (ours_hinted[k] - theirs[k]) / size);
  }
  rows[0].diff = worst_robust, rows[1].diff = worst_hinted;
  std::printf("\n%s: projection of %zu points at 1%% of the size off the surface\n", name,
              points.size());
  std::printf("  %-46s %10s %16s %22s\n", "method", "us/point", "OCCT/this",
              "max (ours-OCCT)/size");
  for (const Row& r : rows) {
    char d[32] = "(reference)";
    if (r.diff > -1) std::snprintf(d, sizeof d, "%.2e", r.diff);
    std::printf("  %-46s %10.2f %15.1fx %22s\n", r.method.c_str(), r.ns * 1e-3,
                rows.back().ns / r.ns, d);
  }
}

} // namespace

int main(int argc, char** argv) {
  const int grid = argc > 1 ? std::atoi(argv[1]) : 256;
  if (grid < 2) {
    std::fprintf(stderr, "bench_nurbs_surface_d2: grid size must be >= 2\n");
    return 1;
  }
  std::mt19937 rng(12345);
  test::ShapeSpec spec; // bicubic, 8 x 8 poles, clamped
  const BSplineSurface plain = test::random_surface(rng, spec);
  spec.rational = true;
  const BSplineSurface rational = test::random_surface(rng, spec);
  run("bicubic non-rational", plain, grid);
  run("bicubic rational", rational, grid);
  run_projection("bicubic non-rational", plain);
  run_projection("bicubic rational", rational);
  std::printf("\n(D2 tables: one SurfaceGridEvaluator per surface, built outside the timing; ns "
              "per evaluation "
              "is the best of 10 interleaved rounds of >= 0.05 s of thread CPU time per method)\n");
  return 0;
}
