#include "vertex_grading.h"

#include "surfgrid/core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sg::block {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kCandidateStep = 1.25; // candidate spacings: the neighbour's times 1.25^k

double ratio(double a, double b) {
  return std::max(a, b) / std::min(a, b);
}

// Every vertex's end spacings as (spacing, edge id).
using VertexSpacings = std::map<int, std::vector<std::pair<double, int>>>;
VertexSpacings vertex_spacings(const std::vector<GradingEdge>& edges) {
  VertexSpacings out;
  for (const GradingEdge& e : edges) {
    if (e.start_spacing > 0) out[e.start_vertex].push_back({e.start_spacing, e.id});
    if (e.end_spacing > 0) out[e.end_vertex].push_back({e.end_spacing, e.id});
  }
  return out;
}

// The smallest spacing at a vertex of the edges other than `skip`, NaN for none.
double smallest_other(const VertexSpacings& spacings, int vertex, int skip) {
  double h = INFINITY;
  if (auto it = spacings.find(vertex); it != spacings.end())
    for (const auto& [spacing, id] : it->second)
      if (id != skip) h = std::min(h, spacing);
  return std::isfinite(h) ? h : kNaN;
}

// One edge of a sheet: its index in the edge list, whether it runs against the sheet, and its
// neighbour spacings at its start and end.
struct SheetEdge {
  size_t index;
  bool flipped;
  double start_neighbour, end_neighbour;
};

// The sheets: edges linked by `opposite`, with their orientation relative to the first edge.
// Union-find by edge index with the parity of the path to the root.
std::vector<std::vector<std::pair<size_t, bool>>>
sheets(const std::vector<GradingEdge>& edges, const std::vector<OppositeEdges>& opposite) {
  std::map<int, size_t> index_of;
  for (size_t k = 0; k < edges.size(); ++k) index_of[edges[k].id] = k;
  std::vector<size_t> parent(edges.size());
  std::vector<bool> parity(edges.size(), false); // relative to the parent
  for (size_t k = 0; k < parent.size(); ++k) parent[k] = k;
  auto find = [&](size_t k, bool& flip) {
    flip = false;
    while (parent[k] != k) flip = flip != parity[k], k = parent[k];
    return k;
  };
  for (const OppositeEdges& o : opposite) {
    const auto a = index_of.find(o.a), b = index_of.find(o.b);
    if (a == index_of.end() || b == index_of.end()) continue;
    bool fa = false, fb = false;
    const size_t ra = find(a->second, fa), rb = find(b->second, fb);
    if (ra == rb) continue; // a second link: checked below
    parent[rb] = ra;
    parity[rb] = (fa != fb) != o.reversed;
  }
  // A sheet whose links disagree on an orientation (a twisted loop of blocks) is left out.
  std::set<size_t> twisted;
  for (const OppositeEdges& o : opposite) {
    const auto a = index_of.find(o.a), b = index_of.find(o.b);
    if (a == index_of.end() || b == index_of.end()) continue;
    bool fa = false, fb = false;
    const size_t root = find(a->second, fa);
    find(b->second, fb);
    if ((fa != fb) != o.reversed) twisted.insert(root);
  }
  std::map<size_t, std::vector<std::pair<size_t, bool>>> by_root;
  for (size_t k = 0; k < edges.size(); ++k) {
    bool flip = false;
    const size_t root = find(k, flip);
    if (!twisted.count(root)) by_root[root].push_back({k, flip});
  }
  std::vector<std::vector<std::pair<size_t, bool>>> out;
  for (auto& [root, members] : by_root) out.push_back(std::move(members));
  return out;
}

// The fractions of a tanh with first and last spacings as fractions of the length, in the
// sheet's orientation; empty when no monotone distribution meets them.
std::vector<double> sheet_fractions(double first, double last, int cells) {
  grid::Distribution d;
  d.kind = grid::Distribution::Kind::tanh;
  d.first = first, d.last = last;
  try {
    return grid::distribution_fractions(d, cells + 1, 1.0);
  } catch (const Error&) {
    return {};
  }
}

double sheet_cost(const std::vector<GradingEdge>& edges, const std::vector<SheetEdge>& sheet,
                  std::vector<double> f) {
  double worst = 1;
  std::vector<double> reversed(f.size());
  for (size_t k = 0; k < f.size(); ++k) reversed[k] = 1.0 - f[f.size() - 1 - k];
  for (const SheetEdge& s : sheet)
    worst = std::max(worst, largest_size_ratio(s.flipped ? reversed : f, edges[s.index].length,
                                               s.start_neighbour, s.end_neighbour));
  return worst;
}

// Candidate end fractions: none (NaN), and the sheet's smallest neighbour spacing at that end
// (as a fraction of each edge's length) times kCandidateStep^k below the uniform 1 / cells.
std::vector<double> end_candidates(const std::vector<GradingEdge>& edges,
                                   const std::vector<SheetEdge>& sheet, bool at_start) {
  double smallest = INFINITY;
  for (const SheetEdge& s : sheet) {
    const GradingEdge& e = edges[s.index];
    const bool start = at_start != s.flipped;
    const double neighbour = start ? s.start_neighbour : s.end_neighbour,
                 uniform = start ? e.start_spacing : e.end_spacing;
    if (neighbour > 0 && uniform > kGradeAbove * neighbour)
      smallest = std::min(smallest, neighbour / e.length);
  }
  std::vector<double> out = {kNaN};
  const double uniform = 1.0 / edges[sheet.front().index].cells;
  for (double q = smallest; std::isfinite(q) && q < uniform; q *= kCandidateStep) out.push_back(q);
  return out;
}

// The best tanh fractions of one sheet, or empty to keep it uniform.
std::vector<double> sheet_grading(const std::vector<GradingEdge>& edges,
                                  const std::vector<SheetEdge>& sheet, double& first,
                                  double& last) {
  const int cells = edges[sheet.front().index].cells;
  const std::vector<double> firsts = end_candidates(edges, sheet, true),
                            lasts = end_candidates(edges, sheet, false);
  if (firsts.size() == 1 && lasts.size() == 1) return {};
  std::vector<double> uniform(size_t(cells) + 1);
  for (int k = 0; k <= cells; ++k) uniform[size_t(k)] = double(k) / cells;
  const double uniform_cost = sheet_cost(edges, sheet, uniform);
  double best_cost = kMinGain * uniform_cost;
  std::vector<double> best;
  for (double f0 : firsts)
    for (double f1 : lasts) {
      if (std::isnan(f0) && std::isnan(f1)) continue;
      const std::vector<double> f = sheet_fractions(f0, f1, cells);
      if (f.empty()) continue;
      const double cost = sheet_cost(edges, sheet, f);
      if (cost < best_cost) best_cost = cost, best = f, first = f0, last = f1;
    }
  return best;
}

} // namespace

double largest_size_ratio(const std::vector<double>& f, double length, double start_neighbour,
                          double end_neighbour) {
  const size_t n = f.size() - 1;
  double worst = 1;
  for (size_t k = 0; k + 1 < n; ++k)
    worst = std::max(worst, ratio(f[k + 1] - f[k], f[k + 2] - f[k + 1]));
  if (start_neighbour > 0) worst = std::max(worst, ratio((f[1] - f[0]) * length, start_neighbour));
  if (end_neighbour > 0) worst = std::max(worst, ratio((f[n] - f[n - 1]) * length, end_neighbour));
  return worst;
}

std::map<int, grid::Distribution> vertex_gradings(const std::vector<GradingEdge>& edges,
                                                  const std::vector<OppositeEdges>& opposite,
                                                  const std::set<int>& blocked) {
  std::map<int, grid::Distribution> out;
  const VertexSpacings spacings = vertex_spacings(edges);
  for (const auto& members : sheets(edges, opposite)) {
    std::vector<SheetEdge> sheet;
    bool gradable = true;
    for (const auto& [k, flipped] : members) {
      const GradingEdge& e = edges[k];
      gradable = gradable && e.gradable && !blocked.count(e.id) && e.cells >= 2 && e.length > 0 &&
                 e.cells == edges[members.front().first].cells;
      sheet.push_back({k, flipped, smallest_other(spacings, e.start_vertex, e.id),
                       smallest_other(spacings, e.end_vertex, e.id)});
    }
    double first = kNaN, last = kNaN;
    if (!gradable || sheet_grading(edges, sheet, first, last).empty()) continue;
    for (const SheetEdge& s : sheet) {
      const GradingEdge& e = edges[s.index];
      grid::Distribution d;
      d.kind = grid::Distribution::Kind::tanh;
      d.first = (s.flipped ? last : first) * e.length;
      d.last = (s.flipped ? first : last) * e.length;
      out[e.id] = d;
    }
  }
  return out;
}

} // namespace sg::block
