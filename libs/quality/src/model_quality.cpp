#include "surfgrid/quality/model_quality.h"

#include "surfgrid/io/block_grids.h"
#include "surfgrid/quality/cell_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <utility>

namespace sg::quality {
namespace {

Vec3 node_point(const io::Grid& g, std::array<int, 2> ij) {
  return g.point(ij[0], ij[1]);
}

// The distance from side node k to the next node into the grid.
double first_spacing(const io::Grid& g, io::Side side, int k) {
  const auto ij = io::side_node(g, side, k), step = io::side_inward(side);
  return distance(node_point(g, ij), node_point(g, {ij[0] + step[0], ij[1] + step[1]}));
}

struct PairChecker {
  ModelQuality& m;
  void compare(const io::Grid& a, io::Side sa, int ka, const io::Grid& b, io::Side sb, int kb,
               const std::string& where) {
    const Vec3 p = node_point(a, io::side_node(a, sa, ka)),
               q = node_point(b, io::side_node(b, sb, kb));
    ++m.interface_nodes;
    if (!(p.x == q.x && p.y == q.y && p.z == q.z)) ++m.unmatched;
    m.max_gap = std::max(m.max_gap, distance(p, q));
    const double h = first_spacing(a, sa, ka), hd = first_spacing(b, sb, kb);
    const double lo = std::min(h, hd), hi = std::max(h, hd);
    if (lo > 0 && hi / lo > m.max_interface_jump) {
      m.max_interface_jump = hi / lo;
      m.worst_interface = where + " node " + std::to_string(ka);
    }
  }
};

using PointKey = std::array<uint64_t, 3>;
PointKey key_of(Vec3 p) {
  PointKey k;
  std::memcpy(&k[0], &p.x, 8), std::memcpy(&k[1], &p.y, 8), std::memcpy(&k[2], &p.z, 8);
  return k;
}
using EdgeKey = std::pair<PointKey, PointKey>;
EdgeKey edge_key(Vec3 a, Vec3 b) {
  PointKey ka = key_of(a), kb = key_of(b);
  if (kb < ka) std::swap(ka, kb);
  return {ka, kb};
}

// Boundary cell edges of every non-periodic, non-collapsed side, with how often each occurs.
struct BoundaryEdge {
  size_t grid;
  io::Side side;
  int k; // the edge from side node k to k+1
};

bool is_seam(const io::Grid& g, io::Side s) {
  return ((s == io::Side::imin || s == io::Side::imax) && g.periodic_i) ||
         ((s == io::Side::jmin || s == io::Side::jmax) && g.periodic_j);
}

void count_free_edges(const io::BlocksFile& blocks, const std::map<int, size_t>& grid_of,
                      const std::vector<const io::Grid*>& grids, ModelQuality& m) {
  std::map<EdgeKey, int> count;
  std::vector<std::pair<EdgeKey, BoundaryEdge>> edges;
  for (size_t g = 0; g < grids.size(); ++g)
    for (int s = 0; s < 4; ++s) {
      const io::Grid& grid = *grids[g];
      const io::Side side = io::Side(s);
      if (is_seam(grid, side)) continue;
      for (int k = 0; k + 1 < io::side_nodes(grid, side); ++k) {
        const Vec3 a = node_point(grid, io::side_node(grid, side, k)),
                   b = node_point(grid, io::side_node(grid, side, k + 1));
        if (distance(a, b) == 0) continue; // a collapsed side: a pole, no edge
        const EdgeKey key = edge_key(a, b);
        ++count[key];
        edges.push_back({key, {g, side, k}});
      }
    }
  // Free sides declared in the blocks file, and interfaces whose donor is not given.
  using Range = std::tuple<size_t, int, int, int>; // grid, side, begin, end
  std::vector<Range> declared, omitted;
  for (const io::BlockFreeSide& f : blocks.free_sides)
    if (auto it = grid_of.find(f.block); it != grid_of.end())
      declared.push_back({it->second, f.side, f.begin, f.end});
  for (const io::BlockInterface& f : blocks.interfaces) {
    const auto me = grid_of.find(f.block), donor = grid_of.find(f.donor);
    if (me != grid_of.end() && donor == grid_of.end())
      omitted.push_back({me->second, f.side, f.begin, f.end});
    if (donor != grid_of.end() && me == grid_of.end())
      omitted.push_back({donor->second, f.donor_side, std::min(f.donor_begin, f.donor_end),
                         std::max(f.donor_begin, f.donor_end)});
  }
  auto covered = [](const std::vector<Range>& ranges, const BoundaryEdge& e) {
    for (const auto& [g, s, begin, end] : ranges)
      if (g == e.grid && s == int(e.side) && begin <= e.k && e.k + 1 <= end) return true;
    return false;
  };
  for (const auto& [key, e] : edges) {
    if (count[key] > 1 || covered(declared, e)) continue;
    if (covered(omitted, e))
      ++m.open_by_omission;
    else
      ++m.undeclared_free_edges;
  }
}

double bounding_diagonal(const std::vector<const io::Grid*>& grids) {
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const io::Grid* g : grids)
    for (size_t k = 0; k < g->node_count(); ++k) {
      lo = {std::min(lo.x, g->x[k]), std::min(lo.y, g->y[k]), std::min(lo.z, g->z[k])};
      hi = {std::max(hi.x, g->x[k]), std::max(hi.y, g->y[k]), std::max(hi.z, g->z[k])};
    }
  return grids.empty() ? 0.0 : distance(lo, hi);
}

std::map<int, size_t> grid_of_block(const std::vector<const io::Block*>& of) {
  std::map<int, size_t> out;
  for (size_t g = 0; g < of.size(); ++g) out[of[g]->id] = g;
  return out;
}

// The cell beside side node k..k+1 of a side, and its direction (0: i, 1: j) across the side.
struct SideCell {
  int i, j, along;
};
SideCell side_cell(const io::Grid& g, io::Side side, int k) {
  const auto ij = io::side_node(g, side, k);
  const int along = side == io::Side::imin || side == io::Side::imax ? 0 : 1;
  return {std::min(ij[0], g.ni - 2), std::min(ij[1], g.nj - 2), along};
}

} // namespace

std::vector<std::vector<double>> interface_growth(const io::BlocksFile& blocks,
                                                  const std::vector<const io::Block*>& of,
                                                  const std::vector<const io::Grid*>& grids) {
  std::vector<std::vector<double>> growth(grids.size());
  for (size_t g = 0; g < grids.size(); ++g)
    growth[g].assign(size_t(grids[g]->ni - 1) * size_t(grids[g]->nj - 1), 1.0);
  const std::map<int, size_t> grid_of = grid_of_block(of);
  for (const io::BlockInterface& f : blocks.interfaces) {
    const auto me = grid_of.find(f.block), donor = grid_of.find(f.donor);
    if (me == grid_of.end() || donor == grid_of.end()) continue;
    const io::Grid &a = *grids[me->second], &b = *grids[donor->second];
    const int step = f.donor_end >= f.donor_begin ? 1 : -1;
    // Cell k of the range lies between nodes begin+k and begin+k+1, matched to the donor's
    // nodes donor_begin+step*k and the next one: the donor cell starts at the lower of the two.
    for (int k = 0; k < f.end - f.begin; ++k) {
      const int kb = f.donor_begin + step * k;
      const SideCell ca = side_cell(a, io::Side(f.side), f.begin + k),
                     cb = side_cell(b, io::Side(f.donor_side), std::min(kb, kb + step));
      const double ratio = larger_over_smaller(cell_size(a, ca.i, ca.j, ca.along),
                                               cell_size(b, cb.i, cb.j, cb.along));
      double &ra = growth[me->second][size_t(ca.i + (a.ni - 1) * ca.j)],
             &rb = growth[donor->second][size_t(cb.i + (b.ni - 1) * cb.j)];
      ra = std::max(ra, ratio), rb = std::max(rb, ratio);
    }
  }
  return growth;
}

ModelQuality model_quality(const io::BlocksFile& blocks, const std::vector<const io::Block*>& of,
                           const std::vector<const io::Grid*>& grids,
                           const std::vector<double>& grid_max_growth) {
  ModelQuality m;
  m.blocks = int(grids.size());
  m.skipped_faces = int(blocks.skipped.size());
  m.model_size = bounding_diagonal(grids);
  const std::map<int, size_t> grid_of = grid_of_block(of);
  PairChecker check{m};
  for (const io::BlockInterface& f : blocks.interfaces) {
    const auto me = grid_of.find(f.block), donor = grid_of.find(f.donor);
    if (me == grid_of.end() || donor == grid_of.end()) continue;
    const io::Grid &a = *grids[me->second], &b = *grids[donor->second];
    const int step = f.donor_end >= f.donor_begin ? 1 : -1;
    const std::string where = "block " + std::to_string(f.block) + " side " +
                              std::to_string(f.side) + " / block " + std::to_string(f.donor);
    for (int k = 0; k <= f.end - f.begin; ++k)
      check.compare(a, io::Side(f.side), f.begin + k, b, io::Side(f.donor_side),
                    f.donor_begin + step * k, where);
  }
  for (size_t g = 0; g < grids.size(); ++g) {
    const io::Grid& grid = *grids[g];
    const std::string where = "block " + std::to_string(of[g]->id) + " seam";
    if (grid.periodic_i)
      for (int k = 0; k < grid.nj; ++k)
        check.compare(grid, io::Side::imin, k, grid, io::Side::imax, k, where);
    if (grid.periodic_j)
      for (int k = 0; k < grid.ni; ++k)
        check.compare(grid, io::Side::jmin, k, grid, io::Side::jmax, k, where);
  }
  m.max_gap_relative = m.model_size > 0 ? m.max_gap / m.model_size : 0.0;
  count_free_edges(blocks, grid_of, grids, m);
  m.max_growth_ratio = 1;
  for (double g : grid_max_growth)
    if (std::isfinite(g)) m.max_growth_ratio = std::max(m.max_growth_ratio, g);
  return m;
}

bool model_figure(const ModelQuality& m, const std::string& name, double& value) {
  const std::pair<const char*, double> figures[] = {
      {"blocks", m.blocks},
      {"interface_nodes", double(m.interface_nodes)},
      {"unmatched", double(m.unmatched)},
      {"max_gap", m.max_gap},
      {"max_gap_relative", m.max_gap_relative},
      {"undeclared_free_edges", double(m.undeclared_free_edges)},
      {"open_by_omission", double(m.open_by_omission)},
      {"skipped_faces", double(m.skipped_faces)},
      {"max_interface_jump", m.max_interface_jump},
      {"max_growth_ratio", m.max_growth_ratio}};
  for (const auto& [n, v] : figures)
    if (name == n) {
      value = v;
      return true;
    }
  return false;
}

} // namespace sg::quality
