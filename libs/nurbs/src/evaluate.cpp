#include "surfgrid/nurbs/evaluate.h"

#include "domain_parameter.h"
#include "surfgrid/nurbs/basis.h"

namespace sg::nurbs {
using detail::domain_parameter;

SurfaceDerivatives evaluate_surface(const BSplineSurface& s, double u, double v) noexcept {
  const int p = s.degree_u, q = s.degree_v;
  u = domain_parameter(u, s.u_first(), s.u_last(), s.periodic_u);
  v = domain_parameter(v, s.v_first(), s.v_last(), s.periodic_v);
  const int su = find_span(p, s.knots_u, s.poles_u, u);
  const int sv = find_span(q, s.knots_v, s.poles_v, v);
  double nu[3 * (kMaxDegree + 1)], nv[3 * (kMaxDegree + 1)];
  basis_derivatives(p, s.knots_u, su, u, 2, nu);
  basis_derivatives(q, s.knots_v, sv, v, 2, nv);

  // Homogeneous derivatives A^(k,l) (xyz times weight) and w^(k,l) for k + l <= 2.
  Vec3 A[3][3] = {};
  double W[3][3] = {};
  const bool rational = s.rational();
  for (int b = 0; b <= q; ++b) {
    const int j = sv - q + b;
    Vec3 row[3] = {};
    double wrow[3] = {0, 0, 0};
    for (int a = 0; a <= p; ++a) {
      const int i = su - p + a;
      const int index = i + s.poles_u * j;
      const double w = rational ? s.weights[index] : 1.0;
      const Vec3 pw = w * s.poles[index];
      for (int k = 0; k <= 2; ++k) {
        const double n = nu[k * (p + 1) + a];
        row[k] += n * pw;
        wrow[k] += n * w;
      }
    }
    for (int l = 0; l <= 2; ++l) {
      const double n = nv[l * (q + 1) + b];
      for (int k = 0; k + l <= 2; ++k) {
        A[k][l] += n * row[k];
        W[k][l] += n * wrow[k];
      }
    }
  }
  SurfaceDerivatives d;
  if (!rational) {
    d.s = A[0][0], d.s_u = A[1][0], d.s_v = A[0][1];
    d.s_uu = A[2][0], d.s_uv = A[1][1], d.s_vv = A[0][2];
    return d;
  }
  // Piegl & Tiller A4.4 (quotient rule) for orders up to 2.
  const double w = W[0][0];
  d.s = A[0][0] / w;
  d.s_u = (A[1][0] - W[1][0] * d.s) / w;
  d.s_v = (A[0][1] - W[0][1] * d.s) / w;
  d.s_uu = (A[2][0] - 2.0 * W[1][0] * d.s_u - W[2][0] * d.s) / w;
  d.s_vv = (A[0][2] - 2.0 * W[0][1] * d.s_v - W[0][2] * d.s) / w;
  d.s_uv = (A[1][1] - W[1][0] * d.s_v - W[0][1] * d.s_u - W[1][1] * d.s) / w;
  return d;
}

Vec3 surface_point(const BSplineSurface& s, double u, double v) noexcept {
  return evaluate_surface(s, u, v).s;
}

CurveDerivatives evaluate_curve(const BSplineCurve& c, double t) noexcept {
  const int p = c.degree;
  t = domain_parameter(t, c.first_parameter(), c.last_parameter(), c.periodic);
  const int span = find_span(p, c.knots, c.pole_count(), t);
  double n[3 * (kMaxDegree + 1)];
  basis_derivatives(p, c.knots, span, t, 2, n);
  Vec3 A[3] = {};
  double W[3] = {0, 0, 0};
  const bool rational = c.rational();
  for (int a = 0; a <= p; ++a) {
    const int i = span - p + a;
    const double w = rational ? c.weights[i] : 1.0;
    const Vec3 pw = w * c.poles[i];
    for (int k = 0; k <= 2; ++k) {
      A[k] += n[k * (p + 1) + a] * pw;
      W[k] += n[k * (p + 1) + a] * w;
    }
  }
  CurveDerivatives d;
  if (!rational) {
    d.c = A[0], d.c_t = A[1], d.c_tt = A[2];
    return d;
  }
  d.c = A[0] / W[0];
  d.c_t = (A[1] - W[1] * d.c) / W[0];
  d.c_tt = (A[2] - 2.0 * W[1] * d.c_t - W[2] * d.c) / W[0];
  return d;
}

Vec3 curve_point(const BSplineCurve& c, double t) noexcept {
  return evaluate_curve(c, t).c;
}

} // namespace sg::nurbs
