#include "surfgrid/block/block_grid.h"
#include "surfgrid/block/edge_node.h"

#include "surfgrid/core/error.h"
#include "surfgrid/grid/distribution_grid.h"
#include "surfgrid/grid/tfi.h"
#include "surfgrid/io/grid_folds.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/evaluate_batch.h"

#include "edge_parameters.h"

#include <cmath>

namespace sg::block {

namespace {

struct SideNodes {
  std::vector<grid::UV> uv;
  std::vector<Vec3> xyz;
  io::GridSide side;
};

std::string place_of(const io::Block& b) {
  return "block " + std::to_string(b.id) + " (patch " + std::to_string(b.patch) + ")";
}

// The nodes of an edges side, in side order.
SideNodes edge_side(const io::PatchFile& patches, const io::BlocksFile& blocks,
                    const io::Patch& patch, const io::Block& b, const io::BlockSide& s) {
  SideNodes out;
  bool degenerate = true, on_cut = false;
  for (size_t q = 0; q < s.segments.size(); ++q) {
    const io::BlockSegment& g = s.segments[q];
    const int step = g.to > g.from ? 1 : -1;
    if (g.loop < 0) { // a cut: its (u,v) line on this face; interior points S(u,v)
      const io::BlockEdge* be = blocks.find_edge(g.edge);
      if (!be || !be->cut || be->cut_patch != b.patch)
        throw_bad_input("", place_of(b),
                        "edge " + std::to_string(g.edge) + " is not a cut of this block's patch");
      on_cut = true, degenerate = false;
      for (int k = g.from + (q > 0 ? step : 0); k != g.to + step; k += step) {
        const double t = be->t[size_t(k)];
        const grid::UV uv{be->cut_from.x + t * (be->cut_to.x - be->cut_from.x),
                          be->cut_from.y + t * (be->cut_to.y - be->cut_from.y)};
        out.uv.push_back(uv);
        out.xyz.push_back(k == 0             ? blocks.find_vertex(be->start_vertex)->point
                          : k == be->cells() ? blocks.find_vertex(be->end_vertex)->point
                                             : nurbs::surface_point(patch.surface, uv.u, uv.v));
      }
      continue;
    }
    if (g.loop >= int(patch.loops.size()) || g.use >= int(patch.loops[g.loop].edges.size()))
      throw_bad_input("", place_of(b), "names an edge use its patch does not have");
    const io::EdgeUse& use = patch.loops[g.loop].edges[g.use];
    const io::Edge* e = patches.find_edge(g.edge);
    const io::BlockEdge* be = blocks.find_edge(g.edge);
    if (!e || !be || use.edge_id != g.edge)
      throw_bad_input("", place_of(b),
                      "edge " + std::to_string(g.edge) +
                          " is not that edge use's edge in the patch file");
    degenerate = degenerate && e->degenerate;
    const Vec3 start = blocks.find_vertex(be->start_vertex)->point;
    const Vec3 end = blocks.find_vertex(be->end_vertex)->point;
    for (int k = g.from + (q > 0 ? step : 0); k != g.to + step; k += step) {
      const double t = be->t[size_t(k)];
      const Vec3 uv = edge_node_uv(*e, use, t);
      out.uv.push_back({uv.x, uv.y});
      out.xyz.push_back(e->degenerate || !e->curve ? start
                        : k == 0                   ? start
                        : k == be->cells()         ? end
                                                   : edge_node_point(*e, t, start));
    }
    out.side.segments.push_back({g.loop, g.use, edge_to_pcurve(*e, use, be->t[size_t(g.from)]),
                                 edge_to_pcurve(*e, use, be->t[size_t(g.to)])});
  }
  out.side.kind = degenerate ? io::SideKind::degenerate : io::SideKind::curves;
  if (on_cut) { // a cut is no pcurve of the patch: only the side's own nodes describe it
    out.side.kind = io::SideKind::polyline;
    out.side.segments.clear();
  }
  return out;
}

// Normalized chord length along the side's nodes (4.4)-(4.5); by (u,v) where it has no 3D length.
std::vector<double> fractions(const SideNodes& s) {
  const size_t n = s.uv.size();
  std::vector<double> f(n, 0.0), g(n, 0.0);
  for (size_t k = 1; k < n; ++k) {
    f[k] = f[k - 1] + distance(s.xyz[k], s.xyz[k - 1]);
    g[k] = g[k - 1] + std::hypot(s.uv[k].u - s.uv[k - 1].u, s.uv[k].v - s.uv[k - 1].v);
  }
  std::vector<double>& use = f.back() > 0 ? f : g;
  for (size_t k = 0; k < n; ++k)
    use[k] = use.back() > 0 ? use[k] / use.back() : double(k) / (n - 1);
  use.front() = 0, use.back() = 1;
  return use;
}

} // namespace

BlockGrid block_grid(const io::PatchFile& patches, const io::BlocksFile& blocks, const io::Block& b,
                     const std::string& blocks_name, const std::string& blocks_hash) {
  const io::Patch* patch = patches.find_patch(b.patch);
  if (!patch) throw_bad_input("", place_of(b), "its patch is not in the patch file");
  std::array<SideNodes, 4> S;
  for (int k = 0; k < 4; ++k)
    if (b.sides[k].kind == io::BlockSideKind::edges)
      S[k] = edge_side(patches, blocks, *patch, b, b.sides[k]);
  // Point sides: every node at the vertex, (u,v) where the neighbouring sides meet.
  const int imin = int(io::Side::imin), imax = int(io::Side::imax);
  const int jmin = int(io::Side::jmin), jmax = int(io::Side::jmax);
  const std::array<std::pair<int, bool>, 4> neighbour = {
      std::pair{jmin, false}, std::pair{jmin, true}, std::pair{imin, false}, std::pair{imin, true}};
  for (int k = 0; k < 4; ++k)
    if (b.sides[k].kind == io::BlockSideKind::point) {
      const SideNodes& n = S[neighbour[k].first];
      const int count = k < 2 ? b.nj : b.ni;
      S[k].uv.assign(size_t(count), neighbour[k].second ? n.uv.back() : n.uv.front());
      S[k].xyz.assign(size_t(count), blocks.find_vertex(b.sides[k].vertex)->point);
      S[k].side.kind = io::SideKind::degenerate;
    }
  // Corners: the i-sides' ends take the j-sides' (u,v) (the same vertex, one pcurve's value).
  S[imin].uv.front() = S[jmin].uv.front(), S[imax].uv.front() = S[jmin].uv.back();
  S[imin].uv.back() = S[jmax].uv.front(), S[imax].uv.back() = S[jmax].uv.back();

  const grid::DistributionGrid st = grid::distribution_grid(fractions(S[jmin]), fractions(S[jmax]),
                                                            fractions(S[imin]), fractions(S[imax]));
  const grid::ParamGrid uv = grid::tfi(S[jmin].uv, S[jmax].uv, S[imin].uv, S[imax].uv, st);

  BlockGrid out;
  io::Grid& g = out.grid;
  g.resize(b.ni, b.nj);
  g.u = uv.u;
  g.v = uv.v;
  nurbs::SurfaceDerivativeBuffers buffers;
  buffers.x = g.x.data(), buffers.y = g.y.data(), buffers.z = g.z.data();
  nurbs::SurfaceGridEvaluator(patch->surface)
      .evaluate_points(g.u.data(), g.v.data(), g.node_count(), buffers);
  // Boundary nodes: the stored edge points, never S(u,v).
  auto put = [&](int i, int j, const Vec3& p) {
    const int k = g.index(i, j);
    out.max_edge_gap = std::max(out.max_edge_gap, distance(p, {g.x[k], g.y[k], g.z[k]}));
    g.x[k] = p.x, g.y[k] = p.y, g.z[k] = p.z;
  };
  for (int i = 0; i < b.ni; ++i) put(i, 0, S[jmin].xyz[i]), put(i, b.nj - 1, S[jmax].xyz[i]);
  for (int j = 0; j < b.nj; ++j) put(0, j, S[imin].xyz[j]), put(b.ni - 1, j, S[imax].xyz[j]);
  for (size_t k = 0; k < g.node_count(); ++k)
    if (!std::isfinite(g.x[k]) || !std::isfinite(g.y[k]) || !std::isfinite(g.z[k]))
      throw_numerical("", place_of(b), "the surface evaluates to a non-finite point");

  g.patch_id = patch->id;
  g.patch_hash = io::patch_hash(*patch);
  g.periodic_i = b.periodic_i;
  g.periodic_j = b.periodic_j;
  g.units = patches.units;
  for (int k = 0; k < 4; ++k) {
    g.sides[k] = S[k].side;
    const bool periodic = k < 2 ? b.periodic_i : b.periodic_j;
    if (periodic) g.sides[k].kind = io::SideKind::periodic;
  }
  for (const io::BlockInterface& f : blocks.interfaces) {
    if (f.block == b.id) g.sides[f.side].shared.push_back({f.begin, f.end});
    if (f.donor == b.id)
      g.sides[f.donor_side].shared.push_back(
          {std::min(f.donor_begin, f.donor_end), std::max(f.donor_begin, f.donor_end)});
  }
  g.block_id = b.id;
  g.block_name = b.name;
  g.blocks_file = blocks_name;
  g.blocks_hash = blocks_hash;
  out.folds = io::describe_folds(io::grid_folds(g), g);
  return out;
}

} // namespace sg::block
