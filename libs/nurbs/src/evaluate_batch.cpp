#include "surfgrid/nurbs/evaluate_batch.h"

#include "domain_parameter.h"
#include "surface_kernel.h"
#include "surfgrid/nurbs/basis.h"

#include <algorithm>
#include <cstring>

namespace sg::nurbs {
namespace {

using detail::domain_parameter;
using detail::find_span_hinted;
using namespace detail;

int requested_order(const SurfaceDerivativeBuffers& o) {
  if (o.x_uu || o.y_uu || o.z_uu || o.x_uv || o.y_uv || o.z_uv || o.x_vv || o.y_vv || o.z_vv)
    return 2;
  if (o.x_u || o.y_u || o.z_u || o.x_v || o.y_v || o.z_v) return 1;
  return 0;
}

// Results are staged in a small block and copied out one quantity at a time: writing the 18
// output streams node by node made the grid sweep 2-3x slower when the caller's arrays were
// separately mmap-ed (same address modulo 4096, so all streams compete for one L1 cache set).
constexpr int kChunk = 64;
struct Staging {
  double q[18][kChunk];
  int count = 0;

  void add(const SurfaceDerivatives& d, int order) {
    const int k = count++;
    q[0][k] = d.s.x, q[1][k] = d.s.y, q[2][k] = d.s.z;
    if (order < 1) return;
    q[3][k] = d.s_u.x, q[4][k] = d.s_u.y, q[5][k] = d.s_u.z;
    q[6][k] = d.s_v.x, q[7][k] = d.s_v.y, q[8][k] = d.s_v.z;
    if (order < 2) return;
    q[9][k] = d.s_uu.x, q[10][k] = d.s_uu.y, q[11][k] = d.s_uu.z;
    q[12][k] = d.s_uv.x, q[13][k] = d.s_uv.y, q[14][k] = d.s_uv.z;
    q[15][k] = d.s_vv.x, q[16][k] = d.s_vv.y, q[17][k] = d.s_vv.z;
  }
  // Copy the staged nodes to out[offset .. offset + count) and empty the block.
  void flush(const SurfaceDerivativeBuffers& o, std::size_t offset, int order) {
    double* const dst[18] = {o.x,    o.y,    o.z,    o.x_u,  o.y_u,  o.z_u,
                             o.x_v,  o.y_v,  o.z_v,  o.x_uu, o.y_uu, o.z_uu,
                             o.x_uv, o.y_uv, o.z_uv, o.x_vv, o.y_vv, o.z_vv};
    const int quantities = order == 0 ? 3 : order == 1 ? 9 : 18;
    for (int c = 0; c < quantities; ++c)
      if (dst[c]) std::memcpy(dst[c] + offset, q[c], sizeof(double) * std::size_t(count));
    count = 0;
  }
};

// Degree is a template parameter for 1..3 (P > 0; P = 0: the runtime degree), so the inner
// loops unroll: measured 1.4x faster for bicubic than the runtime-degree loop.
template <bool Rational, int Order, int P>
void grid_row(int runtime_p, int m, const int* su, const double* Nu, int col_lo, const double* T,
              std::size_t row_offset, const SurfaceDerivativeBuffers& out) {
  constexpr int NC = Rational ? 4 : 3;
  const int p = P > 0 ? P : runtime_p;
  const int stride = 3 * (p + 1);
  Staging stage;
  for (int i = 0; i < m; ++i) {
    const double* n = Nu + std::size_t(i) * stride;
    const double* t = T + std::size_t(su[i] - p - col_lo) * 12;
    double A[kCombos][4] = {};
    for (int a = 0; a <= p; ++a, t += 12) {
      const double n0 = n[a];
      for (int c = 0; c < NC; ++c) A[D00][c] += n0 * t[c];
      if (Order >= 1) {
        const double n1 = n[p + 1 + a];
        for (int c = 0; c < NC; ++c) {
          A[D10][c] += n1 * t[c];
          A[D01][c] += n0 * t[4 + c];
        }
        if (Order >= 2) {
          const double n2 = n[2 * (p + 1) + a];
          for (int c = 0; c < NC; ++c) {
            A[D20][c] += n2 * t[c];
            A[D11][c] += n1 * t[4 + c];
            A[D02][c] += n0 * t[8 + c];
          }
        }
      }
    }
    stage.add(finish<Rational>(A, Order), Order);
    if (stage.count == kChunk) stage.flush(out, row_offset + i + 1 - kChunk, Order);
  }
  stage.flush(out, row_offset + m - stage.count, Order);
}

template <bool Rational, int Order>
void grid_row_any_degree(int p, int m, const int* su, const double* Nu, int col_lo, const double* T,
                         std::size_t row_offset, const SurfaceDerivativeBuffers& out) {
  switch (p) {
  case 1:
    return grid_row<Rational, Order, 1>(p, m, su, Nu, col_lo, T, row_offset, out);
  case 2:
    return grid_row<Rational, Order, 2>(p, m, su, Nu, col_lo, T, row_offset, out);
  case 3:
    return grid_row<Rational, Order, 3>(p, m, su, Nu, col_lo, T, row_offset, out);
  default:
    return grid_row<Rational, Order, 0>(p, m, su, Nu, col_lo, T, row_offset, out);
  }
}

} // namespace

// ---- storage -------------------------------------------------------------------------------

SurfaceDerivativeArrays::SurfaceDerivativeArrays(std::size_t count, int order) {
  for (auto* v : {&x, &y, &z}) v->assign(count, 0.0);
  if (order >= 1)
    for (auto* v : {&x_u, &y_u, &z_u, &x_v, &y_v, &z_v}) v->assign(count, 0.0);
  if (order >= 2)
    for (auto* v : {&x_uu, &y_uu, &z_uu, &x_uv, &y_uv, &z_uv, &x_vv, &y_vv, &z_vv})
      v->assign(count, 0.0);
}

SurfaceDerivativeBuffers SurfaceDerivativeArrays::buffers() {
  auto ptr = [](std::vector<double>& v) { return v.empty() ? nullptr : v.data(); };
  SurfaceDerivativeBuffers b;
  b.x = ptr(x), b.y = ptr(y), b.z = ptr(z);
  b.x_u = ptr(x_u), b.y_u = ptr(y_u), b.z_u = ptr(z_u);
  b.x_v = ptr(x_v), b.y_v = ptr(y_v), b.z_v = ptr(z_v);
  b.x_uu = ptr(x_uu), b.y_uu = ptr(y_uu), b.z_uu = ptr(z_uu);
  b.x_uv = ptr(x_uv), b.y_uv = ptr(y_uv), b.z_uv = ptr(z_uv);
  b.x_vv = ptr(x_vv), b.y_vv = ptr(y_vv), b.z_vv = ptr(z_vv);
  return b;
}

SurfaceDerivatives SurfaceDerivativeArrays::at(std::size_t k) const {
  auto get = [k](const std::vector<double>& a, const std::vector<double>& b,
                 const std::vector<double>& c) {
    return a.empty() ? Vec3{} : Vec3{a[k], b[k], c[k]};
  };
  return {get(x, y, z),          get(x_u, y_u, z_u),    get(x_v, y_v, z_v),
          get(x_uu, y_uu, z_uu), get(x_uv, y_uv, z_uv), get(x_vv, y_vv, z_vv)};
}

// ---- evaluator -----------------------------------------------------------------------------

SurfaceGridEvaluator::SurfaceGridEvaluator(const BSplineSurface& s)
    : p_(s.degree_u), q_(s.degree_v), nu_(s.poles_u), nv_(s.poles_v), periodic_u_(s.periodic_u),
      periodic_v_(s.periodic_v), rational_(s.rational()), knots_u_(s.knots_u), knots_v_(s.knots_v),
      pw_(4 * s.poles.size()) {
  for (std::size_t k = 0; k < s.poles.size(); ++k) {
    const double w = rational_ ? s.weights[k] : 1.0;
    pw_[4 * k] = w * s.poles[k].x, pw_[4 * k + 1] = w * s.poles[k].y;
    pw_[4 * k + 2] = w * s.poles[k].z, pw_[4 * k + 3] = w;
  }
  tabulate_span_polynomials();
}

// The Taylor coefficients N^(k)(centre) / k! of each basis function of each span (P&T A2.3 up to
// order = degree), contracted with the homogeneous poles of the span.
void SurfaceGridEvaluator::tabulate_span_polynomials() {
  const int p = p_, q = q_, su_count = nu_ - p, sv_count = nv_ - q;
  const std::size_t per_span = std::size_t(4) * (p + 1) * (q + 1);
  if (su_count <= 0 || sv_count <= 0 ||
      std::size_t(su_count) * std::size_t(sv_count) * per_span > kMaxSpanTable)
    return;
  auto taylor = [](int degree, const std::vector<double>& knots, int span, double centre) {
    std::vector<double> c(std::size_t(degree + 1) * (degree + 1)); // c[a * (degree+1) + k]
    basis_derivatives(degree, knots, span, centre, degree, c.data());
    std::vector<double> out(c.size());
    double factorial = 1;
    for (int k = 0; k <= degree; ++k) {
      if (k > 0) factorial *= k;
      for (int a = 0; a <= degree; ++a)
        out[a * (degree + 1) + k] = c[k * (degree + 1) + a] / factorial;
    }
    return out;
  };
  centre_u_.assign(su_count, 0.0), centre_v_.assign(sv_count, 0.0);
  span_poly_.assign(std::size_t(su_count) * sv_count * per_span, 0.0);
  std::vector<std::vector<double>> cu(su_count);
  for (int su = p; su < nu_; ++su)
    if (knots_u_[su] < knots_u_[su + 1]) {
      centre_u_[su - p] = 0.5 * (knots_u_[su] + knots_u_[su + 1]);
      cu[su - p] = taylor(p, knots_u_, su, centre_u_[su - p]);
    }
  for (int sv = q; sv < nv_; ++sv) {
    if (!(knots_v_[sv] < knots_v_[sv + 1])) continue;
    centre_v_[sv - q] = 0.5 * (knots_v_[sv] + knots_v_[sv + 1]);
    const std::vector<double> cv = taylor(q, knots_v_, sv, centre_v_[sv - q]);
    for (int su = p; su < nu_; ++su) {
      if (cu[su - p].empty()) continue;
      double* C = &span_poly_[(std::size_t(su - p) + std::size_t(su_count) * (sv - q)) * per_span];
      for (int b = 0; b <= q; ++b)
        for (int a = 0; a <= p; ++a) {
          const double* pw = &pw_[4 * (std::size_t(su - p + a) + std::size_t(nu_) * (sv - q + b))];
          for (int l = 0; l <= q; ++l)
            for (int k = 0; k <= p; ++k) {
              const double f = cu[su - p][a * (p + 1) + k] * cv[b * (q + 1) + l];
              double* c = C + 4 * (std::size_t(l) * (p + 1) + k);
              for (int x = 0; x < 4; ++x) c[x] += f * pw[x];
            }
        }
    }
  }
}

void SurfaceGridEvaluator::evaluate_grid(const double* u, int m, const double* v, int n,
                                         const SurfaceDerivativeBuffers& out) const {
  if (m <= 0 || n <= 0) return;
  const int order = requested_order(out);
  const int p = p_, q = q_;
  const double u0 = knots_u_[p], u1 = knots_u_[nu_], v0 = knots_v_[q], v1 = knots_v_[nv_];

  // ---- spans and basis derivatives, once per u column and once per v row
  std::vector<int> su(m), sv(n);
  std::vector<double> Nu(std::size_t(m) * 3 * (p + 1), 0.0), Nv(std::size_t(n) * 3 * (q + 1), 0.0);
  int hint = -1;
  for (int i = 0; i < m; ++i) {
    const double t = domain_parameter(u[i], u0, u1, periodic_u_);
    hint = su[i] = find_span_hinted(p, knots_u_, nu_, t, hint);
    basis_derivatives(p, knots_u_, su[i], t, order, &Nu[std::size_t(i) * 3 * (p + 1)]);
  }
  hint = -1;
  for (int j = 0; j < n; ++j) {
    const double t = domain_parameter(v[j], v0, v1, periodic_v_);
    hint = sv[j] = find_span_hinted(q, knots_v_, nv_, t, hint);
    basis_derivatives(q, knots_v_, sv[j], t, order, &Nv[std::size_t(j) * 3 * (q + 1)]);
  }
  const auto [lo_it, hi_it] = std::minmax_element(su.begin(), su.end());
  const int col_lo = *lo_it - p, col_hi = *hi_it;
  std::vector<double> T(std::size_t(col_hi - col_lo + 1) * 12, 0.0);

  for (int j = 0; j < n; ++j) {
    // ---- contract the poles of the touched columns with the v basis of row j
    const double* nv = &Nv[std::size_t(j) * 3 * (q + 1)];
    for (int col = col_lo; col <= col_hi; ++col) {
      double* t = &T[std::size_t(col - col_lo) * 12];
      std::fill(t, t + 12, 0.0);
      for (int b = 0; b <= q; ++b) {
        const double* pw = &pw_[4 * (std::size_t(col) + std::size_t(nu_) * (sv[j] - q + b))];
        for (int l = 0; l <= order; ++l) {
          const double nb = nv[l * (q + 1) + b];
          for (int c = 0; c < 4; ++c) t[4 * l + c] += nb * pw[c];
        }
      }
    }
    // ---- each node of the row: a (p+1)-term sum per derivative combination
    const std::size_t row = std::size_t(m) * j;
    const int* s = su.data();
    const double* nu = Nu.data();
    if (rational_) {
      if (order == 2)
        grid_row_any_degree<true, 2>(p, m, s, nu, col_lo, T.data(), row, out);
      else if (order == 1)
        grid_row_any_degree<true, 1>(p, m, s, nu, col_lo, T.data(), row, out);
      else
        grid_row_any_degree<true, 0>(p, m, s, nu, col_lo, T.data(), row, out);
    } else {
      if (order == 2)
        grid_row_any_degree<false, 2>(p, m, s, nu, col_lo, T.data(), row, out);
      else if (order == 1)
        grid_row_any_degree<false, 1>(p, m, s, nu, col_lo, T.data(), row, out);
      else
        grid_row_any_degree<false, 0>(p, m, s, nu, col_lo, T.data(), row, out);
    }
  }
}

namespace {

// S and its derivatives up to order 2 (Order 1: S, S_u, S_v only, the same bits) from a span's
// polynomial C[l][k][c] (see span_poly_) at du = u - uc, dv = v - vc: Horner in du for each power
// of dv (value, first and second derivative), then Horner in dv over those.
template <bool Rational, int Order, int P_, int Q_>
SurfaceDerivatives span_polynomial_point(const double* C, int runtime_p, int runtime_q, double du,
                                         double dv) noexcept {
  constexpr int NC = Rational ? 4 : 3;
  const int p = P_ > 0 ? P_ : runtime_p, q = Q_ > 0 ? Q_ : runtime_q;
  double A[kCombos][4] = {};
  for (int l = q; l >= 0; --l) {
    const double* c = C + 4 * std::size_t(l) * (p + 1);
    double r0[4], r1[4] = {}, r2[4] = {};
    for (int x = 0; x < NC; ++x) r0[x] = c[4 * p + x];
    for (int k = p - 1; k >= 0; --k)
      for (int x = 0; x < NC; ++x) {
        if (Order >= 2) r2[x] = r2[x] * du + 2.0 * r1[x];
        r1[x] = r1[x] * du + r0[x];
        r0[x] = r0[x] * du + c[4 * k + x];
      }
    for (int x = 0; x < NC; ++x) {
      if (Order >= 2) A[D02][x] = A[D02][x] * dv + 2.0 * A[D01][x];
      A[D01][x] = A[D01][x] * dv + A[D00][x];
      A[D00][x] = A[D00][x] * dv + r0[x];
      if (Order >= 2) A[D11][x] = A[D11][x] * dv + A[D10][x];
      A[D10][x] = A[D10][x] * dv + r1[x];
      if (Order >= 2) A[D20][x] = A[D20][x] * dv + r2[x];
    }
  }
  return finish<Rational>(A, Order);
}

template <bool Rational, int Order>
SurfaceDerivatives span_polynomial_any_degree(const double* C, int p, int q, double du,
                                              double dv) noexcept {
  if (p == 3 && q == 3) return span_polynomial_point<Rational, Order, 3, 3>(C, p, q, du, dv);
  if (p == 2 && q == 2) return span_polynomial_point<Rational, Order, 2, 2>(C, p, q, du, dv);
  return span_polynomial_point<Rational, Order, 0, 0>(C, p, q, du, dv);
}

} // namespace

template <int Order>
SurfaceDerivatives SurfaceGridEvaluator::evaluate_order(double u, double v,
                                                        SpanHint& hint) const noexcept {
  const int p = p_, q = q_;
  u = domain_parameter(u, knots_u_[p], knots_u_[nu_], periodic_u_);
  v = domain_parameter(v, knots_v_[q], knots_v_[nv_], periodic_v_);
  hint.u = find_span_hinted(p, knots_u_, nu_, u, hint.u);
  hint.v = find_span_hinted(q, knots_v_, nv_, v, hint.v);
  if (!span_poly_.empty()) {
    const int iu = hint.u - p, iv = hint.v - q;
    const double* C =
        &span_poly_[(std::size_t(iu) + std::size_t(nu_ - p) * iv) * 4 * (p + 1) * (q + 1)];
    const double du = u - centre_u_[iu], dv = v - centre_v_[iv];
    return rational_ ? span_polynomial_any_degree<true, Order>(C, p, q, du, dv)
                     : span_polynomial_any_degree<false, Order>(C, p, q, du, dv);
  }
  double Nu[3 * (kMaxDegree + 1)], Nv[3 * (kMaxDegree + 1)];
  basis_derivatives(p, knots_u_, hint.u, u, 2, Nu);
  basis_derivatives(q, knots_v_, hint.v, v, 2, Nv);
  return rational_ ? tensor_point<true>(pw_.data(), nu_, p, q, hint.u, hint.v, Nu, Nv)
                   : tensor_point<false>(pw_.data(), nu_, p, q, hint.u, hint.v, Nu, Nv);
}

SurfaceDerivatives SurfaceGridEvaluator::evaluate(double u, double v,
                                                  SpanHint& hint) const noexcept {
  return evaluate_order<2>(u, v, hint);
}

SurfaceDerivatives SurfaceGridEvaluator::evaluate_first_order(double u, double v,
                                                              SpanHint& hint) const noexcept {
  return evaluate_order<1>(u, v, hint);
}

void SurfaceGridEvaluator::evaluate_points(const double* u, const double* v, std::size_t count,
                                           const SurfaceDerivativeBuffers& out) const noexcept {
  const int order = requested_order(out);
  const int p = p_, q = q_;
  const double u0 = knots_u_[p], u1 = knots_u_[nu_], v0 = knots_v_[q], v1 = knots_v_[nv_];
  double Nu[3 * (kMaxDegree + 1)] = {}, Nv[3 * (kMaxDegree + 1)] = {};
  Staging stage;
  int su = -1, sv = -1;
  double last_u = 0, last_v = 0; // the parameters Nu, Nv belong to (valid once su, sv >= 0)
  for (std::size_t k = 0; k < count; ++k) {
    const double tu = domain_parameter(u[k], u0, u1, periodic_u_);
    const double tv = domain_parameter(v[k], v0, v1, periodic_v_);
    if (su < 0 || tu != last_u) {
      su = find_span_hinted(p, knots_u_, nu_, tu, su);
      basis_derivatives(p, knots_u_, su, tu, 2, Nu);
      last_u = tu;
    }
    if (sv < 0 || tv != last_v) {
      sv = find_span_hinted(q, knots_v_, nv_, tv, sv);
      basis_derivatives(q, knots_v_, sv, tv, 2, Nv);
      last_v = tv;
    }
    const SurfaceDerivatives d = rational_
                                     ? tensor_point<true>(pw_.data(), nu_, p, q, su, sv, Nu, Nv)
                                     : tensor_point<false>(pw_.data(), nu_, p, q, su, sv, Nu, Nv);
    stage.add(d, order);
    if (stage.count == kChunk) stage.flush(out, k + 1 - kChunk, order);
  }
  stage.flush(out, count - stage.count, order);
}

void evaluate_curve_batch(const BSplineCurve& c, const double* t, std::size_t count,
                          CurveDerivatives* out) noexcept {
  const int p = c.degree, n = c.pole_count();
  const double first = c.first_parameter(), last = c.last_parameter();
  const bool rational = c.rational();
  double N[3 * (kMaxDegree + 1)];
  int span = -1;
  for (std::size_t k = 0; k < count; ++k) {
    const double tk = domain_parameter(t[k], first, last, c.periodic);
    span = find_span_hinted(p, c.knots, n, tk, span);
    basis_derivatives(p, c.knots, span, tk, 2, N);
    Vec3 A[3];
    double W[3] = {0, 0, 0};
    for (int a = 0; a <= p; ++a) {
      const int i = span - p + a;
      const double w = rational ? c.weights[i] : 1.0;
      const Vec3 pw = w * c.poles[i];
      for (int d = 0; d <= 2; ++d) {
        A[d] += N[d * (p + 1) + a] * pw;
        W[d] += N[d * (p + 1) + a] * w;
      }
    }
    CurveDerivatives& r = out[k];
    if (!rational) {
      r.c = A[0], r.c_t = A[1], r.c_tt = A[2];
      continue;
    }
    r.c = A[0] / W[0];
    r.c_t = (A[1] - W[1] * r.c) / W[0];
    r.c_tt = (A[2] - 2.0 * W[1] * r.c_t - W[2] * r.c) / W[0];
  }
}

} // namespace sg::nurbs
