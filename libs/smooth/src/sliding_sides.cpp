// Sliding (orthogonal) sides of the elliptic solver (see sliding_sides.h).
#include "sliding_sides.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sg::smooth::detail {

namespace {

// The orthogonality condition (side_orthogonality()) at node k of the side `walk` of a level.
double orthogonality(const SlidingSide& side, const SideWalk& walk, const Level& level,
                     const SurfaceSampler& sampler, double s_k, int k) {
  const auto [ii, jj] = walk.node(k, 1);
  const int ki = level.index(ii, jj);
  return side_orthogonality(side.curve, sampler, s_k, double(level.u[ki]), double(level.v[ki])).r;
}

} // namespace

SlidingSide make_sliding_side(const SideWalk& walk, grid::SideCurve curve, const io::Grid& grid,
                              const std::vector<Level>& levels) {
  SlidingSide side{walk, std::move(curve), {}, {}, {}, {}};
  side.s.resize(walk.count());
  for (int k = 0; k < walk.count(); ++k) {
    const auto [i, j] = walk.node(k);
    const int kk = grid.index(i, j);
    side.s[k] = side.curve.project(grid.u[kk], grid.v[kk], double(k) / (walk.count() - 1));
  }
  side.s.front() = 0.0, side.s.back() = 1.0;
  for (const Level& l : levels) {
    const SideWalk w{walk.side, l.ni, l.nj};
    side.level_s.emplace_back(w.count(), 0.0);
    side.level_f.emplace_back(w.count(), 0.0);
  }
  inject_side_parameters(side);
  for (const std::vector<double>& sl : side.level_s) {
    side.level_gap.emplace_back(sl.size(), 0.0);
    for (size_t k = 0; k + 1 < sl.size(); ++k)
      side.level_gap.back()[k] = kMinGap * std::max(0.0, sl[k + 1] - sl[k]);
  }
  return side;
}

void inject_side_parameters(SlidingSide& side) {
  side.level_s[0] = side.s;
  for (size_t l = 1; l < side.level_s.size(); ++l)
    for (size_t k = 0; k < side.level_s[l].size(); ++k)
      side.level_s[l][k] = side.level_s[l - 1][2 * k];
}

Orthogonality side_orthogonality(const grid::SideCurve& curve, const SurfaceSampler& sampler,
                                 double s, double u1, double v1) {
  Orthogonality o;
  o.p = curve.at(s);
  const nurbs::SurfaceDerivatives d = sampler.derivatives(o.p.u, o.p.v);
  const nurbs::SurfaceDerivatives d1 = sampler.derivatives(u1, v1);
  const Vec3 x_s = o.p.u_s * d.s_u + o.p.v_s * d.s_v;
  const double t2 = dot(x_s, x_s);
  if (!(t2 > 0)) return o;
  o.r = dot(d.s - d1.s, x_s) / t2;
  o.dr_du1 = -dot(d1.s_u, x_s) / t2;
  o.dr_dv1 = -dot(d1.s_v, x_s) / t2;
  return o;
}

double bounded_slide(const std::vector<double>& s, const std::vector<double>& gap, int k,
                     double s_new) {
  double lo = std::max(s[k - 1] + 0.2 * (s[k] - s[k - 1]), s[k - 1] + gap[k - 1]);
  double hi = std::min(s[k + 1] - 0.2 * (s[k + 1] - s[k]), s[k + 1] - gap[k]);
  lo = std::min(lo, s[k]), hi = std::max(hi, s[k]);
  return std::min(std::max(s_new, lo), hi);
}

std::string unreachable(const SlidingSide& side, const Level& fine, const SurfaceSampler& sampler) {
  const SideWalk w{side.walk.side, fine.ni, fine.nj};
  const int n = w.count();
  int beyond = 0;
  double first = HUGE_VAL, last = -HUGE_VAL;
  for (int k = 1; k + 1 < n; ++k) {
    // One Newton step of the condition from the grid as it is: the foot of the perpendicular.
    const double r = orthogonality(side, w, fine, sampler, side.s[k], k);
    if (!std::isfinite(r)) continue;
    const double foot = side.s[k] - r;
    first = std::min(first, foot), last = std::max(last, foot);
    if (foot < 0.0 || foot > 1.0) ++beyond;
  }
  if (beyond < 3 || 10 * beyond <= n - 2) return "";
  char text[320];
  std::snprintf(text, sizeof text,
                "side %s: orthogonality cannot be reached by sliding: the perpendiculars from the "
                "interior fall beyond the side's ends at %d of its %d inner nodes (at s = "
                "%.2f..%.2f of [0,1]: the grid lines lean by more than the side is long); the "
                "side is held fixed (dirichlet)",
                io::side_name(side.walk.side), beyond, n - 2, first, last);
  return text;
}

void slide(SlidingSide& side, Level& fine) {
  const int n = side.walk.count();
  for (int k = 1; k + 1 < n; ++k) {
    const auto [ib, jb] = side.walk.node(k, 0);
    const auto [ii, jj] = side.walk.node(k, 1);
    const int kb = fine.index(ib, jb), ki = fine.index(ii, jj);
    const double s_new =
        bounded_slide(side.s, side.level_gap[0], k,
                      side.curve.project(double(fine.u[ki]), double(fine.v[ki]), side.s[k]));
    side.s[k] = s_new;
    const grid::SideCurve::Point p = side.curve.at(s_new);
    fine.u[kb] = p.u, fine.v[kb] = p.v;
  }
}

void relax_sliding(std::vector<SlidingSide>& sides, Level& level, const SurfaceSampler& sampler,
                   int l) {
  for (SlidingSide& side : sides) {
    const SideWalk w{side.walk.side, level.ni, level.nj};
    std::vector<double>& sl = side.level_s[l];
    const std::vector<double>& fl = side.level_f[l];
    for (int k = 1; k + 1 < w.count(); ++k) {
      const double r = orthogonality(side, w, level, sampler, sl[k], k) - fl[k];
      if (!std::isfinite(r)) continue;
      sl[k] = bounded_slide(sl, side.level_gap[l], k, sl[k] - r);
      const grid::SideCurve::Point p = side.curve.at(sl[k]);
      const auto [i, j] = w.node(k);
      level.set(i, j, p.u, p.v);
    }
  }
}

std::vector<std::vector<double>> restrict_sliding(std::vector<SlidingSide>& sides,
                                                  const Level& fine, const SurfaceSampler& sampler,
                                                  const Level& coarse,
                                                  const SurfaceSampler& coarse_sampler, int l) {
  std::vector<std::vector<double>> injected(sides.size());
  for (size_t q = 0; q < sides.size(); ++q) {
    SlidingSide& side = sides[q];
    const SideWalk wf{side.walk.side, fine.ni, fine.nj};
    const SideWalk wc{side.walk.side, coarse.ni, coarse.nj};
    std::vector<double>& sc = side.level_s[l + 1];
    std::vector<double>& fc = side.level_f[l + 1];
    for (int k = 0; k < wc.count(); ++k) sc[k] = side.level_s[l][2 * k];
    injected[q] = sc;
    for (int k = 1; k + 1 < wc.count(); ++k) {
      const double r_f = side.level_f[l][2 * k] -
                         orthogonality(side, wf, fine, sampler, side.level_s[l][2 * k], 2 * k);
      fc[k] = 2.0 * r_f;
    }
  }
  for (SlidingSide& side : sides) {
    const SideWalk wc{side.walk.side, coarse.ni, coarse.nj};
    for (int k = 1; k + 1 < wc.count(); ++k)
      side.level_f[l + 1][k] +=
          orthogonality(side, wc, coarse, coarse_sampler, side.level_s[l + 1][k], k);
  }
  return injected;
}

void prolong_sliding(std::vector<SlidingSide>& sides,
                     const std::vector<std::vector<double>>& injected, Level& fine, int l) {
  for (size_t q = 0; q < sides.size(); ++q) {
    SlidingSide& side = sides[q];
    const SideWalk wf{side.walk.side, fine.ni, fine.nj};
    std::vector<double> e(injected[q].size());
    for (size_t k = 0; k < e.size(); ++k) e[k] = side.level_s[l + 1][k] - injected[q][k];
    std::vector<double>& sf = side.level_s[l];
    const int n = wf.count();
    std::vector<double> moved = sf;
    for (int k = 1; k + 1 < n; ++k)
      moved[k] = sf[k] + (k % 2 == 0 ? e[k / 2] : 0.5 * (e[k / 2] + e[k / 2 + 1]));
    // Keep the order of the nodes and their minimum gaps (bounded_slide(), node after node).
    for (int k = 1; k + 1 < n; ++k) {
      sf[k] = bounded_slide(sf, side.level_gap[l], k, moved[k]);
      const grid::SideCurve::Point p = side.curve.at(sf[k]);
      const auto [i, j] = wf.node(k);
      fine.set(i, j, p.u, p.v);
    }
  }
}

// y = the line's correction with the ends held (b.rhs_u, b.rhs_v). The correction with end steps
// ds0, ds1 is y + ds0 a0 z0 (u_s, v_s)_0 + ds1 a1 z1 (u_s, v_s)_1, z0 and z1 the line's responses
// to a unit load on its second and last-but-one rows; the two orthogonality conditions, linear in
// (ds0, ds1) and in the corrections of the nodes next to the ends, give (ds0, ds1) (a 2x2 solve).
void slide_line_ends(Level& level, const SurfaceSampler& sampler, const SlidingEnds& ends,
                     bool along_i, int line, int m, double a0, double a1, LineSystem& b) {
  const SlidingEnd& e0 = ends[along_i ? int(io::Side::imin) : int(io::Side::jmin)];
  const SlidingEnd& e1 = ends[along_i ? int(io::Side::imax) : int(io::Side::jmax)];
  const int count = along_i ? level.nj : level.ni;
  if (m < 3 || line <= 0 || line >= count - 1) return;
  const bool on0 = e0.curve && b.moves[1] && a0 > 0, on1 = e1.curve && b.moves[m - 2] && a1 > 0;
  if (!on0 && !on1) return;
  auto node = [&](int t) { return along_i ? level.index(t, line) : level.index(line, t); };
  std::fill(b.z_u.begin(), b.z_u.begin() + m, 0.0);
  std::fill(b.z_v.begin(), b.z_v.begin() + m, 0.0);
  b.z_u[1] = 1.0, b.z_v[m - 2] = 1.0;
  thomas(m, b.lower, b.diag, b.upper, b.z_u, b.z_v, b.w);
  Orthogonality o0, o1;
  double rho0 = 0, rho1 = 0;
  if (on0) {
    const int k1 = node(1);
    o0 = side_orthogonality(*e0.curve, sampler, (*e0.s)[line], double(level.u[k1]),
                            double(level.v[k1]));
    rho0 = o0.r - (*e0.f)[line];
  }
  if (on1) {
    const int k1 = node(m - 2);
    o1 = side_orthogonality(*e1.curve, sampler, (*e1.s)[line], double(level.u[k1]),
                            double(level.v[k1]));
    rho1 = o1.r - (*e1.f)[line];
  }
  // Directions of the line's correction per unit end step, at the node next to each end.
  const double c00 = a0 * b.z_u[1] * (o0.dr_du1 * o0.p.u_s + o0.dr_dv1 * o0.p.v_s);
  const double c01 = a1 * b.z_v[1] * (o0.dr_du1 * o1.p.u_s + o0.dr_dv1 * o1.p.v_s);
  const double c10 = a0 * b.z_u[m - 2] * (o1.dr_du1 * o0.p.u_s + o1.dr_dv1 * o0.p.v_s);
  const double c11 = a1 * b.z_v[m - 2] * (o1.dr_du1 * o1.p.u_s + o1.dr_dv1 * o1.p.v_s);
  const double r0 = -rho0 - o0.dr_du1 * b.rhs_u[1] - o0.dr_dv1 * b.rhs_v[1];
  const double r1 = -rho1 - o1.dr_du1 * b.rhs_u[m - 2] - o1.dr_dv1 * b.rhs_v[m - 2];
  double ds0 = 0, ds1 = 0;
  if (on0 && on1) {
    const double m00 = 1 + c00, m11 = 1 + c11, det = m00 * m11 - c01 * c10;
    if (!(std::fabs(det) > 1e-12 * (std::fabs(m00 * m11) + std::fabs(c01 * c10)))) return;
    ds0 = (r0 * m11 - c01 * r1) / det, ds1 = (m00 * r1 - c10 * r0) / det;
  } else if (on0) {
    if (!(std::fabs(1 + c00) > 1e-12)) return;
    ds0 = r0 / (1 + c00);
  } else {
    if (!(std::fabs(1 + c11) > 1e-12)) return;
    ds1 = r1 / (1 + c11);
  }
  if (!std::isfinite(ds0) || !std::isfinite(ds1)) return;
  auto apply = [&](const SlidingEnd& e, int t, double ds) {
    std::vector<double>& s = *e.s;
    const double s_new = bounded_slide(s, *e.gap, line, s[line] + ds);
    const double step = s_new - s[line];
    s[line] = s_new;
    const grid::SideCurve::Point p = e.curve->at(s_new);
    level.set(along_i ? t : line, along_i ? line : t, p.u, p.v);
    return step;
  };
  if (on0) ds0 = apply(e0, 0, ds0);
  if (on1) ds1 = apply(e1, m - 1, ds1);
  for (int t = 0; t < m; ++t) {
    if (!b.moves[t]) continue;
    b.rhs_u[t] += ds0 * a0 * b.z_u[t] * o0.p.u_s + ds1 * a1 * b.z_v[t] * o1.p.u_s;
    b.rhs_v[t] += ds0 * a0 * b.z_u[t] * o0.p.v_s + ds1 * a1 * b.z_v[t] * o1.p.v_s;
  }
}

namespace {

// The lines between two opposite sliding sides a (at each line's first node) and b (at its
// last), lines 1..lines-2 of m nodes, and the mode: the (u,v) step of each node per unit model
// distance of translation, and the ds of the two ends.
struct LinePair {
  SlidingSide* a = nullptr;
  SlidingSide* b = nullptr;
  bool along_i = true;
  int lines = 0, m = 0;
  std::vector<double> du, dv;       // per node of the level (0: does not move)
  std::vector<double> per_a, per_b; // ds of the ends per unit translation, per line
  int node(const Level& l, int line, int t) const {
    return along_i ? l.index(t, line) : l.index(line, t);
  }
};

// The pair of sliding sides at the ends of the lines along i (imin, imax) or along j (jmin,
// jmax); pair.a or pair.b null if one of them does not slide.
LinePair line_pair(std::vector<SlidingSide>& sides, const Level& fine, bool along_i) {
  LinePair pair;
  pair.along_i = along_i;
  pair.lines = along_i ? fine.nj : fine.ni;
  pair.m = along_i ? fine.ni : fine.nj;
  for (SlidingSide& side : sides) {
    if (side.walk.side == (along_i ? io::Side::imin : io::Side::jmin)) pair.a = &side;
    if (side.walk.side == (along_i ? io::Side::imax : io::Side::jmax)) pair.b = &side;
  }
  return pair;
}

// Whether the lines between the pair's sides span a strip translate_lines() can move: both
// sides slide, at least one inner line of at least one inner node, not periodic.
bool spans_strip(const LinePair& pair, const Level& fine) {
  return pair.a && pair.b && pair.lines >= 3 && pair.m >= 3 && !fine.periodic_i && !fine.periodic_j;
}

// The mode of the lines between a and b on the fine level: the ends slide by t / |x_s| and the
// nodes between them by the (u,v) steps of the ends interpolated along the line.
bool make_pair(LinePair& pair, const Level& fine, const SurfaceSampler& sampler) {
  pair.du.assign(fine.u.size(), 0.0), pair.dv.assign(fine.u.size(), 0.0);
  pair.per_a.assign(pair.lines, 0.0), pair.per_b.assign(pair.lines, 0.0);
  auto speed = [&](const SlidingSide& side, int line, grid::SideCurve::Point& p) {
    p = side.curve.at(side.level_s[0][line]);
    const nurbs::SurfaceDerivatives d = sampler.derivatives(p.u, p.v);
    const Vec3 x_s = p.u_s * d.s_u + p.v_s * d.s_v;
    return std::sqrt(dot(x_s, x_s));
  };
  for (int line = 1; line + 1 < pair.lines; ++line) {
    grid::SideCurve::Point pa, pb;
    const double la = speed(*pair.a, line, pa), lb = speed(*pair.b, line, pb);
    if (!(la > 0 && lb > 0 && std::isfinite(la) && std::isfinite(lb))) return false;
    pair.per_a[line] = 1.0 / la, pair.per_b[line] = 1.0 / lb;
    for (int t = 0; t < pair.m; ++t) {
      const int k = pair.node(fine, line, t);
      if (t > 0 && t + 1 < pair.m && fine.role[k] != active) continue;
      const double w = double(t) / (pair.m - 1);
      pair.du[k] = (1 - w) * pa.u_s / la + w * pb.u_s / lb;
      pair.dv[k] = (1 - w) * pa.v_s / la + w * pb.v_s / lb;
    }
  }
  return true;
}

// The lines of one colour (line % 3; -1: all) moved by t[line] along the mode, in (u,v) only.
void shift(const LinePair& pair, Level& fine, const std::vector<double>& t, int colour) {
  for (int line = 1; line + 1 < pair.lines; ++line) {
    if (colour >= 0 && line % 3 != colour) continue;
    for (int q = 0; q < pair.m; ++q) {
      const int k = pair.node(fine, line, q);
      if (pair.du[k] == 0.0 && pair.dv[k] == 0.0) continue;
      fine.u[k] = fine.u[k] + t[line] * pair.du[k];
      fine.v[k] = fine.v[k] + t[line] * pair.dv[k];
    }
  }
}

// The residual of each line along the mode, sum of du r_u wu^2 + dv r_v wv^2 over its nodes
// (the weights of the residual norm: u and v in units of their ranges), with the cached metric.
std::vector<double> mode_residuals(const LinePair& pair, Level& fine, const SurfaceSampler& sampler,
                                   const SweepSettings& st, double wu, double wv) {
  std::vector<double> r_u, r_v;
  level_residual(fine, sampler, false, st.beltrami_scale, st.threads, 1.0, 1.0, &r_u, &r_v, nullptr,
                 nullptr, false);
  std::vector<double> g(pair.lines, 0.0);
  for (int line = 1; line + 1 < pair.lines; ++line)
    for (int q = 1; q + 1 < pair.m; ++q) {
      const int k = pair.node(fine, line, q);
      if (fine.role[k] == active)
        g[line] += pair.du[k] * r_u[k] * wu * wu + pair.dv[k] * r_v[k] * wv * wv;
    }
  return g;
}

// The largest |t| of the lines over kTranslateStep x the (u,v) distance of a node of the line to
// the same node of the next line or the one before.
double trust_ratio(const LinePair& pair, const Level& fine, const std::vector<double>& t) {
  double worst = 0;
  const int across = pair.along_i ? fine.ni : 1; // index step from one line to the next
  for (int line = 1; line + 1 < pair.lines; ++line)
    for (int q = 0; q < pair.m; ++q) {
      const int k = pair.node(fine, line, q);
      const double step = std::fabs(t[line]) * std::hypot(pair.du[k], pair.dv[k]);
      if (step == 0.0) continue;
      for (const int kk : {k - across, k + across}) {
        const double d = std::hypot(double(fine.u[kk] - fine.u[k]), double(fine.v[kk] - fine.v[k]));
        worst = std::max(worst, step / (kTranslateStep * d));
      }
    }
  return worst;
}

// The lines moved by t, the ends line after line within bounded_slide() (the line taking the
// smaller of its two ends' steps) and put on their curves.
void translate(LinePair& pair, Level& fine, std::vector<double>& t) {
  std::vector<double>& sa = pair.a->level_s[0];
  std::vector<double>& sb = pair.b->level_s[0];
  for (int line = 1; line + 1 < pair.lines; ++line) {
    if (t[line] == 0.0) continue;
    const double wa = t[line] * pair.per_a[line], wb = t[line] * pair.per_b[line];
    const double fa =
        (bounded_slide(sa, pair.a->level_gap[0], line, sa[line] + wa) - sa[line]) / wa;
    const double fb =
        (bounded_slide(sb, pair.b->level_gap[0], line, sb[line] + wb) - sb[line]) / wb;
    t[line] *= std::max(0.0, std::min(fa, fb));
    sa[line] += t[line] * pair.per_a[line], sb[line] += t[line] * pair.per_b[line];
  }
  shift(pair, fine, t, -1);
  for (int line = 1; line + 1 < pair.lines; ++line) {
    const grid::SideCurve::Point pa = pair.a->curve.at(sa[line]);
    const grid::SideCurve::Point pb = pair.b->curve.at(sb[line]);
    const int ka = pair.node(fine, line, 0), kb = pair.node(fine, line, pair.m - 1);
    fine.set(ka % fine.ni, ka / fine.ni, pa.u, pa.v);
    fine.set(kb % fine.ni, kb / fine.ni, pb.u, pb.v);
  }
}

// The mean over the lines' inner nodes of (distance to the next line) / (spacing along the
// line), in model units (the cached surface metric): how much stiffer a line is along than across.
double line_aspect(const LinePair& pair, const Level& fine) {
  const int along = pair.along_i ? 1 : fine.ni, across = pair.along_i ? fine.ni : 1;
  double sum = 0;
  int count = 0;
  for (int line = 1; line + 1 < pair.lines; ++line)
    for (int q = 1; q + 1 < pair.m; ++q) {
      const int k = pair.node(fine, line, q);
      if (fine.role[k] != active) continue;
      const SurfaceMetric& g = fine.metric[k];
      auto length2 = [&](int step) {
        const double du = 0.5 * double(fine.u[k + step] - fine.u[k - step]);
        const double dv = 0.5 * double(fine.v[k + step] - fine.v[k - step]);
        return g.surface_g11 * du * du + 2 * g.surface_g12 * du * dv + g.surface_g22 * dv * dv;
      };
      const double a = std::sqrt(length2(across) / length2(along));
      if (std::isfinite(a)) sum += a, ++count;
    }
  return count > 0 ? sum / count : 0.0;
}

} // namespace

std::array<bool, 2> stiff_lines(std::vector<SlidingSide>& sides, const Level& fine) {
  std::array<bool, 2> stiff{false, false};
  for (const bool along_i : {true, false}) {
    const LinePair pair = line_pair(sides, fine, along_i);
    stiff[along_i ? 0 : 1] = spans_strip(pair, fine) && line_aspect(pair, fine) >= kStiffLines;
  }
  return stiff;
}

void translate_lines(std::vector<SlidingSide>& sides, Level& fine, const SurfaceSampler& sampler,
                     const SweepSettings& st, double weight_u, double weight_v,
                     const std::array<bool, 2>& which) {
  for (const bool along_i : {true, false}) {
    LinePair pair = line_pair(sides, fine, along_i);
    if (!which[along_i ? 0 : 1] || !spans_strip(pair, fine) || !make_pair(pair, fine, sampler))
      continue;
    const int n = pair.lines;
    const std::vector<double> g0 = mode_residuals(pair, fine, sampler, st, weight_u, weight_v);
    // The Jacobian of g by differences, one colour of lines (line % 3) at a time: the 9-point
    // stencil couples a line to its two neighbours only, which have the other two colours. The
    // difference step is 1e-4 of the line's (u,v) step limit.
    const std::vector<DoubleDouble> u0 = fine.u, v0 = fine.v;
    std::vector<double> unit(n, 1.0);
    const double eps = 1e-4 / std::max(trust_ratio(pair, fine, unit), 1e-300);
    std::vector<double> lower(n - 2, 0.0), diag(n - 2, 1.0), upper(n - 2, 0.0);
    for (int colour = 0; colour < 3; ++colour) {
      shift(pair, fine, std::vector<double>(n, eps), colour);
      const std::vector<double> g = mode_residuals(pair, fine, sampler, st, weight_u, weight_v);
      fine.u = u0, fine.v = v0;
      for (int line = 1; line + 1 < n; ++line) {
        const double dg = (g[line] - g0[line]) / eps;
        std::vector<double>& row = line % 3 == colour         ? diag
                                   : (line - 1) % 3 == colour ? lower
                                                              : upper;
        row[line - 1] = dg;
      }
    }
    // G t = -g (tridiagonal across the lines; the sides across them are held), then the trust
    // region: the largest step kTranslateStep of the distance to the next line.
    std::vector<double> x(n - 2), unused(n - 2, 0.0), w(n - 2, 0.0);
    for (int line = 1; line + 1 < n; ++line) x[line - 1] = -g0[line];
    thomas(n - 2, lower, diag, upper, x, unused, w);
    std::vector<double> t(n, 0.0);
    bool finite_steps = true;
    for (int line = 1; line + 1 < n; ++line)
      t[line] = x[line - 1], finite_steps = finite_steps && std::isfinite(t[line]);
    if (!finite_steps) continue;
    const double ratio = trust_ratio(pair, fine, t);
    if (ratio > 1.0)
      for (double& x_line : t) x_line /= ratio;
    translate(pair, fine, t);
  }
}

} // namespace sg::smooth::detail
