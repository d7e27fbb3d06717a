#include "occt_distance.h"

#include "surfgrid/nurbs/basis.h"

#include <Geom_BSplineSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>

#include <algorithm>
#include <cmath>

namespace sg::test {

namespace {

// Distinct knots and multiplicities of a flat knot vector.
void split_knots(const std::vector<double>& flat, std::vector<double>& knots,
                 std::vector<int>& mults) {
  for (double k : flat) {
    if (!knots.empty() && k == knots.back())
      ++mults.back();
    else
      knots.push_back(k), mults.push_back(1);
  }
}

} // namespace

double occt_max_gap(const nurbs::BSplineSurface& s, const std::vector<double>& u,
                    const std::vector<double>& v, const std::vector<Vec3>& points) {
  // The unwrapped (periodic) knot vectors are given to OCCT as non-periodic ones: the same
  // surface on [knots[p], knots[n]].
  std::vector<double> ku, kv;
  std::vector<int> mu, mv;
  split_knots(s.knots_u, ku, mu);
  split_knots(s.knots_v, kv, mv);
  TColgp_Array2OfPnt poles(1, s.poles_u, 1, s.poles_v);
  TColStd_Array2OfReal weights(1, s.poles_u, 1, s.poles_v);
  for (int j = 0; j < s.poles_v; ++j)
    for (int i = 0; i < s.poles_u; ++i) {
      const Vec3& p = s.pole(i, j);
      poles.SetValue(i + 1, j + 1, gp_Pnt(p.x, p.y, p.z));
      weights.SetValue(i + 1, j + 1, s.weight(i, j));
    }
  TColStd_Array1OfReal aku(1, int(ku.size())), akv(1, int(kv.size()));
  TColStd_Array1OfInteger amu(1, int(mu.size())), amv(1, int(mv.size()));
  for (size_t k = 0; k < ku.size(); ++k)
    aku.SetValue(int(k) + 1, ku[k]), amu.SetValue(int(k) + 1, mu[k]);
  for (size_t k = 0; k < kv.size(); ++k)
    akv.SetValue(int(k) + 1, kv[k]), amv.SetValue(int(k) + 1, mv[k]);
  Handle(Geom_BSplineSurface) surface =
      new Geom_BSplineSurface(poles, weights, aku, akv, amu, amv, s.degree_u, s.degree_v);
  double worst = 0;
  const double slack = 1e-12;
  for (size_t k = 0; k < points.size(); ++k) {
    const double a = nurbs::wrap_parameter(u[k], s.u_first(), s.u_last(), s.periodic_u);
    const double b = nurbs::wrap_parameter(v[k], s.v_first(), s.v_last(), s.periodic_v);
    if (!s.periodic_u && (u[k] < s.u_first() - slack || u[k] > s.u_last() + slack)) return 1e300;
    if (!s.periodic_v && (v[k] < s.v_first() - slack || v[k] > s.v_last() + slack)) return 1e300;
    const gp_Pnt q = surface->Value(a, b);
    worst =
        std::max(worst, std::hypot(q.X() - points[k].x, q.Y() - points[k].y, q.Z() - points[k].z));
  }
  return worst;
}

} // namespace sg::test
