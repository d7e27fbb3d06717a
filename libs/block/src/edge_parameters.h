// The parameter of an edge's 3D curve and of one use's pcurve at the same point. Imported edges
// are "same parameter" (the pcurve and the 3D curve share t, and the ranges are equal); where an
// edge use's range differs, the two ranges are mapped onto each other linearly. A degenerate edge
// may have no range at all (t_first = t_last, no 3D curve): its parameter is then the pcurve's.
#pragma once

#include "surfgrid/io/patch.h"

namespace sg::block {

inline bool has_range(const io::Edge& e) {
  return e.t_last > e.t_first;
}

inline double edge_to_pcurve(const io::Edge& e, const io::EdgeUse& u, double t) {
  if ((u.t_first == e.t_first && u.t_last == e.t_last) || !has_range(e)) return t;
  return u.t_first + (t - e.t_first) * (u.t_last - u.t_first) / (e.t_last - e.t_first);
}

inline double pcurve_to_edge(const io::Edge& e, const io::EdgeUse& u, double t) {
  if ((u.t_first == e.t_first && u.t_last == e.t_last) || !has_range(e)) return t;
  return e.t_first + (t - u.t_first) * (e.t_last - e.t_first) / (u.t_last - u.t_first);
}

} // namespace sg::block
