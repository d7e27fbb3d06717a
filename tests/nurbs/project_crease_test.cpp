// project_point at C0 creases (full-multiplicity interior knots, kinked control nets): points on
// the surface, on and next to the creases, come back to themselves; a point above a ridge has its
// foot on the ridge (the one-sided optimality condition); the robust answer is never farther than
// dense sampling.
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/project.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace sg;
using namespace sg::nurbs;

namespace {

// Biquadratic in u with a double knot at u = 0.5 (a ridge: the control net rises to pole 2 and
// falls steeply after it) and bicubic in v with a triple knot at v = 0.3 (a kink across v).
// The two sides of each crease are parametrised at different speeds, so S_u and S_v jump.
BSplineSurface crease_surface(bool rational) {
  BSplineSurface s;
  s.degree_u = 2, s.poles_u = 5;
  s.knots_u = {0, 0, 0, 0.5, 0.5, 1, 1, 1};
  s.degree_v = 3, s.poles_v = 7;
  s.knots_v = {0, 0, 0, 0, 0.3, 0.3, 0.3, 1, 1, 1, 1};
  const double xs[5] = {0, 0.2, 0.5, 0.65, 0.75};
  const double zs[5] = {0, 0.3, 0.6, 0.2, -0.3};
  const double ys[7] = {0, 0.1, 0.2, 0.3, 0.6, 0.8, 1.0};
  const double dz[7] = {0, 0.02, 0.05, 0.08, 0.0, -0.05, -0.02};
  for (int j = 0; j < 7; ++j)
    for (int i = 0; i < 5; ++i) {
      s.poles.push_back(Vec3{xs[i] + 0.05 * ys[j], ys[j], zs[i] + dz[j] + 0.1 * xs[i] * ys[j]} *
                        100.0);
      if (rational) s.weights.push_back(1 + 0.3 * std::sin(1.7 * i + 0.9 * j));
    }
  return s;
}

double size_of(const BSplineSurface& s) {
  return bounding_box_diagonal(s.poles);
}

// Parameters on, next to and away from the creases.
std::vector<double> near_creases(double crease, double first, double last, std::mt19937& rng) {
  std::vector<double> t = {first, last, crease};
  for (double e : {1e-12, 1e-9, 1e-6, 1e-4, 1e-2, 0.05})
    t.push_back(crease - e * (last - first)), t.push_back(crease + e * (last - first));
  std::uniform_real_distribution<double> U(first, last);
  for (int k = 0; k < 12; ++k) t.push_back(U(rng));
  return t;
}

} // namespace

TEST_CASE("project_point at a C0 crease: surface points come back to themselves", "[nurbs]") {
  for (const bool rational : {false, true}) {
    SECTION(rational ? "rational" : "polynomial") {
      const BSplineSurface s = crease_surface(rational);
      validate(s);
      const double size = size_of(s);
      std::mt19937 rng(23);
      const std::vector<double> us = near_creases(0.5, 0, 1, rng);
      const std::vector<double> vs = near_creases(0.3, 0, 1, rng);
      int tested = 0;
      for (double u : us)
        for (double v : vs) {
          const Vec3 p = surface_point(s, u, v);
          const SurfaceProjection r = project_point(s, p);
          INFO("u " << u << " v " << v << " -> " << r.u << " " << r.v << " d " << r.distance);
          CHECK(r.converged);
          CHECK(r.distance <= 1e-9 * size);
          CHECK(norm(r.point - p) <= 1e-9 * size);
          // Hinted from a grid step away on the same face, or from either face for a point on
          // the crease: tracking along a grid line up to the kink. (A hint on the other face of
          // this sharp ridge rightly stops at the local minimum there: project.h.)
          const double hu = u < 0.5 ? u - 0.02 : u + 0.02;
          const double hv = v < 0.3 ? v - 0.02 : v + 0.02;
          const SurfaceProjection h = project_point(s, p, hu, hv);
          CHECK(h.converged);
          CHECK(norm(h.point - p) <= 1e-9 * size);
          if (u == 0.5 || v == 0.3) {
            const double cu = u == 0.5 ? 0.48 : hu, cv = v == 0.3 ? 0.28 : hv;
            const SurfaceProjection c = project_point(s, p, cu, cv);
            CHECK(c.converged);
            CHECK(norm(c.point - p) <= 1e-9 * size);
          }
          ++tested;
        }
      CHECK(tested == static_cast<int>(us.size() * vs.size()));
    }
  }
}

TEST_CASE("project_point at a C0 crease: a point above the ridge has its foot on the ridge",
          "[nurbs]") {
  const BSplineSurface s = crease_surface(false);
  const double size = size_of(s);
  for (double v : {0.1, 0.3, 0.55, 0.9}) {
    // One-sided normals of the two faces at the ridge point; their bisector lies in the normal
    // cone of the ridge, so a point a little way along it projects to the ridge point.
    const double left = std::nextafter(0.5, 0.0);
    const SurfaceDerivatives dl = evaluate_surface(s, left, v), dr = evaluate_surface(s, 0.5, v);
    Vec3 nl = cross(dl.s_u, dl.s_v), nr = cross(dr.s_u, dr.s_v);
    nl = nl / norm(nl), nr = nr / norm(nr);
    REQUIRE(dot(nl, nr) < 0.9); // a real kink (more than ~25 degrees)
    Vec3 bis = nl + nr;
    bis = bis / norm(bis);
    for (double off : {1e-3, 1e-2, 2e-2}) {
      const Vec3 p = dr.s + off * size * bis;
      const SurfaceProjection r = project_point(s, p);
      INFO("v " << v << " off " << off << " -> " << r.u << " " << r.v);
      CHECK(r.converged);
      CHECK(std::abs(r.u - 0.5) <= 1e-9);
      CHECK(std::abs(r.distance - off * size) <= 1e-9 * size);
      CHECK(norm(r.point - dr.s) <= 1e-9 * size);
      // Hinted from either face: the same ridge point.
      for (double hu : {0.3, 0.7}) {
        const SurfaceProjection h = project_point(s, p, hu, v);
        CHECK(h.converged);
        CHECK(norm(h.point - dr.s) <= 1e-9 * size);
      }
    }
  }
}

TEST_CASE("project_point at a C0 crease: never worse than dense sampling", "[nurbs]") {
  const BSplineSurface s = crease_surface(true);
  const double size = size_of(s);
  std::vector<Vec3> samples;
  for (int j = 0; j <= 200; ++j)
    for (int i = 0; i <= 200; ++i) samples.push_back(surface_point(s, i / 200.0, j / 200.0));
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> unit(-0.3, 0.3);
  int worse = 0;
  for (int k = 0; k < 60; ++k) {
    const Vec3 p = samples[rng() % samples.size()] + size * Vec3{unit(rng), unit(rng), unit(rng)};
    double best = 1e300;
    for (const Vec3& q : samples) best = std::min(best, norm(q - p));
    const SurfaceProjection r = project_point(s, p);
    CHECK(std::abs(norm(r.point - p) - r.distance) <= 1e-12 * size);
    if (r.distance > best + 1e-12 * size) ++worse;
  }
  CHECK(worse == 0);
}

TEST_CASE("project_point at C0 creases: a folded strip of many bilinear spans", "[nurbs]") {
  // Degree 1 across 19 spans (every knot a crease), the control polygon an irregular staircase
  // of steps and risers (k1_alias_nurbs.stp patch 2 is of this kind): small spans next to long
  // ones, folds of 90 degrees.
  BSplineSurface s;
  s.degree_u = 1, s.poles_u = 2, s.knots_u = {0, 0, 1, 1};
  s.degree_v = 1, s.poles_v = 20;
  s.knots_v = {0};
  for (int k = 0; k <= 19; ++k) s.knots_v.push_back(k);
  s.knots_v.push_back(19);
  double x = 0, y = 0;
  for (int j = 0; j < 20; ++j) {
    for (int i = 0; i < 2; ++i) s.poles.push_back({x, y, 10.0 * i});
    // Alternate long runs and short risers, sizes varying along the strip.
    if (j % 2 == 0)
      x += 2.54 * (1 + (j % 5));
    else
      y += (j % 3 == 0 ? -1 : 1) * 17.78 / (1 + (j % 4));
  }
  validate(s);
  const double size = bounding_box_diagonal(s.poles);
  int bad = 0, tested = 0;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 19 * 40; ++j) {
      const double u = i / 10.0, v = j / 40.0;
      const Vec3 p = surface_point(s, u, v);
      const SurfaceProjection r = project_point(s, p);
      ++tested;
      if (!(r.converged && r.distance <= 1e-9 * size)) {
        ++bad;
        INFO("u " << u << " v " << v << " -> " << r.u << " " << r.v << " d " << r.distance);
        CHECK(r.distance <= 1e-9 * size);
      }
    }
  CHECK(bad == 0);
  CHECK(tested == 11 * 761);
}
