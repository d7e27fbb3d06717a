// vertex_grading: cells and node distributions graded towards much shorter spacings where grid
// lines run from one edge into another (docs/blocking.md "Interval assignment", "One distribution
// per edge").
//
// Neighbours: two piece ends are neighbours where a grid line runs from one into the other:
// consecutive pieces of a block side, and at a corner of an interface the two blocks' sides
// across it (a 0.2 mm flange edge and the 11.7 mm edge that continues it in the next face). Edges
// that merely meet at a block corner are not (their cells are not consecutive along a line).
//
// grading_lower_bounds (sg-block step 4): where a piece's uniform spacing is more than kGradeAbove
// times the smallest spacing s of its neighbours at one of its ends, it needs enough cells for a
// geometric growth of at most kGrowth from s up to the target spacing H (about
// log(H/s)/log(kGrowth)), plus one: a lower bound in the interval assignment. The spacings are
// re-estimated with the new counts (a graded piece's far end is coarser than s) and the bounds
// recomputed until none rises (at most kBoundPasses), so that the grading spreads to the
// neighbours of the graded pieces too.
//
// vertex_gradings (sg-block step 5): an edge end whose uniform spacing is more than kGradeAbove
// times its neighbours' smallest asks for a tanh distribution (grid/boundary_distribution.h)
// instead of equal arc length. The opposite sides of a block must keep one distribution (else TFI
// slants its lines across the block and folds thin blocks), so edges are graded by sheets: the
// edges linked by being whole opposite sides of a block, all with the same cell count, get the same
// fractions of their lengths (in their orientations). A sheet is left as it is if any of its edges
// is not gradable or sits opposite a side of several edges. The fractions are chosen among tanh
// distributions whose first and last spacings are multiples of kCandidateStep of the sheet's
// smallest neighbour spacing (or of its uniform spacing) so that the largest size ratio over the
// sheet (every jump to a neighbour, every ratio of consecutive cells) is smallest, and used only if
// that drops below kMinGain of the uniform one.
// Pure; the neighbour spacings are the neighbours' uniform ones (one pass).
#pragma once

#include "surfgrid/grid/boundary_distribution.h"

#include <array>
#include <map>
#include <set>
#include <vector>

namespace sg::block {

/// An end of piece `piece`: 0 at its start (its lower edge parameter), 1 at its end.
struct PieceEnd {
  int piece = 0;
  int end = 0;
};
/// Pairs of neighbouring piece ends (see above).
using Neighbours = std::vector<std::pair<PieceEnd, PieceEnd>>;

/// The smallest end spacing of the neighbours of every piece end (NaN: none), from each piece's
/// spacings at its two ends (NaN or 0: a piece without length, left out).
std::vector<std::array<double, 2>>
neighbour_spacings(const std::vector<std::array<double, 2>>& end_spacing,
                   const Neighbours& neighbours);

/// An edge of one piece for vertex_gradings: its neighbours' smallest uniform spacing at its
/// start and end (NaN: none); gradable = false for an edge that must keep its distribution (a
/// --dist of the user's, several pieces).
struct GradingEdge {
  int id = 0;
  double length = 0; // 3D arc length
  int cells = 0;
  double start_neighbour = 0, end_neighbour = 0;
  bool gradable = false;
};

struct OppositeEdges {
  int a = 0, b = 0;
  bool reversed = false;
};

constexpr double kGradeAbove = 2.0;  // grade an end whose jump to the neighbour exceeds this
constexpr double kMinGain = 0.9;     // and only if the largest ratio drops below this fraction
constexpr double kGrowth = 1.3;      // the growth the lower bounds make room for (CFD: 1.25-1.3)
constexpr int kBoundPasses = 8;      // re-estimates of the spacings for the lower bounds
constexpr double kCoarsestEnd = 4.0; // graded end spacings up to this times the uniform one

/// One piece for the lower bounds: its 3D length (0: none, left alone), its cells as estimated
/// so far (>= 1), and whether its bound may rise (its spacings count at its neighbours anyway).
struct BoundPiece {
  double length = 0;
  int cells = 1;
  bool may_rise = true;
};

/// Cells of a geometric distribution over `length` whose cells grow by `growth` from `start` and
/// from `end` (0: that end free) up to at most `cap`, and its largest cell.
struct GradedCells {
  int cells = 1;
  double largest = 0;
};
GradedCells graded_cells(double length, double start, double end, double cap, double growth);

/// The cells of every piece that the grading needs for target spacing `spacing`: its `cells`
/// where it needs no more.
std::vector<int> grading_lower_bounds(const std::vector<BoundPiece>& pieces,
                                      const Neighbours& neighbours, double spacing);

std::map<int, grid::Distribution> vertex_gradings(const std::vector<GradingEdge>& edges,
                                                  const std::vector<OppositeEdges>& opposite,
                                                  const std::set<int>& blocked);

/// The largest size ratio of the fractions f (grid::distribution_fractions) over an edge of
/// `length`, with the jumps to the neighbour spacings at its two ends (NaN: none).
double largest_size_ratio(const std::vector<double>& f, double length, double start_neighbour,
                          double end_neighbour);

} // namespace sg::block
