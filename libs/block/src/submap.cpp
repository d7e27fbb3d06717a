// Submapping (docs/blocking.md "Submapping"): a face with more than four corners is cut from each
// reflex corner (interior angle about 270 degrees) along the continuation of one of its two edges,
// in (u,v), to the first point of the boundary the ray meets; each piece with reflex corners left
// is cut again. Pieces of three or four corners are blocks, made by grid::face_region on a patch
// whose loop is the piece (the same side and orientation rules as every other face).
#include "face_blocks.h"

#include "surfgrid/core/error.h"
#include "surfgrid/core/numbers.h"
#include "surfgrid/grid/face_region.h"
#include "surfgrid/nurbs/evaluate.h"

#include "edge_parameters.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace sg::block {

namespace {

// Ray samples per run for the boundary the cut ray may hit.
constexpr int kRaySamples = 64;
// A hit within this fraction of a run's parameter range from its end is that end (the cut ends
// at the vertex: no sliver piece).
constexpr double kSnapToVertex = 0.02;
// At most this many pieces per face (a guard: each cut removes a reflex corner).
constexpr int kMaxPieces = 64;
// A piece whose opposite sides differ in 3D length by more than this factor is refused: the
// interval assignment would have to squeeze the long side's edges (on s1_revolutions.stp, taking
// such pieces forced 101 edges to less than half their target, against 31 without them).
constexpr double kMaxOppositeRatio = 4.0;

// A run of the piece's loop, counter-clockwise: an original edge use (use >= 0) or a cut
// (use = -1 - index into cuts), between parameters t_from and t_to.
struct Run {
  int use = 0;
  double t_from = 0, t_to = 0;
};

struct Face {
  const io::PatchFile& file;
  const io::Patch& patch;
  int loop = 0;
  std::vector<Cut>& cuts;
  size_t first_cut = 0; // cuts of this face start here
  double snap = 0;      // 3D: a cut ending this near a vertex ends at it
};

const Cut& cut_of(const Face& f, const Run& r) {
  return f.cuts[size_t(-1 - r.use)];
}

grid::UV run_uv(const Face& f, const Run& r, double t) {
  if (r.use < 0) {
    const Cut& c = cut_of(f, r);
    return {c.from.u + t * (c.to.u - c.from.u), c.from.v + t * (c.to.v - c.from.v)};
  }
  const Vec3 p = nurbs::curve_point(f.patch.loops[f.loop].edges[r.use].pcurve, t);
  return {p.x, p.y};
}

// d(u,v)/dt along the run's direction of travel.
grid::UV run_direction(const Face& f, const Run& r, double t) {
  const double dir = r.t_to >= r.t_from ? 1.0 : -1.0;
  if (r.use < 0) {
    const Cut& c = cut_of(f, r);
    return {dir * (c.to.u - c.from.u), dir * (c.to.v - c.from.v)};
  }
  const nurbs::CurveDerivatives d =
      nurbs::evaluate_curve(f.patch.loops[f.loop].edges[r.use].pcurve, t);
  return {dir * d.c_t.x, dir * d.c_t.y};
}

Vec3 tangent_3d(const Face& f, const Run& r, double t) {
  const grid::UV uv = run_uv(f, r, t), d = run_direction(f, r, t);
  const nurbs::SurfaceDerivatives s = nurbs::evaluate_surface(f.patch.surface, uv.u, uv.v);
  return d.u * s.s_u + d.v * s.s_v;
}

// Signed 3D turn at the start of runs[p] (as grid::outer_loop defines it).
double signed_turn(const Face& f, const std::vector<Run>& runs, int p) {
  const int m = int(runs.size());
  const Run& in = runs[size_t((p + m - 1) % m)];
  const Run& out = runs[size_t(p)];
  const Vec3 a = tangent_3d(f, in, in.t_to), b = tangent_3d(f, out, out.t_from);
  const double na = norm(a), nb = norm(b);
  if (na <= 0 || nb <= 0) return 180.0;
  const double angle = std::acos(std::clamp(dot(a, b) / (na * nb), -1.0, 1.0)) * 180.0 / kPi;
  const grid::UV uv = run_uv(f, out, out.t_from);
  const nurbs::SurfaceDerivatives s = nurbs::evaluate_surface(f.patch.surface, uv.u, uv.v);
  return dot(cross(a, b), cross(s.s_u, s.s_v)) < 0 ? -angle : angle;
}

struct Hit {
  int run = -1;
  double t = 0, distance = std::numeric_limits<double>::infinity(); // ray parameter
};

// The first boundary point the ray from runs[p]'s start along `d` meets (runs adjacent to the
// start excluded).
Hit cast(const Face& f, const std::vector<Run>& runs, int p, grid::UV d) {
  const int m = int(runs.size());
  const grid::UV o = run_uv(f, runs[size_t(p)], runs[size_t(p)].t_from);
  Hit best;
  for (int k = 0; k < m; ++k) {
    if (k == p || k == (p + m - 1) % m) continue;
    const Run& r = runs[size_t(k)];
    grid::UV q0 = run_uv(f, r, r.t_from);
    for (int q = 1; q <= kRaySamples; ++q) {
      const double t1 = r.t_from + (r.t_to - r.t_from) * q / kRaySamples;
      const double t0 = r.t_from + (r.t_to - r.t_from) * (q - 1) / kRaySamples;
      const grid::UV q1 = run_uv(f, r, t1);
      // o + s d = q0 + w (q1 - q0)
      const double ex = q1.u - q0.u, ey = q1.v - q0.v;
      const double det = d.u * (-ey) - d.v * (-ex);
      if (std::abs(det) > 0) {
        const double rx = q0.u - o.u, ry = q0.v - o.v;
        const double s = (rx * (-ey) - ry * (-ex)) / det;
        const double w = (d.u * ry - d.v * rx) / det;
        if (s > 1e-12 && w >= 0 && w <= 1 && s < best.distance) best = {k, t0 + w * (t1 - t0), s};
      }
      q0 = q1;
    }
  }
  return best;
}

std::vector<Run> slice(const std::vector<Run>& runs, int from, int to) { // runs[from..to-1] cyclic
  std::vector<Run> out;
  const int m = int(runs.size());
  for (int k = from; k != to; k = (k + 1) % m) out.push_back(runs[size_t(k)]);
  return out;
}

// Cut the piece at its reflex corner p; returns the two pieces.
std::pair<std::vector<Run>, std::vector<Run>> cut_piece(Face& f, const std::vector<Run>& runs,
                                                        int p, int& next_cut_id) {
  const int m = int(runs.size());
  const Run& in = runs[size_t((p + m - 1) % m)];
  const Run& out = runs[size_t(p)];
  const grid::UV din = run_direction(f, in, in.t_to), dout = run_direction(f, out, out.t_from);
  const grid::UV start = run_uv(f, out, out.t_from);
  // Continue either edge; take the shorter cut in 3D.
  Hit hit;
  double best = std::numeric_limits<double>::infinity();
  for (const grid::UV d : {din, grid::UV{-dout.u, -dout.v}}) {
    const Hit h = cast(f, runs, p, d);
    if (h.run < 0) continue;
    const grid::UV end = run_uv(f, runs[size_t(h.run)], h.t);
    const double length = grid::SidePath::line(f.patch.surface, start, end).length();
    if (length < best) best = length, hit = h;
  }
  if (hit.run < 0)
    throw_bad_input("", "patch " + std::to_string(f.patch.id),
                    "submapping: the cut from a reflex corner meets no boundary");
  const Run& h = runs[size_t(hit.run)];
  const double range = h.t_to - h.t_from;
  int split_at = -1; // the cut ends at the start of runs[split_at] (a vertex)
  if (std::abs(hit.t - h.t_from) <= kSnapToVertex * std::abs(range)) split_at = hit.run;
  if (std::abs(h.t_to - hit.t) <= kSnapToVertex * std::abs(range)) split_at = (hit.run + 1) % m;
  {
    // Within a cell (f.snap) of a vertex in 3D: a piece that short would get one cell beside
    // cells of H (exhaust.stp: a 0.046 mm piece of an 11.7 mm edge).
    auto point = [&](double t) {
      const grid::UV uv = run_uv(f, h, t);
      return nurbs::surface_point(f.patch.surface, uv.u, uv.v);
    };
    const Vec3 at = point(hit.t), a = point(h.t_from), b = point(h.t_to);
    const double snap = std::min(f.snap, 0.25 * distance(a, b));
    // Only between two CAD edge uses (a vertex where a cut starts is no CAD point to end at),
    // and not at the corner the cut starts from or at its neighbours (a piece of no area).
    const int next = (hit.run + 1) % m;
    auto allowed = [&](int k) {
      return h.use >= 0 && runs[size_t(k)].use >= 0 && k != p && k != (p + 1) % m &&
             k != (p + m - 1) % m;
    };
    if (split_at < 0 && allowed(hit.run) && distance(at, a) < snap) split_at = hit.run;
    if (split_at < 0 && allowed(next) && distance(at, b) < snap) split_at = next;
  }
  Cut c;
  c.id = next_cut_id++;
  c.patch = &f.patch;
  c.from = start;
  // Where a run of a CAD edge starts: that edge and its parameter there.
  auto edge_at_start = [&](const Run& r, int& edge, double& t) {
    if (r.use < 0) return;
    const io::EdgeUse& use = f.patch.loops[f.loop].edges[size_t(r.use)];
    if (const io::Edge* e = f.file.find_edge(use.edge_id))
      edge = use.edge_id, t = pcurve_to_edge(*e, use, r.t_from);
  };
  edge_at_start(out, c.start_edge, c.start_t);
  if (split_at >= 0) {
    c.to = run_uv(f, runs[size_t(split_at)], runs[size_t(split_at)].t_from);
    edge_at_start(runs[size_t(split_at)], c.end_edge, c.end_t);
  } else {
    c.to = run_uv(f, h, hit.t);
    if (h.use < 0)
      throw_bad_input("", "patch " + std::to_string(f.patch.id),
                      "submapping: a cut would end inside another cut");
    const io::EdgeUse& use = f.patch.loops[f.loop].edges[size_t(h.use)];
    const io::Edge* e = f.file.find_edge(use.edge_id);
    if (!e)
      throw_bad_input("", "patch " + std::to_string(f.patch.id), "edge not in the edge table");
    c.end_edge = use.edge_id;
    c.end_t = pcurve_to_edge(*e, use, hit.t);
  }
  f.cuts.push_back(c);
  const int index = -int(f.cuts.size()); // -1 - (size - 1)
  const Run back{index, 1.0, 0.0}, forth{index, 0.0, 1.0};
  std::vector<Run> a, b;
  if (split_at >= 0) {
    a = slice(runs, p, split_at);
    b = slice(runs, split_at, p);
  } else {
    a = slice(runs, p, hit.run);
    a.push_back({h.use, h.t_from, hit.t});
    b = {{h.use, hit.t, h.t_to}};
    for (const Run& r : slice(runs, (hit.run + 1) % m, p)) b.push_back(r);
  }
  a.push_back(back);
  b.push_back(forth);
  return {a, b};
}

// A piece with 3 or 4 convex corners as one block: face_region on a patch whose only loop is the
// piece, corners named (for three, the sharpest last: it collapses).
FaceBlock piece_block(const Face& f, const std::vector<Run>& runs, const std::vector<double>& turn,
                      double corner_angle) {
  std::vector<PieceRun> piece_runs;
  std::vector<int> corners;
  for (size_t k = 0; k < runs.size(); ++k) {
    const Run& r = runs[k];
    piece_runs.push_back(
        {r.use >= 0 ? f.loop : -1, r.use >= 0 ? r.use : -1 - r.use, r.t_from, r.t_to});
    if (turn[k] > corner_angle) corners.push_back(int(k));
  }
  if (corners.size() == 3) {
    std::stable_sort(corners.begin(), corners.end(),
                     [&](int a, int b) { return turn[size_t(a)] < turn[size_t(b)]; });
  }
  return piece_region_block(f.file, f.patch, f.cuts, piece_runs, corners, corner_angle);
}

} // namespace

io::Loop piece_loop(const io::Patch& face, const std::vector<Cut>& cuts,
                    const std::vector<PieceRun>& runs) {
  io::Loop loop;
  loop.outer = true;
  for (const PieceRun& r : runs) {
    io::EdgeUse u;
    if (r.loop >= 0) {
      u = face.loops[size_t(r.loop)].edges[size_t(r.use)];
    } else {
      const Cut& c = cuts[size_t(r.use)];
      u.edge_id = c.id;
      u.pcurve.degree = 1;
      u.pcurve.knots = {0, 0, 1, 1};
      u.pcurve.poles = {{c.from.u, c.from.v, 0}, {c.to.u, c.to.v, 0}};
    }
    u.t_first = std::min(r.t_from, r.t_to);
    u.t_last = std::max(r.t_from, r.t_to);
    u.reversed = r.t_from > r.t_to;
    u.seam = false;
    loop.edges.push_back(u);
  }
  return loop;
}

FaceBlock piece_region_block(const io::PatchFile& file, const io::Patch& face,
                             const std::vector<Cut>& cuts, const std::vector<PieceRun>& runs,
                             const std::vector<int>& corners, double corner_angle) {
  io::Patch piece = face;
  piece.loops.assign(1, piece_loop(face, cuts, runs));
  grid::FaceRegionOptions o;
  o.corner_angle = corner_angle;
  o.corners = corners;
  const grid::FaceRegion region = grid::face_region(piece, o, &file);
  for (const auto& [a, b] :
       {std::pair{io::Side::imin, io::Side::imax}, std::pair{io::Side::jmin, io::Side::jmax}}) {
    const double la = region.sides[int(a)].path.length(), lb = region.sides[int(b)].path.length();
    if (la > 0 && lb > 0 && std::max(la, lb) > kMaxOppositeRatio * std::min(la, lb)) {
      std::ostringstream why;
      why.precision(3);
      why << "a piece of the face would make a block whose opposite sides are " << la << " and "
          << lb << " long (more than " << kMaxOppositeRatio
          << "x apart): name 4 corners with --corners";
      throw_bad_input("", "patch " + std::to_string(face.id), why.str());
    }
  }
  FaceBlock fb;
  fb.patch = &face;
  for (int s = 0; s < 4; ++s)
    for (const io::SideSegment& g : region.sides[s].side.segments) {
      const PieceRun& r = runs[size_t(g.use)];
      if (r.loop < 0) {
        fb.runs[s].push_back({-1, -1, cuts[size_t(r.use)].id, g.t_from, g.t_to});
        continue;
      }
      const io::EdgeUse& use = face.loops[size_t(r.loop)].edges[size_t(r.use)];
      const io::Edge& e = *file.find_edge(use.edge_id);
      fb.runs[s].push_back({r.loop, r.use, use.edge_id, pcurve_to_edge(e, use, g.t_from),
                            pcurve_to_edge(e, use, g.t_to)});
    }
  return fb;
}

std::vector<FaceBlock> submap_face(const io::PatchFile& file, const io::Patch& patch,
                                   double corner_angle, double snap, int& next_cut_id,
                                   std::vector<Cut>& cuts) {
  const std::string place = "patch " + std::to_string(patch.id);
  const grid::OuterLoop outer = grid::outer_loop(patch, &file);
  Face f{file, patch, outer.loop, cuts, cuts.size(), snap};
  std::vector<Run> first;
  int convex = 0, reflex = 0;
  for (size_t k = 0; k < outer.uses.size(); ++k) {
    const grid::OuterLoopUse& u = outer.uses[k];
    if (u.seam || u.degenerate)
      throw_bad_input("", place, "submapping: a face with a seam or a pole is not submapped");
    first.push_back({u.use, u.t_from, u.t_to});
    convex += outer.turn[k] > corner_angle;
    reflex += outer.turn[k] < -corner_angle;
  }
  if (convex - reflex != 4) {
    std::ostringstream why;
    why << "submapping needs convex minus reflex corners = 4 (a rectilinear outline); the outer "
           "loop has "
        << convex << " convex and " << reflex << " reflex corners beyond " << corner_angle
        << " degrees: name 4 corners with --corners";
    throw_bad_input("", place, why.str());
  }
  std::vector<std::vector<Run>> work = {first};
  std::vector<FaceBlock> blocks;
  while (!work.empty()) {
    if (int(blocks.size() + work.size()) > kMaxPieces)
      throw_bad_input("", place, "submapping: more than 64 pieces");
    const std::vector<Run> runs = work.back();
    work.pop_back();
    std::vector<double> turn(runs.size());
    int corners = 0, first_reflex = -1;
    for (int k = 0; k < int(runs.size()); ++k) {
      turn[size_t(k)] = signed_turn(f, runs, k);
      corners += turn[size_t(k)] > corner_angle;
      if (turn[size_t(k)] < -corner_angle && first_reflex < 0) first_reflex = k;
    }
    if (first_reflex >= 0) {
      auto [a, b] = cut_piece(f, runs, first_reflex, next_cut_id);
      work.push_back(b);
      work.push_back(a);
      continue;
    }
    if (corners != 3 && corners != 4)
      throw_bad_input("", place,
                      "submapping left a piece with " + std::to_string(corners) +
                          " corners (a block needs 3 or 4)");
    blocks.push_back(piece_block(f, runs, turn, corner_angle));
  }
  return blocks;
}

} // namespace sg::block
