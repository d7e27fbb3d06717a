#include "surfgrid/smooth/model_smooth.h"

#include "cut_strips.h"

#include "surfgrid/block/edge_node.h"
#include "surfgrid/core/error.h"
#include "surfgrid/io/block_grids.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <utility>

namespace sg::smooth {

namespace {

// Each node's Newton step is relaxed by its own factor: the interior neighbours follow a moved
// node in the next solves, so a full step is too short where they do (on the rocket with a tanh
// circle a fixed 1 needs ~220 outer iterations, 1.5 ~130, 2 ~115, 2.5 diverges), and too long
// where the node's neighbours along the edge pull the other way (exhaust.stp diverged at a fixed
// 1.5): the factor grows while the residual keeps its sign and is halved when it flips.
constexpr double relaxation_start = 1.0, relaxation_max = 1.8, relaxation_growth = 1.2;
// No edge cell gets shorter than this share of its input length (in t): where the condition
// has no root along the edge (the rows beside it spread wider than the edge on both sides, as on
// exhaust.stp's edge 2) the nodes stop there instead of piling up at the edge's ends.
constexpr double min_cell = 0.5;
// Nor does a node make its two edge cells differ by more than the larger of this and their
// ratio in the input: sg-block grades edges towards short ones, and a straight crossing line is
// not worth a spacing jump along the edge (exhaust.stp: max growth ratio 12.4 in the TFI, 35.5
// floating without it).
constexpr double max_growth = 1.3;

struct Holder {
  int grid = 0;
  int node = 0, inward = 0;  // grid indices of the node and of its interior neighbour
  int before = 0, after = 0; // grid indices of its neighbours along the side
  const io::EdgeUse* use = nullptr;
};

struct FloatingNode {
  const io::Edge* edge = nullptr;
  std::vector<double>* t = nullptr; // the edge's current node parameters
  int k = 0;                        // node index on the edge
  Vec3 start;                       // the edge's start vertex (degenerate edges: never floating)
  double relaxation = relaxation_start, last_residual = 0;
  double min_before = 0, min_after = 0; // the shortest its edge cells may get, in t
  double growth = 1;                    // the largest ratio of its two edge cells allowed
  std::vector<Holder> holders;
};

using NodeKey = std::pair<int, int>; // edge id, node index on it

// Where each edge node interior to a block side and to its CAD edge sits in the run's grids.
void collect_holders(const io::PatchFile& patches, const io::BlocksFile& blocks,
                     const std::vector<const io::Block*>& block_of_grid,
                     const std::vector<io::Grid>& grids, std::map<NodeKey, FloatingNode>& nodes) {
  for (size_t g = 0; g < grids.size(); ++g) {
    const io::Block& b = *block_of_grid[g];
    const io::Patch* patch = patches.find_patch(b.patch);
    if (!patch) continue;
    for (int s = 0; s < 4; ++s) {
      const io::BlockSide& side = b.sides[size_t(s)];
      if (side.kind != io::BlockSideKind::edges) continue;
      const int count = io::side_nodes(grids[g], io::Side(s));
      const std::array<int, 2> in = io::side_inward(io::Side(s));
      int c = 0;
      for (size_t q = 0; q < side.segments.size(); ++q) {
        const io::BlockSegment& seg = side.segments[q];
        const int step = seg.to > seg.from ? 1 : -1;
        const io::BlockEdge* be = blocks.find_edge(seg.edge);
        const io::Edge* e = patches.find_edge(seg.edge);
        for (int k = seg.from + (q > 0 ? step : 0); k != seg.to + step; k += step, ++c) {
          if (seg.loop < 0 || !be || !e || be->cut || e->degenerate || !e->curve) continue;
          if (k <= 0 || k >= be->cells() || c <= 0 || c >= count - 1) continue;
          const std::array<int, 2> ij = io::side_node(grids[g], io::Side(s), c);
          const std::array<int, 2> p = io::side_node(grids[g], io::Side(s), c - 1);
          const std::array<int, 2> q = io::side_node(grids[g], io::Side(s), c + 1);
          FloatingNode& n = nodes[{seg.edge, k}];
          n.edge = e, n.k = k, n.start = blocks.find_vertex(be->start_vertex)->point;
          n.holders.push_back({int(g), grids[g].index(ij[0], ij[1]),
                               grids[g].index(ij[0] + in[0], ij[1] + in[1]),
                               grids[g].index(p[0], p[1]), grids[g].index(q[0], q[1]),
                               &patch->loops[size_t(seg.loop)].edges[size_t(seg.use)]});
        }
      }
    }
  }
}

// The shared edges that stay held, one sentence each: a block outside the run, a cut (unless
// `floating`: then cuts move, cut_strips.h).
std::vector<std::string> held_edges(const io::BlocksFile& blocks, const std::set<int>& in_run,
                                    bool floating) {
  std::vector<std::string> held;
  for (const io::BlockInterface& f : blocks.interfaces) {
    const bool a = in_run.count(f.block) > 0, b = in_run.count(f.donor) > 0;
    const io::BlockEdge* be = blocks.find_edge(f.edge);
    const std::string edge = "edge " + std::to_string(f.edge);
    if (a != b)
      held.push_back(edge + " is shared with block " + std::to_string(a ? f.donor : f.block) +
                     ", which is not in the run: held");
    else if (a && be && be->cut && !floating)
      held.push_back(edge + " is a cut inside patch " + std::to_string(be->cut_patch) +
                     " (not a CAD edge): held");
  }
  return held;
}

// The largest |90 degrees - angle| between a floating node's edge (the chord of its neighbours)
// and the grid line from it into either block.
double junction_deviation(const std::vector<FloatingNode*>& floating,
                          const std::vector<io::Grid>& grids) {
  double largest = 0;
  for (const FloatingNode* n : floating)
    for (const Holder& h : n->holders) {
      const io::Grid& g = grids[size_t(h.grid)];
      const Vec3 along = g.point_at(h.after) - g.point_at(h.before);
      const Vec3 across = g.point_at(h.inward) - g.point_at(h.node);
      const double c = dot(along, across) / (norm(along) * norm(across));
      largest = std::max(largest, std::abs(std::asin(std::clamp(c, -1.0, 1.0))) * 180 / M_PI);
    }
  return largest;
}

// How far the grid line crossing a floating node turns there, in the plane normal to the edge
// (degrees): ~0 at a smooth junction, 180 minus the faces' dihedral angle at a crease.
double crossing_turn(const FloatingNode& n, const std::vector<io::Grid>& grids) {
  const Vec3 d = block::edge_node_tangent(*n.edge, (*n.t)[size_t(n.k)]);
  const Vec3 e = d / norm(d);
  const io::Grid &a = grids[size_t(n.holders[0].grid)], &b = grids[size_t(n.holders[1].grid)];
  Vec3 in = a.point_at(n.holders[0].node) - a.point_at(n.holders[0].inward);
  Vec3 out = b.point_at(n.holders[1].inward) - b.point_at(n.holders[1].node);
  in = in - dot(in, e) * e, out = out - dot(out, e) * e;
  const double c = dot(in, out) / (norm(in) * norm(out));
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180 / M_PI;
}

// A junction that is not smooth (a crease: the crossing lines turn by more than max_turn at a
// node of the edge) has no smooth crossing line to aim at: the whole edge is held.
void hold_creases(std::vector<FloatingNode*>& floating, const std::vector<io::Grid>& grids,
                  double max_turn, std::vector<std::string>& held) {
  std::map<int, double> turn; // edge id -> largest turn
  for (const FloatingNode* n : floating) {
    double& t = turn[n->edge->id];
    t = std::max(t, crossing_turn(*n, grids));
  }
  for (const auto& [edge, t] : turn)
    if (t > max_turn) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "edge %d: the grid lines crossing it turn by up to %.1f deg there (a crease, "
                    "more than %.0f): held",
                    edge, t, max_turn);
      held.push_back(text);
    }
  floating.erase(
      std::remove_if(floating.begin(), floating.end(),
                     [&](const FloatingNode* n) { return turn[n->edge->id] > max_turn; }),
      floating.end());
}

// One Newton step of every floating node (Jacobi: all from the same grids), then the nodes put
// into both grids (marking them `changed`). Returns the largest move over the local edge spacing.
double move_floating_nodes(std::vector<FloatingNode*>& floating, std::vector<io::Grid>& grids,
                           std::vector<char>& changed) {
  std::vector<double> next(floating.size());
  double largest = 0;
  for (size_t f = 0; f < floating.size(); ++f) {
    FloatingNode& n = *floating[f];
    const std::vector<double>& t = *n.t;
    const double tk = t[size_t(n.k)], lo = t[size_t(n.k - 1)], hi = t[size_t(n.k + 1)];
    const Vec3 c = block::edge_node_point(*n.edge, tk, n.start);
    const Vec3 d = block::edge_node_tangent(*n.edge, tk);
    Vec3 across = -2.0 * c;
    for (const Holder& h : n.holders) across = across + grids[size_t(h.grid)].point_at(h.inward);
    // F(t) = C'.(x_A1 + x_B1 - 2 C), dF/dt ~ -2 |C'|^2 with the neighbours held; they follow the
    // node in the next solves: the step is relaxed (relaxation_start above).
    const double residual = dot(d, across);
    n.relaxation = residual * n.last_residual < 0
                       ? 0.5 * n.relaxation
                       : std::min(relaxation_max, relaxation_growth * n.relaxation);
    n.last_residual = residual;
    double dt = n.relaxation * residual / (2.0 * dot(d, d));
    dt = std::clamp(dt, -0.4 * (tk - lo), 0.4 * (hi - tk));
    dt =
        std::clamp(dt, std::min(0.0, lo + n.min_before - tk), std::max(0.0, hi - n.min_after - tk));
    // (hi - t) / (t - lo) within [1 / growth, growth]; a node outside (its neighbours moved)
    // stays or moves back.
    const double g = n.growth, lowest = (hi + g * lo) / (1 + g), highest = (g * hi + lo) / (1 + g);
    dt = std::clamp(dt, std::min(0.0, lowest - tk), std::max(0.0, highest - tk));
    next[f] = tk + dt;
    const double spacing = std::min(tk - lo, hi - tk);
    largest = std::max(largest, std::abs(dt) / spacing);
  }
  for (size_t f = 0; f < floating.size(); ++f) {
    FloatingNode& n = *floating[f];
    (*n.t)[size_t(n.k)] = next[f];
    const Vec3 p = block::edge_node_point(*n.edge, next[f], n.start);
    for (const Holder& h : n.holders) {
      io::Grid& g = grids[size_t(h.grid)];
      changed[size_t(h.grid)] = 1;
      const Vec3 uv = block::edge_node_uv(*n.edge, *h.use, next[f]);
      g.u[size_t(h.node)] = uv.x, g.v[size_t(h.node)] = uv.y;
      g.x[size_t(h.node)] = p.x, g.y[size_t(h.node)] = p.y, g.z[size_t(h.node)] = p.z;
    }
  }
  return largest;
}

// The moves shrink by a rate r per outer iteration: what is still to come is about
// move r / (1 - r); both it and the move must be below the tolerance.
bool settled(double previous_move, double move, const ModelSmoothOptions& options) {
  const double rate = previous_move > 0 ? move / previous_move : 0;
  return move < options.move_tolerance && rate < 1 &&
         move * rate / (1 - rate) < options.move_tolerance;
}

// Each grid's patch; sg::Error(BadInput) for a block whose patch is not in the patch file.
std::vector<const io::Patch*> patches_of(const io::PatchFile& patches,
                                         const std::vector<const io::Block*>& block_of_grid) {
  std::vector<const io::Patch*> of;
  for (const io::Block* b : block_of_grid) {
    of.push_back(patches.find_patch(b->patch));
    if (!of.back())
      throw_bad_input("", "block " + std::to_string(b->id), "its patch is not in the patch file");
  }
  return of;
}

// (1) of the outer iteration: every block whose nodes moved since its last solve (`changed`;
// then `solved`), by itself, its shared sides held. False on a failure. The control functions
// are the input grids' (`controls`), the same in every outer iteration: computed again from each
// result they would drift.
bool smooth_blocks(const std::vector<const io::Patch*>& patch_of_grid,
                   const EllipticOptions& elliptic, std::vector<ControlFunctions>& controls,
                   std::vector<char>& changed, std::vector<char>& solved, ModelSmoothResult& out) {
  for (size_t g = 0; g < out.grids.size(); ++g) {
    io::Grid& grid = out.grids[g];
    solved[g] = changed[g], changed[g] = 0;
    if (!solved[g] || grid.ni < 3 || grid.nj < 3) continue; // no interior node
    const io::Patch& patch = *patch_of_grid[g];
    EllipticOptions opt = elliptic;
    hold_shared_sides(grid, opt.boundary);
    if (controls[g].control_p.empty())
      controls[g] = control_functions(patch, grid, opt.control, opt.control_weight,
                                      opt.control_smoothing_passes, opt.average_beltramians,
                                      nullptr, 1, nullptr, all_sides_held(opt.boundary));
    opt.given_p = controls[g].control_p, opt.given_q = controls[g].control_q;
    EllipticResult r = elliptic_smooth(patch, grid, opt);
    keep_shared_nodes(grid, r.grid);
    const bool ok = r.ok();
    grid = r.grid;
    out.solves[g] = std::move(r);
    if (!ok) {
      out.failed = int(g);
      return false;
    }
  }
  return true;
}

} // namespace

ModelSmoothResult smooth_model(const io::PatchFile& patches, const io::BlocksFile& blocks,
                               const std::vector<const io::Block*>& block_of_grid,
                               std::vector<io::Grid> grids, const ModelSmoothOptions& options) {
  ModelSmoothResult out;
  std::set<int> in_run;
  for (const io::Block* b : block_of_grid) in_run.insert(b->id);
  out.held = held_edges(blocks, in_run, options.floating);
  const std::vector<const io::Patch*> patch_of_grid = patches_of(patches, block_of_grid);

  std::map<NodeKey, FloatingNode> nodes;
  collect_holders(patches, blocks, block_of_grid, grids, nodes);
  std::map<int, std::vector<double>> edge_t; // the floating edges' current node parameters
  std::vector<FloatingNode*> floating;
  for (auto& [key, n] : nodes) {
    // One node of two different blocks: a seam (one block twice) or a T (three) stays held.
    if (n.holders.size() != 2 || n.holders[0].grid == n.holders[1].grid) continue;
    if (!edge_t.count(key.first)) edge_t[key.first] = blocks.find_edge(key.first)->t;
    n.t = &edge_t[key.first];
    const std::vector<double>& t0 = *n.t;
    n.min_before = min_cell * (t0[size_t(n.k)] - t0[size_t(n.k - 1)]);
    n.min_after = min_cell * (t0[size_t(n.k + 1)] - t0[size_t(n.k)]);
    n.growth = std::max({max_growth, n.min_after / n.min_before, n.min_before / n.min_after});
    floating.push_back(&n);
  }
  hold_creases(floating, grids, options.max_turn, out.held);
  const std::vector<FloatingNode*> shared = floating;
  out.junction_before = junction_deviation(shared, grids);
  if (!options.floating) floating.clear();
  out.floating_nodes = int(floating.size());
  std::vector<detail::CutStrip> strips;
  if (options.floating) strips = detail::cut_strips(blocks, block_of_grid, grids, out.held);
  out.grids = std::move(grids);
  out.solves.resize(out.grids.size());

  std::vector<ControlFunctions> controls(out.grids.size());
  std::vector<char> changed(out.grids.size(), 1), solved(out.grids.size(), 0);
  double last_move = 0, previous_move = 0;
  for (int outer = 1; outer <= options.max_outer; ++outer) {
    out.outer_iterations = outer;
    if (!smooth_blocks(patch_of_grid, options.elliptic, controls, changed, solved, out)) return out;
    if ((floating.empty() && strips.empty()) ||
        (outer > 2 && settled(previous_move, last_move, options))) {
      out.moves_converged = true;
      break;
    }
    previous_move = last_move;
    last_move = detail::move_cuts(patch_of_grid, strips, options.elliptic, controls, solved,
                                  out.grids, changed, out.held);
    last_move = std::max(last_move, move_floating_nodes(floating, out.grids, changed));
    out.max_move = last_move;
    if (options.on_outer) options.on_outer(outer, last_move);
  }
  out.moving_cuts = int(strips.size());
  out.junction_after = junction_deviation(shared, out.grids);
  return out;
}

} // namespace sg::smooth
