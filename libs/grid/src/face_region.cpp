#include "surfgrid/grid/face_region.h"

#include "surfgrid/core/error.h"
#include "surfgrid/nurbs/evaluate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

namespace sg::grid {

namespace {

const double kPi = std::acos(-1.0);

std::string place_of(const io::Patch& patch) {
  return "patch " + std::to_string(patch.id);
}

double model_size(const io::Patch& patch) {
  return std::max(nurbs::bounding_box_diagonal(patch.surface.poles), 1e-300);
}

// ---------------------------------------------------------------------------------------------
// The whole parametric rectangle.

bool closed_between(const io::Patch& patch, UV a0, UV a1, UV b0, UV b1, double tol) {
  // S along the segment a0-a1 equals S along b0-b1, point for point.
  for (int k = 0; k <= 8; ++k) {
    const double r = k / 8.0;
    const Vec3 pa =
        nurbs::surface_point(patch.surface, a0.u + r * (a1.u - a0.u), a0.v + r * (a1.v - a0.v));
    const Vec3 pb =
        nurbs::surface_point(patch.surface, b0.u + r * (b1.u - b0.u), b0.v + r * (b1.v - b0.v));
    if (distance(pa, pb) > tol) return false;
  }
  return true;
}

bool collapsed_segment(const io::Patch& patch, UV a, UV b, double tol) {
  const Vec3 p0 = nurbs::surface_point(patch.surface, a.u, a.v);
  for (int k = 1; k <= 8; ++k) {
    const double r = k / 8.0;
    const Vec3 p =
        nurbs::surface_point(patch.surface, a.u + r * (b.u - a.u), a.v + r * (b.v - a.v));
    if (distance(p, p0) > tol) return false;
  }
  return true;
}

FaceRegion rectangle_region(const io::Patch& patch) {
  const double tol = 1e-9 * model_size(patch);
  const UV c00{patch.u_min, patch.v_min}, c10{patch.u_max, patch.v_min};
  const UV c11{patch.u_max, patch.v_max}, c01{patch.u_min, patch.v_max};
  const bool whole_u = patch.u_min <= patch.surface.u_first() + 1e-12 &&
                       patch.u_max >= patch.surface.u_last() - 1e-12;
  const bool whole_v = patch.v_min <= patch.surface.v_first() + 1e-12 &&
                       patch.v_max >= patch.surface.v_last() - 1e-12;
  const bool closed_u =
      (patch.surface.periodic_u && whole_u) || closed_between(patch, c00, c01, c10, c11, tol);
  const bool closed_v =
      (patch.surface.periodic_v && whole_v) || closed_between(patch, c00, c10, c01, c11, tol);
  // Corners P0..P3 counter-clockwise; jmin = P0->P1, imax = P1->P2, jmax = P3->P2, imin = P0->P3.
  std::array<UV, 4> P = {c00, c10, c11, c01};
  bool periodic_i = closed_u, periodic_j = closed_v;
  if (closed_v && !closed_u) { // i along v, j along -u: periodic in i
    P = {c10, c11, c01, c00};
    periodic_i = true, periodic_j = false;
  }
  FaceRegion region;
  region.periodic_i = periodic_i;
  region.periodic_j = periodic_j;
  const std::array<std::pair<UV, UV>, 4> ends = {std::pair{P[0], P[3]}, std::pair{P[1], P[2]},
                                                 std::pair{P[0], P[1]}, std::pair{P[3], P[2]}};
  for (int k = 0; k < 4; ++k) {
    RegionSide& side = region.sides[k];
    side.path = SidePath::line(patch.surface, ends[k].first, ends[k].second);
    side.side.kind = io::SideKind::line;
    const bool i_side = k == int(io::Side::imin) || k == int(io::Side::imax);
    if ((i_side && periodic_i) || (!i_side && periodic_j))
      side.side.kind = io::SideKind::periodic;
    else if (collapsed_segment(patch, ends[k].first, ends[k].second, tol))
      side.side.kind = io::SideKind::degenerate;
  }
  region.description = periodic_i && periodic_j ? "parametric rectangle, periodic in i and j"
                       : periodic_i             ? (closed_u ? "parametric rectangle, periodic in u"
                                                            : "parametric rectangle, periodic in v (i along v)")
                                                : "parametric rectangle";
  return region;
}

// ---------------------------------------------------------------------------------------------
// A CAD face's outer loop.

struct DirectedUse {
  int use = 0; // index into the outer loop's edges
  double t_from = 0, t_to = 0;
  UV start, end;
  Vec3 tangent_start, tangent_end; // 3D, in the direction of travel
  bool degenerate = false, seam = false;
};

UV pcurve_uv(const nurbs::BSplineCurve& c, double t) {
  const Vec3 p = nurbs::curve_point(c, t);
  return {p.x, p.y};
}

Vec3 tangent_3d(const io::Patch& patch, const nurbs::BSplineCurve& c, double t, double direction) {
  const nurbs::CurveDerivatives d = nurbs::evaluate_curve(c, t);
  const nurbs::SurfaceDerivatives s = nurbs::evaluate_surface(patch.surface, d.c.x, d.c.y);
  return direction * (d.c_t.x * s.s_u + d.c_t.y * s.s_v);
}

// A side as a chain of directed uses (or, empty, a point: the collapsed side of a 3-sided face).
struct Chain {
  std::vector<DirectedUse> uses;
  UV point; // for an empty chain
};

Chain reversed_chain(const Chain& c) {
  Chain r;
  r.point = c.point;
  for (auto it = c.uses.rbegin(); it != c.uses.rend(); ++it) {
    DirectedUse d = *it;
    std::swap(d.t_from, d.t_to);
    std::swap(d.start, d.end);
    std::swap(d.tangent_start, d.tangent_end);
    d.tangent_start = -d.tangent_start, d.tangent_end = -d.tangent_end;
    r.uses.push_back(d);
  }
  return r;
}

bool chain_degenerate(const Chain& c) {
  return std::all_of(c.uses.begin(), c.uses.end(),
                     [](const DirectedUse& d) { return d.degenerate; });
}

bool chain_seam(const Chain& c) {
  return !c.uses.empty() &&
         std::all_of(c.uses.begin(), c.uses.end(), [](const DirectedUse& d) { return d.seam; });
}

UV chain_start(const Chain& c) {
  return c.uses.empty() ? c.point : c.uses.front().start;
}
UV chain_end(const Chain& c) {
  return c.uses.empty() ? c.point : c.uses.back().end;
}

RegionSide make_side(const io::Patch& patch, int loop, const Chain& c) {
  RegionSide side;
  if (c.uses.empty()) {
    side.side.kind = io::SideKind::degenerate;
    side.path = SidePath::line(patch.surface, c.point, c.point);
    return side;
  }
  for (const DirectedUse& d : c.uses) side.side.segments.push_back({loop, d.use, d.t_from, d.t_to});
  side.path = SidePath::curves(patch, side.side.segments);
  side.side.kind = chain_seam(c)         ? io::SideKind::periodic
                   : chain_degenerate(c) ? io::SideKind::degenerate
                                         : io::SideKind::curves;
  return side;
}

// Counter-clockwise sides S0..S3 (S_k from corner k to corner k+1) into grid sides, starting at
// S_r: jmin = S_r, imax = S_r+1, jmax = reverse(S_r+2), imin = reverse(S_r+3).
void assign_sides(FaceRegion& region, const io::Patch& patch, int loop,
                  const std::array<Chain, 4>& S, int r) {
  region.sides[int(io::Side::jmin)] = make_side(patch, loop, S[r % 4]);
  region.sides[int(io::Side::imax)] = make_side(patch, loop, S[(r + 1) % 4]);
  region.sides[int(io::Side::jmax)] = make_side(patch, loop, reversed_chain(S[(r + 2) % 4]));
  region.sides[int(io::Side::imin)] = make_side(patch, loop, reversed_chain(S[(r + 3) % 4]));
}

DirectedUse directed_use(const io::Patch& patch, int loop, int use, double t_from, double t_to,
                         bool degenerate, bool seam) {
  const nurbs::BSplineCurve& c = patch.loops[loop].edges[use].pcurve;
  DirectedUse d;
  d.use = use;
  d.t_from = t_from, d.t_to = t_to;
  d.start = pcurve_uv(c, t_from);
  d.end = pcurve_uv(c, t_to);
  const double dir = t_to >= t_from ? 1.0 : -1.0;
  d.tangent_start = tangent_3d(patch, c, t_from, dir);
  d.tangent_end = tangent_3d(patch, c, t_to, dir);
  d.degenerate = degenerate, d.seam = seam;
  return d;
}

double use_length(const io::Patch& patch, int loop, const DirectedUse& d) {
  return SidePath::curves(patch, {{loop, d.use, d.t_from, d.t_to}}).length();
}

double chain_length(const io::Patch& patch, int loop, const Chain& c) {
  double length = 0;
  for (const DirectedUse& d : c.uses) length += use_length(patch, loop, d);
  return length;
}

// Split a chain at its 3D arc-length midpoint (inside an edge use if need be).
void split_chain(const io::Patch& patch, int loop, const Chain& c, Chain& a, Chain& b) {
  const double half = 0.5 * chain_length(patch, loop, c);
  double done = 0;
  size_t k = 0;
  a.uses.clear(), b.uses.clear();
  for (; k < c.uses.size(); ++k) {
    const double length = use_length(patch, loop, c.uses[k]);
    if (done + length >= half) break;
    a.uses.push_back(c.uses[k]);
    done += length;
  }
  if (k == c.uses.size()) k = c.uses.size() - 1; // rounding: split the last use
  const DirectedUse& d = c.uses[k];
  const SidePath path = SidePath::curves(patch, {{loop, d.use, d.t_from, d.t_to}});
  const double s = path.s_at_length(half - done);
  const double t_mid = d.t_from + s * (d.t_to - d.t_from);
  a.uses.push_back(directed_use(patch, loop, d.use, d.t_from, t_mid, d.degenerate, d.seam));
  b.uses.push_back(directed_use(patch, loop, d.use, t_mid, d.t_to, d.degenerate, d.seam));
  for (size_t q = k + 1; q < c.uses.size(); ++q) b.uses.push_back(c.uses[q]);
  a.point = chain_start(a), b.point = chain_start(b);
}

double turn_degrees(Vec3 in, Vec3 out) {
  const double a = norm(in), b = norm(out);
  if (a <= 0 || b <= 0) return 180.0;
  const double c = std::clamp(dot(in, out) / (a * b), -1.0, 1.0);
  return std::acos(c) * 180.0 / kPi;
}

// ---- loop_region, step by step.

// Tolerances of the loop analysis.
// An edge use whose points on the surface stay within this fraction of the patch size of its start
// (sampled at kCollapseSamples points) is degenerate (a pole without its degenerate flag).
constexpr double kCollapsedFraction = 1e-7;
constexpr int kCollapseSamples = 8;
// Consecutive uses join when their ends agree in (u,v) to this fraction of the domain, or in 3D
// to this fraction of the patch size or kEdgeToleranceFactor times the edges' CAD tolerance.
constexpr double kClosedUvFraction = 1e-6;
constexpr double kClosedModelFraction = 1e-6;
constexpr double kEdgeToleranceFactor = 10.0;
// Samples per edge use for the loop's signed area in (u,v) (its orientation).
constexpr int kAreaSamplesPerUse = 16;
// With more than four junctions beyond --corner-angle, the four sharpest are the corners when
// they turn this many degrees more than the fifth.
constexpr double kClearlySharpestGap = 15.0;
// corner_alternatives: at most this many convex junctions (those that turn most) are combined.
constexpr int kMaxSearchCorners = 8;
// corner_alternatives on a smooth loop (fewer than 3 corners by corner_angle): its convex
// junctions turning by more than this fraction of corner_angle are the candidates.
constexpr double kSmoothLoopCornerFraction = 0.5;
// Ties in "runs most nearly along +u" go to the earlier side.
constexpr double kTieBreak = 1e-9;
// Named split points closer than this fraction of the loop (to each other or to a corner) are
// refused: a side of no length.
constexpr double kSplitPointGap = 1e-6;
// split_alternatives: the split points at equal fractions of their side, then moved along it by
// these fractions of the side (the least first: the default's shape kept where it can be); the loop
// fractions rounded to 1/kSplitDecimals (printable as
// --split-at).
constexpr double kSplitShifts[] = {0.0,       1.0 / 128, -1.0 / 128, 1.0 / 64, -1.0 / 64, 1.0 / 32,
                                   -1.0 / 32, 1.0 / 16,  -1.0 / 16,  1.0 / 8,  -1.0 / 8};
constexpr double kSplitDecimals = 1e4;

// The outer loop's index; the face must have no holes.
int outer_loop_of(const io::Patch& patch) {
  const std::string place = place_of(patch);
  int outer = -1, holes = 0;
  for (int k = 0; k < int(patch.loops.size()); ++k) {
    if (patch.loops[k].outer && outer < 0)
      outer = k;
    else
      ++holes;
  }
  if (outer < 0) throw_bad_input("", place, "the face has no outer loop");
  if (holes > 0)
    throw_bad_input("", place,
                    "the face has " + std::to_string(holes) + (holes == 1 ? " hole" : " holes") +
                        " (inner loops): a face with holes is not one structured block");
  if (patch.loops[outer].edges.empty()) throw_bad_input("", place, "the outer loop has no edges");
  return outer;
}

// The loop's uses in file order with their ends, tangents, and seam and degenerate flags (a seam:
// an edge used twice in the loop).
std::vector<DirectedUse> directed_uses(const io::Patch& patch, const io::Loop& loop,
                                       const io::PatchFile* file) {
  const int m = int(loop.edges.size());
  const double tol3 = kCollapsedFraction * model_size(patch);
  std::map<int, int> use_count;
  for (const io::EdgeUse& e : loop.edges) ++use_count[e.edge_id];
  std::vector<DirectedUse> uses(m);
  for (int k = 0; k < m; ++k) {
    const io::EdgeUse& e = loop.edges[k];
    DirectedUse& d = uses[k];
    d.use = k;
    d.t_from = e.reversed ? e.t_last : e.t_first;
    d.t_to = e.reversed ? e.t_first : e.t_last;
    d.start = pcurve_uv(e.pcurve, d.t_from);
    d.end = pcurve_uv(e.pcurve, d.t_to);
    const double dir = d.t_to >= d.t_from ? 1.0 : -1.0;
    d.tangent_start = tangent_3d(patch, e.pcurve, d.t_from, dir);
    d.tangent_end = tangent_3d(patch, e.pcurve, d.t_to, dir);
    d.seam = e.seam || use_count[e.edge_id] >= 2;
    const io::Edge* edge = file ? file->find_edge(e.edge_id) : nullptr;
    bool collapsed = edge && edge->degenerate;
    if (!collapsed) { // no 3D extent on the surface either
      collapsed = true;
      const Vec3 p0 = nurbs::surface_point(patch.surface, d.start.u, d.start.v);
      for (int q = 1; q <= kCollapseSamples && collapsed; ++q) {
        const UV p = pcurve_uv(e.pcurve, d.t_from + (d.t_to - d.t_from) * q / kCollapseSamples);
        collapsed = distance(nurbs::surface_point(patch.surface, p.u, p.v), p0) <= tol3;
      }
    }
    d.degenerate = collapsed && !d.seam;
  }
  return uses;
}

// Closed? In (u,v), or else in 3D within the CAD tolerance: imported pcurves may jump in (u,v)
// where the surface collapses (a pole without its degenerate edge) or miss by their approximation
// error; such a junction joins the same 3D point.
void check_closed(const io::Patch& patch, const io::Loop& loop,
                  const std::vector<DirectedUse>& uses, const io::PatchFile* file) {
  const int m = int(uses.size());
  const double du = std::max(patch.u_max - patch.u_min, 1e-300),
               dv = std::max(patch.v_max - patch.v_min, 1e-300);
  for (int k = 0; k < m; ++k) {
    const int next = (k + 1) % m;
    const UV a = uses[k].end, b = uses[next].start;
    if (std::abs(a.u - b.u) <= kClosedUvFraction * du &&
        std::abs(a.v - b.v) <= kClosedUvFraction * dv)
      continue;
    double tolerance = kClosedModelFraction * model_size(patch);
    for (int q : {k, next})
      if (const io::Edge* e = file ? file->find_edge(loop.edges[q].edge_id) : nullptr)
        tolerance = std::max(tolerance, kEdgeToleranceFactor * e->tolerance);
    const double gap = distance(nurbs::surface_point(patch.surface, a.u, a.v),
                                nurbs::surface_point(patch.surface, b.u, b.v));
    if (gap <= tolerance) continue;
    std::ostringstream why;
    why << "the outer loop is not closed: edge use " << k << " ends at (u,v) = (" << a.u << ", "
        << a.v << "), use " << next << " starts at (" << b.u << ", " << b.v << "), " << gap
        << " apart in 3D (tolerance " << tolerance << ")";
    throw_bad_input("", place_of(patch), why.str());
  }
}

// The loop counter-clockwise in (u,v) (by its signed area); vertex p = where use D[p] starts.
struct CcwLoop {
  std::vector<DirectedUse> D;
  bool ccw = true; // the file's order was counter-clockwise already
  int size() const { return int(D.size()); }
  int position_of_vertex(int file_vertex) const {
    return ccw ? file_vertex : (size() - file_vertex) % size();
  }
  Chain chain(int from, int to) const { // D[from .. to-1] cyclically
    Chain c;
    for (int p = from; p != to; p = (p + 1) % size()) c.uses.push_back(D[p]);
    c.point = D[from % size()].start;
    return c;
  }
};

CcwLoop counter_clockwise(const io::Loop& loop, const std::vector<DirectedUse>& uses) {
  double area = 0;
  std::vector<UV> poly;
  for (size_t k = 0; k < uses.size(); ++k)
    for (int q = 0; q < kAreaSamplesPerUse; ++q)
      poly.push_back(
          pcurve_uv(loop.edges[k].pcurve,
                    uses[k].t_from + (uses[k].t_to - uses[k].t_from) * q / kAreaSamplesPerUse));
  for (size_t k = 0; k < poly.size(); ++k) {
    const UV a = poly[k], b = poly[(k + 1) % poly.size()];
    area += a.u * b.v - b.u * a.v;
  }
  CcwLoop L;
  L.ccw = area >= 0;
  if (L.ccw) {
    L.D = uses;
  } else {
    Chain all;
    all.uses = uses;
    L.D = reversed_chain(all).uses;
  }
  return L;
}

// How nearly a chain runs along +u (1: exactly), -2 for a collapsed one (which goes to jmax).
double along_u(const io::Patch& patch, const Chain& c) {
  if (c.uses.empty() || chain_degenerate(c)) return -2.0;
  const double du = std::max(patch.u_max - patch.u_min, 1e-300),
               dv = std::max(patch.v_max - patch.v_min, 1e-300);
  const UV a = chain_start(c), b = chain_end(c);
  const double eu = (b.u - a.u) / du, ev = (b.v - a.v) / dv, len = std::hypot(eu, ev);
  return len > 0 ? eu / len : -1.0;
}

// A loop with seam uses: the seams are imin and imax (one seam), or all four sides (a torus).
FaceRegion periodic_region(const io::Patch& patch, int outer, const CcwLoop& L,
                           const std::vector<int>& seams, const FaceRegionOptions& options) {
  const std::string place = place_of(patch);
  const io::Loop& loop = patch.loops[outer];
  const std::vector<DirectedUse>& D = L.D;
  const int m = L.size();
  if (!options.corners.empty())
    throw_bad_input("", place, "--corners does not apply to a periodic face (its seam is the cut)");
  if (!options.split_at.empty())
    throw_usage("--split-at does not apply to a periodic face (" + place + ")");
  FaceRegion region;
  std::ostringstream description;
  if (seams.size() == 2) {
    const int p = seams[0], q = seams[1];
    std::array<Chain, 4> S;
    S[0].uses = {D[p]};
    S[1] = L.chain((p + 1) % m, q);
    S[1].point = D[p].end;
    S[2].uses = {D[q]};
    S[3] = L.chain((q + 1) % m, p);
    S[3].point = D[q].end;
    // jmin is S1 or S3: not a collapsed chain (that goes to jmax), else the one running most
    // nearly along +u.
    const int r = along_u(patch, S[3]) > along_u(patch, S[1]) + kTieBreak ? 3 : 1;
    assign_sides(region, patch, outer, S, r);
    region.periodic_i = true;
    description << "periodic face (seam), " << m << " edge uses";
  } else if (seams.size() == 4 && m == 4 && D[0].seam && D[1].seam &&
             loop.edges[D[0].use].edge_id == loop.edges[D[2].use].edge_id &&
             loop.edges[D[1].use].edge_id == loop.edges[D[3].use].edge_id) {
    std::array<Chain, 4> S;
    for (int k = 0; k < 4; ++k) S[k].uses = {D[k]};
    assign_sides(region, patch, outer, S, 0);
    region.periodic_i = region.periodic_j = true;
    description << "doubly periodic face (two seams)";
  } else {
    throw_bad_input("", place,
                    "the outer loop has " + std::to_string(seams.size()) +
                        " seam edge uses mixed with other edges: not one periodic block");
  }
  region.description = description.str();
  return region;
}

// The 3D turning angle at each vertex p of the loop (from D[p-1] into D[p]); 180 at either end of
// a degenerate use, so that it is a side of its own.
std::vector<double> junction_turns(const CcwLoop& L) {
  const int m = L.size();
  std::vector<double> turn(m);
  for (int p = 0; p < m; ++p) {
    const DirectedUse& in = L.D[(p + m - 1) % m];
    const DirectedUse& out = L.D[p];
    turn[p] =
        (in.degenerate || out.degenerate) ? 180.0 : turn_degrees(in.tangent_end, out.tangent_start);
  }
  return turn;
}

// The turns signed: positive turning left about S_u x S_v (convex, interior angle 180 - turn),
// negative turning right (reflex, 180 + |turn|).
std::vector<double> signed_turns(const io::Patch& patch, const CcwLoop& L,
                                 const std::vector<double>& turn) {
  const int m = L.size();
  std::vector<double> out(m);
  for (int p = 0; p < m; ++p) {
    const DirectedUse& d = L.D[p];
    const DirectedUse& in = L.D[(p + m - 1) % m];
    const nurbs::SurfaceDerivatives s =
        nurbs::evaluate_surface(patch.surface, d.start.u, d.start.v);
    const double side = dot(cross(in.tangent_end, d.tangent_start), cross(s.s_u, s.s_v));
    out[p] = side < 0 ? -turn[p] : turn[p];
  }
  return out;
}

struct Corners {
  std::vector<int> at;          // positions in D, ascending
  int collapse_at = -1;         // a corner that becomes a collapsed side (three-sided face)
  bool smooth = false;          // fewer than 3 corners: sides split at arc-length midpoints
  int origin = -1;              // the corner of node (0,0), when named
  std::vector<double> split_at; // a smooth loop's named split points (FaceRegionOptions)
  std::string description;
};

// Named corners (--corners), the four junctions of a four-edge loop, or the junctions turning by
// more than corner_angle.
Corners find_corners(const io::Patch& patch, const CcwLoop& L, const std::vector<double>& turn,
                     const FaceRegionOptions& options) {
  const std::string place = place_of(patch);
  const int m = L.size();
  Corners c;
  std::ostringstream description;
  if (!options.corners.empty()) {
    const auto& named = options.corners;
    if (named.size() != 3 && named.size() != 4)
      throw_usage("--corners: name 3 or 4 corners (outer-loop use indices), got " +
                  std::to_string(named.size()));
    for (int k : named) {
      if (k < 0 || k >= m)
        throw_bad_input("", place,
                        "--corners: " + std::to_string(k) +
                            " is not an edge use of the outer loop (0.." + std::to_string(m - 1) +
                            ")");
      c.at.push_back(L.position_of_vertex(k));
    }
    c.origin = c.at[0];
    if (named.size() == 3) c.collapse_at = c.at[2];
    std::sort(c.at.begin(), c.at.end());
    if (std::adjacent_find(c.at.begin(), c.at.end()) != c.at.end())
      throw_bad_input("", place, "--corners names the same corner twice");
    description << "corners named";
  } else if (m == 4) {
    c.at = {0, 1, 2, 3};
    description << "4 edges";
  } else {
    std::vector<int> order(m);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return turn[a] > turn[b]; });
    int count = 0;
    while (count < m && turn[order[count]] > options.corner_angle) ++count;
    if (count > 4 && turn[order[3]] - turn[order[4]] >= kClearlySharpestGap) count = 4;
    if (count > 4) {
      std::ostringstream why;
      why.precision(3);
      why << "the outer loop (" << m << " edge uses) has " << count
          << " corners turning by more than " << options.corner_angle
          << " degrees; a structured block needs 3 or 4: name them with --corners (edge use: "
             "turn at its start, sharpest first:";
      for (int k = 0; k < std::min(count, 12); ++k)
        why << (k ? "," : "") << " " << L.position_of_vertex(order[k]) << ": " << turn[order[k]]
            << " deg";
      why << (count > 12 ? ", ..." : "") << "; sg-info --loops lists every junction)";
      throw_bad_input("", place, why.str());
    }
    c.at.assign(order.begin(), order.begin() + count);
    if (count < 3) {
      // A smooth loop (a disc, a rounded face): keep its corners and split the longest side at
      // its 3D arc-length midpoint until there are four sides, or split where named.
      c.smooth = true;
      c.split_at = options.split_at;
      if (!c.split_at.empty() && int(c.split_at.size()) != 4 - count)
        throw_usage("--split-at: " + place + " has " + std::to_string(count) +
                    (count == 1 ? " corner" : " corners") + ", so it takes " +
                    std::to_string(4 - count) + " split points, got " +
                    std::to_string(c.split_at.size()));
      if (c.at.empty() && c.split_at.empty()) c.at = {0};
      description << count << (count == 1 ? " corner" : " corners") << " from " << m
                  << (m == 1 ? " edge" : " edges")
                  << (c.split_at.empty() ? ", split at arc-length midpoints"
                                         : ", split at the named points");
    } else {
      description << count << " corners from " << m << " edges";
      if (count == 3) c.collapse_at = order[0]; // the sharpest corner collapses
    }
    std::sort(c.at.begin(), c.at.end());
  }
  c.description = description.str();
  return c;
}

// A point of the loop: at 3D arc length s from vertex 0, on use D[p] at pcurve parameter t;
// corner >= 0 for a corner (its position), -1 for a split point.
struct LoopPoint {
  double s = 0;
  int p = 0;
  double t = 0;
  int corner = -1;
};

// The 3D arc length from vertex 0 to each vertex p of the loop, and the loop's length last.
std::vector<double> loop_starts(const io::Patch& patch, int outer, const CcwLoop& L) {
  std::vector<double> start(size_t(L.size()) + 1, 0.0);
  for (int p = 0; p < L.size(); ++p) start[p + 1] = start[p] + use_length(patch, outer, L.D[p]);
  return start;
}

// The part of D[p] from parameter a to b (both in its direction), if it has any.
void append_part(const io::Patch& patch, int outer, const DirectedUse& d, double a, double b,
                 Chain& chain) {
  if (a == b) return;
  chain.uses.push_back(directed_use(patch, outer, d.use, a, b, d.degenerate, d.seam));
}

// The chain from point a to point b, counter-clockwise.
Chain chain_between(const io::Patch& patch, int outer, const CcwLoop& L, const LoopPoint& a,
                    const LoopPoint& b) {
  const int m = L.size();
  Chain chain;
  chain.point = pcurve_uv(patch.loops[outer].edges[L.D[a.p].use].pcurve, a.t);
  if (a.p == b.p && b.s > a.s) {
    append_part(patch, outer, L.D[a.p], a.t, b.t, chain);
    return chain;
  }
  append_part(patch, outer, L.D[a.p], a.t, L.D[a.p].t_to, chain);
  for (int p = (a.p + 1) % m; p != b.p; p = (p + 1) % m) chain.uses.push_back(L.D[p]);
  append_part(patch, outer, L.D[b.p], L.D[b.p].t_from, b.t, chain);
  return chain;
}

// A smooth loop cut at its corners and at the named split points (fractions of its 3D arc
// length from vertex 0, Corners::split_at).
std::vector<Chain> sides_split_at(const io::Patch& patch, int outer, const CcwLoop& L,
                                  const Corners& c, std::vector<int>& side_start) {
  const int m = L.size();
  const std::vector<double> start = loop_starts(patch, outer, L);
  const double total = start[m];
  std::vector<LoopPoint> points;
  for (int p : c.at) points.push_back({start[p], p, L.D[p].t_from, p});
  for (double f : c.split_at) {
    if (!(f >= 0 && f < 1))
      throw_usage("--split-at: " + std::to_string(f) + " is not in [0,1) (a fraction of the loop)");
    const double s = f * total;
    int p = 0;
    while (p + 1 < m && start[p + 1] <= s) ++p;
    const DirectedUse& d = L.D[p];
    const SidePath path = SidePath::curves(patch, {{outer, d.use, d.t_from, d.t_to}});
    const double r = s > start[p] ? path.s_at_length(s - start[p]) : 0.0;
    points.push_back({s, p, d.t_from + r * (d.t_to - d.t_from), -1});
  }
  std::sort(points.begin(), points.end(),
            [](const LoopPoint& a, const LoopPoint& b) { return a.s < b.s; });
  for (size_t k = 0; k < points.size(); ++k) {
    const LoopPoint& a = points[k];
    const LoopPoint& b = points[(k + 1) % points.size()];
    const double gap = b.s - a.s + (k + 1 == points.size() ? total : 0.0);
    if (gap <= kSplitPointGap * total)
      throw_usage("--split-at: two of the corners and split points of " + place_of(patch) +
                  " coincide");
  }
  std::vector<Chain> sides;
  side_start.clear();
  for (size_t k = 0; k < points.size(); ++k) {
    sides.push_back(chain_between(patch, outer, L, points[k], points[(k + 1) % points.size()]));
    side_start.push_back(points[k].corner);
  }
  return sides;
}

// The chains between consecutive corners (a point chain at a collapsed corner), split at 3D
// arc-length midpoints while a smooth loop has fewer than four. side_start: each side's corner
// (-1 for a split point).
std::vector<Chain> sides_between(const io::Patch& patch, int outer, const CcwLoop& L,
                                 const Corners& c, std::vector<int>& side_start) {
  if (c.smooth && !c.split_at.empty()) return sides_split_at(patch, outer, L, c, side_start);
  const int m = L.size(), nc = int(c.at.size());
  std::vector<Chain> sides;
  side_start.clear();
  for (int k = 0; k < nc; ++k) {
    const int from = c.at[k], to = c.at[(k + 1) % nc];
    if (from == c.collapse_at) {
      Chain point;
      point.point = L.D[from].start;
      sides.push_back(point);
      side_start.push_back(from);
    }
    if (nc == 1) { // the whole loop from its one corner
      Chain whole;
      for (int q = 0; q < m; ++q) whole.uses.push_back(L.D[(from + q) % m]);
      whole.point = L.D[from].start;
      sides.push_back(whole);
    } else {
      sides.push_back(L.chain(from, to));
    }
    side_start.push_back(from);
  }
  while (c.smooth && sides.size() < 4) {
    size_t longest = 0;
    double longest_length = -1;
    for (size_t k = 0; k < sides.size(); ++k) {
      const double length = chain_length(patch, outer, sides[k]);
      if (length > longest_length) longest_length = length, longest = k;
    }
    Chain a, b;
    split_chain(patch, outer, sides[longest], a, b);
    sides[longest] = a;
    sides.insert(sides.begin() + longest + 1, b);
    side_start.insert(side_start.begin() + longest + 1, -1);
  }
  if (sides.size() != 4)
    throw_bad_input("", place_of(patch), "could not cut the outer loop into 4 sides");
  return sides;
}

// Which side is jmin: the one starting at the named origin, else opposite a collapsed side, else
// the one running most nearly along +u.
int jmin_side(const io::Patch& patch, const std::array<Chain, 4>& S,
              const std::vector<int>& side_start, int origin) {
  if (origin >= 0) {
    for (int k = 0; k < 4; ++k)
      if (side_start[k] == origin && !S[k].uses.empty()) return k;
    return 0;
  }
  int collapsed = -1;
  for (int k = 0; k < 4; ++k)
    if (S[k].uses.empty() || chain_degenerate(S[k])) collapsed = k;
  if (collapsed >= 0) return (collapsed + 2) % 4; // the collapsed side at jmax
  int r = 0;
  double best = -1e300;
  for (int k = 0; k < 4; ++k) {
    const double a = along_u(patch, S[k]);
    if (a > best + kTieBreak) best = a, r = k;
  }
  return r;
}

FaceRegion loop_region(const io::Patch& patch, const FaceRegionOptions& options,
                       const io::PatchFile* file) {
  const int outer = outer_loop_of(patch);
  const io::Loop& loop = patch.loops[outer];
  const std::vector<DirectedUse> uses = directed_uses(patch, loop, file);
  check_closed(patch, loop, uses, file);
  const CcwLoop L = counter_clockwise(loop, uses);
  std::vector<int> seams;
  for (int p = 0; p < L.size(); ++p)
    if (L.D[p].seam) seams.push_back(p);
  if (!seams.empty()) return periodic_region(patch, outer, L, seams, options);

  const Corners corners = find_corners(patch, L, junction_turns(L), options);
  if (!options.split_at.empty() && !corners.smooth)
    throw_usage("--split-at applies to a loop with fewer than 3 corners; " + place_of(patch) +
                " is cut at its corners (" + corners.description + ")");
  std::vector<int> side_start;
  const std::vector<Chain> sides = sides_between(patch, outer, L, corners, side_start);
  const std::array<Chain, 4> S = {sides[0], sides[1], sides[2], sides[3]};
  FaceRegion region;
  assign_sides(region, patch, outer, S, jmin_side(patch, S, side_start, corners.origin));
  region.description = corners.description;
  if (corners.collapse_at >= 0) region.description += ", three-sided (collapsed corner)";
  return region;
}

// The corner sets tried after the default: subsets of the convex junctions turning by more than
// corner_angle (the kMaxSearchCorners that turn most), of four, then of three with each of them
// collapsed; within a size, by the sum of their turns, most first.
struct CornerSet {
  std::vector<int> at; // positions in D, ascending
  int collapse_at = -1;
  double turn_sum = 0;
};

std::vector<CornerSet> candidate_sets(const std::vector<double>& signed_turn, double corner_angle,
                                      const Corners& default_corners) {
  std::vector<int> convex;
  for (int p = 0; p < int(signed_turn.size()); ++p)
    if (signed_turn[p] > corner_angle) convex.push_back(p);
  std::stable_sort(convex.begin(), convex.end(),
                   [&](int a, int b) { return signed_turn[a] > signed_turn[b]; });
  if (convex.size() > size_t(kMaxSearchCorners)) convex.resize(kMaxSearchCorners);
  std::sort(convex.begin(), convex.end());
  const int n = int(convex.size());
  std::vector<CornerSet> sets;
  for (int size = 4; size >= 3; --size) {
    std::vector<CornerSet> of_size;
    for (int mask = 0; mask < (1 << n); ++mask) {
      int bits = 0;
      for (int k = 0; k < n; ++k) bits += (mask >> k) & 1;
      if (bits != size) continue;
      CornerSet c;
      for (int k = 0; k < n; ++k)
        if (mask & (1 << k)) c.at.push_back(convex[k]), c.turn_sum += signed_turn[convex[k]];
      if (size == 4) {
        of_size.push_back(c);
        continue;
      }
      for (int collapse : c.at) {
        CornerSet t = c;
        t.collapse_at = collapse;
        of_size.push_back(t);
      }
    }
    std::stable_sort(of_size.begin(), of_size.end(), [](const CornerSet& a, const CornerSet& b) {
      return a.turn_sum > b.turn_sum + kTieBreak;
    });
    for (const CornerSet& c : of_size)
      if (c.at != default_corners.at || c.collapse_at != default_corners.collapse_at)
        sets.push_back(c);
  }
  return sets;
}

// The outer loop counter-clockwise with its junctions' turns, for the corner and split-point
// searches; none on periodic faces and poles, which keep their construction.
struct SearchedLoop {
  int outer = 0;
  CcwLoop L;
  std::vector<double> turn;
};
std::optional<SearchedLoop> searched_loop(const io::Patch& patch, const io::PatchFile* file) {
  SearchedLoop out;
  out.outer = outer_loop_of(patch);
  const io::Loop& loop = patch.loops[out.outer];
  const std::vector<DirectedUse> uses = directed_uses(patch, loop, file);
  check_closed(patch, loop, uses, file);
  out.L = counter_clockwise(loop, uses);
  for (const DirectedUse& d : out.L.D)
    if (d.seam || d.degenerate) return std::nullopt;
  out.turn = junction_turns(out.L);
  return out;
}

} // namespace

std::vector<std::vector<int>> corner_alternatives(const io::Patch& patch,
                                                  const FaceRegionOptions& options,
                                                  const io::PatchFile* file) {
  if (patch.loops.empty() || !options.corners.empty()) return {};
  const std::optional<SearchedLoop> searched = searched_loop(patch, file);
  if (!searched) return {};
  const int outer = searched->outer;
  const CcwLoop& L = searched->L;
  const std::vector<double>& turn = searched->turn;
  const Corners default_corners = find_corners(patch, L, turn, options);
  // A smooth loop (cut at arc-length points) may still have kinks short of corner_angle.
  const double least_turn =
      options.corner_angle * (default_corners.smooth ? kSmoothLoopCornerFraction : 1.0);
  std::vector<std::vector<int>> named;
  for (const CornerSet& set :
       candidate_sets(signed_turns(patch, L, turn), least_turn, default_corners)) {
    Corners c;
    c.at = set.at;
    c.collapse_at = set.collapse_at;
    std::vector<int> side_start;
    const std::vector<Chain> sides = sides_between(patch, outer, L, c, side_start);
    const std::array<Chain, 4> S = {sides[0], sides[1], sides[2], sides[3]};
    const int r = jmin_side(patch, S, side_start, -1);
    // --corners order: the corners of nodes (0,0), (ni-1,0), (ni-1,nj-1)[, (0,nj-1)], the
    // third of three the collapsed one (at jmax); vertex positions back to file-order indices.
    // Four corners in both orientations (i along one pair of sides or the other: ni and nj
    // differ), the default rule's first.
    for (int turn_by = 0; turn_by < (set.at.size() == 4 ? 2 : 1); ++turn_by) {
      std::vector<int> corners;
      for (int k = 0; k < int(set.at.size()); ++k)
        corners.push_back(L.position_of_vertex(side_start[(r + turn_by + k) % 4]));
      named.push_back(corners);
    }
  }
  return named;
}

std::vector<std::vector<double>> split_alternatives(const io::Patch& patch,
                                                    const FaceRegionOptions& options,
                                                    const io::PatchFile* file) {
  if (patch.loops.empty() || !options.corners.empty() || !options.split_at.empty()) return {};
  const std::optional<SearchedLoop> searched = searched_loop(patch, file);
  if (!searched) return {};
  const int outer = searched->outer;
  const CcwLoop& L = searched->L;
  const std::vector<double>& turn = searched->turn;
  const Corners c = find_corners(patch, L, turn, options);
  if (!c.smooth) return {};
  const std::vector<double> start = loop_starts(patch, outer, L);
  const double total = start.back();
  // The sides between the corners (the loop's own, not vertex 0 when it has none): their starts
  // and lengths along the loop.
  std::vector<double> from, length;
  for (int p : c.at)
    if (turn[p] > options.corner_angle) from.push_back(start[p]);
  const int k = int(from.size());
  if (k == 0) from = {0.0};
  for (size_t q = 0; q < from.size(); ++q)
    length.push_back(q + 1 < from.size() ? from[q + 1] - from[q] : from[0] + total - from[q]);
  // Every share of the 4 - k points among the sides (n[q] on side q).
  std::vector<std::vector<int>> shares;
  if (k <= 1)
    shares = {{4 - k}};
  else
    for (int a = 4 - k; a >= 0; --a) shares.push_back({a, 4 - k - a});
  std::vector<std::vector<double>> out;
  for (const std::vector<int>& n : shares)
    for (double shift : kSplitShifts) {
      std::vector<double> at;
      for (size_t q = 0; q < n.size(); ++q)
        for (int r = (k == 0 ? 0 : 1); r <= (k == 0 ? 3 : n[q]); ++r) {
          const double fraction = double(r) / (k == 0 ? 4 : n[q] + 1) + shift;
          double f = (from[q] + fraction * length[q]) / total;
          f = std::round((f - std::floor(f)) * kSplitDecimals) / kSplitDecimals;
          at.push_back(f >= 1 ? 0.0 : f);
        }
      std::sort(at.begin(), at.end());
      if (std::find(out.begin(), out.end(), at) == out.end()) out.push_back(at);
    }
  return out;
}

OuterLoop outer_loop(const io::Patch& patch, const io::PatchFile* file) {
  return loop_counter_clockwise(patch, outer_loop_of(patch), file);
}

OuterLoop loop_counter_clockwise(const io::Patch& patch, int loop_index,
                                 const io::PatchFile* file) {
  if (loop_index < 0 || loop_index >= int(patch.loops.size()) ||
      patch.loops[loop_index].edges.empty())
    throw_bad_input("", place_of(patch), "no loop " + std::to_string(loop_index) + " with edges");
  OuterLoop out;
  out.loop = loop_index;
  const io::Loop& loop = patch.loops[out.loop];
  const std::vector<DirectedUse> uses = directed_uses(patch, loop, file);
  check_closed(patch, loop, uses, file);
  const CcwLoop L = counter_clockwise(loop, uses);
  for (const DirectedUse& d : L.D)
    out.uses.push_back({d.use, d.t_from, d.t_to, d.degenerate, d.seam});
  out.turn = signed_turns(patch, L, junction_turns(L));
  return out;
}

FaceRegion face_region(const io::Patch& patch, const FaceRegionOptions& options,
                       const io::PatchFile* file) {
  if (patch.loops.empty()) {
    if (!options.corners.empty() || !options.split_at.empty())
      throw_usage(std::string(options.corners.empty() ? "--split-at" : "--corners") +
                  " applies to CAD faces with boundary loops; patch " + std::to_string(patch.id) +
                  " is a parametric rectangle");
    return rectangle_region(patch);
  }
  return loop_region(patch, options, file);
}

} // namespace sg::grid
