// boundary_distribution: where the n nodes of one grid side go along it (paper §4, the boundary
// distribution that (4.2)-(4.5) start from).
//
// Distribution kinds (docs/tools/sg-tfi.md "--dist"):
// - arc_length (default): nodes at equal 3D arc length along the physical boundary;
// - parameter: nodes at equal steps of the side's path parameter s (SidePath: linear in the (u,v)
//   segment or in the pcurve parameter within each edge);
// - tanh: stretched in arc length with the given first and/or last spacing in model units.
//   One-sided (only first or only last given): s(x) = 1 + tanh(d (x - 1)) / tanh(d) (Thompson,
//   Warsi & Mastin 1985, §8), d solved so that the first interval is exactly `first`. Two-sided:
//   Vinokur (1983) u(x) = 1/2 (1 + tanh(d (x - 1/2)) / tanh(d/2)), s = u / (A + (1 - A) u), with
//   d and A solved by Newton so that the first and last intervals are exactly `first` and `last`
//   (Vinokur's closed-form values, which match the end slopes only, are the starting guess). A
//   spacing larger than uniform switches to the tan form of the same family.
// In:  the side's path (SidePath, 3D arc length on the surface), the node count n >= 2.
// Out: the path parameters s[0..n-1], s[0] = 0, s[n-1] = 1, strictly increasing (a side of zero
//      length, a collapsed side, gets uniform parameter steps).
// Errors: sg::Error(Usage) for spacings that are not positive, or whose sum is not below the
//      side's length, or that a monotone distribution with n nodes cannot meet.
// Cost: one arc-length inversion (a few surface evaluations) per node.
// See also: side_path.h, distribution_grid.h, tfi_grid.h.
#pragma once

#include "surfgrid/grid/side_path.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace sg::grid {

struct Distribution {
  enum class Kind { arc_length, parameter, tanh };
  Kind kind = Kind::arc_length;
  double first = std::numeric_limits<double>::quiet_NaN(); // first spacing, model units (tanh)
  double last = std::numeric_limits<double>::quiet_NaN();  // last spacing, model units (tanh)
};

/// Parse a --dist value: "arc", "param", "tanh:first=F", "tanh:last=L", "tanh:first=F,last=L".
/// Throws sg::Error(Usage) naming the text on anything else.
Distribution parse_distribution(const std::string& text);
std::string to_string(const Distribution& distribution);

/// Fractions of the length, 0 = f[0] < f[1] < ... < f[n-1] = 1, for a side of the given length
/// (model units; only stretched distributions use it). Pure.
std::vector<double> distribution_fractions(const Distribution& distribution, int n, double length);

/// The path parameters of n nodes along `path` (see above).
std::vector<double> boundary_distribution(const SidePath& path, int n,
                                          const Distribution& distribution);

} // namespace sg::grid
