// elliptic_smooth: exact grids on analytic surfaces, convergence orders, seams, degenerate sides,
// determinism. Each accuracy test also runs the system without the Beltramians (beltrami_scale 0,
// Winslow in (u,v)) and with them mis-signed (-1), and requires those to miss the exact grid.
#include "smooth_test_support.h"
#include "surfgrid/core/error.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/smooth/elliptic_smooth.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

using namespace sg;
using namespace sg::smooth;

namespace {
const double kPi = 3.14159265358979323846;

struct Run {
  double error = 0;
  EllipticResult result;
};

EllipticOptions options(double beltrami_scale = 1.0, SolverKind solver = SolverKind::multigrid) {
  EllipticOptions o;
  o.control = ControlMode::none; // the exact harmonic grids
  o.beltrami_scale = beltrami_scale;
  o.solver = solver;
  o.threads = 1;
  return o;
}

// The boundary nodes at the exact grid's points, the interior by TFI in (u,v).
io::Grid initial_grid(const io::Patch& patch, int ni, int nj,
                      const std::function<Vec3(int, int)>& exact, bool periodic_i = false) {
  io::Grid g = smooth::test::grid_from_uv(patch, ni, nj, [&](int i, int j) {
    const double s = double(i) / (ni - 1), t = double(j) / (nj - 1);
    const double u0 = patch.u_min + s * (patch.u_max - patch.u_min);
    const double v0 = patch.v_min + t * (patch.v_max - patch.v_min);
    const bool side = i == 0 || j == 0 || i == ni - 1 || j == nj - 1;
    if (!side) return smooth::test::UV{u0, v0};
    return smooth::test::invert(patch.surface, exact(i, j), {u0, v0});
  });
  g.periodic_i = periodic_i;
  if (periodic_i)
    for (int j = 0; j < nj; ++j) { // the seam: the same point, parameters one period apart
      g.u[g.index(0, j)] = patch.u_min, g.u[g.index(ni - 1, j)] = patch.u_max;
      g.v[g.index(ni - 1, j)] = g.v[g.index(0, j)];
    }
  smooth::test::tfi_interior(patch, g);
  return g;
}

Run solve(const io::Patch& patch, const io::Grid& g, const std::function<Vec3(int, int)>& exact,
          const EllipticOptions& o) {
  Run r;
  r.result = elliptic_smooth(patch, g, o);
  r.error = smooth::test::max_error(r.result.grid, exact);
  return r;
}

// Plane [0,1]^2, uniform Cartesian exact grid.
Run plane_run(int n, const EllipticOptions& o) {
  const io::Patch patch = smooth::test::make_patch(smooth::test::distorted_plane());
  auto exact = [n](int i, int j) { return Vec3{double(i) / (n - 1), double(j) / (n - 1), 0.0}; };
  return solve(patch, initial_grid(patch, n, n, exact), exact, o);
}

// Quarter cylinder, uniform in arc length.
const double kHeight = 1.5;
Run cylinder_run(int n, const EllipticOptions& o) {
  const io::Patch patch = smooth::test::make_patch(smooth::test::distorted_cylinder(kHeight, 3.0));
  auto exact = [n](int i, int j) {
    const double a = 0.5 * kPi * i / (n - 1);
    return Vec3{std::cos(a), std::sin(a), kHeight * j / (n - 1)};
  };
  return solve(patch, initial_grid(patch, n, n, exact), exact, o);
}

// Sphere zone: longitude uniform, Mercator ordinate uniform (conformal, so harmonic).
const double kLat0 = 0.15, kLat1 = 1.0, kLon = 1.2;
double mercator(double lat) {
  return std::log(std::tan(0.25 * kPi + 0.5 * lat));
}
Vec3 mercator_point(int i, int j, int ni, int nj) {
  const double lon = kLon * i / (ni - 1);
  const double y = mercator(kLat0) + (mercator(kLat1) - mercator(kLat0)) * j / (nj - 1);
  const double lat = 2.0 * std::atan(std::exp(y)) - 0.5 * kPi;
  return {std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
}
Run sphere_run(int ni, int nj, const EllipticOptions& o) {
  const io::Patch patch =
      smooth::test::make_patch(smooth::test::sphere_zone(kLat0, kLat1, kLon, 2.0));
  auto exact = [ni, nj](int i, int j) { return mercator_point(i, j, ni, nj); };
  return solve(patch, initial_grid(patch, ni, nj, exact), exact, o);
}

void check_order(const char* what, const std::vector<int>& sizes, const std::vector<double>& e) {
  for (size_t k = 0; k < sizes.size(); ++k) {
    std::string line = sg::test::formatted("%s %4d: max error %.3e", what, sizes[k], e[k]);
    if (k > 0)
      line += sg::test::formatted("  ratio %.2f  order %.2f", e[k - 1] / e[k],
                                  std::log2(e[k - 1] / e[k]));
    WARN(line);
  }
  for (size_t k = 1; k < sizes.size(); ++k) {
    INFO(what << ": sizes " << sizes[k - 1] << " -> " << sizes[k] << ", errors " << e[k - 1]
              << " -> " << e[k]);
    CHECK(std::log2(e[k - 1] / e[k]) > 1.8);
  }
}
} // namespace

TEST_CASE("elliptic_smooth: distorted plane -> uniform Cartesian grid at second order",
          "[smooth]") {
  const std::vector<int> sizes = {17, 33, 65, 129};
  std::vector<double> errors;
  for (int n : sizes) {
    const Run r = plane_run(n, options());
    CHECK(r.result.stop == StopReason::converged);
    CHECK_FALSE(r.result.fold.folded);
    errors.push_back(r.error);
  }
  check_order("plane", sizes, errors);
  CHECK(errors.back() < 1e-4);
  // Negative controls: without the Beltramians, or with them mis-signed, the grid is wrong by O(1).
  for (double scale : {0.0, -1.0}) {
    const Run wrong = plane_run(33, options(scale));
    INFO("beltrami_scale " << scale << ": error " << wrong.error);
    CHECK(wrong.error > 100 * errors[1]);
  }
}

TEST_CASE("elliptic_smooth: in parameters of uniform mean speed the arc-length grid of the "
          "distorted cylinder is the discrete solution",
          "[smooth]") {
  // The cylinder (cos θ(u), sin θ(u), H v) with θ'' != 0: in the coordinates of
  // EllipticOptions::uniform_speed its parametrization is by arc length, the Beltramians vanish
  // and the uniform grid solves the discrete equations exactly (errors at the solver's
  // tolerance), where in (u,v) it has their O(h^2) truncation error.
  const io::Patch patch = smooth::test::make_patch(smooth::test::distorted_cylinder(kHeight, 3.0));
  for (int n : {9, 17, 33}) {
    EllipticOptions o = options();
    const Run plain = cylinder_run(n, o);
    o.uniform_speed = true;
    const Run mapped = cylinder_run(n, o);
    INFO(n << ": error " << plain.error << " in (u,v), " << mapped.error << " in (s,t)");
    CHECK(mapped.result.ok());
    CHECK(mapped.error < 1e-7);
    CHECK(plain.error > 100 * mapped.error);
    // The output is in the surface's parameters: its points are the surface's at its (u,v).
    const io::Grid& g = mapped.result.grid;
    for (size_t k = 0; k < g.node_count(); k += 7) {
      const Vec3 p = nurbs::surface_point(patch.surface, g.u[k], g.v[k]);
      CHECK(norm(p - Vec3{g.x[k], g.y[k], g.z[k]}) < 1e-12);
    }
  }
}

TEST_CASE("elliptic_smooth: the surface form does not see the parametrization", "[smooth]") {
  // The surface form (EllipticOptions::surface_form) takes its differences of the nodes' points in
  // space: the uniform arc-length grid of the distorted cylinder (cos θ(u), sin θ(u), H v) and the
  // Cartesian grid of the distorted plane solve it exactly (their second differences are normal
  // to the surface, or zero), where the parametric form has its O(h^2) truncation error from
  // θ'' != 0. On the sphere zone (not developable) it converges at second order like the other.
  // The starts: the interior moved off the exact grid by a smooth bump.
  auto from_bump = [](const io::Patch& patch, int n, const std::function<Vec3(int, int)>& exact,
                      const EllipticOptions& o) {
    io::Grid g = initial_grid(patch, n, n, exact);
    for (int j = 1; j < n - 1; ++j)
      for (int i = 1; i < n - 1; ++i) {
        const double s = double(i) / (n - 1), t = double(j) / (n - 1);
        const double bump = std::sin(kPi * s) * std::sin(kPi * t);
        g.u[g.index(i, j)] += 0.04 * (patch.u_max - patch.u_min) * bump;
        g.v[g.index(i, j)] -= 0.03 * (patch.v_max - patch.v_min) * bump;
      }
    smooth::test::evaluate_points(patch, g);
    return solve(patch, g, exact, o);
  };
  const io::Patch cylinder =
      smooth::test::make_patch(smooth::test::distorted_cylinder(kHeight, 3.0));
  const io::Patch plane = smooth::test::make_patch(smooth::test::distorted_plane());
  for (int n : {9, 17, 33}) {
    auto on_cylinder = [n](int i, int j) {
      const double a = 0.5 * kPi * i / (n - 1);
      return Vec3{std::cos(a), std::sin(a), kHeight * j / (n - 1)};
    };
    auto on_plane = [n](int i, int j) {
      return Vec3{double(i) / (n - 1), double(j) / (n - 1), 0.0};
    };
    EllipticOptions o = options();
    const Run plain = from_bump(cylinder, n, on_cylinder, o);
    o.surface_form = true;
    const Run space = from_bump(cylinder, n, on_cylinder, o);
    INFO(n << ": error " << plain.error << " in (u,v), " << space.error << " in space, "
           << space.result.iterations << " sweeps");
    CHECK(space.result.ok());
    CHECK(space.result.iterations > 0);
    CHECK(space.error < 1e-6);
    CHECK(plain.error > 100 * space.error);
    const Run flat = from_bump(plane, n, on_plane, o);
    CHECK(flat.result.ok());
    CHECK(flat.error < 1e-6);
  }
  std::vector<double> errors;
  const std::vector<int> sizes = {9, 17, 33};
  for (int n : sizes) {
    EllipticOptions o = options();
    o.surface_form = true;
    const Run r = sphere_run(n, n, o);
    CHECK(r.result.ok());
    errors.push_back(r.error);
  }
  check_order("sphere, surface form", sizes, errors);
  // Where it does not apply it says so.
  EllipticOptions o = options();
  o.surface_form = true;
  o.boundary = parse_boundary_conditions("all=dirichlet-orthogonal:0.01");
  const io::Patch patch = smooth::test::make_patch(smooth::test::distorted_plane());
  auto exact = [](int i, int j) { return Vec3{i / 8.0, j / 8.0, 0.0}; };
  CHECK_THROWS_AS(elliptic_smooth(patch, initial_grid(patch, 9, 9, exact), o), sg::Error);
}

TEST_CASE("elliptic_smooth: distorted cylinder -> uniform arc-length grid", "[smooth]") {
  const std::vector<int> sizes = {9, 17, 33, 65};
  std::vector<double> errors;
  for (int n : sizes) {
    const Run r = cylinder_run(n, options());
    CHECK(r.result.stop == StopReason::converged);
    errors.push_back(r.error);
  }
  check_order("cylinder", sizes, errors);
  for (double scale : {0.0, -1.0}) {
    const Run wrong = cylinder_run(33, options(scale));
    INFO("beltrami_scale " << scale << ": error " << wrong.error);
    CHECK(wrong.error > 100 * errors[2]);
  }
}

TEST_CASE("elliptic_smooth: sphere zone -> the Mercator (conformal) grid", "[smooth]") {
  const std::vector<int> sizes = {9, 17, 33, 65};
  std::vector<double> errors;
  for (int n : sizes) {
    const Run r = sphere_run(n, n, options());
    CHECK(r.result.stop == StopReason::converged);
    CHECK_FALSE(r.result.fold.folded);
    errors.push_back(r.error);
  }
  check_order("sphere", sizes, errors);
  for (double scale : {0.0, -1.0}) {
    const Run wrong = sphere_run(33, 33, options(scale));
    INFO("beltrami_scale " << scale << ": error " << wrong.error);
    CHECK(wrong.error > 30 * errors[2]);
  }
}

TEST_CASE("elliptic_smooth: SOR and multigrid reach the same grid", "[smooth]") {
  const Run mg = sphere_run(17, 17, options());
  const Run sor = sphere_run(17, 17, options(1.0, SolverKind::sor));
  CHECK(sor.result.stop == StopReason::converged);
  double d = 0;
  for (size_t k = 0; k < mg.result.grid.node_count(); ++k)
    d = std::max(d, std::hypot(mg.result.grid.x[k] - sor.result.grid.x[k],
                               mg.result.grid.y[k] - sor.result.grid.y[k]));
  CHECK(d < 1e-7);
  WARN(sg::test::formatted("sphere 17: multigrid %d cycles, SOR %d sweeps", mg.result.iterations,
                           sor.result.iterations));
}

TEST_CASE("elliptic_smooth: bit-identical for any thread count", "[smooth]") {
  const io::Patch patch =
      smooth::test::make_patch(smooth::test::sphere_zone(kLat0, kLat1, kLon, 2.0));
  auto exact = [](int i, int j) { return mercator_point(i, j, 33, 17); };
  const io::Grid g = initial_grid(patch, 33, 17, exact);
  EllipticOptions o = options();
  o.threads = 1;
  const EllipticResult a = elliptic_smooth(patch, g, o);
  for (int t : {2, 3, 5}) {
    o.threads = t;
    const EllipticResult b = elliptic_smooth(patch, g, o);
    CHECK(b.grid.u == a.grid.u);
    CHECK(b.grid.v == a.grid.v);
    CHECK(b.iterations == a.iterations);
  }
}

namespace {
// Second difference |x(i+1) - 2 x(i) + x(i-1)| along i, wrapping across the seam of a periodic
// grid.
double second_difference_i(const io::Grid& g, int i, int j) {
  const int im = i == 0 ? g.ni - 2 : i - 1, ip = i + 1;
  return norm(g.point(ip, j) - 2.0 * g.point(i, j) + g.point(im, j));
}
} // namespace

TEST_CASE("elliptic_smooth: periodic cylinder is exact and smooth across the seam", "[smooth]") {
  const double height = 1.5;
  const io::Patch patch = smooth::test::make_patch(smooth::test::closed_cylinder(height));
  std::vector<double> errors;
  const std::vector<int> sizes = {17, 33};
  auto exact_for = [&](int ni, int nj) {
    return [&patch, ni, nj, height](int i, int j) {
      const double u = smooth::test::closed_cylinder_u_at(patch.surface, double(i) / (ni - 1));
      const Vec3 p = nurbs::surface_point(patch.surface, u, 0.0);
      return Vec3{p.x, p.y, height * j / (nj - 1)};
    };
  };
  for (int n : sizes) {
    const int ni = 2 * n - 1, nj = n;
    const auto exact = exact_for(ni, nj);
    // Boundary rows at the exact points; the interior, seam included, off them by a periodic
    // perturbation.
    io::Grid g = initial_grid(patch, ni, nj, exact, true);
    for (int j = 1; j < nj - 1; ++j)
      for (int i = 0; i < ni; ++i) {
        const double s = double(i) / (ni - 1), t = double(j) / (nj - 1);
        g.u[g.index(i, j)] += 0.03 * std::sin(kPi * t) * (0.5 + std::cos(2 * kPi * s));
      }
    smooth::test::evaluate_points(patch, g);
    const Run r = solve(patch, g, exact, options());
    CHECK(r.result.stop == StopReason::converged);
    CHECK_FALSE(r.result.fold.folded);
    errors.push_back(r.error);
    // The seam is an ordinary grid line: its second difference is no larger than the interior's.
    const io::Grid& out = r.result.grid;
    double seam = 0, interior = 0;
    for (int j = 1; j < nj - 1; ++j) {
      seam = std::max(seam, second_difference_i(out, 0, j));
      for (int i = 1; i < ni - 1; ++i)
        interior = std::max(interior, second_difference_i(out, i, j));
    }
    INFO("n " << n << ": seam " << seam << ", interior " << interior);
    CHECK(seam <= interior);
    for (int j = 0; j < nj; ++j) CHECK(distance(out.point(0, j), out.point(ni - 1, j)) < 1e-14);
    if (n == 33)
      for (double scale : {0.0, -1.0}) {
        const Run wrong = solve(patch, g, exact, options(scale));
        INFO("beltrami_scale " << scale << ": error " << wrong.error);
        CHECK(wrong.error > 30 * r.error);
      }
  }
  check_order("periodic cylinder", sizes, errors);
}

TEST_CASE("elliptic_smooth: sphere cap and cone with a degenerate side converge unfolded",
          "[smooth]") {
  // A sector of a surface of revolution with the pole (apex) as one side. With the nodes of the
  // remaining parallel uniform in longitude, the grid lines i = const of the harmonic grid are the
  // meridians at uniform longitude (xi = a longitude is harmonic: (longitude, Mercator) are
  // conformal). Revolutions are parametrized by a rational quadratic, not by the angle.
  struct Case {
    const char* name;
    nurbs::BSplineSurface surface;
    bool pole_at_jmax;
    double lat; // of the parallel side (cone: z = 0 circle, radius 1)
  };
  const double lon = 1.3;
  const Case cases[] = {
      {"sphere cap (pole at jmax)", smooth::test::sphere_zone(0.4, 0.5 * kPi, lon, 2.0), true, 0.4},
      {"cone (apex at jmin)", smooth::test::cone(lon), false, 0.0}};
  for (const Case& c : cases) {
    const io::Patch patch = smooth::test::make_patch(c.surface);
    const int n = 33;
    auto run = [&](double beltrami_scale) {
      io::Grid g = smooth::test::grid_from_uv(patch, n, n, [&](int i, int j) {
        const double s = double(i) / (n - 1), t = double(j) / (n - 1);
        const int parallel = c.pole_at_jmax ? 0 : n - 1;
        const double v = patch.v_min + (patch.v_max - patch.v_min) * t;
        if (j != parallel)
          return smooth::test::UV{patch.u_min + (patch.u_max - patch.u_min) * s * s, v};
        const double a = lon * s;
        const Vec3 p{std::cos(c.lat) * std::cos(a), std::cos(c.lat) * std::sin(a), std::sin(c.lat)};
        return smooth::test::invert(patch.surface, p, {s, v});
      });
      return std::make_pair(g, elliptic_smooth(patch, g, options(beltrami_scale)));
    };
    const auto [g, r] = run(1.0);
    INFO(c.name << ": " << stop_reason_name(r.stop) << " after " << r.iterations << ", "
                << r.fold.describe());
    CHECK(r.stop == StopReason::converged);
    CHECK_FALSE(r.fold.folded);
    // The degenerate side did not move.
    const int jd = c.pole_at_jmax ? n - 1 : 0;
    for (int i = 0; i < n; ++i) {
      CHECK(r.grid.u[r.grid.index(i, jd)] == g.u[g.index(i, jd)]);
      CHECK(r.grid.v[r.grid.index(i, jd)] == g.v[g.index(i, jd)]);
    }
    // Beside the pole the discretization is first order at best (triangular cells, eta maps
    // to latitude singularly); the meridians are checked on the half of the grid away from it.
    auto longitude_error = [&](const io::Grid& q) {
      double e = 0;
      for (int j = 0; j < n; ++j) {
        if (std::abs(j - jd) < n / 2) continue;
        for (int i = 0; i < n; ++i) {
          const Vec3 p = q.point(i, j);
          e = std::max(e, std::fabs(std::atan2(p.y, p.x) - lon * i / (n - 1)));
        }
      }
      return e;
    };
    const double e = longitude_error(r.grid);
    const double e_wrong = longitude_error(run(0.0).second.grid);
    WARN(sg::test::formatted("%s %d: max longitude error %.3e rad (without Beltramians %.3e)",
                             c.name, n, e, e_wrong));
    CHECK(e < 2e-3);
    CHECK(e_wrong > 10 * e);
  }
}

TEST_CASE("elliptic_smooth: orthogonal sides meet the interior at right angles", "[smooth]") {
  const io::Patch patch = smooth::test::make_patch(smooth::test::distorted_plane());
  const int n = 33;
  auto exact = [n](int i, int j) {
    // A boundary distribution far from orthogonal to anything: clustered along each side.
    const double s = double(i) / (n - 1), t = double(j) / (n - 1);
    return Vec3{s * s * (3 - 2 * s), t * (0.3 + 0.7 * t), 0.0};
  };
  io::Grid g = initial_grid(patch, n, n, exact);
  for (auto& side : g.sides) side.kind = io::SideKind::line;
  EllipticOptions o = options();
  o.boundary = parse_boundary_conditions("all=orthogonal");
  const EllipticResult r = elliptic_smooth(patch, g, o);
  CHECK(r.stop == StopReason::converged);
  CHECK_FALSE(r.fold.folded);
  double sum = 0, worst = 0;
  int count = 0;
  auto angle_deviation = [&](Vec3 along, Vec3 across) {
    const double c = std::fabs(dot(along, across)) / (norm(along) * norm(across));
    return std::fabs(90.0 - std::acos(std::min(1.0, c)) * 180.0 / kPi);
  };
  for (int k = 1; k + 1 < n; ++k) {
    const io::Grid& q = r.grid;
    const double d[4] = {
        angle_deviation(q.point(0, k + 1) - q.point(0, k - 1), q.point(1, k) - q.point(0, k)),
        angle_deviation(q.point(n - 1, k + 1) - q.point(n - 1, k - 1),
                        q.point(n - 2, k) - q.point(n - 1, k)),
        angle_deviation(q.point(k + 1, 0) - q.point(k - 1, 0), q.point(k, 1) - q.point(k, 0)),
        angle_deviation(q.point(k + 1, n - 1) - q.point(k - 1, n - 1),
                        q.point(k, n - 2) - q.point(k, n - 1))};
    for (double x : d) sum += x, worst = std::max(worst, x), ++count;
  }
  // With every side sliding and the corners fixed, the harmonic grid of the square is the uniform
  // Cartesian one, whatever the initial boundary distribution.
  const double e = smooth::test::max_error(r.grid, [n](int i, int j) {
    return Vec3{double(i) / (n - 1), double(j) / (n - 1), 0.0};
  });
  WARN(sg::test::formatted(
      "orthogonal plane %d: mean boundary angle deviation %.3f deg, max %.3f deg, "
      "distance from the uniform grid %.2e",
      n, sum / count, worst, e));
  CHECK(sum / count < 1.0);
  CHECK(e < 2e-3);
  // Corners stay.
  CHECK(r.grid.u[0] == g.u[0]);
  CHECK(r.grid.v[r.grid.index(n - 1, n - 1)] == g.v[g.index(n - 1, n - 1)]);
}

TEST_CASE("find_folded_cell: reports the folded cell and the Jacobian", "[smooth]") {
  const io::Patch patch = smooth::test::make_patch(smooth::test::distorted_plane());
  io::Grid g = smooth::test::grid_from_uv(patch, 9, 7, [](int i, int j) {
    return smooth::test::UV{i / 8.0, j / 6.0};
  });
  CHECK_FALSE(find_folded_cell(patch.surface, g).folded);
  // Push node (4,3) across its neighbour (5,3).
  g.u[g.index(4, 3)] = 5.6 / 8.0;
  smooth::test::evaluate_points(patch, g);
  const FoldReport f = find_folded_cell(patch.surface, g);
  CHECK(f.folded);
  CHECK(f.jacobian == "param_jacobian");
  CHECK(f.i >= 3);
  CHECK(f.i <= 4);
  CHECK(f.value <= 0);
  CHECK(f.describe().find("cell (") == 0);
}
