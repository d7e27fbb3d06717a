// project_point: closest-point projection onto surfaces and curves (project.h).
#include "nurbs_test_shapes.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/project.h"

#include <catch2/catch.hpp>

using namespace sg;
using namespace sg::nurbs;
using sg::test::KnotKind;

namespace {

Vec3 unit_normal(const SurfaceDerivatives& d) {
  const Vec3 n = cross(d.s_u, d.s_v);
  return n / norm(n);
}

// Smallest principal radius of curvature is at least ~1/|k|; a bound from |S_uu| etc. is not
// needed here: offsets are kept well below the curvature radius by checking the foot point.
struct Case {
  const char* name;
  test::ShapeSpec spec;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"bicubic clamped", {}});
  test::ShapeSpec r;
  r.degree_u = r.degree_v = 2, r.rational = true, r.poles_u = 6, r.poles_v = 7;
  c.push_back({"rational biquadratic", r});
  test::ShapeSpec u;
  u.kind_u = u.kind_v = KnotKind::Unclamped;
  c.push_back({"bicubic unclamped", u});
  test::ShapeSpec per;
  per.kind_u = KnotKind::Periodic, per.poles_u = 10, per.bump = 0.05;
  c.push_back({"periodic in u", per});
  test::ShapeSpec big;
  big.size = 1e3, big.length = 1e-2;
  c.push_back({"scaled 1e3 / domain 1e-2", big});
  return c;
}

} // namespace

TEST_CASE("project_point: surface points come back to themselves", "[nurbs]") {
  std::mt19937 rng(7);
  for (const Case& c : cases()) {
    SECTION(c.name) {
      const BSplineSurface s = test::random_surface(rng, c.spec);
      validate(s);
      const double size = bounding_box_diagonal(s.poles);
      std::uniform_real_distribution<double> U(s.u_first(), s.u_last()), V(s.v_first(), s.v_last());
      for (int k = 0; k < 200; ++k) {
        const double u = U(rng), v = V(rng);
        const Vec3 p = surface_point(s, u, v);
        const SurfaceProjection r = project_point(s, p);
        CHECK(r.converged);
        CHECK(r.distance <= 1e-12 * size);
        CHECK(norm(r.point - p) <= 1e-12 * size);
        // Hinted from a nearby parameter: same answer.
        const SurfaceProjection h = project_point(s, p, u + 0.01 * (s.u_last() - s.u_first()), v);
        CHECK(h.converged);
        CHECK(norm(h.point - p) <= 1e-12 * size);
      }
    }
  }
}

TEST_CASE("project_point: offset along the normal gives the foot point and the distance",
          "[nurbs]") {
  std::mt19937 rng(11);
  for (const Case& c : cases()) {
    SECTION(c.name) {
      const BSplineSurface s = test::random_surface(rng, c.spec);
      const double size = bounding_box_diagonal(s.poles);
      const double du = s.u_last() - s.u_first(), dv = s.v_last() - s.v_first();
      std::uniform_real_distribution<double> U(s.u_first() + 0.1 * du, s.u_last() - 0.1 * du);
      std::uniform_real_distribution<double> V(s.v_first() + 0.1 * dv, s.v_last() - 0.1 * dv);
      int tested = 0;
      for (int k = 0; k < 200; ++k) {
        const double u = U(rng), v = V(rng);
        const SurfaceDerivatives d = evaluate_surface(s, u, v);
        const Vec3 n = unit_normal(d);
        // Offset small against the local curvature radius: |S_uu|/|S_u|^2 bounds 1/radius.
        const double curv =
            std::max({norm(d.s_uu) / dot(d.s_u, d.s_u), norm(d.s_vv) / dot(d.s_v, d.s_v),
                      norm(d.s_uv) / (norm(d.s_u) * norm(d.s_v))});
        const double h = std::min(0.02 * size, 0.2 / curv) * (k % 2 ? 1 : -1);
        const Vec3 p = d.s + h * n;
        const SurfaceProjection r = project_point(s, p);
        CHECK(r.converged);
        // Never farther than the known foot point; a nearer point elsewhere on the surface (the
        // offset is only small against the local curvature) is legitimate but must be rare.
        CHECK(r.distance <= std::abs(h) * (1 + 1e-12));
        if (r.distance < std::abs(h) - 1e-9 * size) continue;
        ++tested;
        CHECK(std::abs(r.distance - std::abs(h)) <= 1e-12 * size);
        CHECK(norm(r.point - d.s) <= 1e-10 * size);
        if (!s.periodic_u) CHECK(std::abs(r.u - u) <= 1e-9 * du);
        CHECK(std::abs(r.v - v) <= 1e-9 * dv);
      }
      CHECK(tested >= 195);
    }
  }
}

TEST_CASE("project_point: points beyond the domain edge clamp to the edge", "[nurbs]") {
  // A bilinear plane patch z = 0 on [0,2]x[0,1]: beyond the edge u = 2 the nearest point has
  // u = 2 exactly, and beyond the corner both parameters clamp.
  BSplineSurface s;
  s.degree_u = s.degree_v = 1, s.poles_u = s.poles_v = 2;
  s.knots_u = {0, 0, 1, 1}, s.knots_v = {0, 0, 1, 1};
  s.poles = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {2, 1, 0}};
  validate(s);
  SurfaceProjection r = project_point(s, {3, 0.25, 0.5});
  CHECK(r.converged);
  CHECK(r.u == 1.0);
  CHECK(r.v == Approx(0.25).margin(1e-14));
  CHECK(r.distance == Approx(std::sqrt(1 + 0.25)).epsilon(1e-14));
  r = project_point(s, {-1, -1, 0});
  CHECK(r.converged);
  CHECK(r.u == 0.0);
  CHECK(r.v == 0.0);
  CHECK(r.distance == Approx(std::sqrt(2.0)).epsilon(1e-14));
  // Hinted from the far corner: the bound handling must still find the edge.
  r = project_point(s, {3, 0.25, 0.5}, 0.0, 1.0);
  CHECK(r.converged);
  CHECK(r.u == 1.0);
  CHECK(r.v == Approx(0.25).margin(1e-14));

  // A curved random patch: a point pushed out beyond u_last along -S_u... its projection lies on
  // the edge u = u_last and matches the curve projection onto that edge.
  std::mt19937 rng(3);
  const BSplineSurface c = test::random_surface(rng, {});
  const double size = bounding_box_diagonal(c.poles);
  for (int k = 0; k < 20; ++k) {
    const double v = 0.1 + 0.8 * k / 19.0;
    const SurfaceDerivatives d = evaluate_surface(c, c.u_last(), v);
    const Vec3 p = d.s + 0.1 * size * d.s_u / norm(d.s_u);
    const SurfaceProjection e = project_point(c, p);
    CHECK(e.converged);
    CHECK(e.u == c.u_last());
    // On the edge the residual is orthogonal to S_v.
    const SurfaceDerivatives de = evaluate_surface(c, e.u, e.v);
    CHECK(std::abs(dot(e.point - p, de.s_v)) <= 1e-10 * norm(de.s_v) * e.distance);
  }
}

TEST_CASE("project_point: periodic wrap across the seam", "[nurbs]") {
  std::mt19937 rng(5);
  test::ShapeSpec spec;
  spec.kind_u = KnotKind::Periodic, spec.poles_u = 9, spec.bump = 0.05;
  const BSplineSurface s = test::random_surface(rng, spec);
  const double size = bounding_box_diagonal(s.poles);
  // Points near the seam u = first, hinted from the other side of the seam.
  for (double u : {s.u_first() + 1e-3, s.u_last() - 1e-3, s.u_first()}) {
    const Vec3 p = surface_point(s, u, 0.5);
    const SurfaceProjection h = project_point(s, p, s.u_last() - 2e-3, 0.5);
    CHECK(h.converged);
    CHECK(norm(h.point - p) <= 1e-12 * size);
    CHECK(h.u >= s.u_first());
    CHECK(h.u < s.u_last());
  }
}

TEST_CASE("project_point: curves", "[nurbs]") {
  std::mt19937 rng(9);
  for (auto kind : {KnotKind::Clamped, KnotKind::Unclamped, KnotKind::Periodic}) {
    for (bool rational : {false, true}) {
      test::CurveSpec spec;
      spec.kind = kind, spec.rational = rational, spec.poles = 9;
      const BSplineCurve c = test::random_curve(rng, spec);
      validate(c);
      const double size = bounding_box_diagonal(c.poles);
      std::uniform_real_distribution<double> T(c.first_parameter(), c.last_parameter());
      for (int k = 0; k < 100; ++k) {
        const double t = T(rng);
        const CurveDerivatives d = evaluate_curve(c, t);
        const CurveProjection r = project_point(c, d.c);
        CHECK(r.converged);
        CHECK(r.distance <= 1e-12 * size);
        // Offset orthogonally to the tangent, in the osculating plane, small against the radius.
        const Vec3 tangent = d.c_t / norm(d.c_t);
        Vec3 nrm = d.c_tt - dot(d.c_tt, tangent) * tangent;
        const double kappa = norm(nrm) / dot(d.c_t, d.c_t);
        nrm = nrm / norm(nrm);
        const double h = std::min(0.01 * size, 0.2 / kappa);
        const CurveProjection o = project_point(c, d.c + h * nrm, t + 0.01);
        CHECK(o.converged);
        CHECK(std::abs(o.distance - h) <= 1e-12 * size);
        CHECK(norm(o.point - d.c) <= 1e-10 * size);
      }
      // Beyond the end of an open curve: clamps to the end.
      if (kind != KnotKind::Periodic) {
        const CurveDerivatives e = evaluate_curve(c, c.last_parameter());
        const CurveProjection r = project_point(c, e.c + 0.2 * size * e.c_t / norm(e.c_t));
        CHECK(r.converged);
        CHECK(r.t == c.last_parameter());
      }
    }
  }
}

TEST_CASE("project_point: never worse than dense sampling, for points far off the surface",
          "[nurbs]") {
  // Global check of the robust start: random points up to one surface size away, compared with
  // the nearest of 201 x 201 samples (the projection must be at least as near, to rounding).
  std::mt19937 rng(13);
  for (const Case& c : cases()) {
    SECTION(c.name) {
      const BSplineSurface s = test::random_surface(rng, c.spec);
      const double size = bounding_box_diagonal(s.poles);
      std::vector<Vec3> samples;
      for (int j = 0; j <= 200; ++j)
        for (int i = 0; i <= 200; ++i)
          samples.push_back(surface_point(s, s.u_first() + (s.u_last() - s.u_first()) * i / 200.0,
                                          s.v_first() + (s.v_last() - s.v_first()) * j / 200.0));
      Vec3 lo = samples[0], hi = samples[0];
      for (const Vec3& p : samples) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
      }
      std::uniform_real_distribution<double> unit(-0.5, 1.5);
      int worse = 0;
      for (int k = 0; k < 40; ++k) {
        const Vec3 p{lo.x + unit(rng) * (hi.x - lo.x), lo.y + unit(rng) * (hi.y - lo.y),
                     lo.z + unit(rng) * (hi.z - lo.z)};
        double best = 1e300;
        for (const Vec3& q : samples) best = std::min(best, distance(p, q));
        const SurfaceProjection r = project_point(s, p);
        CHECK(r.converged);
        CHECK(std::abs(distance(r.point, p) - r.distance) <= 1e-14 * size);
        if (r.distance > best + 1e-12 * size) ++worse;
      }
      CHECK(worse == 0);
    }
  }
}

TEST_CASE("project_point: degenerate edge (a collapsed row of poles)", "[nurbs]") {
  // A quarter of a sphere of radius 2 as a rational biquadratic: the v = 1 edge collapses to the
  // north pole, where S_u = 0. Points above the sphere project radially.
  BSplineSurface s;
  s.degree_u = s.degree_v = 2, s.poles_u = s.poles_v = 3;
  s.knots_u = s.knots_v = {0, 0, 0, 1, 1, 1};
  const double h = std::sqrt(0.5), R = 2;
  const Vec3 ring[3] = {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}}; // quarter circle in xy
  const double wr[3] = {1, h, 1};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      // Meridian from the equator (j = 0) to the pole (j = 2), quarter circle in (r, z).
      const double rr[3] = {1, 1, 0}, zz[3] = {0, 1, 1};
      const double wm[3] = {1, h, 1};
      s.poles.push_back(R * Vec3{ring[i].x * rr[j], ring[i].y * rr[j], zz[j]});
      s.weights.push_back(wr[i] * wm[j]);
    }
  validate(s);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(0.02, 0.98);
  for (int k = 0; k < 100; ++k) {
    // A direction inside the octant, nearer and nearer the pole.
    const double az = 0.5 * 3.14159265358979323846 * unit(rng);
    const double el = 0.5 * 3.14159265358979323846 * (1 - std::pow(unit(rng), 3));
    const Vec3 dir{std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
    const double off = 0.5 * unit(rng);
    const SurfaceProjection r = project_point(s, (R + off) * dir);
    CHECK(r.converged);
    CHECK(std::abs(r.distance - off) <= 1e-12 * R);
    CHECK(norm(r.point - R * dir) <= 1e-8 * R);
  }
  // Exactly above the pole: any u is right; v must be 1.
  const SurfaceProjection top = project_point(s, {0, 0, 3});
  CHECK(std::abs(top.distance - 1) <= 1e-12);
  CHECK(std::abs(top.v - 1) <= 1e-8);
}
