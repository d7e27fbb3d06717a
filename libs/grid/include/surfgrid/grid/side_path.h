// SidePath: a curve in a patch's (u,v), parametrized by s in [0,1], with its 3D arc length on
// the surface. It is the geometry behind a grid side (SideCurve, boundary_distribution).
//
// A path is a chain of pieces, each a straight (u,v) segment or a range [t_from, t_to] of a pcurve
// (an io::EdgeUse's 2D curve, z = 0). Piece k covers s in [share_k, share_k+1], the shares being
// proportional to the pieces' 3D arc lengths (to their (u,v) lengths when the whole path has no 3D
// extent, a collapsed side); inside a piece s is linear in the segment's parameter or in t.
// In:  the surface (copied), the pieces. Out: at(s) -> (u, v, du/ds, dv/ds); length() and
//      length_at(s) in model units (3D arc length along S(u(s), v(s))); s_at_length(L).
// Arc length: composite 5-point Gauss-Legendre on 48 sub-intervals per piece (more for pcurves
// with many knot spans), tabulated once; length_at adds one 5-point rule, s_at_length inverts by
// safeguarded Newton. Relative accuracy ~1e-12 on smooth pieces (tests/grid/side_path_test.cpp).
// Errors: none after construction (BadInput only from the builders: a segment naming a loop or
// edge use the patch lacks). Cost of construction: ~250 surface evaluations per piece.
// See also: side_curve.h (the grid-side view the smoother uses), boundary_distribution.h.
#pragma once

#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/bspline.h"

#include <vector>

namespace sg::grid {

struct UV {
  double u = 0, v = 0;
};

struct SidePiece {
  bool is_line = true;
  UV a, b;                    // for a line: from a to b
  nurbs::BSplineCurve pcurve; // otherwise: this 2D curve from t_from to t_to
  double t_from = 0, t_to = 0;
};

class SidePath {
public:
  struct Point {
    double u = 0, v = 0;     // on the path
    double u_s = 0, v_s = 0; // d(u,v)/ds
  };

  SidePath() = default;
  SidePath(const nurbs::BSplineSurface& surface, std::vector<SidePiece> pieces);

  /// A straight (u,v) segment from a to b.
  static SidePath line(const nurbs::BSplineSurface& surface, UV a, UV b);
  /// The chain of the patch's pcurves named by `segments` (io::GridSide::segments).
  /// Throws sg::Error(BadInput) naming the patch if a segment names a missing loop or edge use.
  static SidePath curves(const io::Patch& patch, const std::vector<io::SideSegment>& segments);
  /// Straight (u,v) pieces through the given nodes (at least 2).
  static SidePath polyline(const nurbs::BSplineSurface& surface, const std::vector<UV>& nodes);

  bool empty() const { return pieces_.empty(); }
  Point at(double s) const;
  /// The 3D point S(u(s), v(s)).
  Vec3 point(double s) const;
  /// |dS/ds| at s, model units per unit s.
  double speed(double s) const;
  /// Total 3D arc length, model units.
  double length() const { return table_.empty() ? 0.0 : table_.back(); }
  /// 3D arc length from s = 0 to s.
  double length_at(double s) const;
  /// The s in [0,1] where length_at(s) = L (L clamped to [0, length()]).
  double s_at_length(double length) const;
  /// The s in [0,1] of the path point nearest in 3D to `target`, searched from s_hint outwards.
  double nearest(Vec3 target, double s_hint) const;
  const nurbs::BSplineSurface& surface() const { return surface_; }
  const std::vector<SidePiece>& pieces() const { return pieces_; }

private:
  int sub_of(double s) const;
  double gauss_length(double s0, double s1) const;

  nurbs::BSplineSurface surface_;
  std::vector<SidePiece> pieces_;
  std::vector<double> share_; // pieces + 1 values, 0 .. 1
  std::vector<double> knots_; // sub-interval boundaries in s
  std::vector<double> table_; // cumulative 3D arc length at knots_
};

} // namespace sg::grid
