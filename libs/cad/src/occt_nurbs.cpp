#include "occt_nurbs.h"

#include "surfgrid/core/error.h"

#include <Standard_Failure.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array1OfPnt2d.hxx>
#include <TColgp_Array2OfPnt.hxx>

#include <cmath>

namespace sg::cad {
namespace {

// Distinct knots and multiplicities (1-based OCCT arrays) to our flat knot vector: clamped or
// not as OCCT has it for non-periodic; unwrapped (n + 2p + 1 knots) for periodic.
std::vector<double> flat_knots(const TColStd_Array1OfReal& knots,
                               const TColStd_Array1OfInteger& mults, int degree, bool periodic,
                               int pole_count) {
  std::vector<double> flat;
  const int lo = knots.Lower(), hi = knots.Upper();
  if (!periodic) {
    for (int i = lo; i <= hi; ++i)
      for (int m = 0; m < mults(i); ++m) flat.push_back(knots(i));
    return flat;
  }
  // One period s_0..s_{n-1}: every knot but the last with its multiplicity.
  std::vector<double> period;
  for (int i = lo; i < hi; ++i)
    for (int m = 0; m < mults(i); ++m) period.push_back(knots(i));
  const int n = int(period.size());
  const double T = knots(hi) - knots(lo);
  const int m1 = mults(lo);
  auto s = [&](int j) {
    const int q = (j >= 0) ? j / n : -((-j + n - 1) / n);
    return period[size_t(j - q * n)] + q * T;
  };
  (void)pole_count; // n == pole_count for a valid periodic OCCT B-spline
  for (int i = 0; i <= n + 2 * degree; ++i) flat.push_back(s(i - degree + m1 - 1));
  return flat;
}

Vec3 vec(const gp_Pnt& p, double scale) {
  return {p.X() * scale, p.Y() * scale, p.Z() * scale};
}

// Knots (distinct, multiplicities) back from our flat vector, OCCT style. For a periodic one,
// the period is [t_p, t_{n+p}] and m_1 is how often t_p repeats at or before index p.
void distinct_knots(const std::vector<double>& flat, int degree, bool periodic, int unique_poles,
                    std::vector<double>& knots, std::vector<int>& mults) {
  knots.clear();
  mults.clear();
  size_t first = 0, last = flat.size() - 1;
  if (periodic) {
    first = size_t(degree);
    last = size_t(unique_poles + degree);
  }
  for (size_t i = first; i <= last; ++i) {
    if (!knots.empty() && flat[i] == knots.back())
      ++mults.back();
    else {
      knots.push_back(flat[i]);
      mults.push_back(1);
    }
  }
  if (periodic) {
    int m1 = 1;
    for (int i = degree - 1; i >= 0 && flat[size_t(i)] == flat[size_t(degree)]; --i) ++m1;
    mults.front() = m1;
    mults.back() = m1;
  }
}

template <class Array1Real, class Array1Int>
void fill(const std::vector<double>& k, const std::vector<int>& m, Array1Real& ka, Array1Int& ma) {
  for (size_t i = 0; i < k.size(); ++i) {
    ka(int(i) + 1) = k[i];
    ma(int(i) + 1) = m[i];
  }
}

} // namespace

nurbs::BSplineSurface to_nurbs(const Geom_BSplineSurface& s, double scale) {
  nurbs::BSplineSurface out;
  out.degree_u = s.UDegree();
  out.degree_v = s.VDegree();
  out.periodic_u = s.IsUPeriodic();
  out.periodic_v = s.IsVPeriodic();
  const int nu = s.NbUPoles(), nv = s.NbVPoles();
  out.knots_u = flat_knots(s.UKnots(), s.UMultiplicities(), out.degree_u, out.periodic_u, nu);
  out.knots_v = flat_knots(s.VKnots(), s.VMultiplicities(), out.degree_v, out.periodic_v, nv);
  out.poles_u = nu + (out.periodic_u ? out.degree_u : 0);
  out.poles_v = nv + (out.periodic_v ? out.degree_v : 0);
  const TColgp_Array2OfPnt& poles = s.Poles();
  const TColStd_Array2OfReal* weights = s.Weights();
  out.poles.resize(size_t(out.poles_u) * size_t(out.poles_v));
  std::vector<double> w(out.poles.size(), 1.0);
  for (int j = 0; j < out.poles_v; ++j)
    for (int i = 0; i < out.poles_u; ++i) {
      const int oi = poles.LowerRow() + i % nu, oj = poles.LowerCol() + j % nv;
      out.pole(i, j) = vec(poles(oi, oj), scale);
      if (weights) w[size_t(i + out.poles_u * j)] = (*weights)(oi, oj);
    }
  if (nurbs::rational_weights_differ(w)) out.weights = std::move(w);
  return out;
}

namespace {

// A 3D or 2D OCCT B-spline curve to ours; `point` maps one of its poles to a Vec3. A periodic
// curve's first `degree` poles are repeated at the end (our periodic form).
template <class Curve, class Point>
nurbs::BSplineCurve curve_to_nurbs(const Curve& c, const Point& point) {
  nurbs::BSplineCurve out;
  out.degree = c.Degree();
  out.periodic = c.IsPeriodic();
  const int n = c.NbPoles();
  out.knots = flat_knots(c.Knots(), c.Multiplicities(), out.degree, out.periodic, n);
  const int count = n + (out.periodic ? out.degree : 0);
  const auto& poles = c.Poles();
  const TColStd_Array1OfReal* weights = c.Weights();
  std::vector<double> w(size_t(count), 1.0);
  for (int i = 0; i < count; ++i) {
    out.poles.push_back(point(poles(poles.Lower() + i % n)));
    if (weights) w[size_t(i)] = (*weights)(weights->Lower() + i % n);
  }
  if (nurbs::rational_weights_differ(w)) out.weights = std::move(w);
  return out;
}

} // namespace

nurbs::BSplineCurve to_nurbs(const Geom_BSplineCurve& c, double scale) {
  return curve_to_nurbs(c, [&](const gp_Pnt& p) { return vec(p, scale); });
}

nurbs::BSplineCurve to_nurbs(const Geom2d_BSplineCurve& c) {
  return curve_to_nurbs(c, [](const gp_Pnt2d& p) { return Vec3{p.X(), p.Y(), 0.0}; });
}

Handle(Geom_BSplineSurface) to_occt(const nurbs::BSplineSurface& s, double scale) {
  const int nu = s.poles_u - (s.periodic_u ? s.degree_u : 0);
  const int nv = s.poles_v - (s.periodic_v ? s.degree_v : 0);
  std::vector<double> ku, kv;
  std::vector<int> mu, mv;
  distinct_knots(s.knots_u, s.degree_u, s.periodic_u, nu, ku, mu);
  distinct_knots(s.knots_v, s.degree_v, s.periodic_v, nv, kv, mv);
  TColgp_Array2OfPnt poles(1, nu, 1, nv);
  TColStd_Array2OfReal weights(1, nu, 1, nv);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const Vec3& p = s.pole(i, j);
      poles(i + 1, j + 1) = gp_Pnt(p.x * scale, p.y * scale, p.z * scale);
      weights(i + 1, j + 1) = s.weight(i, j);
    }
  TColStd_Array1OfReal uk(1, int(ku.size())), vk(1, int(kv.size()));
  TColStd_Array1OfInteger um(1, int(mu.size())), vm(1, int(mv.size()));
  fill(ku, mu, uk, um);
  fill(kv, mv, vk, vm);
  try {
    if (s.rational())
      return new Geom_BSplineSurface(poles, weights, uk, vk, um, vm, s.degree_u, s.degree_v,
                                     s.periodic_u, s.periodic_v);
    return new Geom_BSplineSurface(poles, uk, vk, um, vm, s.degree_u, s.degree_v, s.periodic_u,
                                   s.periodic_v);
  } catch (const Standard_Failure& e) {
    throw Error(ErrorKind::Output, "", "surface",
                std::string("OpenCASCADE rejects the B-spline surface: ") + e.GetMessageString());
  }
}

namespace {
template <class Curve, class PoleArray, class MakePole>
Handle(Curve) make_curve(const nurbs::BSplineCurve& c, MakePole make_pole) {
  const int n = c.pole_count() - (c.periodic ? c.degree : 0);
  std::vector<double> k;
  std::vector<int> m;
  distinct_knots(c.knots, c.degree, c.periodic, n, k, m);
  PoleArray poles(1, n);
  TColStd_Array1OfReal weights(1, n);
  for (int i = 0; i < n; ++i) {
    poles(i + 1) = make_pole(c.poles[size_t(i)]);
    weights(i + 1) = c.rational() ? c.weights[size_t(i)] : 1.0;
  }
  TColStd_Array1OfReal ka(1, int(k.size()));
  TColStd_Array1OfInteger ma(1, int(m.size()));
  fill(k, m, ka, ma);
  try {
    if (c.rational()) return new Curve(poles, weights, ka, ma, c.degree, c.periodic);
    return new Curve(poles, ka, ma, c.degree, c.periodic);
  } catch (const Standard_Failure& e) {
    throw Error(ErrorKind::Output, "", "curve",
                std::string("OpenCASCADE rejects the B-spline curve: ") + e.GetMessageString());
  }
}
} // namespace

Handle(Geom_BSplineCurve) to_occt(const nurbs::BSplineCurve& c, double scale) {
  return make_curve<Geom_BSplineCurve, TColgp_Array1OfPnt>(
      c, [scale](const Vec3& p) { return gp_Pnt(p.x * scale, p.y * scale, p.z * scale); });
}

Handle(Geom2d_BSplineCurve) to_occt_2d(const nurbs::BSplineCurve& c) {
  return make_curve<Geom2d_BSplineCurve, TColgp_Array1OfPnt2d>(
      c, [](const Vec3& p) { return gp_Pnt2d(p.x, p.y); });
}

} // namespace sg::cad
