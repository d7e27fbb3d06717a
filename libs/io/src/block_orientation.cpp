#include "surfgrid/io/block_orientation.h"

#include <deque>
#include <map>

namespace sg::io {
namespace {

// The direction, in increasing side index, of a side on the counter-clockwise boundary.
int boundary_sense(Side side) {
  return side == Side::jmin || side == Side::imax ? 1 : -1;
}

// 1/3 sum over cells of centroid . area vector: the volume a closed surface encloses, positive
// when i x j points out.
double enclosed_volume(const Grid& g, bool turned) {
  double volume = 0;
  for (int j = 0; j + 1 < g.nj; ++j)
    for (int i = 0; i + 1 < g.ni; ++i) {
      const Vec3 p0 = g.point(i, j), p1 = g.point(i + 1, j), p2 = g.point(i + 1, j + 1),
                 p3 = g.point(i, j + 1);
      const Vec3 area = 0.5 * cross(p2 - p0, p3 - p1);
      volume += dot(0.25 * (p0 + p1 + p2 + p3), area) / 3;
    }
  return turned ? -volume : volume;
}

} // namespace

BlockTurns orient_blocks(const BlocksFile& blocks, const std::vector<const Block*>& of,
                         const std::vector<const Grid*>& grids) {
  std::map<int, size_t> grid_of_block;
  for (size_t k = 0; k < of.size(); ++k) grid_of_block[of[k]->id] = k;
  // Neighbours: (other grid, whether the two must differ in their turn).
  std::vector<std::vector<std::pair<size_t, bool>>> next(grids.size());
  for (const BlockInterface& f : blocks.interfaces) {
    const auto a = grid_of_block.find(f.block), b = grid_of_block.find(f.donor);
    if (a == grid_of_block.end() || b == grid_of_block.end() || a->second == b->second) continue;
    const int along = f.donor_end > f.donor_begin ? 1 : -1;
    const bool differ =
        boundary_sense(Side(f.side)) * boundary_sense(Side(f.donor_side)) * along == 1;
    next[a->second].push_back({b->second, differ});
    next[b->second].push_back({a->second, differ});
  }
  BlockTurns out;
  out.turn.assign(grids.size(), false);
  std::vector<int> component(grids.size(), -1);
  int components = 0;
  for (size_t root = 0; root < grids.size(); ++root) {
    if (component[root] >= 0) continue;
    const int c = components++;
    std::vector<size_t> members;
    std::deque<size_t> queue = {root};
    component[root] = c;
    while (!queue.empty()) {
      const size_t k = queue.front();
      queue.pop_front();
      members.push_back(k);
      for (const auto& [n, differ] : next[k]) {
        const bool wanted = out.turn[k] != differ;
        if (component[n] < 0) {
          component[n] = c, out.turn[n] = wanted;
          queue.push_back(n);
        } else if (out.turn[n] != wanted) {
          ++out.conflicts;
        }
      }
    }
    double volume = 0;
    for (size_t k : members) volume += enclosed_volume(*grids[k], out.turn[k]);
    if (volume < 0)
      for (size_t k : members) out.turn[k] = !out.turn[k];
  }
  out.conflicts /= 2; // each conflicting interface is seen from both of its blocks
  return out;
}

Grid reversed_in_i(const Grid& g) {
  Grid r;
  r.ni = g.ni, r.nj = g.nj;
  r.patch_id = g.patch_id, r.patch_hash = g.patch_hash;
  r.periodic_i = g.periodic_i, r.periodic_j = g.periodic_j;
  r.units = g.units;
  const size_t n = g.node_count();
  r.u.resize(n), r.v.resize(n), r.x.resize(n), r.y.resize(n), r.z.resize(n);
  for (int j = 0; j < g.nj; ++j)
    for (int i = 0; i < g.ni; ++i) {
      const size_t to = size_t(r.index(i, j)), from = size_t(g.index(g.ni - 1 - i, j));
      r.u[to] = g.u[from], r.v[to] = g.v[from];
      r.x[to] = g.x[from], r.y[to] = g.y[from], r.z[to] = g.z[from];
    }
  return r;
}

} // namespace sg::io
