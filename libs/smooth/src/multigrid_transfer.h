// Private to libs/smooth: the transfers between the levels of the FAS multigrid
// (elliptic_smooth.cpp runs the cycles): coarse structure, injection of the unknowns,
// full-weighting restriction of a residual, bilinear prolongation of a correction.
#pragma once

#include "elliptic_level.h"

#include <vector>

namespace sg::smooth::detail {

/// Whether the level has a coarser one (every other node): (n-1) even both ways and >= 5 nodes.
bool can_coarsen(const Level& fine);
/// The next coarser level: sizes, roles, seam offsets, P and Q (x2, they are per index step);
/// (u,v) and the cached metric injected, f = 0.
Level coarsen_structure(const Level& fine);
/// (u,v) and the cached metric of the fine nodes at even indices onto the coarse level.
/// The transfers run by rows on `threads` threads (for_chunks), the same bits for any count.
void inject(const Level& fine, Level& coarse, int threads);
/// Full weighting of a fine field onto the coarse level's active nodes (0 elsewhere; mirrors hold
/// their owner's value).
void restrict_full_weighting(const Level& fine, const std::vector<double>& r, const Level& coarse,
                             std::vector<double>& out, int threads);
/// fine += bilinear interpolation of the coarse correction, at active fine nodes (steps bounded
/// to the domain as a relaxation's are).
void prolong_add(const Level& coarse, const std::vector<double>& e_u,
                 const std::vector<double>& e_v, Level& fine, const SweepSettings& settings);

} // namespace sg::smooth::detail
