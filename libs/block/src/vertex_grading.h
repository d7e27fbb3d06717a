// vertex_grading: node distributions graded towards much shorter spacings at the vertices that
// edges share (sg-block step 5; docs/blocking.md "Grading at vertices").
//
// Where a 0.2 mm CAD edge meets an edge of 8 mm cells, the cells on either side of the vertex
// (and the grids of the faces across it) jump by 40. An edge end whose uniform spacing is more
// than kGradeAbove times the smallest spacing of the other edges at its vertex asks for a tanh
// distribution (grid/boundary_distribution.h) instead of equal arc length. The opposite sides of
// a block must keep one distribution (else TFI slants its lines across the block and folds thin
// blocks), so edges are graded by sheets: the edges linked by being whole opposite sides of a
// block, all with the same cell count, get the same fractions of their lengths (in their
// orientations). A sheet is left as it is if any of its edges is not gradable or sits opposite a
// side of several edges. The fractions are chosen among tanh distributions whose first and last
// spacings are multiples of the sheet's smallest neighbour spacing so that the largest size
// ratio over the sheet (every jump at a vertex to the smallest other spacing there, every ratio of
// consecutive cells) is smallest, and used only if that drops below kMinGain of the uniform one.
// In:  every edge with its vertices, cell count and uniform end spacings (model units);
//      gradable = false for an edge that must keep its distribution (a --dist of the user's,
//      several pieces); its spacings still count at its vertices. Opposite: pairs of edges that are
//      whole opposite sides of one block (reversed: they run against each other), and blocked:
//      edges opposite a side of several edges.
// Out: the graded edges' distributions by edge id; edges not listed stay equal arc length.
// The neighbour spacings are the other edges' uniform ones (one pass). Pure.
#pragma once

#include "surfgrid/grid/boundary_distribution.h"

#include <map>
#include <set>
#include <vector>

namespace sg::block {

struct GradingEdge {
  int id = 0;
  int start_vertex = 0, end_vertex = 0;
  double length = 0; // 3D arc length
  int cells = 0;
  double start_spacing = 0, end_spacing = 0; // the uniform first and last cell lengths
  bool gradable = false;
};

struct OppositeEdges {
  int a = 0, b = 0;
  bool reversed = false;
};

constexpr double kGradeAbove = 2.0; // grade an end whose jump to the neighbour exceeds this
constexpr double kMinGain = 0.9;    // and only if the largest ratio drops below this fraction

std::map<int, grid::Distribution> vertex_gradings(const std::vector<GradingEdge>& edges,
                                                  const std::vector<OppositeEdges>& opposite,
                                                  const std::set<int>& blocked);

/// The largest size ratio of the fractions f (grid::distribution_fractions) over an edge of
/// `length`, with the jumps to the neighbour spacings at its two ends (NaN: none).
double largest_size_ratio(const std::vector<double>& f, double length, double start_neighbour,
                          double end_neighbour);

} // namespace sg::block
