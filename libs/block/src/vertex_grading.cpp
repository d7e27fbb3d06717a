#include "vertex_grading.h"

#include "surfgrid/core/error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace sg::block {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kCandidateStep = 1.1; // candidate spacings: the neighbour's times 1.1^k

double ratio(double a, double b) {
  return std::max(a, b) / std::min(a, b);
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
// (as a fraction of each edge's length) times kCandidateStep^k up to kCoarsestEnd times the
// uniform 1 / cells; without a short neighbour there, the uniform one times kCandidateStep^k
// (a coarser far end lets the cells grow from a short neighbour at the other end).
std::vector<double> end_candidates(const std::vector<GradingEdge>& edges,
                                   const std::vector<SheetEdge>& sheet, bool at_start) {
  const double uniform = 1.0 / edges[sheet.front().index].cells;
  double smallest = INFINITY;
  for (const SheetEdge& s : sheet) {
    const GradingEdge& e = edges[s.index];
    const bool start = at_start != s.flipped;
    const double neighbour = start ? s.start_neighbour : s.end_neighbour;
    if (neighbour > 0 && e.length / e.cells > kGradeAbove * neighbour)
      smallest = std::min(smallest, neighbour / e.length);
  }
  std::vector<double> out = {kNaN};
  for (double q = std::isfinite(smallest) ? smallest : uniform; q < kCoarsestEnd * uniform;
       q *= kCandidateStep)
    out.push_back(q);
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
  for (const auto& members : sheets(edges, opposite)) {
    std::vector<SheetEdge> sheet;
    bool gradable = true;
    for (const auto& [k, flipped] : members) {
      const GradingEdge& e = edges[k];
      gradable = gradable && e.gradable && !blocked.count(e.id) && e.cells >= 2 && e.length > 0 &&
                 e.cells == edges[members.front().first].cells;
      sheet.push_back({k, flipped, e.start_neighbour, e.end_neighbour});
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

namespace sg::block {

GradedCells graded_cells(double length, double start, double end, double cap, double growth) {
  // Grow from both ends, always the smaller side next; a free end starts at the cap.
  double a = start > 0 ? std::min(start, cap) : cap, b = end > 0 ? std::min(end, cap) : cap;
  double left = length, largest = 0;
  int cells = 0;
  while (left > 1e-12 * length) {
    double& next = a <= b ? a : b;
    const double cell = std::min(next, left);
    left -= cell, ++cells, largest = std::max(largest, cell);
    next = std::min(next * growth, cap);
  }
  return {std::max(cells, 1), largest};
}

std::vector<std::array<double, 2>>
neighbour_spacings(const std::vector<std::array<double, 2>>& end_spacing,
                   const Neighbours& neighbours) {
  std::vector<std::array<double, 2>> out(end_spacing.size(), {kNaN, kNaN});
  auto take = [&](PieceEnd to, PieceEnd from) {
    const double h = end_spacing[size_t(from.piece)][size_t(from.end)];
    double& s = out[size_t(to.piece)][size_t(to.end)];
    if (h > 0 && !(s <= h)) s = h;
  };
  for (const auto& [a, b] : neighbours) take(a, b), take(b, a);
  return out;
}

std::vector<int> grading_lower_bounds(const std::vector<BoundPiece>& pieces,
                                      const Neighbours& neighbours, double spacing) {
  std::vector<int> cells(pieces.size());
  std::vector<std::array<double, 2>> end_spacing(pieces.size());
  for (size_t p = 0; p < pieces.size(); ++p) {
    cells[p] = std::max(1, pieces[p].cells);
    const double h = pieces[p].length / cells[p];
    end_spacing[p] = {h, h};
  }
  for (int pass = 0; pass < kBoundPasses; ++pass) {
    const std::vector<std::array<double, 2>> near = neighbour_spacings(end_spacing, neighbours);
    bool raised = false;
    for (size_t p = 0; p < pieces.size(); ++p) {
      if (!(pieces[p].length > 0) || !pieces[p].may_rise) continue;
      const double own = pieces[p].length / cells[p];
      auto grade_from = [&](double s) { return s > 0 && own > kGradeAbove * s ? s : 0.0; };
      const double g0 = grade_from(near[p][0]), g1 = grade_from(near[p][1]);
      if (g0 == 0 && g1 == 0) continue;
      const GradedCells g = graded_cells(pieces[p].length, g0, g1, spacing, kGrowth);
      if (g.cells + 1 > cells[p]) cells[p] = g.cells + 1, raised = true;
      end_spacing[p] = {g0 > 0 ? g0 : g.largest, g1 > 0 ? g1 : g.largest};
    }
    if (!raised) break;
  }
  return cells;
}

} // namespace sg::block
