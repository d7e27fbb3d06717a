// Faces with holes (docs/blocking.md "Faces with holes"): a box around each hole and blocks
// around the boxes, or pieces of one hole with four blocks around it, or the O-grid; and disks
// (docs/blocking.md "Disks"): the butterfly.
#include "face_blocks.h"

#include "surfgrid/core/error.h"
#include "surfgrid/core/numbers.h"
#include "surfgrid/grid/face_region.h"
#include "surfgrid/nurbs/evaluate.h"

#include "edge_parameters.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

namespace sg::block {

namespace {

// Samples per use of a butterfly's loop for its arc-length quarter points.
constexpr size_t kLoopSamples = 256;

// A loop counter-clockwise in (u,v). For a piece of a face (a face with several holes cut into
// pieces), `patch` is the piece and `origin` maps each use of its loop to the face's run it came
// from (a cut: loop -1); otherwise `patch` is the face itself.
struct LoopRuns {
  LoopRuns(const io::Patch& p, grid::OuterLoop l) : patch(p), loop(std::move(l)) {}
  LoopRuns(const io::Patch& piece, grid::OuterLoop l, const io::Patch& of,
           std::vector<PieceRun> from, const std::vector<Cut>& all_cuts)
      : patch(piece), loop(std::move(l)), face(&of), origin(std::move(from)), cuts(&all_cuts) {}
  const io::Patch& patch;
  grid::OuterLoop loop; // uses counter-clockwise in (u,v)
  const io::Patch* face = nullptr;
  std::vector<PieceRun> origin;
  const std::vector<Cut>* cuts = nullptr;
  const io::Patch& face_patch() const { return face ? *face : patch; }
  grid::UV start_uv(size_t k) const {
    const grid::OuterLoopUse& u = loop.uses[k];
    const Vec3 p = nurbs::curve_point(patch.loops[loop.loop].edges[u.use].pcurve, u.t_from);
    return {p.x, p.y};
  }
};

// The run of use k (counter-clockwise order) between pcurve parameters t0 and t1, in the face's
// own loops and edge parameters.
SideRun run_of(const io::PatchFile& file, const LoopRuns& L, size_t k, double t0, double t1) {
  int loop = L.loop.loop, use_index = L.loop.uses[k].use;
  if (!L.origin.empty()) {
    const PieceRun& o = L.origin[size_t(use_index)];
    if (o.loop < 0) return {-1, -1, (*L.cuts)[size_t(o.use)].id, t0, t1};
    loop = o.loop, use_index = o.use;
  }
  const io::EdgeUse& use = L.face_patch().loops[size_t(loop)].edges[size_t(use_index)];
  const io::Edge& e = *file.find_edge(use.edge_id);
  return {loop, use_index, use.edge_id, pcurve_to_edge(e, use, t0), pcurve_to_edge(e, use, t1)};
}

// The runs of a loop from vertex `first` on, counter-clockwise (ccw) or clockwise.
std::vector<SideRun> runs_from(const io::PatchFile& file, const LoopRuns& L, size_t first,
                               bool ccw) {
  std::vector<SideRun> runs;
  const size_t m = L.loop.uses.size();
  for (size_t q = 0; q < m; ++q) {
    // Clockwise from vertex `first`: the use ending there first, each run backwards.
    const size_t k = ccw ? (first + q) % m : (first + m - 1 - q) % m;
    const grid::OuterLoopUse& u = L.loop.uses[k];
    runs.push_back(run_of(file, L, k, ccw ? u.t_from : u.t_to, ccw ? u.t_to : u.t_from));
  }
  return runs;
}

// A point of a loop: use k (counter-clockwise order) at pcurve parameter t.
struct LoopPoint {
  size_t k = 0;
  double t = 0;
};

// A stretch of use k between pcurve parameters t0 -> t1.
struct UseStretch {
  size_t k = 0;
  double t0 = 0, t1 = 0;
};

// The stretches from a to b counter-clockwise (a whole loop when a = b).
std::vector<UseStretch> stretches_ccw(const grid::OuterLoop& loop, LoopPoint a, LoopPoint b) {
  const size_t m = loop.uses.size();
  auto along = [&](size_t k, double t) { // position along use k, 0 at its start
    const grid::OuterLoopUse& u = loop.uses[k];
    return (t - u.t_from) / (u.t_to - u.t_from);
  };
  if (a.k == b.k && along(b.k, b.t) > along(a.k, a.t)) return {{a.k, a.t, b.t}};
  std::vector<UseStretch> out = {{a.k, a.t, loop.uses[a.k].t_to}};
  for (size_t k = (a.k + 1) % m; k != b.k; k = (k + 1) % m)
    out.push_back({k, loop.uses[k].t_from, loop.uses[k].t_to});
  out.push_back({b.k, loop.uses[b.k].t_from, b.t});
  return out;
}

// The runs from a to b counter-clockwise (a whole loop when a = b).
std::vector<SideRun> walk_ccw(const io::PatchFile& file, const LoopRuns& L, LoopPoint a,
                              LoopPoint b) {
  std::vector<SideRun> runs;
  for (const UseStretch& s : stretches_ccw(L.loop, a, b))
    runs.push_back(run_of(file, L, s.k, s.t0, s.t1));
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

// Sample q of a loop, or the vertex sample (the first of a use) within `snap` of it along the
// loop (a quarter point 0.046 mm from a vertex left a piece of one 0.046 mm cell beside 11.6 mm
// ones on exhaust.stp's face 3). `along`: arc length at each sample, kLoopSamples per use.
size_t snapped_to_vertex(const std::vector<double>& along, double total, size_t q, double snap) {
  const size_t n = along.size();
  const size_t before = q - q % kLoopSamples, after = (before + kLoopSamples) % n;
  const double to_before = along[q] - along[before],
               to_after = (after == 0 ? total : along[after]) - along[q];
  if (to_before <= to_after && to_before < snap && before != 0) return before;
  if (to_after < snap && after != 0) return after;
  return q;
}

} // namespace

std::vector<FaceBlock> butterfly_face(const io::PatchFile& file, const io::Patch& patch,
                                      double snap, int& next_cut_id, std::vector<Cut>& cuts) {
  const std::string place = "patch " + std::to_string(patch.id);
  if (patch.loops.size() != 1) throw_bad_input("", place, "a butterfly needs one loop");
  const LoopRuns O{patch, grid::loop_counter_clockwise(patch, 0, &file)};
  for (const grid::OuterLoopUse& u : O.loop.uses)
    if (u.seam || u.degenerate)
      throw_bad_input("", place, "a disk with a seam or pole is not a butterfly");
  // Quarter points by 3D arc length along the loop (the first at its first vertex), and the
  // (u,v) centre of the loop's samples.
  constexpr int kSamples = int(kLoopSamples);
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
    quarter.push_back(samples[snapped_to_vertex(along, total, q, std::min(snap, total / 16))]);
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

namespace {

// 3D length of a loop between two of its vertices, counter-clockwise (kLengthSamples per use).
constexpr int kLengthSamples = 32;
double loop_length(const LoopRuns& L, size_t from, size_t to) {
  double length = 0;
  for (size_t k = from; k != to; k = (k + 1) % L.loop.uses.size()) {
    const grid::OuterLoopUse& u = L.loop.uses[k];
    Vec3 previous = loop_point(L, {k, u.t_from});
    for (int q = 1; q <= kLengthSamples; ++q) {
      const Vec3 p = loop_point(L, {k, u.t_from + (u.t_to - u.t_from) * q / kLengthSamples});
      length += distance(p, previous);
      previous = p;
    }
  }
  return length;
}

// The shortest of the sides between consecutive corners (vertex indices, sorted) in 3D.
double shortest_side(const LoopRuns& O, const std::vector<size_t>& corners) {
  double shortest = std::numeric_limits<double>::infinity();
  for (size_t q = 0; q < corners.size(); ++q)
    shortest = std::min(shortest, loop_length(O, corners[q], corners[(q + 1) % corners.size()]));
  return shortest;
}

// The outer loop's four block corners: its junctions beyond corner_angle (its four junctions
// when it has four edges). With `fill` (a piece of a face with several holes, whose cut ends are
// its only sharp corners where the face's corners are rounded), fewer corners are completed by
// the junctions that make the shortest side longest (a rounded plate's end: the ends of its
// arcs on the long sides). Empty when there are not four.
std::vector<LoopPoint> outer_corners(const LoopRuns& O, double corner_angle, bool fill) {
  const size_t m = O.loop.uses.size();
  std::vector<size_t> taken;
  for (size_t k = 0; k < m; ++k)
    if (O.loop.turn[k] > corner_angle) taken.push_back(k);
  if (taken.size() != 4 && m == 4) taken = {0, 1, 2, 3}; // four edges: their junctions
  if (fill && !taken.empty() && taken.size() < 4 && m >= 4) {
    // Every choice of the missing corners among the other junctions (m is small).
    std::vector<size_t> best = taken;
    double best_side = -1;
    for (unsigned mask = 0; mask < (1u << m); ++mask) {
      std::vector<size_t> c;
      for (size_t k = 0; k < m; ++k)
        if ((mask >> k & 1u) || std::count(taken.begin(), taken.end(), k)) c.push_back(k);
      if (c.size() != 4 ||
          std::any_of(taken.begin(), taken.end(), [&](size_t t) { return mask >> t & 1u; }))
        continue;
      const double side = shortest_side(O, c);
      if (side > best_side) best_side = side, best = c;
    }
    taken = best;
  }
  std::sort(taken.begin(), taken.end());
  std::vector<LoopPoint> corners;
  for (size_t k : taken) corners.push_back({k, O.loop.uses[k].t_from});
  if (corners.size() != 4) corners.clear();
  return corners;
}

// The run at a vertex of a loop, with a CAD edge where one meets there (a corner where a piece's
// cut starts is the end of the CAD edge before it, the cut's own CAD end point).
SideRun cad_run_at(const io::PatchFile& file, const LoopRuns& L, LoopPoint p) {
  const SideRun r = run_of(file, L, p.k, p.t, p.t);
  const size_t m = L.loop.uses.size();
  if (r.loop >= 0 || p.t != L.loop.uses[p.k].t_from) return r;
  const size_t k = (p.k + m - 1) % m;
  return run_of(file, L, k, L.loop.uses[k].t_to, L.loop.uses[k].t_to);
}

grid::UV loop_uv(const LoopRuns& L, LoopPoint p) {
  const Vec3 uv =
      nurbs::curve_point(L.patch.loops[L.loop.loop].edges[L.loop.uses[p.k].use].pcurve, p.t);
  return {uv.x, uv.y};
}

// A hole of four edges (a slot: two lines, two half circles): the cuts from the four corners
// end at its vertices, each corner's nearest, when those are four and in the corners' order;
// otherwise the nearest points `feet` stay. (Nearest points put the slot's half circles in the
// blocks along its sides, whose TFI then folds with one cell across.)
std::vector<LoopPoint> vertex_feet_of(const LoopRuns& O, const LoopRuns& H,
                                      const std::vector<LoopPoint>& corners,
                                      const std::vector<LoopPoint>& feet) {
  std::vector<size_t> k_of;
  for (const LoopPoint& c : corners) {
    size_t best = 0;
    for (size_t k = 1; k < 4; ++k)
      if (distance(loop_point(H, {k, H.loop.uses[k].t_from}), loop_point(O, c)) <
          distance(loop_point(H, {best, H.loop.uses[best].t_from}), loop_point(O, c)))
        best = k;
    k_of.push_back(best);
  }
  for (const size_t step : {size_t(1), size_t(3)}) {
    bool cyclic = true;
    for (size_t q = 1; q < 4; ++q) cyclic = cyclic && k_of[q] == (k_of[q - 1] + step) % 4;
    if (!cyclic) continue;
    std::vector<LoopPoint> out;
    for (size_t k : k_of) out.push_back({k, H.loop.uses[k].t_from});
    return out;
  }
  return feet;
}

// Four blocks between an outer loop O and a hole H (docs/blocking.md "Faces with holes").
std::vector<FaceBlock> four_blocks_around(const io::PatchFile& file, const LoopRuns& O,
                                          const LoopRuns& H, double corner_angle, bool fill,
                                          bool vertex_feet, int& next_cut_id,
                                          std::vector<Cut>& cuts) {
  const io::Patch& face = O.face_patch();
  const std::vector<LoopPoint> corners = outer_corners(O, corner_angle, fill);
  if (corners.empty())
    throw_bad_input("", "patch " + std::to_string(face.id),
                    "four blocks around a hole need an outer loop of 4 corners");
  // Each corner's nearest hole point (sampled, 256 per use).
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
  if (vertex_feet && H.loop.uses.size() == 4) feet = vertex_feet_of(O, H, corners, feet);
  std::vector<Cut> made;
  for (size_t q = 0; q < 4; ++q) {
    Cut c;
    c.id = next_cut_id++;
    c.patch = &face;
    c.from = loop_uv(H, feet[q]);
    c.to = loop_uv(O, corners[q]);
    const SideRun hr = cad_run_at(file, H, feet[q]);
    const SideRun orr = cad_run_at(file, O, corners[q]);
    c.start_edge = hr.edge, c.start_t = hr.a;
    c.end_edge = orr.edge, c.end_t = orr.a;
    made.push_back(c);
  }
  for (const Cut& c : made) cuts.push_back(c);
  // i counter-clockwise about the hole (both loops are counter-clockwise in (u,v)) or clockwise,
  // whichever gives (d/di) x (d/dj) > 0 in (u,v) with j from the hole out along the cuts.
  const grid::UV di = [&] {
    const UseStretch s = stretches_ccw(H.loop, feet[0], feet[1]).front();
    const grid::UV p = loop_uv(H, {s.k, s.t0 + 0.01 * (s.t1 - s.t0)});
    return grid::UV{p.u - made[0].from.u, p.v - made[0].from.v};
  }();
  const grid::UV dj{made[0].to.u - made[0].from.u, made[0].to.v - made[0].from.v};
  const bool ccw = di.u * dj.v - di.v * dj.u > 0;
  std::vector<FaceBlock> blocks;
  for (size_t q = 0; q < 4; ++q) {
    const size_t r = (q + 1) % 4;
    FaceBlock fb;
    fb.patch = &face;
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

} // namespace

std::vector<FaceBlock> four_block_hole_face(const io::PatchFile& file, const io::Patch& patch,
                                            double corner_angle, int& next_cut_id,
                                            std::vector<Cut>& cuts) {
  const auto [outer, hole] = outer_and_hole(patch, "four blocks around a hole");
  const LoopRuns O{patch, grid::loop_counter_clockwise(patch, outer, &file)};
  const LoopRuns H{patch, grid::loop_counter_clockwise(patch, hole, &file)};
  return four_blocks_around(file, O, H, corner_angle, false, false, next_cut_id, cuts);
}

namespace {

// Samples per use for a hole's (u,v) box and for the crossings of a cut line with the outer loop.
constexpr int kLineSamples = 64;
// A crossing within this fraction of a use's parameter range from its end is that vertex.
constexpr double kSnapToVertex = 0.02;
// A cut between holes must meet the outer loop at between this and 180 minus this degrees in 3D,
// so that neither piece gets a corner flatter than 135 degrees (nor one sharper than 45).
constexpr double kMinCutAngle = 45.0;

struct HoleBox {
  int loop = 0;
  grid::UV lo{1e300, 1e300}, hi{-1e300, -1e300};
};

double coordinate(grid::UV p, int axis) {
  return axis == 0 ? p.u : p.v;
}

HoleBox hole_box(const io::PatchFile& file, const io::Patch& patch, int loop) {
  const LoopRuns L{patch, grid::loop_counter_clockwise(patch, loop, &file)};
  HoleBox b;
  b.loop = loop;
  for (size_t k = 0; k < L.loop.uses.size(); ++k)
    for (int q = 0; q < kLineSamples; ++q) {
      const grid::OuterLoopUse& u = L.loop.uses[k];
      const grid::UV p = loop_uv(L, {k, u.t_from + (u.t_to - u.t_from) * q / kLineSamples});
      b.lo = {std::min(b.lo.u, p.u), std::min(b.lo.v, p.v)};
      b.hi = {std::max(b.hi.u, p.u), std::max(b.hi.v, p.v)};
    }
  return b;
}

// The holes in order along u (axis 0) or v (axis 1), choosing the axis along which consecutive
// holes' boxes leave the widest gap relative to the face's extent; empty when they overlap along
// both.
std::pair<int, std::vector<HoleBox>> holes_in_order(const io::Patch& patch,
                                                    std::vector<HoleBox> boxes) {
  int best_axis = -1;
  double best_gap = 0;
  std::vector<HoleBox> best;
  for (int axis = 0; axis < 2; ++axis) {
    std::sort(boxes.begin(), boxes.end(), [&](const HoleBox& a, const HoleBox& b) {
      return coordinate(a.lo, axis) < coordinate(b.lo, axis);
    });
    const double extent = axis == 0 ? patch.u_max - patch.u_min : patch.v_max - patch.v_min;
    double gap = std::numeric_limits<double>::infinity();
    for (size_t k = 1; k < boxes.size(); ++k)
      gap = std::min(gap, (coordinate(boxes[k].lo, axis) - coordinate(boxes[k - 1].hi, axis)) /
                              std::max(extent, 1e-300));
    if (gap > best_gap) best_gap = gap, best_axis = axis, best = boxes;
  }
  return {best_axis, best};
}

// Where the outer loop crosses the line coordinate(u,v) = c: the crossing going towards larger c
// and the one going back. Refused unless there are exactly these two.
template <class Coordinate>
std::pair<LoopPoint, LoopPoint> crossings(const LoopRuns& O, const Coordinate& coordinate, double c,
                                          const std::string& place) {
  std::vector<std::pair<LoopPoint, bool>> found; // point, going towards larger c
  for (size_t k = 0; k < O.loop.uses.size(); ++k) {
    const grid::OuterLoopUse& u = O.loop.uses[k];
    auto t_at = [&](int q) { return u.t_from + (u.t_to - u.t_from) * q / kLineSamples; };
    double x0 = coordinate(loop_uv(O, {k, t_at(0)})) - c;
    for (int q = 1; q <= kLineSamples; ++q) {
      const double x1 = coordinate(loop_uv(O, {k, t_at(q)})) - c;
      // Half-open [x0, x1) so that a crossing at a sample is counted once.
      if ((x0 <= 0 && x1 > 0) || (x0 >= 0 && x1 < 0)) {
        double t = t_at(q - 1) + (t_at(q) - t_at(q - 1)) * x0 / (x0 - x1);
        const double range = u.t_to - u.t_from;
        LoopPoint p{k, t};
        if (std::abs(t - u.t_from) <= kSnapToVertex * std::abs(range)) p.t = u.t_from;
        if (std::abs(u.t_to - t) <= kSnapToVertex * std::abs(range))
          p = {(k + 1) % O.loop.uses.size(), O.loop.uses[(k + 1) % O.loop.uses.size()].t_from};
        found.push_back({p, x1 > x0});
      }
      x0 = x1;
    }
  }
  if (found.size() != 2 || found[0].second == found[1].second)
    throw_bad_input("", place,
                    "several holes: a cut line crosses the outer loop " +
                        std::to_string(found.size()) + " times (it must cross it twice)");
  return found[0].second ? std::pair{found[0].first, found[1].first}
                         : std::pair{found[1].first, found[0].first};
}

// The 3D angle between the cut from `from` to `to` and the outer loop at `to`, in degrees.
double cut_angle(const LoopRuns& O, LoopPoint at, grid::UV from, grid::UV to) {
  const grid::OuterLoopUse& u = O.loop.uses[at.k];
  const nurbs::CurveDerivatives d =
      nurbs::evaluate_curve(O.patch.loops[O.loop.loop].edges[u.use].pcurve, at.t);
  const nurbs::SurfaceDerivatives s = nurbs::evaluate_surface(O.patch.surface, to.u, to.v);
  const Vec3 a = (to.u - from.u) * s.s_u + (to.v - from.v) * s.s_v;
  const Vec3 b = d.c_t.x * s.s_u + d.c_t.y * s.s_v;
  return std::acos(std::clamp(dot(a, b) / (norm(a) * norm(b)), -1.0, 1.0)) * 180.0 / kPi;
}

// The piece runs counter-clockwise from a to b along the outer loop.
void append_outer(std::vector<PieceRun>& runs, const LoopRuns& O, LoopPoint a, LoopPoint b) {
  for (const UseStretch& s : stretches_ccw(O.loop, a, b))
    if (s.t1 != s.t0) runs.push_back({O.loop.loop, O.loop.uses[s.k].use, s.t0, s.t1});
}

} // namespace

namespace {

// A box around a hole reaches this fraction of the hole's smaller 3D extent beyond it; where
// that is more than half the way to the x-line between it and its neighbour, the box reaches the
// line (no thin strip of blocks between them).
constexpr double kBoxMargin = 0.3;

// The face's (u,v) in a frame whose x runs along the axis the holes are ordered on (x = u, y = v;
// or x = v, y = -u), which keeps (u,v)'s orientation: counter-clockwise stays counter-clockwise.
struct Frame {
  int axis = 0;
  double x(grid::UV p) const { return axis == 0 ? p.u : p.v; }
  double y(grid::UV p) const { return axis == 0 ? p.v : -p.u; }
  grid::UV uv(double x, double y) const { return axis == 0 ? grid::UV{x, y} : grid::UV{-y, x}; }
};

// A hole's box in the frame: [x0, x1] x [y0, y1], the hole's (u,v) box widened by the margin;
// on_left / on_right: its side is the x-line there (x0 or x1 its x).
struct HoleFrame {
  int loop = 0;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  bool on_left = false, on_right = false;
};

// The boxes and, between neighbours, the x-lines midway between the holes.
struct BoxLayout {
  std::vector<HoleFrame> boxes;
  std::vector<double> line_x; // line k between boxes k and k + 1
};

BoxLayout box_layout(const io::Patch& patch, const Frame& F, const std::vector<HoleBox>& holes) {
  BoxLayout out;
  std::vector<HoleFrame> raw;
  for (const HoleBox& h : holes)
    raw.push_back({h.loop, std::min(F.x(h.lo), F.x(h.hi)), std::max(F.x(h.lo), F.x(h.hi)),
                   std::min(F.y(h.lo), F.y(h.hi)), std::max(F.y(h.lo), F.y(h.hi))});
  for (size_t k = 1; k < raw.size(); ++k) out.line_x.push_back(0.5 * (raw[k - 1].x1 + raw[k].x0));
  double previous_my = 0;
  for (size_t k = 0; k < raw.size(); ++k) {
    HoleFrame f = raw[k];
    // The margin in 3D, turned into (u,v) along x and y by the 3D lengths across the box.
    const double xm = 0.5 * (f.x0 + f.x1), ym = 0.5 * (f.y0 + f.y1);
    auto S = [&](double x, double y) {
      const grid::UV p = F.uv(x, y);
      return nurbs::surface_point(patch.surface, p.u, p.v);
    };
    const double lx = distance(S(f.x0, ym), S(f.x1, ym)), ly = distance(S(xm, f.y0), S(xm, f.y1));
    if (!(lx > 0 && ly > 0))
      throw_bad_input("", "patch " + std::to_string(patch.id), "a hole without extent");
    const double margin = kBoxMargin * std::min(lx, ly);
    const double mx = margin * (f.x1 - f.x0) / lx, my = margin * (f.y1 - f.y0) / ly;
    f.on_left = k > 0 && mx > 0.5 * (f.x0 - out.line_x[k - 1]);
    f.on_right = k + 1 < raw.size() && mx > 0.5 * (out.line_x[k] - f.x1);
    f.x0 = f.on_left ? out.line_x[k - 1] : f.x0 - mx;
    f.x1 = f.on_right ? out.line_x[k] : f.x1 + mx;
    f.y0 -= my, f.y1 += my;
    // Boxes of neighbours at nearly the same height share their lines (no sliver between).
    if (k > 0) {
      const double snap = 0.5 * std::min(my, previous_my);
      if (std::abs(f.y0 - out.boxes.back().y0) < snap) f.y0 = out.boxes.back().y0;
      if (std::abs(f.y1 - out.boxes.back().y1) < snap) f.y1 = out.boxes.back().y1;
    }
    previous_my = my;
    out.boxes.push_back(f);
  }
  return out;
}

// A cut's end: inside the face (edge 0) or on a CAD edge of the outer loop.
struct CutEnd {
  grid::UV uv;
  int edge = 0;
  double t = 0;
};

CutEnd outer_end(const io::PatchFile& file, const LoopRuns& O, LoopPoint p) {
  const SideRun r = cad_run_at(file, O, p);
  return {loop_uv(O, p), r.edge, r.a};
}

size_t add_cut(const io::Patch& patch, CutEnd from, CutEnd to, int& next_cut_id,
               std::vector<Cut>& cuts) {
  Cut c;
  c.id = next_cut_id++;
  c.patch = &patch;
  c.from = from.uv, c.to = to.uv;
  c.start_edge = from.edge, c.start_t = from.t;
  c.end_edge = to.edge, c.end_t = to.t;
  cuts.push_back(c);
  return cuts.size() - 1;
}

// A ray's end on the outer loop must meet it at kMinCutAngle..180 - kMinCutAngle degrees.
void check_angle(const LoopRuns& O, LoopPoint at, grid::UV from) {
  const double angle = cut_angle(O, at, from, loop_uv(O, at));
  if (angle < kMinCutAngle || angle > 180 - kMinCutAngle)
    throw_bad_input("", "patch " + std::to_string(O.patch.id),
                    "several holes: a cut would meet the outer loop at " +
                        std::to_string(int(std::lround(angle))) + " degrees");
}

// A line of constant x across the face between two holes, cut into segments at the heights where
// the rays of the boxes on either side end on it: nodes lo, (x, ys)..., hi.
struct XLine {
  double x = 0;
  LoopPoint lo, hi;
  std::vector<double> ys;
  std::vector<size_t> segments; // cut indices, node k to node k + 1
  size_t node(double y) const {
    return size_t(std::find(ys.begin(), ys.end(), y) - ys.begin()) + 1;
  }
  size_t top() const { return ys.size() + 1; }
};

XLine make_x_line(const io::PatchFile& file, const LoopRuns& O, const Frame& F, double x,
                  std::vector<double> ys, int& next_cut_id, std::vector<Cut>& cuts) {
  const std::string place = "patch " + std::to_string(O.patch.id);
  XLine L;
  L.x = x;
  std::tie(L.lo, L.hi) = crossings(
      O, [&](grid::UV p) { return F.x(p); }, x, place);
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  if (!(F.y(loop_uv(O, L.lo)) < ys.front() && ys.back() < F.y(loop_uv(O, L.hi))))
    throw_bad_input("", place, "several holes: a box around a hole leaves the face");
  L.ys = ys;
  std::vector<CutEnd> nodes = {outer_end(file, O, L.lo)};
  for (double y : ys) nodes.push_back({F.uv(x, y)});
  nodes.push_back(outer_end(file, O, L.hi));
  check_angle(O, L.lo, nodes[1].uv);
  check_angle(O, L.hi, nodes[nodes.size() - 2].uv);
  for (size_t k = 0; k + 1 < nodes.size(); ++k)
    L.segments.push_back(add_cut(O.patch, nodes[k], nodes[k + 1], next_cut_id, cuts));
  return L;
}

// A piece's loop, counter-clockwise, run by run.
struct PieceLoop {
  const LoopRuns* O = nullptr;
  std::vector<PieceRun> runs;
  void cut(size_t index, bool forward) {
    runs.push_back({-1, int(index), forward ? 0.0 : 1.0, forward ? 1.0 : 0.0});
  }
  void outer(LoopPoint a, LoopPoint b) { append_outer(runs, *O, a, b); }
  void line(const XLine& L, size_t from, size_t to) {
    for (size_t k = from; k < to; ++k) cut(L.segments[k], true);
    for (size_t k = from; k > to; --k) cut(L.segments[k - 1], false);
  }
};

// One block of a piece without a hole: its corners are the vertices turning beyond
// corner_angle, exactly four of them, or with `fill` two or three completed as outer_corners
// does.
FaceBlock four_sided_piece(const io::PatchFile& file, const io::Patch& face,
                           const std::vector<Cut>& cuts, const std::vector<PieceRun>& runs,
                           double corner_angle, bool fill) {
  io::Patch piece = face;
  piece.loops = {piece_loop(face, cuts, runs)};
  const LoopRuns P{piece, grid::loop_counter_clockwise(piece, 0, &file), face, runs, cuts};
  std::vector<int> corners;
  for (size_t p = 0; p < P.loop.uses.size(); ++p) {
    if (P.loop.uses[p].use != int(p))
      throw_bad_input("", "patch " + std::to_string(face.id), "a piece is not counter-clockwise");
    if (P.loop.turn[p] > corner_angle) corners.push_back(int(p));
  }
  if (fill && corners.size() != 4) {
    corners.clear();
    for (const LoopPoint& c : outer_corners(P, corner_angle, true)) corners.push_back(int(c.k));
  }
  if (corners.size() != 4)
    throw_bad_input("", "patch " + std::to_string(face.id),
                    "several holes: a piece around a box has " + std::to_string(corners.size()) +
                        " corners");
  return piece_region_block(file, face, cuts, runs, corners, corner_angle);
}

} // namespace

namespace {

// Where a hole's box and its rays meet the face: the box's sides (b01 bottom ... b30 left, its
// corners counter-clockwise from the lower left; a side on an x-line is that line's segments),
// the rays down (d0 from corner 0, d1 from 1), up (u1 from 2, u0 from 3), left (l0, l3) and right
// (r1, r2), each a cut ending on the outer loop (the LoopPoint kept) or on the x-line on that
// side. A box on the x-line to its left has no d0, u0, l0, l3 (and on the right no d1, u1, r1,
// r2): the line's segments are its side and its rays.
struct Column {
  const HoleFrame* box = nullptr;
  const XLine* left = nullptr;
  const XLine* right = nullptr;
  LoopPoint down0, down1, up1, up0, left0, left3, right1, right2; // on the outer loop
  size_t b01 = 0, b12 = 0, b23 = 0, b30 = 0;
  size_t d0 = 0, d1 = 0, u1 = 0, u0 = 0, l0 = 0, l3 = 0, r1 = 0, r2 = 0;
};

Column make_column(const io::PatchFile& file, const LoopRuns& O, const Frame& F, const HoleFrame& b,
                   const XLine* left, const XLine* right, int& next_cut_id,
                   std::vector<Cut>& cuts) {
  const std::string place = "patch " + std::to_string(O.patch.id);
  const auto X = [&](grid::UV p) { return F.x(p); };
  const auto Y = [&](grid::UV p) { return F.y(p); };
  auto at = [&](LoopPoint p) { return loop_uv(O, p); };
  Column c;
  c.box = &b, c.left = left, c.right = right;
  bool inside = true;
  if (!b.on_left) {
    std::tie(c.down0, c.up0) = crossings(O, X, b.x0, place);
    inside = inside && Y(at(c.down0)) < b.y0 && Y(at(c.up0)) > b.y1;
  }
  if (!b.on_right) {
    std::tie(c.down1, c.up1) = crossings(O, X, b.x1, place);
    inside = inside && Y(at(c.down1)) < b.y0 && Y(at(c.up1)) > b.y1;
  }
  if (!left) {
    c.left0 = crossings(O, Y, b.y0, place).second, c.left3 = crossings(O, Y, b.y1, place).second;
    inside = inside && X(at(c.left0)) < b.x0 && X(at(c.left3)) < b.x0;
  }
  if (!right) {
    c.right1 = crossings(O, Y, b.y0, place).first, c.right2 = crossings(O, Y, b.y1, place).first;
    inside = inside && X(at(c.right1)) > b.x1 && X(at(c.right2)) > b.x1;
  }
  if (!inside) throw_bad_input("", place, "several holes: a box around a hole leaves the face");
  const CutEnd b0{F.uv(b.x0, b.y0)}, b1{F.uv(b.x1, b.y0)}, b2{F.uv(b.x1, b.y1)},
      b3{F.uv(b.x0, b.y1)};
  auto cut = [&](CutEnd from, CutEnd to) { return add_cut(O.patch, from, to, next_cut_id, cuts); };
  auto ray = [&](CutEnd from, LoopPoint to) {
    check_angle(O, to, from.uv);
    return cut(from, outer_end(file, O, to));
  };
  c.b01 = cut(b0, b1), c.b23 = cut(b2, b3);
  if (!b.on_right) {
    c.b12 = cut(b1, b2), c.d1 = ray(b1, c.down1), c.u1 = ray(b2, c.up1);
    c.r1 = right ? cut(b1, {F.uv(right->x, b.y0)}) : ray(b1, c.right1);
    c.r2 = right ? cut(b2, {F.uv(right->x, b.y1)}) : ray(b2, c.right2);
  }
  if (!b.on_left) {
    c.b30 = cut(b3, b0), c.d0 = ray(b0, c.down0), c.u0 = ray(b3, c.up0);
    c.l0 = left ? cut(b0, {F.uv(left->x, b.y0)}) : ray(b0, c.left0);
    c.l3 = left ? cut(b3, {F.uv(left->x, b.y1)}) : ray(b3, c.left3);
  }
  return c;
}

// The pieces of a column on the box's left (W, SW, NW) or right (E, SE, NE), when the box is
// not on the x-line there.
void left_pieces(const Column& c, std::vector<PieceLoop>& out, const LoopRuns& O) {
  const XLine* L = c.left;
  const HoleFrame& b = *c.box;
  PieceLoop w{&O, {}}, sw{&O, {}}, nw{&O, {}};
  L ? w.line(*L, L->node(b.y1), L->node(b.y0)) : w.outer(c.left3, c.left0);
  w.cut(c.l0, false), w.cut(c.b30, false), w.cut(c.l3, true);
  if (L)
    sw.line(*L, L->node(b.y0), 0), sw.outer(L->lo, c.down0);
  else
    sw.outer(c.left0, c.down0);
  sw.cut(c.d0, false), sw.cut(c.l0, true);
  if (L)
    nw.outer(c.up0, L->hi), nw.line(*L, L->top(), L->node(b.y1));
  else
    nw.outer(c.up0, c.left3);
  nw.cut(c.l3, false), nw.cut(c.u0, true);
  out.insert(out.end(), {w, sw, nw});
}

void right_pieces(const Column& c, std::vector<PieceLoop>& out, const LoopRuns& O) {
  const XLine* R = c.right;
  const HoleFrame& b = *c.box;
  PieceLoop e{&O, {}}, se{&O, {}}, ne{&O, {}};
  e.cut(c.r1, true);
  R ? e.line(*R, R->node(b.y0), R->node(b.y1)) : e.outer(c.right1, c.right2);
  e.cut(c.r2, false), e.cut(c.b12, false);
  if (R)
    se.outer(c.down1, R->lo), se.line(*R, 0, R->node(b.y0));
  else
    se.outer(c.down1, c.right1);
  se.cut(c.r1, false), se.cut(c.d1, true);
  if (R)
    ne.line(*R, R->node(b.y1), R->top()), ne.outer(R->hi, c.up1);
  else
    ne.outer(c.right2, c.up1);
  ne.cut(c.u1, false), ne.cut(c.r2, true);
  out.insert(out.end(), {e, se, ne});
}

// The blocks of three pieces on one side of a box, or where one would not have four corners and
// `merged` is given, the one block of `merged` (its corners completed as outer_corners does).
void side_blocks(const io::PatchFile& file, const io::Patch& patch, const std::vector<Cut>& cuts,
                 double corner_angle, const std::vector<PieceLoop>& three, const PieceLoop* merged,
                 std::vector<FaceBlock>& blocks) {
  std::vector<FaceBlock> made;
  try {
    for (const PieceLoop& p : three)
      made.push_back(four_sided_piece(file, patch, cuts, p.runs, corner_angle, false));
  } catch (const Error& e) {
    if (!merged || e.kind() != ErrorKind::BadInput) throw;
    made = {four_sided_piece(file, patch, cuts, merged->runs, corner_angle, true)};
  }
  blocks.insert(blocks.end(), made.begin(), made.end());
}

// The pieces of a column: the box (four blocks around its hole), the ones below and above it
// and those on its left and right; one block each.
std::vector<FaceBlock> column_blocks(const io::PatchFile& file, const io::Patch& patch,
                                     const LoopRuns& O, const Column& c, double corner_angle,
                                     int& next_cut_id, std::vector<Cut>& cuts) {
  const XLine *L = c.left, *R = c.right;
  const HoleFrame& b = *c.box;
  PieceLoop s{&O, {}}, n{&O, {}}, box{&O, {}};
  s.outer(b.on_left ? L->lo : c.down0, b.on_right ? R->lo : c.down1);
  b.on_right ? s.line(*R, 0, R->node(b.y0)) : s.cut(c.d1, false);
  s.cut(c.b01, false);
  b.on_left ? s.line(*L, L->node(b.y0), 0) : s.cut(c.d0, true);
  n.outer(b.on_right ? R->hi : c.up1, b.on_left ? L->hi : c.up0);
  b.on_left ? n.line(*L, L->top(), L->node(b.y1)) : n.cut(c.u0, false);
  n.cut(c.b23, false);
  b.on_right ? n.line(*R, R->node(b.y1), R->top()) : n.cut(c.u1, true);
  std::vector<FaceBlock> blocks;
  for (const PieceLoop* p : {&s, &n})
    blocks.push_back(four_sided_piece(file, patch, cuts, p->runs, corner_angle, false));
  // At an end of the face the side of the box may have one piece from its ray down to its ray
  // up instead of three, where a corner piece would hold a rounded corner of the face.
  PieceLoop end{&O, {}};
  if (!b.on_left) {
    std::vector<PieceLoop> three;
    left_pieces(c, three, O);
    end.outer(c.up0, c.down0), end.cut(c.d0, false), end.cut(c.b30, false), end.cut(c.u0, true);
    side_blocks(file, patch, cuts, corner_angle, three, L ? nullptr : &end, blocks);
  }
  if (!b.on_right) {
    std::vector<PieceLoop> three;
    right_pieces(c, three, O);
    end.runs.clear();
    end.outer(c.down1, c.up1), end.cut(c.u1, false), end.cut(c.b12, false), end.cut(c.d1, true);
    side_blocks(file, patch, cuts, corner_angle, three, R ? nullptr : &end, blocks);
  }
  // The box and its hole.
  box.cut(c.b01, true);
  b.on_right ? box.line(*R, R->node(b.y0), R->node(b.y1)) : box.cut(c.b12, true);
  box.cut(c.b23, true);
  b.on_left ? box.line(*L, L->node(b.y1), L->node(b.y0)) : box.cut(c.b30, true);
  io::Patch piece = patch;
  piece.loops = {piece_loop(patch, cuts, box.runs), patch.loops[size_t(b.loop)]};
  piece.loops[1].outer = false;
  const LoopRuns P{piece, grid::loop_counter_clockwise(piece, 0, &file), patch, box.runs, cuts};
  std::vector<PieceRun> hole_uses;
  for (int q = 0; q < int(piece.loops[1].edges.size()); ++q) hole_uses.push_back({b.loop, q, 0, 0});
  const LoopRuns H{piece, grid::loop_counter_clockwise(piece, 1, &file), patch, hole_uses, cuts};
  for (FaceBlock& fb : four_blocks_around(file, P, H, corner_angle, false, true, next_cut_id, cuts))
    blocks.push_back(fb);
  return blocks;
}

// Boxes around the holes (docs/blocking.md "Faces with several holes"): x-lines midway between
// neighbours, each hole's box with rays from its corners to the outer loop or the x-lines.
std::vector<FaceBlock> boxed_holes(const io::PatchFile& file, const io::Patch& patch,
                                   const LoopRuns& O, int axis, const std::vector<HoleBox>& holes,
                                   double corner_angle, int& next_cut_id, std::vector<Cut>& cuts) {
  const Frame F{axis};
  const BoxLayout layout = box_layout(patch, F, holes);
  const std::vector<HoleFrame>& boxes = layout.boxes;
  std::vector<XLine> lines;
  for (size_t k = 1; k < boxes.size(); ++k)
    lines.push_back(make_x_line(file, O, F, layout.line_x[k - 1],
                                {boxes[k - 1].y0, boxes[k - 1].y1, boxes[k].y0, boxes[k].y1},
                                next_cut_id, cuts));
  std::vector<FaceBlock> blocks;
  for (size_t k = 0; k < boxes.size(); ++k) {
    const XLine* left = k > 0 ? &lines[k - 1] : nullptr;
    const XLine* right = k + 1 < boxes.size() ? &lines[k] : nullptr;
    const Column c = make_column(file, O, F, boxes[k], left, right, next_cut_id, cuts);
    for (FaceBlock& fb : column_blocks(file, patch, O, c, corner_angle, next_cut_id, cuts))
      blocks.push_back(fb);
  }
  return blocks;
}

} // namespace

namespace {

// One piece per hole between the x-lines midway between neighbours, four blocks around each hole
// (docs/blocking.md "Faces with several holes").
std::vector<FaceBlock> holes_in_pieces(const io::PatchFile& file, const io::Patch& patch,
                                       const LoopRuns& O, int axis,
                                       const std::vector<HoleBox>& holes, double corner_angle,
                                       int& next_cut_id, std::vector<Cut>& cuts) {
  const std::string place = "patch " + std::to_string(patch.id);
  // The cuts: midway between consecutive holes, from the crossing going towards larger
  // coordinate (lo) to the one going back (hi).
  std::vector<std::pair<LoopPoint, LoopPoint>> ends;
  std::vector<size_t> cut_index;
  for (size_t k = 1; k < holes.size(); ++k) {
    const double c = 0.5 * (coordinate(holes[k - 1].hi, axis) + coordinate(holes[k].lo, axis));
    const auto [lo, hi] = crossings(
        O, [&](grid::UV p) { return coordinate(p, axis); }, c, place);
    Cut cut;
    cut.id = next_cut_id++;
    cut.patch = &patch;
    cut.from = loop_uv(O, lo), cut.to = loop_uv(O, hi);
    for (const auto& [at, other] : {std::pair{lo, cut.to}, std::pair{hi, cut.from}}) {
      const double angle = cut_angle(O, at, other, loop_uv(O, at));
      if (angle < kMinCutAngle || angle > 180 - kMinCutAngle)
        throw_bad_input("", place,
                        "several holes: a cut between two holes would meet the outer loop at " +
                            std::to_string(int(std::lround(angle))) + " degrees");
    }
    const SideRun a = cad_run_at(file, O, lo), b = cad_run_at(file, O, hi);
    cut.start_edge = a.edge, cut.start_t = a.a;
    cut.end_edge = b.edge, cut.end_t = b.a;
    cut_index.push_back(cuts.size());
    cuts.push_back(cut);
    ends.push_back({lo, hi});
  }
  // Piece k lies between cuts k-1 and k; its loop counter-clockwise: the outer loop from cut
  // k-1's lo end to cut k's, cut k forwards, the outer loop back to cut k-1's hi end, cut k-1
  // backwards (the first and last pieces hold one cut).
  std::vector<FaceBlock> blocks;
  const size_t n = holes.size();
  for (size_t k = 0; k < n; ++k) {
    std::vector<PieceRun> runs;
    if (k == 0) {
      append_outer(runs, O, ends[0].second, ends[0].first);
      runs.push_back({-1, int(cut_index[0]), 0.0, 1.0});
    } else {
      append_outer(runs, O, ends[k - 1].first, k + 1 < n ? ends[k].first : ends[k - 1].second);
      if (k + 1 < n) {
        runs.push_back({-1, int(cut_index[k]), 0.0, 1.0});
        append_outer(runs, O, ends[k].second, ends[k - 1].second);
      }
      runs.push_back({-1, int(cut_index[k - 1]), 1.0, 0.0});
    }
    io::Patch piece = patch;
    piece.loops = {piece_loop(patch, cuts, runs), patch.loops[size_t(holes[k].loop)]};
    piece.loops[1].outer = false;
    const LoopRuns P{piece, grid::loop_counter_clockwise(piece, 0, &file), patch, runs, cuts};
    std::vector<PieceRun> hole_uses;
    for (int q = 0; q < int(piece.loops[1].edges.size()); ++q)
      hole_uses.push_back({holes[k].loop, q, 0, 0});
    const LoopRuns H{piece, grid::loop_counter_clockwise(piece, 1, &file), patch, hole_uses, cuts};
    for (FaceBlock& fb :
         four_blocks_around(file, P, H, corner_angle, true, false, next_cut_id, cuts))
      blocks.push_back(fb);
  }
  return blocks;
}

} // namespace

std::vector<FaceBlock> holes_face(const io::PatchFile& file, const io::Patch& patch,
                                  double corner_angle, int& next_cut_id, std::vector<Cut>& cuts) {
  const std::string place = "patch " + std::to_string(patch.id);
  int outer = -1;
  std::vector<HoleBox> boxes;
  for (int k = 0; k < int(patch.loops.size()); ++k)
    if (patch.loops[k].outer && outer < 0)
      outer = k;
    else
      boxes.push_back(hole_box(file, patch, k));
  if (outer < 0 || boxes.empty())
    throw_bad_input("", place, "holes: needs one outer loop and at least one hole");
  const LoopRuns O{patch, grid::loop_counter_clockwise(patch, outer, &file)};
  for (const grid::OuterLoopUse& u : O.loop.uses)
    if (u.seam || u.degenerate) {
      if (boxes.size() == 1)
        return four_block_hole_face(file, patch, corner_angle, next_cut_id, cuts);
      throw_bad_input("", place, "several holes: a face with a seam or pole is not blocked");
    }
  const auto [axis, holes] = holes_in_order(patch, boxes);
  if (axis < 0)
    throw_bad_input("", place,
                    "several holes: no line of constant u or v passes between every two holes");
  // Boxes around the holes where the face allows them (every piece four corners), else four
  // blocks around the one hole or pieces of one hole between the x-lines.
  const size_t first_cut = cuts.size();
  const int first_id = next_cut_id;
  try {
    return boxed_holes(file, patch, O, axis, holes, corner_angle, next_cut_id, cuts);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::BadInput) throw;
    cuts.resize(first_cut);
    next_cut_id = first_id;
  }
  if (holes.size() == 1) return four_block_hole_face(file, patch, corner_angle, next_cut_id, cuts);
  return holes_in_pieces(file, patch, O, axis, holes, corner_angle, next_cut_id, cuts);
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
