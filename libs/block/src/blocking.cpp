#include "surfgrid/block/blocking.h"
#include "surfgrid/core/numbers.h"

#include "surfgrid/block/interval_assignment.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/sha256.h"
#include "surfgrid/grid/face_region.h"
#include "surfgrid/nurbs/arc_length.h"
#include "surfgrid/nurbs/evaluate.h"

#include "edge_parameters.h"
#include "face_blocks.h"
#include "vertex_grading.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>

namespace sg::block {

namespace {

// Break parameters closer than this fraction of the edge's range are one break.
constexpr double kBreakMerge = 1e-9;
// Vertex matching: edge ends within 10x the CAD tolerance (or 1e-7 of the model size) are one.
constexpr double kVertexToleranceFactor = 10.0;
constexpr double kVertexModelFraction = 1e-7;
// Tangent samples per piece for the turning angle (--max-turn).
constexpr int kTurnSamples = 64;
// Cuts (lines inside a face, no CAD edge) weigh this much of an edge in the objective, so that
// their spacing gives way to the CAD edges opposite them: with full weight a butterfly's rims
// (0.45 of its arcs' length) pulled exhaust.stp's caps, and through a tube its plates' edges, to
// less than half their target.
constexpr double kCutWeight = 0.1;
// A piece deviates when its cells are off the target by this factor (and by more than a cell).
constexpr double kDeviationFactor = 2.0;
// A piece of a block side this much longer than the opposite side gets no grading bound.
constexpr double kMaxTaper = 2.0;

const io::Edge& edge_of(const io::PatchFile& f, int id) {
  const io::Edge* e = f.find_edge(id);
  if (!e) throw_bad_input("", "edge " + std::to_string(id), "not in the patch file's edge table");
  return *e;
}

// The sliver run a side cut at an arc-length point leaves where the point fell on a vertex.
void drop_slivers(const io::Patch& patch, FaceBlock& fb) {
  for (auto& runs : fb.runs) {
    if (runs.size() < 2) continue;
    std::vector<SideRun> kept;
    for (const SideRun& r : runs) {
      const double range = r.loop < 0 ? 1.0
                                      : std::abs(patch.loops[r.loop].edges[r.use].t_last -
                                                 patch.loops[r.loop].edges[r.use].t_first);
      if (std::abs(r.b - r.a) > kBreakMerge * range) kept.push_back(r);
    }
    if (!kept.empty()) runs = kept;
  }
}

// The four junctions of the outer loop that turn most to the left, in file order of the loop
// (face_region's --corners numbering).
std::vector<int> sharpest_corners(const io::PatchFile& file, const io::Patch& patch) {
  const grid::OuterLoop loop = grid::outer_loop(patch, &file);
  std::vector<size_t> order(loop.uses.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return loop.turn[a] > loop.turn[b]; });
  std::vector<int> corners;
  for (size_t k = 0; k < 4 && k < order.size(); ++k) {
    // Corner K of --corners is where use K (file order) starts; loop.uses[p] starts at p's vertex.
    const grid::OuterLoopUse& u = loop.uses[order[k]];
    const io::EdgeUse& e = patch.loops[loop.loop].edges[u.use];
    corners.push_back(u.t_from == (e.reversed ? e.t_last : e.t_first)
                          ? u.use
                          : (u.use + 1) % int(loop.uses.size()));
  }
  std::sort(corners.begin(), corners.end());
  return corners;
}

FaceBlock region_block(const io::PatchFile& file, const io::Patch& patch,
                       const grid::FaceRegion& region) {
  FaceBlock fb;
  fb.patch = &patch;
  fb.periodic_i = region.periodic_i;
  fb.periodic_j = region.periodic_j;
  for (int k = 0; k < 4; ++k)
    for (const io::SideSegment& s : region.sides[k].side.segments) {
      const io::EdgeUse& use = patch.loops[s.loop].edges[s.use];
      const io::Edge& e = edge_of(file, use.edge_id);
      fb.runs[k].push_back({s.loop, s.use, use.edge_id, pcurve_to_edge(e, use, s.t_from),
                            pcurve_to_edge(e, use, s.t_to)});
    }
  drop_slivers(patch, fb);
  return fb;
}

// A loop that face_region would cut at arc-length points (fewer than three corners, not four
// edges, no seam or pole): a butterfly instead (no 180-degree corners).
bool disk_like(const io::PatchFile& file, const io::Patch& patch, const BlockOptions& options) {
  const grid::OuterLoop loop = grid::outer_loop(patch, &file);
  if (loop.uses.size() == 4) return false;
  int corners = 0;
  for (size_t k = 0; k < loop.uses.size(); ++k) {
    if (loop.uses[k].seam || loop.uses[k].degenerate) return false;
    corners += std::abs(loop.turn[k]) > options.corner_angle;
  }
  return corners < 3;
}

// A face's blocks: one (face_region), or several by submapping when it has more than four
// corners and none are named.
std::vector<FaceBlock> face_blocks(const io::PatchFile& file, const io::Patch& patch,
                                   const BlockOptions& options, int& next_cut_id,
                                   std::vector<Cut>& cuts) {
  if (patch.loops.empty())
    throw_bad_input("", "patch " + std::to_string(patch.id),
                    "no boundary loops (not a CAD face): sg-block needs the edges a face shares");
  grid::FaceRegionOptions ro;
  ro.corner_angle = options.corner_angle;
  if (auto it = options.corners.find(patch.id); it != options.corners.end())
    ro.corners = it->second;
  if (ro.corners.empty() && patch.loops.size() == 1 && disk_like(file, patch, options)) {
    std::vector<FaceBlock> blocks = butterfly_face(file, patch, options.spacing, next_cut_id, cuts);
    for (FaceBlock& fb : blocks) drop_slivers(patch, fb);
    return blocks;
  }
  if (ro.corners.empty() && patch.loops.size() > 2) { // one outer loop and several holes
    std::vector<FaceBlock> blocks =
        holes_face(file, patch, options.corner_angle, next_cut_id, cuts);
    for (FaceBlock& fb : blocks) drop_slivers(patch, fb);
    return blocks;
  }
  grid::FaceRegion region;
  try {
    region = grid::face_region(patch, ro, &file);
  } catch (const Error& e) {
    if (ro.corners.empty() && e.reason().find("the face has 1 hole") != std::string::npos) {
      if (options.hole_blocks == "o-grid") return o_grid_face(file, patch, next_cut_id, cuts);
      std::vector<FaceBlock> blocks;
      try {
        blocks = holes_face(file, patch, options.corner_angle, next_cut_id, cuts);
      } catch (const Error& four) { // no four corners to cut to: the O-grid
        if (four.reason().find("need an outer loop of 4 corners") == std::string::npos) throw;
        return o_grid_face(file, patch, next_cut_id, cuts);
      }
      for (FaceBlock& fb : blocks) drop_slivers(patch, fb);
      return blocks;
    }
    if (!ro.corners.empty() ||
        e.reason().find("a structured block needs 3 or 4") == std::string::npos)
      throw;
    std::vector<FaceBlock> blocks;
    try {
      blocks = submap_face(file, patch, options.corner_angle, options.spacing, next_cut_id, cuts);
    } catch (const Error& sub) {
      if (sub.reason().find("convex minus reflex") == std::string::npos) throw;
      // Not rectilinear: the four sharpest convex corners, the others on the sides.
      ro.corners = sharpest_corners(file, patch);
      region = grid::face_region(patch, ro, &file);
      return {region_block(file, patch, region)};
    }
    for (FaceBlock& fb : blocks) drop_slivers(patch, fb);
    return blocks;
  }
  return {region_block(file, patch, region)};
}

// The break of `edge` nearest to t (the breaks include every run end).
int break_index(const std::vector<double>& breaks, double t) {
  int best = 0;
  for (int k = 1; k < int(breaks.size()); ++k)
    if (std::abs(breaks[k] - t) < std::abs(breaks[best] - t)) best = k;
  return best;
}

// The total angle (degrees) the 3D tangent turns over parameters a..b, from kTurnSamples + 1
// tangents.
template <class Tangent> double turn_degrees(const Tangent& tangent, double a, double b) {
  double total = 0;
  Vec3 previous = tangent(a);
  for (int k = 1; k <= kTurnSamples; ++k) {
    const Vec3 d = tangent(a + (b - a) * k / kTurnSamples);
    const double na = norm(previous), nb = norm(d);
    if (na > 0 && nb > 0)
      total += std::acos(std::clamp(dot(previous, d) / (na * nb), -1.0, 1.0)) * 180.0 / kPi;
    previous = d;
  }
  return total;
}

// The turn of a piece of a CAD edge's 3D curve, or of a cut (its straight (u,v) line on its
// face's surface: tangent S_u du + S_v dv); 0 for an edge without a curve.
double piece_turn(const io::Edge& e, const Cut* cut, double a, double b) {
  if (cut) {
    const grid::UV d{cut->to.u - cut->from.u, cut->to.v - cut->from.v};
    return turn_degrees(
        [&](double t) {
          const nurbs::SurfaceDerivatives s = nurbs::evaluate_surface(
              cut->patch->surface, cut->from.u + t * d.u, cut->from.v + t * d.v);
          return d.u * s.s_u + d.v * s.s_v;
        },
        a, b);
  }
  if (!e.curve) return 0;
  return turn_degrees([&](double t) { return nurbs::evaluate_curve(*e.curve, t).c_t; }, a, b);
}

// Length along an edge between two of its parameters, and the parameter at a length: the CAD
// edge's 3D curve, or a cut's (u,v) line on its surface; none for a degenerate edge.
class EdgeMeasure {
public:
  EdgeMeasure() = default;
  explicit EdgeMeasure(const nurbs::BSplineCurve& c)
      : arc_(std::make_shared<nurbs::CurveArcLength>(c)) {}
  explicit EdgeMeasure(grid::SidePath path)
      : path_(std::make_shared<grid::SidePath>(std::move(path))) {}
  bool has_length() const { return arc_ || path_; }
  double length(double a, double b) const {
    return arc_ ? arc_->length(a, b) : path_->length_at(b) - path_->length_at(a);
  }
  double parameter_at(double a, double length) const {
    return arc_ ? arc_->parameter_at(a, length).t
                : path_->s_at_length(path_->length_at(a) + length);
  }

private:
  std::shared_ptr<nurbs::CurveArcLength> arc_;
  std::shared_ptr<grid::SidePath> path_;
};

struct EdgeState {
  const Cut* cut = nullptr; // a cut of submapping instead of a CAD edge
  const io::Edge* edge = nullptr;
  double t_first = 0, t_last = 0; // the edge's range (a rangeless degenerate edge: its pcurve's)
  std::vector<double> breaks;     // edge parameters, t_first .. t_last
  int first_piece = 0;            // index of its first piece in the global piece list
  double length = 0;
  int start_vertex = 0, end_vertex = 0;
  Vec3 start_point, end_point; // for the vertex matching
  // A cut's end inside a CAD edge is that edge's node at the break, bit for bit: it is matched
  // only to the identical point, never to a vertex within tolerance.
  bool start_exact = false, end_exact = false;
};

// An edge end: (edge id, 0 start / 1 end).
using EdgeEnd = std::pair<int, int>;

// Vertices. Edge ends that meet in a face's loop are one vertex whatever their distance (the CAD
// model may leave gaps: exhaust.stp has 0.2 mm), so that a block corner has one point; other ends
// within the CAD tolerance are joined too. A vertex's point is its first end in edge id order.
void match_vertices(std::map<int, EdgeState>& edges,
                    const std::vector<std::pair<EdgeEnd, EdgeEnd>>& joins, double model_size,
                    io::BlocksFile& out) {
  std::map<EdgeEnd, EdgeEnd> parent;
  auto find = [&](EdgeEnd e) {
    while (parent.count(e) && parent[e] != e) e = parent[e];
    return e;
  };
  for (const auto& [a, b] : joins)
    if (edges.count(a.first) && edges.count(b.first)) {
      const EdgeEnd ra = find(a), rb = find(b);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
  std::map<EdgeEnd, int> vertex_of_root;
  std::vector<double> vertex_tolerance; // -1: exact matches only
  auto find_or_add = [&](Vec3 p, double tol, bool exact) {
    for (size_t k = 0; k < out.vertices.size(); ++k) {
      const double d = distance(out.vertices[k].point, p);
      if (d == 0 || (!exact && vertex_tolerance[k] >= 0 && d <= std::max(tol, vertex_tolerance[k])))
        return out.vertices[k].id;
    }
    out.vertices.push_back({int(out.vertices.size()) + 1, p});
    vertex_tolerance.push_back(exact ? -1.0 : tol);
    return out.vertices.back().id;
  };
  for (auto& [id, es] : edges) {
    const double tol =
        std::max(kVertexToleranceFactor * es.edge->tolerance, kVertexModelFraction * model_size);
    for (int end = 0; end < 2; ++end) {
      const EdgeEnd root = find({id, end});
      int& vertex = end ? es.end_vertex : es.start_vertex;
      if (auto it = vertex_of_root.find(root); it != vertex_of_root.end()) {
        vertex = it->second;
        continue;
      }
      vertex = find_or_add(end ? es.end_point : es.start_point, tol,
                           end ? es.end_exact : es.start_exact);
      vertex_of_root[root] = vertex;
    }
  }
}

// Node parameters of one piece [a, b] with n cells: at the arc-length fractions `fractions`
// (n + 1 of them, 0 to 1) of the piece, or equal arc length; along the parameter for
// `param` or an edge without length.
std::vector<double> piece_nodes(const io::Edge& e, const EdgeMeasure& arc, double a, double b,
                                int n, const grid::Distribution& d,
                                const std::vector<double>& fractions) {
  std::vector<double> t(size_t(n) + 1);
  if (!arc.has_length() || d.kind == grid::Distribution::Kind::parameter) {
    for (int k = 0; k <= n; ++k) t[k] = a + (b - a) * k / n;
  } else {
    const double length = arc.length(a, b);
    for (int k = 1; k < n; ++k)
      t[k] = arc.parameter_at(a, (fractions.empty() ? double(k) / n : fractions[k]) * length);
  }
  t.front() = a, t.back() = b;
  for (int k = 1; k <= n; ++k)
    if (!(t[k] > t[k - 1]))
      throw_numerical("", "edge " + std::to_string(e.id),
                      "node parameters do not increase (a piece too short for its cells)");
  return t;
}

// The arc-length fractions of each piece of a tanh edge (docs/blocking.md "One distribution per
// edge"): one piece, the stretching over the whole edge; cut into pieces, the piece at its
// t_first end stretched from `first` to the mean spacing of the piece after it, the one at its
// t_last end from the mean spacing of the piece before it to `last` (where given), the others
// equal arc length (empty).
std::vector<std::vector<double>> stretched_pieces(const grid::Distribution& d,
                                                  const EdgeMeasure& arc,
                                                  const std::vector<double>& breaks,
                                                  const std::vector<int>& cells) {
  const size_t m = cells.size();
  std::vector<double> length(m);
  for (size_t p = 0; p < m; ++p) length[p] = arc.length(breaks[p], breaks[p + 1]);
  std::vector<std::vector<double>> out(m);
  if (m == 1) {
    out[0] = grid::distribution_fractions(d, cells[0] + 1, length[0]);
    return out;
  }
  auto mean = [&](size_t p) { return length[p] / cells[p]; };
  if (!std::isnan(d.first)) {
    const grid::Distribution head{grid::Distribution::Kind::tanh, d.first, mean(1)};
    out[0] = grid::distribution_fractions(head, cells[0] + 1, length[0]);
  }
  if (!std::isnan(d.last)) {
    const grid::Distribution tail{grid::Distribution::Kind::tanh, mean(m - 2), d.last};
    out[m - 1] = grid::distribution_fractions(tail, cells[m - 1] + 1, length[m - 1]);
  }
  return out;
}

std::string join_ids(const std::set<int>& ids) {
  std::ostringstream s;
  for (int id : ids) s << (s.tellp() > 0 ? ", " : "") << id;
  return s.str();
}

// The whole model's blocking, one step per member function (blocking.h "Steps").
class ModelBlocking {
public:
  ModelBlocking(const io::PatchFile& file, const std::string& path, const BlockOptions& options)
      : file_(file), path_(path), options_(options) {}

  io::BlocksFile run(BlockingReport* report) {
    header();
    collect_faces();
    collect_edges();
    set_up_problem();
    solve();
    write_edges();
    write_blocks();
    write_connections();
    if (report) {
      report->deviations = deviations_;
      std::set<int> patches;
      for (const FaceBlock& fb : faces_) patches.insert(fb.patch->id);
      report->faces = int(patches.size());
      report->blocks = int(out_.blocks.size());
      report->edges = int(edges_.size());
      report->pieces = piece_count_;
    }
    return std::move(out_);
  }

private:
  struct PieceUse {
    int block, side, begin, end; // side node range
    bool forward;                // the side runs along the edge
  };

  void header() {
    if (!(options_.spacing > 0)) throw_usage("--spacing must be a positive length");
    if (options_.min_cells < 1) throw_usage("--min-cells must be at least 1");
    if (options_.max_turn < 0 || options_.max_turn >= 180)
      throw_usage("--max-turn must be between 0 (off) and 180 degrees");
    out_.patch_file = std::filesystem::path(path_).filename().string();
    out_.patch_sha256 = sha256_file(path_);
    out_.units = file_.units;
    out_.spacing = options_.spacing;
    out_.min_cells = options_.min_cells;
    out_.max_turn = options_.max_turn;
    out_.corner_angle = options_.corner_angle;
  }

  // 1. Logical blocks per face.
  void collect_faces() {
    int next_cut_id = 1;
    for (const io::Edge& e : file_.edges) next_cut_id = std::max(next_cut_id, e.id + 1);
    const std::set<int> wanted(options_.patches.begin(), options_.patches.end());
    for (int id : wanted)
      if (!file_.find_patch(id))
        throw_bad_input(path_, "--patches", "no patch " + std::to_string(id));
    for (const io::Patch& patch : file_.patches) {
      if (!wanted.empty() && !wanted.count(patch.id)) continue;
      try {
        for (FaceBlock& fb : face_blocks(file_, patch, options_, next_cut_id, cuts_))
          faces_.push_back(std::move(fb));
      } catch (const Error& e) {
        if (!options_.skip_unsupported || e.kind() != ErrorKind::BadInput)
          throw Error(e.kind(), path_, e.place(),
                      e.reason() + (e.kind() == ErrorKind::BadInput
                                        ? " (--skip-unsupported leaves such faces out)"
                                        : ""));
        out_.skipped.push_back({patch.id, e.reason()});
      }
    }
    if (faces_.empty()) throw_bad_input(path_, "", "no face could be blocked");
  }

  const Cut* cut_of(int id) const {
    for (const Cut& c : cuts_)
      if (c.id == id) return &c;
    return nullptr;
  }

  // The first run of an edge sets its range and end points (a cut's ends are CAD points).
  void start_edge(EdgeState& es, const FaceBlock& fb, const SideRun& r) {
    if (r.loop < 0) {
      es.cut = cut_of(r.edge);
      io::Edge& e = cut_edges_[r.edge];
      e.id = r.edge, e.t_first = 0, e.t_last = 1;
      es.edge = &e;
      es.t_first = 0, es.t_last = 1;
      auto end_point = [&](int edge, double t, grid::UV uv) {
        const io::Edge* ce = edge ? file_.find_edge(edge) : nullptr;
        return ce && ce->curve ? nurbs::curve_point(*ce->curve, t)
                               : nurbs::surface_point(es.cut->patch->surface, uv.u, uv.v);
      };
      es.start_point = end_point(es.cut->start_edge, es.cut->start_t, es.cut->from);
      es.end_point = end_point(es.cut->end_edge, es.cut->end_t, es.cut->to);
      auto inside = [&](int edge, double t) {
        const io::Edge* ce = edge ? file_.find_edge(edge) : nullptr;
        return ce && has_range(*ce) && t != ce->t_first && t != ce->t_last;
      };
      es.start_exact = inside(es.cut->start_edge, es.cut->start_t);
      es.end_exact = inside(es.cut->end_edge, es.cut->end_t);
      return;
    }
    es.edge = &edge_of(file_, r.edge);
    const io::EdgeUse& use = fb.patch->loops[r.loop].edges[r.use];
    es.t_first = has_range(*es.edge) ? es.edge->t_first : use.t_first;
    es.t_last = has_range(*es.edge) ? es.edge->t_last : use.t_last;
    auto end_point = [&](double t) {
      if (es.edge->curve) return nurbs::curve_point(*es.edge->curve, t);
      const Vec3 uv = nurbs::curve_point(use.pcurve, edge_to_pcurve(*es.edge, use, t));
      return nurbs::surface_point(fb.patch->surface, uv.x, uv.y);
    };
    es.start_point = end_point(es.t_first);
    es.end_point = end_point(es.t_last);
  }

  // 2-3. Edges, their breaks (pieces) and vertices.
  void collect_edges() {
    double model_size = 0;
    for (const FaceBlock& fb : faces_)
      model_size = std::max(model_size, nurbs::bounding_box_diagonal(fb.patch->surface.poles));
    for (const FaceBlock& fb : faces_)
      for (const auto& side : fb.runs)
        for (const SideRun& r : side) {
          EdgeState& es = edges_[r.edge];
          if (!es.edge) start_edge(es, fb, r);
          es.breaks.push_back(r.a);
          es.breaks.push_back(r.b);
        }
    for (auto& [id, es] : edges_) {
      std::sort(es.breaks.begin(), es.breaks.end());
      const double merge = kBreakMerge * (es.t_last - es.t_first);
      std::vector<double> kept = {es.t_first};
      for (double t : es.breaks)
        if (t - kept.back() > merge && es.t_last - t > merge) kept.push_back(t);
      kept.push_back(es.t_last);
      es.breaks = kept;
      es.first_piece = piece_count_;
      piece_count_ += int(kept.size()) - 1;
    }
    // Consecutive uses of every loop of the faces share the vertex between them.
    std::vector<std::pair<EdgeEnd, EdgeEnd>> joins;
    std::set<int> seen;
    for (const FaceBlock& fb : faces_) {
      if (!seen.insert(fb.patch->id).second) continue;
      for (const io::Loop& loop : fb.patch->loops)
        for (size_t k = 0; k < loop.edges.size(); ++k) {
          const io::EdgeUse& a = loop.edges[k];
          const io::EdgeUse& b = loop.edges[(k + 1) % loop.edges.size()];
          joins.push_back({{a.edge_id, a.reversed ? 0 : 1}, {b.edge_id, b.reversed ? 1 : 0}});
        }
    }
    match_vertices(edges_, joins, model_size, out_);
  }

  std::vector<int> side_pieces(const std::vector<SideRun>& runs) {
    std::vector<int> pieces;
    for (const SideRun& r : runs) {
      const EdgeState& es = edges_[r.edge];
      int i = break_index(es.breaks, r.a), j = break_index(es.breaks, r.b);
      if (i > j) std::swap(i, j);
      for (int k = i; k < j; ++k) pieces.push_back(es.first_piece + k);
    }
    return pieces;
  }

  // 4. The integer program: targets, lower bounds, one equality per pair of opposite sides.
  void set_up_problem() {
    problem_.target.assign(size_t(piece_count_), 0.0);
    problem_.lower.assign(size_t(piece_count_), 1);
    problem_.weight.assign(size_t(piece_count_), 0.0);
    turn_.assign(size_t(piece_count_), 0.0);
    for (auto& [id, es] : edges_) {
      if (es.cut)
        arcs_[id] =
            EdgeMeasure(grid::SidePath::line(es.cut->patch->surface, es.cut->from, es.cut->to));
      else if (es.edge->curve && !es.edge->degenerate)
        arcs_[id] = EdgeMeasure(*es.edge->curve);
      const bool has_length = arcs_[id].has_length();
      es.length = has_length ? arcs_[id].length(es.t_first, es.t_last) : 0.0;
      for (int k = 0; has_length && k + 1 < int(es.breaks.size()); ++k) {
        const int p = es.first_piece + k; // (a degenerate edge follows the opposite side)
        const double a = es.breaks[k], b = es.breaks[k + 1], length = arcs_[id].length(a, b);
        problem_.target[p] = length / options_.spacing;
        problem_.weight[p] = (es.cut ? kCutWeight : 1.0) / std::max(problem_.target[p], 1.0);
        int lower =
            int(std::ceil(options_.min_cells * length / std::max(es.length, 1e-300) - 1e-9));
        if (options_.max_turn > 0) {
          turn_[size_t(p)] = piece_turn(*es.edge, es.cut, a, b);
          lower = std::max(lower, int(std::ceil(turn_[size_t(p)] / options_.max_turn - 1e-9)));
        }
        problem_.lower[p] = std::max(1, lower);
      }
    }
    grading_bounds();
    for (const FaceBlock& fb : faces_)
      for (int pair = 0; pair < 2; ++pair) {
        const auto &A = fb.runs[2 * pair], &B = fb.runs[2 * pair + 1];
        for (int p : side_pieces(A)) faces_of_piece_[p].insert(fb.patch->id);
        for (int p : side_pieces(B)) faces_of_piece_[p].insert(fb.patch->id);
        if (A.empty() || B.empty()) continue; // a point side takes the opposite's count
        problem_.equalities.push_back({side_pieces(A), side_pieces(B), fb.patch->id});
      }
  }

  // The piece ends of a side in order along it: each piece's near and far end.
  std::vector<std::pair<PieceEnd, PieceEnd>> side_piece_ends(const std::vector<SideRun>& runs) {
    std::vector<std::pair<PieceEnd, PieceEnd>> out;
    for (const SideRun& r : runs) {
      const EdgeState& es = edges_[r.edge];
      const int i = break_index(es.breaks, r.a), j = break_index(es.breaks, r.b);
      for (int k = i; k < j; ++k) out.push_back({{es.first_piece + k, 0}, {es.first_piece + k, 1}});
      for (int k = i - 1; k >= j; --k)
        out.push_back({{es.first_piece + k, 1}, {es.first_piece + k, 0}});
    }
    return out;
  }

  // Neighbouring piece ends (vertex_grading.h): consecutive pieces of a side, and at a block
  // corner on an interface the sides across it (the other sides at that corner of both blocks).
  Neighbours piece_neighbours() {
    Neighbours out;
    std::map<std::pair<int, int>, std::vector<PieceEnd>> across; // corner end -> the other side's
    for (const FaceBlock& fb : faces_) {
      std::array<std::vector<std::pair<PieceEnd, PieceEnd>>, 4> ends;
      for (size_t k = 0; k < 4; ++k) {
        ends[k] = side_piece_ends(fb.runs[k]);
        for (size_t q = 1; q < ends[k].size(); ++q)
          out.push_back({ends[k][q - 1].second, ends[k][q].first});
      }
      auto corner = [&](io::Side a, bool a_last, io::Side b, bool b_last) {
        const auto &ea = ends[size_t(a)], &eb = ends[size_t(b)];
        if (ea.empty() || eb.empty()) return; // a point side
        const PieceEnd x = a_last ? ea.back().second : ea.front().first;
        const PieceEnd y = b_last ? eb.back().second : eb.front().first;
        across[{x.piece, x.end}].push_back(y);
        across[{y.piece, y.end}].push_back(x);
      };
      corner(io::Side::jmin, false, io::Side::imin, false);
      corner(io::Side::jmin, true, io::Side::imax, false);
      corner(io::Side::jmax, false, io::Side::imin, true);
      corner(io::Side::jmax, true, io::Side::imax, true);
    }
    for (const auto& [at, others] : across)
      for (size_t a = 0; a < others.size(); ++a)
        for (size_t b = a + 1; b < others.size(); ++b) out.push_back({others[a], others[b]});
    return out;
  }

  // Per piece, the largest ratio of the length of a block side that holds it to the opposite side's
  // (point sides left out).
  std::vector<double> side_tapers() {
    std::vector<double> taper(problem_.target.size(), 1.0);
    for (const FaceBlock& fb : faces_)
      for (int pair = 0; pair < 2; ++pair) {
        const std::vector<int> a = side_pieces(fb.runs[size_t(2 * pair)]),
                               b = side_pieces(fb.runs[size_t(2 * pair + 1)]);
        if (a.empty() || b.empty()) continue;
        auto length = [&](const std::vector<int>& side) {
          double l = 0;
          for (int p : side) l += problem_.target[size_t(p)];
          return l;
        };
        const double la = length(a), lb = length(b);
        for (int p : a) taper[size_t(p)] = std::max(taper[size_t(p)], la / lb);
        for (int p : b) taper[size_t(p)] = std::max(taper[size_t(p)], lb / la);
      }
    return taper;
  }

  // 4a. Lower bounds for pieces next to much shorter spacings (vertex_grading.h). A piece of a
  // side more than kMaxTaper times longer than its opposite side keeps its count: the opposite
  // side would take the raised count and leave much finer cells beside its own neighbours.
  void grading_bounds() {
    neighbours_ = piece_neighbours();
    const std::vector<double> taper = side_tapers();
    std::vector<BoundPiece> pieces(problem_.target.size());
    for (size_t p = 0; p < pieces.size(); ++p)
      if (problem_.weight[p] > 0) // it has a length
        pieces[p] = {problem_.target[p] * options_.spacing,
                     std::max(problem_.lower[p], int(std::lround(problem_.target[p]))),
                     taper[p] <= kMaxTaper};
    const std::vector<int> bounds = grading_lower_bounds(pieces, neighbours_, options_.spacing);
    for (size_t p = 0; p < bounds.size(); ++p)
      if (pieces[p].length > 0 && bounds[p] > pieces[p].cells) { // raised by the grading
        problem_.lower[p] = bounds[p];
        graded_bound_.insert(int(p));
      }
  }

  void solve() {
    solution_ = solve_intervals(problem_);
    if (solution_.feasible) return;
    const std::set<int> conflict(solution_.conflicts.begin(), solution_.conflicts.end());
    throw_bad_input(path_, "interval assignment",
                    "no node counts satisfy every block: the opposite sides of faces " +
                        join_ids(conflict) +
                        " cannot be equal together (each piece needs at least its --min-cells / "
                        "--max-turn cells); give those faces other corners (--corners) or leave "
                        "one out (--patches)");
  }

  // 5a. Edges of one piece graded towards much shorter spacings at their vertices
  // (vertex_grading.h); the user's --dist and edges of several pieces keep theirs.
  std::map<int, grid::Distribution> vertex_graded() {
    std::vector<std::array<double, 2>> uniform(solution_.cells.size());
    for (size_t p = 0; p < uniform.size(); ++p) {
      const double h = problem_.target[p] * options_.spacing / solution_.cells[p];
      uniform[p] = {h, h};
    }
    const std::vector<std::array<double, 2>> near = neighbour_spacings(uniform, neighbours_);
    std::vector<GradingEdge> edges;
    for (const auto& [id, es] : edges_) {
      const int pieces = int(es.breaks.size()) - 1;
      if (!arcs_[id].has_length() || !(es.length > 0)) continue;
      GradingEdge g;
      g.id = id, g.length = es.length;
      g.cells = pieces == 1 ? solution_.cells[size_t(es.first_piece)] : 0;
      g.start_neighbour = near[size_t(es.first_piece)][0];
      g.end_neighbour = near[size_t(es.first_piece + pieces - 1)][1];
      // Grading makes cells up to kCoarsestEnd times the uniform ones: keep --max-turn's per cell.
      const bool turn_kept =
          options_.max_turn <= 0 ||
          kCoarsestEnd * turn_[size_t(es.first_piece)] <= options_.max_turn * std::max(g.cells, 1);
      g.gradable = pieces == 1 && !options_.distributions.count(id) && turn_kept;
      edges.push_back(g);
    }
    std::vector<OppositeEdges> opposite;
    std::set<int> blocked;
    for (const FaceBlock& fb : faces_)
      for (int side : {0, 2}) {
        const std::vector<SideRun>&a = fb.runs[size_t(side)], &b = fb.runs[size_t(side + 1)];
        if (a.empty() || b.empty()) continue; // a point side takes any distribution
        if (a.size() == 1 && b.size() == 1 && edges_[a[0].edge].breaks.size() == 2 &&
            edges_[b[0].edge].breaks.size() == 2) {
          opposite.push_back({a[0].edge, b[0].edge, (a[0].a < a[0].b) != (b[0].a < b[0].b)});
          continue;
        }
        for (const auto* runs : {&a, &b})
          for (const SideRun& r : *runs) blocked.insert(r.edge);
      }
    return vertex_gradings(edges, opposite, blocked);
  }

  // 5. One distribution per edge.
  void write_edges() {
    const std::map<int, grid::Distribution> graded = vertex_graded();
    for (auto& [id, es] : edges_) {
      io::BlockEdge be;
      be.id = id;
      be.start_vertex = es.start_vertex;
      be.end_vertex = es.end_vertex;
      be.length = es.length;
      grid::Distribution d;
      if (auto it = options_.distributions.find(id); it != options_.distributions.end())
        d = it->second;
      else if (auto g = graded.find(id); g != graded.end())
        d = g->second;
      be.distribution = grid::to_string(d);
      const int pieces = int(es.breaks.size()) - 1;
      std::vector<int> cells;
      for (int k = 0; k < pieces; ++k) cells.push_back(solution_.cells[size_t(es.first_piece + k)]);
      const bool stretched = d.kind == grid::Distribution::Kind::tanh && arcs_[id].has_length();
      const std::vector<std::vector<double>> fractions =
          stretched ? stretched_pieces(d, arcs_[id], es.breaks, cells)
                    : std::vector<std::vector<double>>(size_t(pieces));
      be.t = {es.breaks.front()};
      be.breaks = {0};
      for (int k = 0; k < pieces; ++k) {
        const int n = cells[size_t(k)];
        const std::vector<double> t = piece_nodes(*es.edge, arcs_[id], es.breaks[k],
                                                  es.breaks[k + 1], n, d, fractions[size_t(k)]);
        be.t.insert(be.t.end(), t.begin() + 1, t.end());
        be.breaks.push_back(be.cells());
      }
      if (es.cut) {
        be.cut = true;
        be.cut_patch = es.cut->patch->id;
        be.cut_from = {es.cut->from.u, es.cut->from.v, 0};
        be.cut_to = {es.cut->to.u, es.cut->to.v, 0};
      }
      break_node_[id] = be.breaks;
      out_.edges.push_back(std::move(be));
    }
    for (const auto& [id, d] : options_.distributions)
      if (!edges_.count(id))
        throw_usage("--dist " + std::to_string(id) + "=...: no block uses edge " +
                    std::to_string(id));
  }

  // The blocks: their sides as segments of edge nodes, ni x nj, point sides at their vertex.
  void write_blocks() {
    int block_id = 0;
    for (const FaceBlock& fb : faces_) {
      io::Block b;
      b.id = ++block_id;
      b.name = "block-" + std::to_string(b.id);
      b.patch = fb.patch->id;
      b.periodic_i = fb.periodic_i;
      b.periodic_j = fb.periodic_j;
      for (int k = 0; k < 4; ++k) {
        int offset = 0;
        for (const SideRun& r : fb.runs[k]) {
          const EdgeState& es = edges_[r.edge];
          const std::vector<int>& nodes = break_node_[r.edge];
          const int ia = break_index(es.breaks, r.a), ib = break_index(es.breaks, r.b);
          const io::BlockSegment g{r.loop, r.use, r.edge, nodes[ia], nodes[ib]};
          const bool forward = g.to > g.from;
          for (int q = std::min(ia, ib); q < std::max(ia, ib); ++q) {
            const int ps = nodes[q], pe = nodes[q + 1];
            const int sb = forward ? offset + ps - g.from : offset + g.from - pe;
            const int se = forward ? offset + pe - g.from : offset + g.from - ps;
            uses_of_piece_[es.first_piece + q].push_back({b.id, k, sb, se, forward});
          }
          offset += std::abs(g.to - g.from);
          b.sides[k].segments.push_back(g);
        }
      }
      auto nodes = [&](int a, int c) { return std::max(b.sides[a].nodes(), b.sides[c].nodes()); };
      b.ni = nodes(int(io::Side::jmin), int(io::Side::jmax));
      b.nj = nodes(int(io::Side::imin), int(io::Side::imax));
      auto end_vertex = [&](const io::BlockSide& s, bool last) {
        const io::BlockSegment& g = last ? s.segments.back() : s.segments.front();
        const io::BlockEdge& e = *out_.find_edge(g.edge);
        return (last ? g.to : g.from) == 0 ? e.start_vertex : e.end_vertex;
      };
      const std::array<std::pair<int, bool>, 4> neighbour = {
          std::pair{int(io::Side::jmin), false}, std::pair{int(io::Side::jmin), true},
          std::pair{int(io::Side::imin), false}, std::pair{int(io::Side::imin), true}};
      for (int k = 0; k < 4; ++k)
        if (b.sides[k].segments.empty()) { // where its neighbours meet
          b.sides[k].kind = io::BlockSideKind::point;
          b.sides[k].vertex = end_vertex(b.sides[neighbour[k].first], neighbour[k].second);
        }
      out_.blocks.push_back(std::move(b));
    }
  }

  // Interfaces, free sides, and the pieces off target by more than 2x.
  void write_connections() {
    for (const auto& [piece, uses] : uses_of_piece_) {
      const auto owner =
          std::upper_bound(edges_.begin(), edges_.end(), piece,
                           [](int p, const auto& e) { return p < e.second.first_piece; });
      const int edge = std::prev(owner)->first;
      report_deviation(piece, edge);
      if (std::prev(owner)->second.edge->degenerate) continue; // a pole: no boundary condition
      if (uses.size() == 1) {
        out_.free_sides.push_back({uses[0].block, uses[0].side, uses[0].begin, uses[0].end, edge});
        continue;
      }
      for (size_t k = 1; k < uses.size(); ++k) {
        const PieceUse &a = uses[0], &d = uses[k];
        if (a.block == d.block && a.side != d.side) continue; // a seam: the block is periodic
        io::BlockInterface f;
        f.block = a.block, f.side = a.side, f.begin = a.begin, f.end = a.end;
        f.donor = d.block, f.donor_side = d.side;
        f.reversed = a.forward != d.forward;
        f.donor_begin = f.reversed ? d.end : d.begin;
        f.donor_end = f.reversed ? d.begin : d.end;
        f.edge = edge;
        out_.interfaces.push_back(f);
      }
    }
  }

  void report_deviation(int piece, int edge) {
    const int n = solution_.cells[size_t(piece)];
    const double target = problem_.target[size_t(piece)];
    if (problem_.weight[size_t(piece)] <= 0 || std::abs(n - target) <= 1) return;
    if (n <= kDeviationFactor * target && kDeviationFactor * n >= target) return;
    std::ostringstream line;
    line.precision(3);
    line << (edges_[edge].cut ? "cut " : "edge ") << edge << ": " << n << " cells for a target of "
         << target << " (length / spacing), forced by ";
    if (n == problem_.lower[size_t(piece)] && n > target)
      line << (graded_bound_.count(piece) ? "the grading towards shorter spacings at its ends"
                                          : "--min-cells / --max-turn");
    else
      line << "the blocks of faces " << join_ids(faces_of_piece_[piece]);
    deviations_.push_back(line.str());
  }

  const io::PatchFile& file_;
  const std::string& path_;
  const BlockOptions& options_;
  io::BlocksFile out_;
  std::vector<FaceBlock> faces_;
  std::vector<Cut> cuts_;
  std::map<int, io::Edge> cut_edges_; // the io::Edge of each cut: range [0, 1], no curve
  std::map<int, EdgeState> edges_;
  std::map<int, EdgeMeasure> arcs_;
  int piece_count_ = 0;
  IntervalProblem problem_;
  IntervalSolution solution_;
  std::map<int, std::set<int>> faces_of_piece_;
  std::set<int> graded_bound_; // pieces whose lower bound the grading raised
  Neighbours neighbours_;
  std::vector<double> turn_; // per piece: the degrees its tangent turns (with --max-turn)
  std::map<int, std::vector<int>> break_node_; // per edge: node index of each break
  std::map<int, std::vector<PieceUse>> uses_of_piece_;
  std::vector<std::string> deviations_;
};

} // namespace

io::BlocksFile make_blocks(const io::PatchFile& file, const std::string& patch_path,
                           const BlockOptions& options, BlockingReport* report) {
  return ModelBlocking(file, patch_path, options).run(report);
}

} // namespace sg::block
