#include "surfgrid/fit/fit_surface.h"
#include "surfgrid/fit/structured_parameters.h"
#include "surfgrid/nurbs/evaluate.h"

#include "known_surface.h"

#include <catch2/catch.hpp>

#include <iostream>

using namespace sg;
using namespace sg::fit;

namespace {

// ni x nj samples of s at parameters graded towards the domain ends.
PointCloud sample(const nurbs::BSplineSurface& s, int ni, int nj) {
  PointCloud c;
  c.ni = ni, c.nj = nj;
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const double a = double(i) / (ni - 1), b = double(j) / (nj - 1);
      const double u = s.u_first() + (s.u_last() - s.u_first()) * (3 * a * a - 2 * a * a * a);
      const double v = s.v_first() + (s.v_last() - s.v_first()) * b * b;
      c.points.push_back(nurbs::surface_point(s, u, v));
    }
  return c;
}

} // namespace

TEST_CASE("structured_parameters chord length on a uniform straight grid", "[fit]") {
  std::vector<Vec3> p;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) p.push_back({i * i * 1.0, j * 2.0, 0});
  PointParameters par = structured_parameters(p, 4, 3, GridSpacing::Chord);
  CHECK(par.u[1] == Approx(1.0 / 9));
  CHECK(par.u[2] == Approx(4.0 / 9));
  CHECK(par.v[4] == Approx(0.5));
  PointParameters cen = structured_parameters(p, 4, 3, GridSpacing::Centripetal);
  CHECK(cen.u[1] == Approx(1 / (1 + std::sqrt(3.0) + std::sqrt(5.0)))); // steps 1, 3, 5
}

TEST_CASE("fit_surface reproduces a known B-spline from a structured grid with its knots",
          "[fit]") {
  const nurbs::BSplineSurface known = test::known_surface();
  const PointCloud cloud = sample(known, 30, 25);
  FitBase base{known, 0, 2, 1, 3};
  FitOptions o;
  o.param = Parametrization::Surface;
  o.knots = KnotPlacement::Base;
  o.iterations = 0;
  const FitResult r = fit_surface(cloud, o, &base);
  REQUIRE(r.surface.poles.size() == known.poles.size());
  double worst = 0;
  for (size_t k = 0; k < known.poles.size(); ++k)
    worst = std::max(worst, distance(r.surface.poles[k], known.poles[k]));
  const double size = nurbs::bounding_box_diagonal(known.poles);
  std::cout << "Known B-spline refit with its knots: max pole difference " << worst
            << ", max point distance " << r.after.max << " (size " << size << ")\n";
  CHECK(worst < 1e-10 * size);
  CHECK(r.after.max < 1e-10 * size);
  // Same knots, normalised onto [0,1].
  CHECK(r.surface.knots_u[4] == Approx(0.15));
  CHECK(r.surface.knots_v[3] == Approx(0.25));
}

TEST_CASE("fit_surface structured chord-length fit converges with parameter correction", "[fit]") {
  const nurbs::BSplineSurface known = test::known_surface();
  const PointCloud cloud = sample(known, 40, 35);
  const double size = nurbs::bounding_box_diagonal(cloud.points);
  FitOptions o;
  o.ctrl_u = 16, o.ctrl_v = 16;
  o.iterations = 0;
  const FitResult plain = fit_surface(cloud, o);
  o.iterations = 10;
  const FitResult corrected = fit_surface(cloud, o);
  std::cout << "Structured chord length 16x16: max/size " << plain.after.max / size
            << " without correction, " << corrected.after.max / size << " after "
            << corrected.corrections << " corrections\n";
  CHECK(plain.parametrization == "chord");
  CHECK(corrected.after.rms < plain.after.rms);
  CHECK(corrected.after.max < 1e-3 * size);
}
