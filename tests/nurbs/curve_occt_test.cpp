// Curves against OpenCASCADE: arc_length (arc_length.h) against GCPnts_AbscissaPoint::Length, and
// project_point onto curves and surfaces (project.h) never farther than
// GeomAPI_ProjectPointOnCurve / GeomAPI_ProjectPointOnSurf.
#include "nurbs_test_shapes.h"
#include "occt_convert.h"
#include "surfgrid/nurbs/arc_length.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/project.h"

#include <catch2/catch.hpp>

#include <GCPnts_AbscissaPoint.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <GeomAdaptor_Curve.hxx>

using namespace sg;
using namespace sg::nurbs;
using sg::test::KnotKind;

TEST_CASE("arc_length agrees with GCPnts_AbscissaPoint::Length", "[nurbs][occt]") {
  std::mt19937 rng(71);
  double worst = 0;
  for (auto kind : {KnotKind::Clamped, KnotKind::Unclamped})
    for (bool rational : {false, true})
      for (int p : {1, 2, 3, 5}) {
        test::CurveSpec spec;
        spec.degree = p, spec.poles = p + 6, spec.kind = kind, spec.rational = rational;
        spec.max_mult = std::max(1, p - 1);
        const BSplineCurve c = test::random_curve(rng, spec);
        GeomAdaptor_Curve adaptor(test::to_occt(c));
        std::uniform_real_distribution<double> T(c.first_parameter(), c.last_parameter());
        const CurveArcLength table(c);
        for (int k = 0; k < 10; ++k) {
          const double t0 = T(rng), t1 = T(rng);
          const double theirs =
              GCPnts_AbscissaPoint::Length(adaptor, std::min(t0, t1), std::max(t0, t1), 1e-14);
          const double ours = std::abs(arc_length(c, t0, t1));
          worst = std::max(worst, std::abs(ours - theirs) / table.total());
          CHECK(std::abs(table.length(t0, t1) - arc_length(c, t0, t1)) <= 1e-12 * table.total());
        }
      }
  INFO("largest difference from OCCT, relative to the curve length: " << worst);
  // OCCT asked for 1e-14 agrees to rounding (~1e-15 measured), so the 1e-12 applies.
  CHECK(worst <= 1e-12);
}

TEST_CASE("project_point is never farther than OCCT's projections", "[nurbs][occt]") {
  std::mt19937 rng(73);
  std::uniform_real_distribution<double> unit(-0.3, 1.3);
  for (bool rational : {false, true}) {
    test::CurveSpec spec;
    spec.rational = rational, spec.poles = 9;
    const BSplineCurve c = test::random_curve(rng, spec);
    Handle(Geom_BSplineCurve) g = test::to_occt(c);
    const double size = bounding_box_diagonal(c.poles);
    for (int k = 0; k < 100; ++k) {
      const Vec3 p{unit(rng) * size * 0.7, unit(rng) * size * 0.5 - 0.2 * size,
                   unit(rng) * size * 0.5 - 0.2 * size};
      const CurveProjection ours = project_point(c, p);
      GeomAPI_ProjectPointOnCurve theirs(gp_Pnt(p.x, p.y, p.z), g);
      // OCCT reports interior extrema only; the nearer end point completes its answer.
      double best = std::min(distance(p, curve_point(c, c.first_parameter())),
                             distance(p, curve_point(c, c.last_parameter())));
      if (theirs.NbPoints() > 0) best = std::min(best, theirs.LowerDistance());
      CHECK(ours.converged);
      CHECK(ours.distance <= best + 1e-12 * size);
    }
  }
  for (bool rational : {false, true}) {
    test::ShapeSpec spec;
    spec.rational = rational;
    const BSplineSurface s = test::random_surface(rng, spec);
    Handle(Geom_BSplineSurface) g = test::to_occt(s);
    const double size = bounding_box_diagonal(s.poles);
    GeomAPI_ProjectPointOnSurf projector;
    projector.Init(g, s.u_first(), s.u_last(), s.v_first(), s.v_last());
    int compared = 0;
    for (int k = 0; k < 100; ++k) {
      const Vec3 p{unit(rng) * 0.8, unit(rng) * 0.8, 0.4 * (unit(rng) - 0.5)};
      const SurfaceProjection ours = project_point(s, p);
      CHECK(ours.converged);
      projector.Perform(gp_Pnt(p.x, p.y, p.z));
      if (projector.NbPoints() == 0) continue;
      ++compared;
      CHECK(ours.distance <= projector.LowerDistance() + 1e-12 * size);
    }
    CHECK(compared >= 50);
  }
}
