#include "surfgrid/smooth/grid_folding.h"

#include "elliptic_level.h"

#include "surfgrid/io/grid_folds.h"
#include "surfgrid/nurbs/evaluate.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

namespace sg::smooth {

std::string FoldReport::describe() const {
  if (!folded) return "not folded";
  std::ostringstream o;
  if (jacobian == "not_finite") {
    o << "cell (" << i << "," << j << "): a coordinate is not finite (NaN or inf) at node ("
      << corner_i << "," << corner_j << ") (a numerical failure, not a fold)";
    return o.str();
  }
  if (jacobian == "grid_folds") {
    o << "cell (" << i << "," << j
      << "): folded (a corner of negative area, or its normal against its neighbours': "
         "sg-quality's test)";
    return o.str();
  }
  if (jacobian == "edge_length") {
    o << "cell (" << i << "," << j << "): its edge from node (" << corner_i << "," << corner_j
      << ") has length " << value << " (nodes merged: the grid collapsed there)";
    return o.str();
  }
  o << "cell (" << i << "," << j << "): " << jacobian << " = " << value << " <= 0 at node ("
    << corner_i << "," << corner_j << ")"
    << (jacobian == "param_jacobian" ? " (the grid folded in (u,v))"
                                     : " (the grid folded on the surface)");
  return o.str();
}

Vec3 fold_node_normal(const nurbs::SurfaceDerivatives& d) {
  const Vec3 n = cross(d.s_u, d.s_v);
  const double nn = norm(n);
  // Not where S_u x S_v is rounding (a pole's nodes): its direction means nothing there.
  if (nn > 1e-8 * norm(d.s_u) * norm(d.s_v) && std::isfinite(nn)) return n / nn;
  return Vec3{0, 0, 0};
}

namespace {
// A side of the grid collapsed to one point on the surface (pole, apex): declared so, or its
// nodes within 1e-10 of the grid's extent of each other.
bool collapsed_side(const io::Grid& g, int side) {
  if ((side < 2 && g.periodic_i) || (side >= 2 && g.periodic_j)) return false;
  return detail::side_is_degenerate(g, io::Side(side));
}

// The grid's collapsed sides and the surface's unit normal at every node, which every cell
// test reads.
struct FoldContext {
  const io::Grid& g;
  const nurbs::SurfaceGridEvaluator& surface;
  bool collapsed[4];
  std::vector<Vec3> own_normal; // node_normal when the caller gave none
  const Vec3* node_normal = nullptr;
  bool on_pole(int i, int j) const {
    return (collapsed[0] && i == 0) || (collapsed[1] && i == g.ni - 1) ||
           (collapsed[2] && j == 0) || (collapsed[3] && j == g.nj - 1);
  }
};

// The unit normal at every node (zero where it is not defined: a pole), by rows on `threads`.
void node_normals(FoldContext& fc, int threads) {
  const io::Grid& g = fc.g;
  fc.own_normal.assign(g.node_count(), Vec3{0, 0, 0});
  fc.node_normal = fc.own_normal.data();
  detail::for_chunks(g.nj, threads, [&](int jb, int je) {
    nurbs::SpanHint hint;
    for (size_t k = size_t(jb) * g.ni; k < size_t(je) * g.ni; ++k)
      fc.own_normal[k] = fold_node_normal(fc.surface.evaluate_first_order(g.u[k], g.v[k], hint));
  });
}

// The verdict on cell (i,j) (folded false: none of the tests below fails).
FoldReport cell_fold(const FoldContext& fc, int i, int j, nurbs::SpanHint& hint) {
  const io::Grid& g = fc.g;
  // Corners in order (0,0), (1,0), (1,1), (0,1); at each, the edge along +xi and along +eta.
  static const int ci[4] = {0, 1, 1, 0}, cj[4] = {0, 0, 1, 1};
  int k[4];
  for (int c = 0; c < 4; ++c) k[c] = g.index(i + ci[c], j + cj[c]);
  // Edge xi at corners 0,1: k1-k0; at corners 2,3: k2-k3. Edge eta at 0,3: k3-k0; at 1,2:
  // k2-k1.
  const int xi_from[4] = {k[0], k[0], k[3], k[3]}, xi_to[4] = {k[1], k[1], k[2], k[2]};
  const int eta_from[4] = {k[0], k[1], k[1], k[0]}, eta_to[4] = {k[3], k[2], k[2], k[3]};
  double uc = 0, vc = 0;
  for (int c = 0; c < 4; ++c) uc += 0.25 * g.u[k[c]], vc += 0.25 * g.v[k[c]];
  const nurbs::SurfaceDerivatives d = fc.surface.evaluate_first_order(uc, vc, hint);
  Vec3 normal = cross(d.s_u, d.s_v);
  double nn = norm(normal);
  if (nn > 0) normal = normal / nn;
  // A singular point of the parametrization inside the cell (S_u and S_v parallel: turbine.stp
  // face 38, a pleat 0.006 wide in v at its side imin) turns the centre's normal over while
  // the cell's corners agree with one another: then the corners' mean normal is the cell's.
  Vec3 corners{0, 0, 0};
  for (int c = 0; c < 4; ++c)
    if (!fc.on_pole(i + ci[c], j + cj[c])) corners = corners + fc.node_normal[size_t(k[c])];
  const double nc = norm(corners);
  if (nc > 0 && !(nn > 0 && dot(normal, corners) > 0.5 * nc)) normal = corners / nc, nn = 1.0;
  // Edge e runs from corner e to corner e+1: edge 0 is the xi edge at corners 0,1, edge 2 at
  // corners 2,3; edge 3 the eta edge at corners 0,3, edge 1 at corners 1,2.
  static const int xi_edge[4] = {0, 0, 2, 2}, eta_edge[4] = {3, 1, 1, 3};
  double length_p[4], length_s[4], longest_p = 0, longest_s = 0;
  for (int e = 0; e < 4; ++e) {
    const int a = k[e], b = k[(e + 1) % 4];
    length_p[e] = std::hypot(g.u[b] - g.u[a], g.v[b] - g.v[a]);
    length_s[e] =
        distance(g.point(i + ci[(e + 1) % 4], j + cj[(e + 1) % 4]), g.point(i + ci[e], j + cj[e]));
    longest_p = std::max(longest_p, length_p[e]);
    longest_s = std::max(longest_s, length_s[e]);
  }
  // Edges shorter than 1e-8 of the cell's longest are degenerate (pole nodes are evaluated at
  // different parameters and differ by rounding, so an exact zero test would not do).
  // A zero-length edge is the geometry of a collapsed side (both ends pole nodes); anywhere
  // else nodes have merged, a degenerate cell that the Jacobian tests below would skip
  // (exhaust.stp face 4 with sliding sides: 40 side nodes slid onto one another). Merged
  // means equal to rounding (1e-12 of the cell); a valid cell may be thinner than the 1e-8
  // below (the row beside a pole at 1e-7 of a cell, degenerate_sides_test.cpp).
  const double tp = 1e-8 * longest_p, ts = 1e-8 * longest_s;
  const double merged_p = 1e-12 * longest_p, merged_s = 1e-12 * longest_s;
  for (int e = 0; e < 4; ++e) {
    const int ai = i + ci[e], aj = j + cj[e];
    if (fc.on_pole(ai, aj) && fc.on_pole(i + ci[(e + 1) % 4], j + cj[(e + 1) % 4])) continue;
    if (length_p[e] <= merged_p || length_s[e] <= merged_s)
      return {true, i, j, ai, aj, "edge_length", std::min(length_p[e], length_s[e])};
  }
  for (int c = 0; c < 4; ++c) {
    const double au = g.u[xi_to[c]] - g.u[xi_from[c]], av = g.v[xi_to[c]] - g.v[xi_from[c]];
    const double bu = g.u[eta_to[c]] - g.u[eta_from[c]], bv = g.v[eta_to[c]] - g.v[eta_from[c]];
    const Vec3 ea{g.x[xi_to[c]] - g.x[xi_from[c]], g.y[xi_to[c]] - g.y[xi_from[c]],
                  g.z[xi_to[c]] - g.z[xi_from[c]]};
    const Vec3 eb{g.x[eta_to[c]] - g.x[eta_from[c]], g.y[eta_to[c]] - g.y[eta_from[c]],
                  g.z[eta_to[c]] - g.z[eta_from[c]]};
    const bool param_degenerate = length_p[xi_edge[c]] <= tp || length_p[eta_edge[c]] <= tp;
    const bool surface_degenerate = length_s[xi_edge[c]] <= ts || length_s[eta_edge[c]] <= ts;
    const double pj = au * bv - av * bu;
    // A corner of the grid (a fixed node) where the face's boundary runs straight on (a face
    // of three sides gridded as a quad: s1_revolutions.stp faces 44, 45, 57, 58) has edges at
    // 180 deg, a zero Jacobian by geometry, in the start as in any result: not a fold. Both
    // edges there are side edges the smoother does not move (Dirichlet sides); within 1e-3
    // (0.06 deg): k1_alias_nurbs.stp face 22 with tanh sides, sin = 3.9e-6.
    const int ni_c = i + ci[c], nj_c = j + cj[c];
    const bool grid_corner = (ni_c == 0 || ni_c == g.ni - 1) && (nj_c == 0 || nj_c == g.nj - 1);
    // (The bound only at a grid corner: two hypot calls at every corner of every cell were 15%
    // of the fold check's instructions.)
    if (grid_corner && std::fabs(pj) <= 1e-3 * std::hypot(au, av) * std::hypot(bu, bv)) continue;
    if (!param_degenerate && !(pj > 0)) {
      return {true, i, j, i + ci[c], j + cj[c], "param_jacobian", pj};
    }
    if (!surface_degenerate && nn > 0 && !fc.on_pole(i + ci[c], j + cj[c])) {
      const double sj = dot(cross(ea, eb), normal);
      if (!(sj > 0)) {
        return {true, i, j, i + ci[c], j + cj[c], "surface_jacobian", sj};
      }
    }
  }
  return {};
}
} // namespace

FoldReport find_folded_cell(const nurbs::BSplineSurface& surface, const io::Grid& g,
                            const nurbs::SurfaceGridEvaluator* evaluator, int threads,
                            const std::vector<Vec3>* node_normals_given) {
  // A NaN is a numerical failure, never a fold: it is reported as such.
  for (int j = 0; j < g.nj; ++j)
    for (int i = 0; i < g.ni; ++i) {
      const int k = g.index(i, j);
      if (std::isfinite(g.u[k]) && std::isfinite(g.v[k]) && std::isfinite(g.x[k]) &&
          std::isfinite(g.y[k]) && std::isfinite(g.z[k]))
        continue;
      return {true, std::min(i, g.ni - 2), std::min(j, g.nj - 2), i, j, "not_finite", g.u[k]};
    }
  std::unique_ptr<nurbs::SurfaceGridEvaluator> own;
  if (!evaluator)
    own = std::make_unique<nurbs::SurfaceGridEvaluator>(surface), evaluator = own.get();
  // On a collapsed side every cell touching it has a zero surface Jacobian at its pole corners
  // by geometry: those corners are judged by the parametric Jacobian and the other corners only.
  FoldContext fc{g, *evaluator, {}, {}, nullptr};
  for (int s = 0; s < 4; ++s) fc.collapsed[s] = collapsed_side(g, s);
  if (node_normals_given && node_normals_given->size() == g.node_count())
    fc.node_normal = node_normals_given->data();
  else
    node_normals(fc, threads);
  // The first folded cell, j outer, i inner: each chunk of rows stops at its first, the earliest
  // row's is the one reported (the same verdict for any thread count).
  std::vector<FoldReport> row_fold(size_t(std::max(0, g.nj - 1)));
  detail::for_chunks(g.nj - 1, threads, [&](int jb, int je) {
    nurbs::SpanHint hint;
    for (int j = jb; j < je; ++j)
      for (int i = 0; i + 1 < g.ni; ++i) {
        FoldReport r = cell_fold(fc, i, j, hint);
        if (r.folded) {
          row_fold[size_t(j)] = std::move(r);
          return;
        }
      }
  });
  for (const FoldReport& r : row_fold)
    if (r.folded) return r;
  // And what sg-quality, sg-tfi and the blocking call folded (one definition): a cell whose
  // corner areas are negative or whose normal opposes its neighbours', which the Jacobians
  // against the surface's normal at the cell's centre above can miss on strongly curved cells.
  const io::GridFolds folds = io::grid_folds(g, io::kDegenerateTolerance,
                                             [&](int rows, const std::function<void(int, int)>& f) {
                                               detail::for_chunks(rows, threads, f);
                                             });
  if (folds.folded.empty()) return {};
  const int fi = folds.folded[0].i, fj = folds.folded[0].j;
  return {true, fi, fj, fi, fj, "grid_folds", 0};
}

} // namespace sg::smooth
