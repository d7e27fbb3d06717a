// Private to libs/smooth: the surface seen by the solver in coordinates of uniform mean speed.
//
// The continuous system (3.20)-(3.21) with its Beltramians (3.14)-(3.15) is invariant under a
// reparametrization of the surface; its discretization is not: where |S_u| or |S_v| varies at the
// scale of the cells, the grid's parameter differences and the Beltramians vary at that scale too
// and the central differences' truncation error is O(1) (fuselage_bare.stp face 3 with t200 tanh
// sides: the Beltramians act as a control of 6.9 per index step, 1.8 in the coordinates below).
// elliptic_smooth uses them for a retry of a run that is no result (EllipticOptions::
// uniform_speed; docs/method.md "Parameters of uniform mean speed" has the figures, and the faces
// where it does not help). The solver then works in coordinates (s,t) with u = a(s),
// v = b(t), monotone maps of each parameter domain onto itself chosen so that the surface's speed
// averaged across the face is uniform: a^{-1}(u) = u_min + (u_max - u_min) F(u) / F(u_max) with
// F(u) = integral of w(u) du, w(u) = mean over v of |S_u(u,v)| (likewise b from |S_v|). The
// surface the solver sees is S~(s,t) = S(a(s), b(t)), by the chain rule
//   S~_s = a' S_u, S~_ss = a'' S_u + a'^2 S_uu, S~_st = a' b' S_uv (likewise t),
// with a' = 1 / (c w(a)), a'' = -w'(a) / (c^2 w(a)^3), c = (u_max - u_min) / F(u_max).
// w is sampled at ~kSamples points (every knot a breakpoint) with its derivative
// w' = mean S_u.S_uu / |S_u| and interpolated by cubic Hermite pieces; a itself is evaluated as
// quintic Hermite pieces in s matching a, a', a'' of that map at the pieces' ends: C2 inside each
// knot span, only as smooth as the surface at its knots (a knot line u = k maps to a^{-1}(k)).
// a', b' > 0, so folds keep their sign. Cost: construction 2 x kSamples x kAcross evaluations;
// per evaluation two quintic pieces found by a bucket table.
#pragma once

#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/bspline.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/smooth/elliptic_smooth.h"

#include <memory>
#include <vector>

namespace sg::smooth::detail {

/// A monotone C1 map x = a(s) of [lo, hi] onto itself (see the top of this file).
class SpeedMap {
public:
  SpeedMap() = default;
  /// From samples x[k] (increasing, x[0] = lo, x.back() = hi) of the speed w > 0 and its
  /// derivative, one-sided at each end of each piece: w0/d0 at the start of piece k, w1/d1 at
  /// its end.
  SpeedMap(std::vector<double> x, std::vector<double> w0, std::vector<double> d0,
           std::vector<double> w1, std::vector<double> d1);
  /// a(s) and its first two derivatives.
  void map(double s, double& x, double& x_s, double& x_ss) const noexcept;
  double to_x(double s) const noexcept {
    double x, a1, a2;
    map(s, x, a1, a2);
    return x;
  }
  /// a^{-1}(x).
  double to_s(double x) const noexcept;

private:
  double integral(int k, double dx) const noexcept; // of w over [x_k, x_k + dx], times c
  double speed(int k, double dx, double& w_x) const noexcept;
  int piece(double s) const noexcept;
  std::vector<double> x_, s_, w0_, d0_, w1_, d1_;
  // Per piece, a(s) as the quintic sum C_i tau^i, tau = (s - s_k) / (s_k+1 - s_k), that matches
  // the exact map's a, a', a'' at both ends (one-sided): evaluating it costs no inversion.
  std::vector<double> quintic_;
  std::vector<int> bucket_; // s -> first piece index, kBuckets uniform buckets
  double c_ = 1;
};

struct Reparametrization {
  SpeedMap u, v;
  /// S~ and its derivatives at (s,t) (inside the domain), from derivatives of S at (a(s), b(t))
  /// given by eval(u, v).
  template <class Eval>
  nurbs::SurfaceDerivatives derivatives(double s, double t, Eval&& eval) const noexcept {
    double a, a1, a2, b, b1, b2;
    u.map(s, a, a1, a2);
    v.map(t, b, b1, b2);
    nurbs::SurfaceDerivatives d = eval(a, b);
    d.s_uu = a2 * d.s_u + (a1 * a1) * d.s_uu;
    d.s_vv = b2 * d.s_v + (b1 * b1) * d.s_vv;
    d.s_uv = (a1 * b1) * d.s_uv;
    d.s_u = a1 * d.s_u;
    d.s_v = b1 * d.s_v;
    return d;
  }
  std::vector<double> to_s(std::vector<double> us) const {
    for (double& x : us) x = u.to_s(x);
    return us;
  }
  std::vector<double> to_t(std::vector<double> vs) const {
    for (double& x : vs) x = v.to_s(x);
    return vs;
  }
};

/// The uniform-mean-speed reparametrization of `surface` over the domain [u_min, u_max] x
/// [v_min, v_max].
Reparametrization uniform_speed_reparametrization(const nurbs::BSplineSurface& surface,
                                                  double u_min, double u_max, double v_min,
                                                  double v_max);

/// The solver's start in either coordinates: the initial grid itself, or (made on first use) the
/// map of the patch and the initial grid mapped to (s,t). applies(): the grid has no sliding or
/// controlled side and no seam (where the map is not used: the side curves and the seams' offsets
/// are in the surface's parameters).
class UniformSpeedStart {
public:
  UniformSpeedStart(const io::Patch& patch, const io::Grid& initial, const EllipticOptions& opt);
  bool applies() const { return applies_; }
  /// The initial grid in the solver's coordinates (uniform_speed and applies(): (s,t)).
  const io::Grid& start(bool uniform_speed);
  /// The map (null: the surface's own parameters).
  std::shared_ptr<const Reparametrization> map(bool uniform_speed);

private:
  const io::Patch& patch_;
  const io::Grid& initial_;
  bool applies_ = false;
  std::shared_ptr<const Reparametrization> map_;
  io::Grid mapped_;
};

} // namespace sg::smooth::detail
