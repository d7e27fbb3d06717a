// SideCurve: one side of a grid as a curve in the patch's (u,v), so that boundary nodes can be
// placed on it (sg-tfi) or slid along it (sg-smooth's orthogonal / Neumann boundaries).
//
// The curve is parametrized by s in [0,1] from the side's first node (lower i or j) to its last.
// How it is built depends on io::GridSide::kind:
// - line: the straight (u,v) segment between the side's end nodes (isoparametric sides);
// - curves: the chain of the patch's pcurves named by the side's segments, each segment taking a
//   share of [0,1] proportional to its 3D arc length;
// - polyline: a curve through the side's own (u,v) nodes (when nothing better is known);
// - degenerate, periodic: not slidable (slidable() is false, at() returns the first node).
// Errors: throws sg::Error(BadInput) if a segment names a loop or edge use the patch lacks.
#pragma once

#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"

#include <memory>

namespace sg::grid {

class SideCurve {
public:
  SideCurve(const io::Patch& patch, const io::Grid& grid, io::Side side);
  ~SideCurve();
  SideCurve(SideCurve&&) noexcept;
  SideCurve& operator=(SideCurve&&) noexcept;

  struct Point {
    double u = 0, v = 0;     // on the curve
    double u_s = 0, v_s = 0; // d(u,v)/ds
  };
  bool slidable() const;
  Point at(double s) const;
  /// The s in [0,1] of the curve point nearest (u,v) in the patch's 3D metric, searched near
  /// s_hint.
  double project(double u, double v, double s_hint) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace sg::grid
