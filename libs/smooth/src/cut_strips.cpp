#include "cut_strips.h"

#include "surfgrid/io/block_grids.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace sg::smooth::detail {

namespace {

using Step = std::array<int, 2>;

int cross(Step a, Step b) {
  return a[0] * b[1] - a[1] * b[0];
}
Step operator-(Step a) {
  return {-a[0], -a[1]};
}
Step scaled(Step a, int s) {
  return {s * a[0], s * a[1]};
}

// The unit index step along a side, in increasing side node order (block_grids.h).
Step side_step(io::Side s) {
  return s == io::Side::imin || s == io::Side::imax ? Step{0, 1} : Step{1, 0};
}

// Cells across the block from the side to the opposite one.
int depth(const io::Grid& g, io::Side s) {
  return (s == io::Side::imin || s == io::Side::imax ? g.ni : g.nj) - 1;
}

int node_at(const io::Grid& g, io::Side s, int k, Step in, int d) {
  const std::array<int, 2> ij = io::side_node(g, s, k);
  return g.index(ij[0] + d * in[0], ij[1] + d * in[1]);
}

// The control functions of a block node in the strip's axes (see StripPart).
std::array<double, 2> strip_controls(const StripPart& part, const ControlFunctions& c, int node) {
  if (c.control_p.empty()) return {0, 0}; // a block without interior nodes has none
  const auto along = [&](Step s) {
    return s[0] != 0 ? s[0] * c.control_p[size_t(node)] : s[1] * c.control_q[size_t(node)];
  };
  return {along(part.along), along(part.across)};
}

// The strip's grid, from the blocks' current nodes.
io::Grid strip_grid(const CutStrip& s, const std::vector<io::Grid>& grids) {
  const io::Grid& a = grids[size_t(s.a.grid)];
  io::Grid g;
  g.patch_id = a.patch_id, g.patch_hash = a.patch_hash, g.units = a.units;
  g.resize(s.ni, s.nj);
  for (size_t k = 0; k < g.node_count(); ++k) {
    const io::Grid& from = grids[size_t(s.grid_of[k])];
    const size_t n = size_t(s.node_of[k]);
    g.u[k] = from.u[n], g.v[k] = from.v[n], g.x[k] = from.x[n], g.y[k] = from.y[n],
    g.z[k] = from.z[n];
  }
  return g;
}

// The strip's control functions: the blocks' where they solve the same nodes (so both solve one
// system); on the cut, where the blocks hold 0 (their sides), the mean of the rows beside it.
void strip_control_functions(const CutStrip& s, const std::vector<ControlFunctions>& controls,
                             EllipticOptions& opt) {
  opt.given_p.assign(size_t(s.ni * s.nj), 0), opt.given_q.assign(size_t(s.ni * s.nj), 0);
  const auto at = [&](size_t k) {
    const StripPart& part = s.grid_of[k] == s.a.grid ? s.a : s.b;
    return strip_controls(part, controls[size_t(part.grid)], s.node_of[k]);
  };
  for (size_t k = 0; k < opt.given_p.size(); ++k) {
    std::array<double, 2> pq = at(k);
    if (int(k) / s.ni == s.middle) {
      const std::array<double, 2> below = at(k - size_t(s.ni)), above = at(k + size_t(s.ni));
      pq = {0.5 * (below[0] + above[0]), 0.5 * (below[1] + above[1])};
    }
    opt.given_p[k] = pq[0], opt.given_q[k] = pq[1];
  }
}

// Puts the solved strip's middle row into both grids; returns the largest move over the local
// spacing on the cut.
double put_middle_row(const CutStrip& s, const io::Grid& solved, std::vector<io::Grid>& grids,
                      std::vector<char>& changed) {
  io::Grid &a = grids[size_t(s.a.grid)], &b = grids[size_t(s.b.grid)];
  const auto cut_node = [&](int c) { return s.node_of[size_t(solved.index(c, s.middle))]; };
  double largest = 0;
  bool moved = false;
  std::vector<Vec3> old(size_t(s.ni));
  for (int c = 0; c < s.ni; ++c) old[size_t(c)] = a.point_at(cut_node(c));
  for (int c = 1; c + 1 < s.ni; ++c) {
    const size_t k = size_t(solved.index(c, s.middle));
    const size_t na = size_t(cut_node(c)), nb = size_t(s.node_b[size_t(c)]);
    const Vec3 now = solved.point_at(int(k));
    const double spacing = std::min(norm(old[size_t(c)] - old[size_t(c - 1)]),
                                    norm(old[size_t(c + 1)] - old[size_t(c)]));
    largest = std::max(largest, norm(now - old[size_t(c)]) / spacing);
    moved = moved || a.u[na] != solved.u[k] || a.v[na] != solved.v[k];
    for (io::Grid* g : {&a, &b}) {
      const size_t n = g == &a ? na : nb;
      g->u[n] = solved.u[k], g->v[n] = solved.v[k];
      g->x[n] = solved.x[k], g->y[n] = solved.y[k], g->z[n] = solved.z[k];
    }
  }
  if (moved) changed[size_t(s.a.grid)] = changed[size_t(s.b.grid)] = 1;
  return largest;
}

// The strip of one interface on a cut, or a sentence why the cut stays held.
bool make_strip(const io::BlockInterface& f, int ga, int gb, const std::vector<io::Grid>& grids,
                CutStrip& s, std::string& why) {
  const io::Grid &a = grids[size_t(ga)], &b = grids[size_t(gb)];
  const io::Side sa = io::Side(f.side), sb = io::Side(f.donor_side);
  const Step in_a = io::side_inward(sa), in_b = io::side_inward(sb);
  s.edge = f.edge, s.ni = f.end - f.begin + 1;
  // The strip's +xi runs along side sa (or against it) so that (xi, eta) keeps block a's
  // orientation in (u,v): the fold check wants positive Jacobians.
  const int flip = cross(side_step(sa), -in_a) > 0 ? 1 : -1;
  const int donor_step = f.reversed ? -1 : 1;
  s.a = {ga, scaled(side_step(sa), flip), -in_a};
  s.b = {gb, scaled(side_step(sb), flip * donor_step), in_b};
  if (cross(s.b.along, s.b.across) <= 0) {
    why = "the two blocks' indices turn opposite ways across it (one grid is mirrored)";
    return false;
  }
  const int ma = std::max(1, depth(a, sa) / 2), mb = std::max(1, depth(b, sb) / 2);
  s.nj = ma + mb + 1, s.middle = ma;
  s.grid_of.assign(size_t(s.ni * s.nj), ga), s.node_of.assign(size_t(s.ni * s.nj), 0);
  s.node_b.assign(size_t(s.ni), 0);
  for (int c = 0; c < s.ni; ++c) {
    const int along = flip > 0 ? c : s.ni - 1 - c; // offset from f.begin
    const int ka = f.begin + along, kb = f.donor_begin + donor_step * along;
    s.node_b[size_t(c)] = node_at(b, sb, kb, in_b, 0);
    for (int r = 0; r < s.nj; ++r) {
      const size_t k = size_t(c + s.ni * r);
      if (r <= ma) {
        s.node_of[k] = node_at(a, sa, ka, in_a, ma - r);
      } else {
        s.grid_of[k] = gb;
        s.node_of[k] = node_at(b, sb, kb, in_b, r - ma);
      }
    }
  }
  return true;
}

} // namespace

std::vector<CutStrip> cut_strips(const io::BlocksFile& blocks,
                                 const std::vector<const io::Block*>& block_of_grid,
                                 const std::vector<io::Grid>& grids,
                                 std::vector<std::string>& held) {
  std::map<int, int> grid_of_block;
  for (size_t g = 0; g < block_of_grid.size(); ++g) grid_of_block[block_of_grid[g]->id] = int(g);
  std::vector<CutStrip> strips;
  for (const io::BlockInterface& f : blocks.interfaces) {
    const io::BlockEdge* edge = blocks.find_edge(f.edge);
    const auto a = grid_of_block.find(f.block), b = grid_of_block.find(f.donor);
    if (!edge || !edge->cut || a == grid_of_block.end() || b == grid_of_block.end()) continue;
    if (f.block == f.donor || f.end - f.begin < 2) continue; // a seam; no node inside
    CutStrip s;
    std::string why;
    if (make_strip(f, a->second, b->second, grids, s, why))
      strips.push_back(std::move(s));
    else
      held.push_back("edge " + std::to_string(f.edge) + " (a cut inside patch " +
                     std::to_string(edge->cut_patch) + "): " + why + ": held");
  }
  return strips;
}

double move_cuts(const std::vector<const io::Patch*>& patch_of_grid, std::vector<CutStrip>& strips,
                 const EllipticOptions& elliptic, const std::vector<ControlFunctions>& controls,
                 const std::vector<char>& solved, std::vector<io::Grid>& grids,
                 std::vector<char>& changed, std::vector<std::string>& held) {
  double largest = 0;
  for (size_t k = 0; k < strips.size();) {
    const CutStrip& s = strips[k];
    if (!solved[size_t(s.a.grid)] && !solved[size_t(s.b.grid)]) {
      ++k;
      continue;
    }
    EllipticOptions opt = elliptic;
    opt.boundary = BoundaryConditions{}; // the strip's border: the blocks' nodes, held
    opt.on_iteration = nullptr;
    strip_control_functions(s, controls, opt);
    const io::Grid start = strip_grid(s, grids);
    const EllipticResult r = elliptic_smooth(*patch_of_grid[size_t(s.a.grid)], start, opt);
    if (!r.ok()) {
      held.push_back(
          "edge " + std::to_string(s.edge) + " (a cut): the strip across it did not smooth (" +
          (r.fold.folded ? r.fold.describe() : stop_reason_name(r.stop)) + "): held from there on");
      strips.erase(strips.begin() + std::ptrdiff_t(k));
      continue;
    }
    largest = std::max(largest, put_middle_row(s, r.grid, grids, changed));
    ++k;
  }
  return largest;
}

} // namespace sg::smooth::detail
