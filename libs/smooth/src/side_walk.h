// Private to libs/smooth: the nodes of one side of a level, and those a few steps inside it (the
// sliding sides, the boundary controls and the rings beside poles walk sides this way).
#pragma once

#include "surfgrid/io/grid.h"

#include <utility>

namespace sg::smooth::detail {

/// Node k (0..count-1) of a side of an ni x nj level, and the node `depth` steps inside from it.
struct SideWalk {
  io::Side side;
  int ni, nj;
  int count() const { return side == io::Side::imin || side == io::Side::imax ? nj : ni; }
  std::pair<int, int> node(int k, int depth = 0) const {
    switch (side) {
    case io::Side::imin:
      return {depth, k};
    case io::Side::imax:
      return {ni - 1 - depth, k};
    case io::Side::jmin:
      return {k, depth};
    case io::Side::jmax:
      return {k, nj - 1 - depth};
    }
    return {0, 0};
  }
  bool along_i() const { return side == io::Side::jmin || side == io::Side::jmax; }
  double inward_sign() const { // +1 when the index grows into the grid
    return side == io::Side::imin || side == io::Side::jmin ? 1.0 : -1.0;
  }
};

} // namespace sg::smooth::detail
