// Private to libs/smooth: the one node kernel of the sweeps and residual passes
// (elliptic_level.cpp, multigrid_transfer.cpp): the residual terms of (3.20)-(3.21) at a node, and
// the bound on a node's step.
#pragma once

#include "elliptic_level.h"

namespace sg::smooth::detail {

/// The terms of (3.20)-(3.21) at node (i,j) of a level (elliptic_residual.h): its 3x3 stencil
/// gathered as differences from the centre, the surface metric evaluated afresh (and cached in
/// level.metric) when `fresh`, else the cached one. SOR, the line relaxation and the residual
/// passes all take their equation from here. Norms: elliptic_residual's scale and rounding.
/// `cross` (8 doubles, or null): gather_cross's values, from the same gather.
/// Always inlined: GCC put it out of line once it had four callers, a call per node of every pass.
template <bool Norms = true>
[[gnu::always_inline]] inline NodeResidual
node_residual(Level& level, const SurfaceSampler& sampler, double beltrami_scale, int i, int j,
              bool fresh, nurbs::SpanHint& hint, double* cross = nullptr) noexcept {
  const int k = level.index(i, j);
  NodeStencil s;
  level.gather(i, j, s);
  if (cross)
    for (int a = 0; a < 4; ++a) cross[a] = s.u[2 * a + 1], cross[4 + a] = s.v[2 * a + 1];
  sampler.unfold(double(level.u[k]), double(level.v[k]), s, hint);
  if (fresh) level.metric[k] = sampler.node_metric(double(level.u[k]), double(level.v[k]), s, hint);
  return elliptic_residual<Norms>(s, level.metric[k], level.p[k], level.q[k], beltrami_scale);
}

/// new_x, unless it is beyond the domain bound [lo, hi]: then half the way from old_x to the
/// bound. A bound can be a singular line (a pole, an apex: the Beltramians are not finite there),
/// so a node clamped onto it would turn the next residual into NaN.
inline DoubleDouble step_within(const DoubleDouble& old_x, const DoubleDouble& new_x, double lo,
                                double hi) noexcept {
  if (new_x.hi > hi) return old_x.hi < hi ? old_x + 0.5 * (hi - old_x.hi) : old_x;
  if (new_x.hi < lo) return old_x.hi > lo ? old_x + (-0.5 * (old_x.hi - lo)) : old_x;
  return new_x;
}

} // namespace sg::smooth::detail
