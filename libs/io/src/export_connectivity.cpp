#include "surfgrid/io/export_connectivity.h"

#include "surfgrid/io/block_grids.h"

#include <map>

namespace sg::io {
namespace {

std::string edge_name(int edge) {
  return "edge" + std::to_string(edge);
}

// The export block of every block id; refuses grids that are not this file's blocks.
std::map<int, size_t> index_by_block(const BlocksFile& blocks, const std::string& blocks_path,
                                     const std::string& blocks_hash,
                                     const std::vector<ExportBlock>& exported) {
  std::vector<const Grid*> grids;
  std::vector<std::string> names;
  for (const ExportBlock& e : exported) grids.push_back(e.grid), names.push_back(e.name);
  const auto of = blocks_of_grids(blocks, blocks_path, blocks_hash, grids, names);
  std::map<int, size_t> index;
  for (size_t k = 0; k < of.size(); ++k) index[of[k]->id] = k;
  return index;
}

// Every node of the side at the same point, to the bit.
bool collapsed(const Grid& g, Side s) {
  const auto first = side_node(g, s, 0);
  const Vec3 p = g.point(first[0], first[1]);
  for (int k = 1; k < side_nodes(g, s); ++k) {
    const auto ij = side_node(g, s, k);
    const Vec3 q = g.point(ij[0], ij[1]);
    if (!(p.x == q.x && p.y == q.y && p.z == q.z)) return false;
  }
  return true;
}

// `self`: the block's own index in the export, the donor of its seam.
void add_seams_and_poles(const BlocksFile& blocks, const Block& b, size_t self, ExportBlock& out) {
  const Grid& g = *out.grid;
  if (b.periodic_i) {
    out.interfaces.push_back({"seam", {Side::imin, 0, g.nj - 1}, self, {Side::imax, 0, g.nj - 1}});
    out.interfaces.push_back({"seam", {Side::imax, 0, g.nj - 1}, self, {Side::imin, 0, g.nj - 1}});
  }
  if (b.periodic_j) {
    out.interfaces.push_back({"seam", {Side::jmin, 0, g.ni - 1}, self, {Side::jmax, 0, g.ni - 1}});
    out.interfaces.push_back({"seam", {Side::jmax, 0, g.ni - 1}, self, {Side::jmin, 0, g.ni - 1}});
  }
  for (int s = 0; s < 4; ++s) {
    const BlockSide& side = b.sides[size_t(s)];
    int pole = side.kind == BlockSideKind::point ? side.vertex : 0;
    // A degenerate CAD edge (the nose of a body of revolution): all its nodes at one point.
    if (!pole && collapsed(g, Side(s)) && !side.segments.empty())
      if (const BlockEdge* e = blocks.find_edge(side.segments.front().edge)) pole = e->start_vertex;
    if (pole)
      out.boundaries.push_back(
          {"pole" + std::to_string(pole), {Side(s), 0, side_nodes(g, Side(s)) - 1}});
  }
}

} // namespace

void add_block_connectivity(const BlocksFile& blocks, const std::string& blocks_path,
                            const std::string& blocks_hash, std::vector<ExportBlock>& exported) {
  const std::map<int, size_t> index = index_by_block(blocks, blocks_path, blocks_hash, exported);
  for (const auto& [block_id, k] : index)
    add_seams_and_poles(blocks, *blocks.find_block(block_id), k, exported[k]);
  for (const BlockInterface& f : blocks.interfaces) {
    const auto me = index.find(f.block), donor = index.find(f.donor);
    const SideRange mine{Side(f.side), f.begin, f.end};
    const SideRange theirs{Side(f.donor_side), f.donor_begin, f.donor_end};
    if (me != index.end() && donor != index.end()) {
      exported[me->second].interfaces.push_back({edge_name(f.edge), mine, donor->second, theirs});
      // The donor's view: its range ascending, paired with ours in the same node order.
      const bool backwards = theirs.begin > theirs.end;
      const SideRange donor_range{theirs.side, std::min(theirs.begin, theirs.end),
                                  std::max(theirs.begin, theirs.end)};
      const SideRange back{mine.side, backwards ? mine.end : mine.begin,
                           backwards ? mine.begin : mine.end};
      exported[donor->second].interfaces.push_back(
          {edge_name(f.edge), donor_range, me->second, back});
    } else if (me != index.end()) {
      exported[me->second].boundaries.push_back({edge_name(f.edge), mine});
    } else if (donor != index.end()) {
      exported[donor->second].boundaries.push_back(
          {edge_name(f.edge),
           {theirs.side, std::min(theirs.begin, theirs.end), std::max(theirs.begin, theirs.end)}});
    }
  }
  for (const BlockFreeSide& s : blocks.free_sides) {
    const auto me = index.find(s.block);
    if (me != index.end())
      exported[me->second].boundaries.push_back(
          {edge_name(s.edge), {Side(s.side), s.begin, s.end}});
  }
}

} // namespace sg::io
