// Test-only conversions between our B-spline structs and OpenCASCADE's Geom_BSpline* (only the
// tests link OCCT; libs/nurbs never does).
//
// to_occt: our flat (unwrapped) knots -> distinct knots + multiplicities; non-periodic only.
// from_occt: any OCCT B-spline, periodic ones converted to our unwrapped form (bspline.h): the
// flat knot sequence of one period, t_0..t_{N-1} (N = OCCT pole count), is extended by the
// period and started so that the last copy of the first knot k_1 sits at index p:
//   K[j] = t(j - p + m_1 - 1), t(i + N) = t(i) + period, and our pole i = OCCT pole (i mod N) + 1.
// This alignment follows BSplCLib::PoleIndex (for a periodic span starting at knot index l the
// first pole is sum_{r <= l} m_r - m_1, 0-based), so no pole shift is needed.
#pragma once

#include "surfgrid/nurbs/bspline.h"

#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array2OfPnt.hxx>

#include <cmath>
#include <vector>

namespace sg::test {

struct DistinctKnots {
  std::vector<double> knots;
  std::vector<int> mults;
};

inline DistinctKnots distinct_knots(const std::vector<double>& flat) {
  DistinctKnots d;
  for (double t : flat) {
    if (!d.knots.empty() && d.knots.back() == t)
      ++d.mults.back();
    else
      d.knots.push_back(t), d.mults.push_back(1);
  }
  return d;
}

inline void fill(const DistinctKnots& d, TColStd_Array1OfReal& k, TColStd_Array1OfInteger& m) {
  k.Resize(1, int(d.knots.size()), false);
  m.Resize(1, int(d.knots.size()), false);
  for (size_t i = 0; i < d.knots.size(); ++i)
    k(int(i) + 1) = d.knots[i], m(int(i) + 1) = d.mults[i];
}

inline Handle(Geom_BSplineSurface) to_occt(const nurbs::BSplineSurface& s) {
  TColgp_Array2OfPnt poles(1, s.poles_u, 1, s.poles_v);
  TColStd_Array2OfReal weights(1, s.poles_u, 1, s.poles_v);
  for (int j = 0; j < s.poles_v; ++j)
    for (int i = 0; i < s.poles_u; ++i) {
      const Vec3 p = s.pole(i, j);
      poles(i + 1, j + 1) = gp_Pnt(p.x, p.y, p.z);
      weights(i + 1, j + 1) = s.weight(i, j);
    }
  TColStd_Array1OfReal ku(1, 2), kv(1, 2);
  TColStd_Array1OfInteger mu(1, 2), mv(1, 2);
  fill(distinct_knots(s.knots_u), ku, mu);
  fill(distinct_knots(s.knots_v), kv, mv);
  if (s.rational())
    return new Geom_BSplineSurface(poles, weights, ku, kv, mu, mv, s.degree_u, s.degree_v);
  return new Geom_BSplineSurface(poles, ku, kv, mu, mv, s.degree_u, s.degree_v);
}

inline Handle(Geom_BSplineCurve) to_occt(const nurbs::BSplineCurve& c) {
  TColgp_Array1OfPnt poles(1, c.pole_count());
  TColStd_Array1OfReal weights(1, c.pole_count());
  for (int i = 0; i < c.pole_count(); ++i) {
    poles(i + 1) = gp_Pnt(c.poles[i].x, c.poles[i].y, c.poles[i].z);
    weights(i + 1) = c.rational() ? c.weights[i] : 1.0;
  }
  TColStd_Array1OfReal k(1, 2);
  TColStd_Array1OfInteger m(1, 2);
  fill(distinct_knots(c.knots), k, m);
  if (c.rational()) return new Geom_BSplineCurve(poles, weights, k, m, c.degree);
  return new Geom_BSplineCurve(poles, k, m, c.degree);
}

// Our knot vector for one direction of an OCCT B-spline given by distinct knots and mults.
inline std::vector<double> unwrapped_knots(const TColStd_Array1OfReal& k,
                                           const TColStd_Array1OfInteger& m, int p, bool periodic) {
  std::vector<double> flat;
  const int lo = k.Lower(), hi = k.Upper();
  if (!periodic) {
    for (int i = lo; i <= hi; ++i)
      for (int r = 0; r < m(i); ++r) flat.push_back(k(i));
    return flat;
  }
  std::vector<double> t; // one period: knots k_1..k_{last-1} with multiplicity
  for (int i = lo; i < hi; ++i)
    for (int r = 0; r < m(i); ++r) t.push_back(k(i));
  const int N = int(t.size());
  const double period = k(hi) - k(lo);
  auto at = [&](int i) {
    const int w = int(std::floor(double(i) / N));
    return t[i - w * N] + w * period;
  };
  for (int j = 0; j < N + 2 * p + 1; ++j) flat.push_back(at(j - p + m(lo) - 1));
  return flat;
}

inline nurbs::BSplineSurface from_occt(const Handle(Geom_BSplineSurface) & g) {
  nurbs::BSplineSurface s;
  s.degree_u = g->UDegree(), s.degree_v = g->VDegree();
  s.periodic_u = g->IsUPeriodic(), s.periodic_v = g->IsVPeriodic();
  const int nu = g->NbUPoles(), nv = g->NbVPoles();
  s.poles_u = nu + (s.periodic_u ? s.degree_u : 0);
  s.poles_v = nv + (s.periodic_v ? s.degree_v : 0);
  TColStd_Array1OfReal ku(1, g->NbUKnots()), kv(1, g->NbVKnots());
  TColStd_Array1OfInteger mu(1, g->NbUKnots()), mv(1, g->NbVKnots());
  g->UKnots(ku), g->VKnots(kv), g->UMultiplicities(mu), g->VMultiplicities(mv);
  s.knots_u = unwrapped_knots(ku, mu, s.degree_u, s.periodic_u);
  s.knots_v = unwrapped_knots(kv, mv, s.degree_v, s.periodic_v);
  s.poles.resize(size_t(s.poles_u) * s.poles_v);
  const bool rational = g->IsURational() || g->IsVRational();
  if (rational) s.weights.resize(s.poles.size());
  for (int j = 0; j < s.poles_v; ++j)
    for (int i = 0; i < s.poles_u; ++i) {
      const gp_Pnt p = g->Pole(i % nu + 1, j % nv + 1);
      s.pole(i, j) = {p.X(), p.Y(), p.Z()};
      if (rational) s.weights[i + size_t(s.poles_u) * j] = g->Weight(i % nu + 1, j % nv + 1);
    }
  return s;
}

inline nurbs::BSplineCurve from_occt(const Handle(Geom_BSplineCurve) & g) {
  nurbs::BSplineCurve c;
  c.degree = g->Degree();
  c.periodic = g->IsPeriodic();
  const int n = g->NbPoles();
  TColStd_Array1OfReal k(1, g->NbKnots());
  TColStd_Array1OfInteger m(1, g->NbKnots());
  g->Knots(k), g->Multiplicities(m);
  c.knots = unwrapped_knots(k, m, c.degree, c.periodic);
  const int count = n + (c.periodic ? c.degree : 0);
  for (int i = 0; i < count; ++i) {
    const gp_Pnt p = g->Pole(i % n + 1);
    c.poles.push_back({p.X(), p.Y(), p.Z()});
    if (g->IsRational()) c.weights.push_back(g->Weight(i % n + 1));
  }
  return c;
}

} // namespace sg::test
