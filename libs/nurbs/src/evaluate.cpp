#include "surfgrid/nurbs/evaluate.h"

#include "domain_parameter.h"
#include "surface_kernel.h"
#include "surfgrid/nurbs/basis.h"

#include <cstddef>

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
  // Gather the (p+1)(q+1) homogeneous poles and run the kernel SurfaceGridEvaluator uses
  // (one formulation to test; by callgrind ~2.5x fewer instructions than summing Vec3s here).
  double pw[4 * (kMaxDegree + 1) * (kMaxDegree + 1)];
  const bool rational = s.rational();
  double* out = pw;
  for (int b = 0; b <= q; ++b) {
    const std::size_t row = std::size_t(s.poles_u) * (sv - q + b) + (su - p);
    for (int a = 0; a <= p; ++a, out += 4) {
      const double w = rational ? s.weights[row + a] : 1.0;
      const Vec3& P = s.poles[row + a];
      out[0] = w * P.x, out[1] = w * P.y, out[2] = w * P.z, out[3] = w;
    }
  }
  return rational ? detail::tensor_point<true>(pw, p + 1, p, q, p, q, nu, nv)
                  : detail::tensor_point<false>(pw, p + 1, p, q, p, q, nu, nv);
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
