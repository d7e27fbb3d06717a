#include "surfgrid/grid/side_curve.h"

#include "surfgrid/grid/side_path.h"
#include "surfgrid/nurbs/evaluate.h"

#include <cassert>

namespace sg::grid {

struct SideCurve::Impl {
  io::SideKind kind = io::SideKind::polyline;
  SidePath path;
  UV first;
};

namespace {

// The (u,v) of the side's nodes, first (lower i or j) to last.
std::vector<UV> side_nodes(const io::Grid& grid, io::Side side) {
  std::vector<UV> nodes;
  const bool along_i = side == io::Side::jmin || side == io::Side::jmax;
  const int count = along_i ? grid.ni : grid.nj;
  for (int k = 0; k < count; ++k) {
    int i = 0, j = 0;
    switch (side) {
    case io::Side::imin:
      i = 0, j = k;
      break;
    case io::Side::imax:
      i = grid.ni - 1, j = k;
      break;
    case io::Side::jmin:
      i = k, j = 0;
      break;
    case io::Side::jmax:
      i = k, j = grid.nj - 1;
      break;
    }
    const int index = grid.index(i, j);
    nodes.push_back({grid.u[index], grid.v[index]});
  }
  return nodes;
}

} // namespace

SideCurve::SideCurve(const io::Patch& patch, const io::Grid& grid, io::Side side)
    : impl_(std::make_unique<Impl>()) {
  const io::GridSide& gs = grid.sides[int(side)];
  impl_->kind = gs.kind;
  const std::vector<UV> nodes = side_nodes(grid, side);
  assert(!nodes.empty() && "SideCurve: the grid has no nodes");
  impl_->first = nodes.front();
  switch (gs.kind) {
  case io::SideKind::line:
    impl_->path = SidePath::line(patch.surface, nodes.front(), nodes.back());
    break;
  case io::SideKind::curves:
    impl_->path = SidePath::curves(patch, gs.segments);
    break;
  case io::SideKind::polyline:
    impl_->path = SidePath::polyline(patch.surface, nodes);
    break;
  case io::SideKind::degenerate:
  case io::SideKind::periodic:
    break;
  }
}

SideCurve::~SideCurve() = default;
SideCurve::SideCurve(SideCurve&&) noexcept = default;
SideCurve& SideCurve::operator=(SideCurve&&) noexcept = default;

bool SideCurve::slidable() const {
  return !impl_->path.empty();
}

SideCurve::Point SideCurve::at(double s) const {
  if (!slidable()) return {impl_->first.u, impl_->first.v, 0.0, 0.0};
  const SidePath::Point p = impl_->path.at(s);
  return {p.u, p.v, p.u_s, p.v_s};
}

double SideCurve::project(double u, double v, double s_hint) const {
  if (!slidable()) return 0.0;
  const Vec3 target = nurbs::surface_point(impl_->path.surface(), u, v);
  return impl_->path.nearest(target, s_hint);
}

} // namespace sg::grid
