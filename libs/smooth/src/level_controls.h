// Private to libs/smooth: control_functions() on the solver's own fine level and sampler, so that
// a solve builds them once, and the surface metric the initial controls evaluate at every node
// is handed to the solver's first residual instead of being evaluated again.
#pragma once

#include "surfgrid/smooth/control_functions.h"

#include "elliptic_level.h"

#include <vector>

namespace sg::smooth::detail {

/// control_functions() of `grid` on `level` (fine_level(grid): its roles, no ring held beside a
/// pole yet) and `sampler` (make_sampler(patch, level) with knot_cells, average_beltramians as
/// wanted). metric non-null: the surface metric of every active node of `level`, as
/// SurfaceSampler::node_metric gives it on the stencil node_residual() takes, written there;
/// metric_written: whether it was (only ControlMode initial and blend evaluate it). sides_held:
/// as control_functions().
ControlFunctions level_control_functions(const io::Patch& patch, const io::Grid& grid,
                                         ControlMode mode, double weight, int smoothing_passes,
                                         const Level& level, const SurfaceSampler& sampler,
                                         int threads, std::vector<SurfaceMetric>* metric,
                                         bool& metric_written, bool sides_held);

/// The initial grid's controls as the other form of the system solved them at the nodes of
/// `level` (surface_form.h): clamped to |P|, |Q| <= 2 and smoothed as level_control_functions()
/// smooths them (P along eta lines, Q along xi lines, `passes` 1-2-1 passes), in place.
void clamp_and_smooth_initial_controls(const Level& level, ControlFunctions& cf, int passes);

} // namespace sg::smooth::detail
