// Batched evaluation of a NURBS surface and its derivatives up to order 2 (S, S_u, S_v, S_uu,
// S_uv, S_vv) over a tensor grid of parameters or over scattered (u,v) pairs, reusing knot spans
// and basis values (Piegl & Tiller 1997, A2.1 span, A2.3 basis derivatives, A3.6 surface
// derivatives, A4.4 rational quotient rule; the same formulas as evaluate_surface).
//
// SurfaceGridEvaluator is built once per surface (it copies the knots and the homogeneous poles
// P*w, w, laid out contiguously) and then serves many calls; it holds no mutable state, so one
// evaluator may be shared between threads.
//
// evaluate_grid(u[0..m), v[0..n), out): node (i,j) = S(u_i, v_j) written at index i + m*j (i, along
// u, fastest, as grid files store nodes). Spans and basis derivatives are computed once per u
// column and once per v row; per row the poles are first contracted with the v basis (for the
// columns the u spans touch), then each node is a (p+1)-term sum for each of the 6 derivative
// combinations. Cost per node (bicubic, non-rational): ~72 multiply-adds plus (poles_u x 4 x 3 x 3)
// / m per row; rational adds the quotient rule (~40 flops). Measured (bench/nurbs, 256 x 256, 8x8
// bicubic): ~30 ns per node non-rational, ~38 ns rational, 4.6x and 6.5x GeomAdaptor_Surface::D2.
// Allocates O((m + n) (p + 1) + poles_u) scratch per call.
// evaluate_points(u[0..count), v[0..count), out): scattered pairs; the span of the previous pair
// is tried first and the basis is reused when a parameter repeats the previous one, so sorted
// parameters (e.g. grid lines) are cheapest. No allocation. noexcept. ~87 ns per point (bicubic).
// evaluate(u, v, hint): one point with a caller-held span hint (tracking loops, smoothing sweeps).
// On a surface of at most kMaxSpanTable doubles of span polynomials (every CAD face; not a fitted
// surface of 10^5 spans) it sums the span's polynomial in powers of (u - centre), (v - centre)
// (Horner, no basis functions: 3.5x fewer flops for a bicubic), tabulated by the constructor;
// same results to rounding. evaluate_first_order: its S, S_u, S_v (the same bits) without the
// second derivatives.
// evaluate_curve_batch: the curve counterpart of evaluate_points.
//
// Parameters outside the domain are clamped (open directions) or wrapped (periodic), exactly as in
// evaluate_surface; results agree with evaluate_surface to rounding (the sums run in a different
// order: ~1e-16 relative, tested to 1e-12).
// Output: SurfaceDerivativeBuffers, caller-owned structure-of-arrays (model units; derivatives in
// model units per parameter unit). A null pointer skips that quantity; if all second-derivative
// pointers are null they are not computed, likewise for the first derivatives.
// Preconditions: validate() has passed, degrees <= kMaxDegree, buffers of the needed length.
// See also: evaluate.h (single point), basis.h.
#pragma once

#include "surfgrid/nurbs/bspline.h"
#include "surfgrid/nurbs/evaluate.h"

#include <cstddef>
#include <vector>

namespace sg::nurbs {

/// Caller-owned outputs: each non-null pointer addresses as many doubles as points evaluated.
struct SurfaceDerivativeBuffers {
  double *x = nullptr, *y = nullptr, *z = nullptr;          // S
  double *x_u = nullptr, *y_u = nullptr, *z_u = nullptr;    // S_u
  double *x_v = nullptr, *y_v = nullptr, *z_v = nullptr;    // S_v
  double *x_uu = nullptr, *y_uu = nullptr, *z_uu = nullptr; // S_uu
  double *x_uv = nullptr, *y_uv = nullptr, *z_uv = nullptr; // S_uv
  double *x_vv = nullptr, *y_vv = nullptr, *z_vv = nullptr; // S_vv
};

/// Owning structure-of-arrays storage for `count` points, up to derivative `order` (0, 1 or 2);
/// buffers() points into it. Vectors of higher orders stay empty.
struct SurfaceDerivativeArrays {
  std::vector<double> x, y, z, x_u, y_u, z_u, x_v, y_v, z_v;
  std::vector<double> x_uu, y_uu, z_uu, x_uv, y_uv, z_uv, x_vv, y_vv, z_vv;

  SurfaceDerivativeArrays() = default;
  explicit SurfaceDerivativeArrays(std::size_t count, int order = 2);
  SurfaceDerivativeBuffers buffers();
  /// Point k gathered back into the array-of-structs form (absent orders are zero).
  SurfaceDerivatives at(std::size_t k) const;
};

/// Span hint for evaluate(): the spans of the previous call, -1 = none.
struct SpanHint {
  int u = -1, v = -1;
};

class SurfaceGridEvaluator {
public:
  explicit SurfaceGridEvaluator(const BSplineSurface& surface);

  /// Tensor grid (m u-values x n v-values), output index i + m*j.
  void evaluate_grid(const double* u, int m, const double* v, int n,
                     const SurfaceDerivativeBuffers& out) const;
  void evaluate_grid(const std::vector<double>& u, const std::vector<double>& v,
                     const SurfaceDerivativeBuffers& out) const {
    evaluate_grid(u.data(), int(u.size()), v.data(), int(v.size()), out);
  }

  /// Scattered pairs (u[k], v[k]), output index k.
  void evaluate_points(const double* u, const double* v, std::size_t count,
                       const SurfaceDerivativeBuffers& out) const noexcept;

  /// One point, trying the spans in `hint` first and updating it.
  SurfaceDerivatives evaluate(double u, double v, SpanHint& hint) const noexcept;
  /// evaluate()'s S, S_u, S_v, the same bits, without the second derivatives where the span
  /// polynomials are tabulated (they may then be left zero): ~40% fewer flops (normals, points).
  SurfaceDerivatives evaluate_first_order(double u, double v, SpanHint& hint) const noexcept;

  bool rational() const { return rational_; }

  /// The largest table of span polynomials the constructor builds (doubles: 8 MB).
  static constexpr std::size_t kMaxSpanTable = std::size_t(1) << 20;

private:
  void tabulate_span_polynomials();
  template <int Order>
  SurfaceDerivatives evaluate_order(double u, double v, SpanHint& hint) const noexcept;

  int p_, q_, nu_, nv_;
  bool periodic_u_, periodic_v_, rational_;
  std::vector<double> knots_u_, knots_v_;
  // Homogeneous poles, u fastest: (x w, y w, z w, w) per pole, 4 doubles each (w = 1 when
  // non-rational, and the 4th component is then not read).
  std::vector<double> pw_;
  // Per non-empty span (su, sv), at (su - p) + (nu - p) (sv - q): the homogeneous surface as
  // C[l][k][c] (4 doubles, (p+1)(q+1) of them) with S = sum C (u - uc)^k (v - vc)^l (Taylor
  // coefficients at the span's centre uc, vc). Empty: evaluate() uses the basis functions.
  std::vector<double> span_poly_, centre_u_, centre_v_;
};

/// Curves: C, C', C'' at t[0..count) into out[0..count) (out must hold count entries), with the
/// span of the previous parameter tried first (sorted parameters skip the span search). Same
/// clamping/wrapping and results as evaluate_curve. noexcept, no allocation.
void evaluate_curve_batch(const BSplineCurve& curve, const double* t, std::size_t count,
                          CurveDerivatives* out) noexcept;

} // namespace sg::nurbs
