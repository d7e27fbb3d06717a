// Faces with one hole (docs/blocking.md "Faces with a hole"): four blocks around the hole or the
// O-grid; and disks (docs/blocking.md "Disks"): the butterfly.
#include "face_blocks.h"

#include "surfgrid/core/error.h"
#include "surfgrid/grid/face_region.h"
#include "surfgrid/nurbs/evaluate.h"

#include "edge_parameters.h"

#include <algorithm>
#include <array>
#include <limits>

namespace sg::block {

namespace {

struct LoopRuns {
  const io::Patch& patch;
  grid::OuterLoop loop; // uses counter-clockwise in (u,v)
  grid::UV start_uv(size_t k) const {
    const grid::OuterLoopUse& u = loop.uses[k];
    const Vec3 p = nurbs::curve_point(patch.loops[loop.loop].edges[u.use].pcurve, u.t_from);
    return {p.x, p.y};
  }
};

// The runs of a loop from vertex `first` on, counter-clockwise (ccw) or clockwise.
std::vector<SideRun> runs_from(const io::PatchFile& file, const LoopRuns& L, size_t first,
                               bool ccw) {
  std::vector<SideRun> runs;
  const size_t m = L.loop.uses.size();
  for (size_t q = 0; q < m; ++q) {
    // Clockwise from vertex `first`: the use ending there first, each run backwards.
    const size_t k = ccw ? (first + q) % m : (first + m - 1 - q) % m;
    const grid::OuterLoopUse& u = L.loop.uses[k];
    const io::EdgeUse& use = L.patch.loops[L.loop.loop].edges[u.use];
    const io::Edge& e = *file.find_edge(use.edge_id);
    const double a = pcurve_to_edge(e, use, ccw ? u.t_from : u.t_to);
    const double b = pcurve_to_edge(e, use, ccw ? u.t_to : u.t_from);
    runs.push_back({L.loop.loop, u.use, use.edge_id, a, b});
  }
  return runs;
}

// A point of a loop: use k (counter-clockwise order) at pcurve parameter t.
struct LoopPoint {
  size_t k = 0;
  double t = 0;
};

SideRun run_of(const io::PatchFile& file, const LoopRuns& L, size_t k, double t0, double t1) {
  const io::EdgeUse& use = L.patch.loops[L.loop.loop].edges[L.loop.uses[k].use];
  const io::Edge& e = *file.find_edge(use.edge_id);
  return {L.loop.loop, L.loop.uses[k].use, use.edge_id, pcurve_to_edge(e, use, t0),
          pcurve_to_edge(e, use, t1)};
}

// The runs from a to b counter-clockwise (a whole loop when a = b).
std::vector<SideRun> walk_ccw(const io::PatchFile& file, const LoopRuns& L, LoopPoint a,
                              LoopPoint b) {
  const size_t m = L.loop.uses.size();
  auto along = [&](size_t k, double t) { // position along use k, 0 at its start
    const grid::OuterLoopUse& u = L.loop.uses[k];
    return (t - u.t_from) / (u.t_to - u.t_from);
  };
  std::vector<SideRun> runs;
  if (a.k == b.k && along(b.k, b.t) > along(a.k, a.t)) {
    runs.push_back(run_of(file, L, a.k, a.t, b.t));
    return runs;
  }
  runs.push_back(run_of(file, L, a.k, a.t, L.loop.uses[a.k].t_to));
  for (size_t k = (a.k + 1) % m; k != b.k; k = (k + 1) % m)
    runs.push_back(run_of(file, L, k, L.loop.uses[k].t_from, L.loop.uses[k].t_to));
  runs.push_back(run_of(file, L, b.k, L.loop.uses[b.k].t_from, b.t));
  return runs;
}

std::vector<SideRun> reversed_runs(std::vector<SideRun> runs) {
  std::reverse(runs.begin(), runs.end());
  for (SideRun& r : runs) std::swap(r.a, r.b);
  return runs;
}

Vec3 loop_point(const LoopRuns& L, LoopPoint p) {
  const Vec3 uv =
      nurbs::curve_point(L.patch.loops[L.loop.loop].edges[L.loop.uses[p.k].use].pcurve, p.t);
  return nurbs::surface_point(L.patch.surface, uv.x, uv.y);
}

grid::UV run_uv_at(const io::PatchFile& file, const io::Patch& patch, const std::vector<Cut>& cuts,
                   const SideRun& r, bool at_end) {
  const double t = at_end ? r.b : r.a;
  if (r.loop < 0) {
    for (const Cut& c : cuts)
      if (c.id == r.edge)
        return {c.from.u + t * (c.to.u - c.from.u), c.from.v + t * (c.to.v - c.from.v)};
  }
  const io::EdgeUse& use = patch.loops[r.loop].edges[r.use];
  const Vec3 p =
      nurbs::curve_point(use.pcurve, edge_to_pcurve(*file.find_edge(use.edge_id), use, t));
  return {p.x, p.y};
}

// Make the block's (u,v) Jacobian positive: i mirrored (jmin, jmax reversed, imin and imax
// swapped) when the corners at (0,0), (ni-1,0), (0,nj-1) turn clockwise.
void orient(const io::PatchFile& file, const io::Patch& patch, const std::vector<Cut>& cuts,
            FaceBlock& fb) {
  auto& jmin = fb.runs[int(io::Side::jmin)];
  auto& imin = fb.runs[int(io::Side::imin)];
  const grid::UV a = run_uv_at(file, patch, cuts, jmin.front(), false);
  const grid::UV b = run_uv_at(file, patch, cuts, jmin.back(), true);
  const grid::UV d = run_uv_at(file, patch, cuts, imin.back(), true);
  if ((b.u - a.u) * (d.v - a.v) - (b.v - a.v) * (d.u - a.u) >= 0) return;
  fb.runs[int(io::Side::jmin)] = reversed_runs(fb.runs[int(io::Side::jmin)]);
  fb.runs[int(io::Side::jmax)] = reversed_runs(fb.runs[int(io::Side::jmax)]);
  std::swap(fb.runs[int(io::Side::imin)], fb.runs[int(io::Side::imax)]);
}

} // namespace

std::vector<FaceBlock> butterfly_face(const io::PatchFile& file, const io::Patch& patch,
                                      int& next_cut_id, std::vector<Cut>& cuts) {
  const std::string place = "patch " + std::to_string(patch.id);
  if (patch.loops.size() != 1) throw_bad_input("", place, "a butterfly needs one loop");
  const LoopRuns O{patch, grid::loop_counter_clockwise(patch, 0, &file)};
  for (const grid::OuterLoopUse& u : O.loop.uses)
    if (u.seam || u.degenerate)
      throw_bad_input("", place, "a disk with a seam or pole is not a butterfly");
  // Quarter points by 3D arc length along the loop (the first at its first vertex), and the
  // (u,v) centre of the loop's samples.
  constexpr int kSamples = 256;
  std::vector<LoopPoint> samples;
  std::vector<double> along = {0};
  grid::UV centre{0, 0};
  for (size_t k = 0; k < O.loop.uses.size(); ++k)
    for (int q = 0; q < kSamples; ++q) {
      const grid::OuterLoopUse& u = O.loop.uses[k];
      samples.push_back({k, u.t_from + (u.t_to - u.t_from) * q / kSamples});
    }
  for (size_t q = 0; q < samples.size(); ++q) {
    const Vec3 uv = nurbs::curve_point(
        patch.loops[O.loop.loop].edges[O.loop.uses[samples[q].k].use].pcurve, samples[q].t);
    centre.u += uv.x / samples.size(), centre.v += uv.y / samples.size();
    if (q > 0)
      along.push_back(along.back() +
                      distance(loop_point(O, samples[q]), loop_point(O, samples[q - 1])));
  }
  const double total =
      along.back() + distance(loop_point(O, samples.back()), loop_point(O, samples.front()));
  std::vector<LoopPoint> quarter = {samples.front()};
  for (int k = 1; k < 4; ++k) {
    size_t q = 0;
    while (q + 1 < samples.size() && along[q + 1] < k * total / 4) ++q;
    quarter.push_back(samples[q]);
  }
  auto loop_uv = [&](const LoopPoint& p) {
    const Vec3 uv =
        nurbs::curve_point(patch.loops[O.loop.loop].edges[O.loop.uses[p.k].use].pcurve, p.t);
    return grid::UV{uv.x, uv.y};
  };
  // The centre square's corners: half-way from the centre to the quarter points, in (u,v).
  std::array<grid::UV, 4> inner;
  for (int k = 0; k < 4; ++k) {
    const grid::UV p = loop_uv(quarter[size_t(k)]);
    inner[size_t(k)] = {centre.u + 0.5 * (p.u - centre.u), centre.v + 0.5 * (p.v - centre.v)};
  }
  auto make_cut = [&](grid::UV from, grid::UV to, const LoopPoint* on_loop) {
    Cut c;
    c.id = next_cut_id++;
    c.patch = &patch;
    c.from = from, c.to = to;
    if (on_loop) {
      const SideRun r = run_of(file, O, on_loop->k, on_loop->t, on_loop->t);
      c.end_edge = r.edge, c.end_t = r.a;
    }
    cuts.push_back(c);
    return c.id;
  };
  std::array<int, 4> spoke, rim;
  for (int k = 0; k < 4; ++k)
    spoke[size_t(k)] = make_cut(inner[size_t(k)], loop_uv(quarter[size_t(k)]), &quarter[size_t(k)]);
  for (int k = 0; k < 4; ++k)
    rim[size_t(k)] = make_cut(inner[size_t(k)], inner[size_t((k + 1) % 4)], nullptr);
  std::vector<FaceBlock> blocks;
  FaceBlock centre_block; // jmin rim 0, imax rim 1, jmax rim 2 reversed, imin rim 3 reversed
  centre_block.patch = &patch;
  centre_block.runs[int(io::Side::jmin)] = {{-1, -1, rim[0], 0.0, 1.0}};
  centre_block.runs[int(io::Side::imax)] = {{-1, -1, rim[1], 0.0, 1.0}};
  centre_block.runs[int(io::Side::jmax)] = {{-1, -1, rim[2], 1.0, 0.0}};
  centre_block.runs[int(io::Side::imin)] = {{-1, -1, rim[3], 1.0, 0.0}};
  blocks.push_back(centre_block);
  for (size_t k = 0; k < 4; ++k) {
    const size_t r = (k + 1) % 4;
    FaceBlock fb; // jmin the rim, jmax the loop, imin and imax the spokes
    fb.patch = &patch;
    fb.runs[int(io::Side::jmin)] = {{-1, -1, rim[k], 0.0, 1.0}};
    fb.runs[int(io::Side::jmax)] = walk_ccw(file, O, quarter[k], quarter[r]);
    fb.runs[int(io::Side::imin)] = {{-1, -1, spoke[k], 0.0, 1.0}};
    fb.runs[int(io::Side::imax)] = {{-1, -1, spoke[r], 0.0, 1.0}};
    blocks.push_back(fb);
  }
  for (FaceBlock& fb : blocks) orient(file, patch, cuts, fb);
  return blocks;
}

namespace {

// The outer loop and the one hole of a face; refused (naming `what`) otherwise.
std::pair<int, int> outer_and_hole(const io::Patch& patch, const std::string& what) {
  int outer = -1, hole = -1, holes = 0;
  for (int k = 0; k < int(patch.loops.size()); ++k)
    if (patch.loops[k].outer && outer < 0)
      outer = k;
    else
      hole = k, ++holes;
  if (outer < 0 || holes != 1)
    throw_bad_input("", "patch " + std::to_string(patch.id),
                    what + " needs one outer loop and one hole");
  return {outer, hole};
}

} // namespace

std::vector<FaceBlock> four_block_hole_face(const io::PatchFile& file, const io::Patch& patch,
                                            double corner_angle, int& next_cut_id,
                                            std::vector<Cut>& cuts) {
  const std::string place = "patch " + std::to_string(patch.id);
  const auto [outer, hole] = outer_and_hole(patch, "four blocks around a hole");
  const LoopRuns O{patch, grid::loop_counter_clockwise(patch, outer, &file)};
  const LoopRuns H{patch, grid::loop_counter_clockwise(patch, hole, &file)};
  std::vector<LoopPoint> corners;
  for (size_t k = 0; k < O.loop.uses.size(); ++k)
    if (O.loop.turn[k] > corner_angle) corners.push_back({k, O.loop.uses[k].t_from});
  if (corners.size() != 4 && O.loop.uses.size() == 4) { // four edges: their junctions (face_region)
    corners.clear();
    for (size_t k = 0; k < 4; ++k) corners.push_back({k, O.loop.uses[k].t_from});
  }
  if (corners.size() != 4)
    throw_bad_input("", place,
                    "four blocks around a hole need an outer loop of 4 corners (it has " +
                        std::to_string(corners.size()) + ")");
  // Each corner's nearest hole point (sampled, kRaySamples per use).
  std::vector<LoopPoint> feet;
  for (const LoopPoint& c : corners) {
    const Vec3 p = loop_point(O, c);
    LoopPoint best;
    double d_best = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < H.loop.uses.size(); ++k)
      for (int q = 0; q < 256; ++q) {
        const grid::OuterLoopUse& u = H.loop.uses[k];
        const LoopPoint h{k, u.t_from + (u.t_to - u.t_from) * q / 256.0};
        const double d = distance(loop_point(H, h), p);
        if (d < d_best) d_best = d, best = h;
      }
    feet.push_back(best);
  }
  std::vector<Cut> made;
  for (size_t q = 0; q < 4; ++q) {
    Cut c;
    c.id = next_cut_id++;
    c.patch = &patch;
    const Vec3 a =
        nurbs::curve_point(patch.loops[hole].edges[H.loop.uses[feet[q].k].use].pcurve, feet[q].t);
    const Vec3 b = nurbs::curve_point(
        patch.loops[outer].edges[O.loop.uses[corners[q].k].use].pcurve, corners[q].t);
    c.from = {a.x, a.y};
    c.to = {b.x, b.y};
    const SideRun hr = run_of(file, H, feet[q].k, feet[q].t, feet[q].t);
    const SideRun orr = run_of(file, O, corners[q].k, corners[q].t, corners[q].t);
    c.start_edge = hr.edge, c.start_t = hr.a;
    c.end_edge = orr.edge, c.end_t = orr.a;
    made.push_back(c);
  }
  for (const Cut& c : made) cuts.push_back(c);
  // i counter-clockwise about the hole (both loops are counter-clockwise in (u,v)) or clockwise,
  // whichever gives (d/di) x (d/dj) > 0 in (u,v) with j from the hole out along the cuts.
  const grid::UV di = [&] {
    const SideRun r = walk_ccw(file, H, feet[0], feet[1]).front();
    const io::EdgeUse& use = patch.loops[r.loop].edges[r.use];
    const io::Edge& e = *file.find_edge(use.edge_id);
    const double t0 = edge_to_pcurve(e, use, r.a), t1 = edge_to_pcurve(e, use, r.b);
    const Vec3 p = nurbs::curve_point(use.pcurve, t0 + 0.01 * (t1 - t0));
    return grid::UV{p.x - made[0].from.u, p.y - made[0].from.v};
  }();
  const grid::UV dj{made[0].to.u - made[0].from.u, made[0].to.v - made[0].from.v};
  const bool ccw = di.u * dj.v - di.v * dj.u > 0;
  std::vector<FaceBlock> blocks;
  for (size_t q = 0; q < 4; ++q) {
    const size_t r = (q + 1) % 4;
    FaceBlock fb;
    fb.patch = &patch;
    std::vector<SideRun> outer_runs = walk_ccw(file, O, corners[q], corners[r]);
    std::vector<SideRun> hole_runs = walk_ccw(file, H, feet[q], feet[r]);
    const Cut* first = &made[q];
    const Cut* last = &made[r];
    if (!ccw) {
      outer_runs = reversed_runs(outer_runs);
      hole_runs = reversed_runs(hole_runs);
      std::swap(first, last);
    }
    fb.runs[int(io::Side::jmax)] = outer_runs;
    fb.runs[int(io::Side::jmin)] = hole_runs;
    fb.runs[int(io::Side::imin)] = {{-1, -1, first->id, 0.0, 1.0}};
    fb.runs[int(io::Side::imax)] = {{-1, -1, last->id, 0.0, 1.0}};
    blocks.push_back(fb);
  }
  return blocks;
}

std::vector<FaceBlock> o_grid_face(const io::PatchFile& file, const io::Patch& patch,
                                   int& next_cut_id, std::vector<Cut>& cuts) {
  const std::string place = "patch " + std::to_string(patch.id);
  const auto [outer, hole] = outer_and_hole(patch, "an O-grid");
  const LoopRuns O{patch, grid::loop_counter_clockwise(patch, outer, &file)};
  const LoopRuns H{patch, grid::loop_counter_clockwise(patch, hole, &file)};
  for (const LoopRuns* L : {&O, &H})
    for (const grid::OuterLoopUse& u : L->loop.uses)
      if (u.seam || u.degenerate)
        throw_bad_input("", place, "a face with a hole and a seam or pole is not blocked");
  // The branch cut: the pair of hole and outer vertices nearest in 3D.
  size_t best_h = 0, best_o = 0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t h = 0; h < H.loop.uses.size(); ++h)
    for (size_t o = 0; o < O.loop.uses.size(); ++o) {
      const grid::UV a = H.start_uv(h), b = O.start_uv(o);
      const double d = distance(nurbs::surface_point(patch.surface, a.u, a.v),
                                nurbs::surface_point(patch.surface, b.u, b.v));
      if (d < best) best = d, best_h = h, best_o = o;
    }
  Cut c;
  c.id = next_cut_id++;
  c.patch = &patch;
  c.from = H.start_uv(best_h);
  c.to = O.start_uv(best_o);
  auto edge_at = [&](const LoopRuns& L, size_t k, int& edge, double& t) {
    const grid::OuterLoopUse& u = L.loop.uses[k];
    const io::EdgeUse& use = patch.loops[L.loop.loop].edges[u.use];
    edge = use.edge_id;
    t = pcurve_to_edge(*file.find_edge(edge), use, u.t_from);
  };
  edge_at(H, best_h, c.start_edge, c.start_t);
  edge_at(O, best_o, c.end_edge, c.end_t);
  cuts.push_back(c);
  // i runs around so that (d/di) x (d/dj) > 0 in (u,v), j from the hole out along the cut: with
  // j outward, i clockwise about the hole's centre. The hole's ccw order (as the hole is seen
  // from inside the face) runs clockwise about its centre.
  FaceBlock fb;
  fb.patch = &patch;
  fb.periodic_i = true;
  fb.runs[int(io::Side::jmin)] = runs_from(file, H, best_h, false);
  fb.runs[int(io::Side::jmax)] = runs_from(file, O, best_o, false);
  // Which way is clockwise about the hole: test the first hole run against the cut direction.
  {
    const SideRun& r = fb.runs[int(io::Side::jmin)].front();
    const io::EdgeUse& use = patch.loops[r.loop].edges[r.use];
    const io::Edge& e = *file.find_edge(use.edge_id);
    const double t0 = edge_to_pcurve(e, use, r.a), t1 = edge_to_pcurve(e, use, r.b);
    const Vec3 p = nurbs::curve_point(use.pcurve, t0 + 0.01 * (t1 - t0));
    const double di_u = p.x - c.from.u, di_v = p.y - c.from.v;
    const double dj_u = c.to.u - c.from.u, dj_v = c.to.v - c.from.v;
    if (di_u * dj_v - di_v * dj_u < 0) {
      fb.runs[int(io::Side::jmin)] = runs_from(file, H, best_h, true);
      fb.runs[int(io::Side::jmax)] = runs_from(file, O, best_o, true);
    }
  }
  fb.runs[int(io::Side::imin)] = {{-1, -1, c.id, 0.0, 1.0}};
  fb.runs[int(io::Side::imax)] = {{-1, -1, c.id, 0.0, 1.0}};
  return {fb};
}

} // namespace sg::block
