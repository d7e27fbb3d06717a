#include "surfgrid/grid/tfi_grid.h"

#include "surfgrid/core/error.h"
#include "surfgrid/core/parallel.h"
#include "surfgrid/grid/distribution_grid.h"
#include "surfgrid/grid/tfi.h"
#include "surfgrid/io/grid_folds.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/evaluate_batch.h"
#include "surfgrid/quality/verdict_quad.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace sg::grid {

namespace {

// corner_cells_convex: a corner's scaled Jacobian below this many times the rounding of its
// edge vectors (machine epsilon x coordinate size / edge length) is flat.
constexpr double kRoundingMargin = 1e3;

// Normalized 3D arc length of the nodes at path parameters `s` (4.4)-(4.5); the parameters
// themselves on a side of no length.
std::vector<double> arc_fractions(const SidePath& path, const std::vector<double>& s) {
  const double length = path.length();
  const double size = nurbs::bounding_box_diagonal(path.surface().poles);
  if (!(length > 1e-12 * size)) return s;
  std::vector<double> f(s.size());
  for (size_t k = 0; k < s.size(); ++k) f[k] = path.length_at(s[k]) / length;
  f.front() = 0, f.back() = 1;
  return f;
}

std::vector<UV> nodes_at(const SidePath& path, const std::vector<double>& s) {
  std::vector<UV> uv(s.size());
  for (size_t k = 0; k < s.size(); ++k) {
    const SidePath::Point p = path.at(s[k]);
    uv[k] = {p.u, p.v};
  }
  return uv;
}

// `uv_folded`, if given: a grid that folds in (u,v) is not evaluated on the surface (the corner
// search's cheap rejection); *uv_folded tells, and the grid returned is empty.
io::Grid build(const io::PatchFile& file, const io::Patch& patch, const TfiOptions& options,
               std::string* description, bool* uv_folded = nullptr) {
  if (options.ni < 2 || options.nj < 2)
    throw_usage("--size: each count must be at least 2 (got " + std::to_string(options.ni) + "x" +
                std::to_string(options.nj) + ")");
  const FaceRegion region = face_region(patch, options.region, &file);
  if (description) *description = region.description;
  const int ni = options.ni, nj = options.nj;
  // A collapsed side (a CAD apex within its tolerance may still have a little 3D length) gets
  // uniform parameter steps, in its distribution and in (s,t): its 3D length is noise.
  auto collapsed = [&](io::Side side) {
    return region.sides[int(side)].side.kind == io::SideKind::degenerate;
  };
  auto params = [&](io::Side side, int n) {
    Distribution d = options.dist[int(side)];
    if (collapsed(side)) d.kind = Distribution::Kind::parameter;
    return boundary_distribution(region.sides[int(side)].path, n, d);
  };
  auto fractions = [&](io::Side side, const std::vector<double>& s) {
    return collapsed(side) ? s : arc_fractions(region.sides[int(side)].path, s);
  };
  const SidePath& p_imin = region.sides[int(io::Side::imin)].path;
  const SidePath& p_imax = region.sides[int(io::Side::imax)].path;
  const SidePath& p_jmin = region.sides[int(io::Side::jmin)].path;
  const SidePath& p_jmax = region.sides[int(io::Side::jmax)].path;
  const std::vector<double> s_jmin = params(io::Side::jmin, ni);
  // A seam pair shares one distribution: both uses are the same 3D curve with the same parameter.
  const std::vector<double> s_jmax = region.periodic_j ? s_jmin : params(io::Side::jmax, ni);
  const std::vector<double> t_imin = params(io::Side::imin, nj);
  const std::vector<double> t_imax = region.periodic_i ? t_imin : params(io::Side::imax, nj);

  const std::vector<UV> bottom = nodes_at(p_jmin, s_jmin), top = nodes_at(p_jmax, s_jmax);
  const std::vector<UV> left = nodes_at(p_imin, t_imin), right = nodes_at(p_imax, t_imax);
  const DistributionGrid st =
      distribution_grid(fractions(io::Side::jmin, s_jmin), fractions(io::Side::jmax, s_jmax),
                        fractions(io::Side::imin, t_imin), fractions(io::Side::imax, t_imax));
  const ParamGrid uv = tfi(bottom, top, left, right, st);
  if (uv_folded && (*uv_folded = io::folds_in_parameters(uv.ni, uv.nj, uv.u, uv.v))) return {};

  io::Grid grid;
  grid.resize(ni, nj);
  grid.u = uv.u;
  grid.v = uv.v;
  // (4.6): x,y,z = S(u,v), batched (rows of nodes reuse spans and basis values).
  nurbs::SurfaceDerivativeBuffers out;
  out.x = grid.x.data(), out.y = grid.y.data(), out.z = grid.z.data();
  nurbs::SurfaceGridEvaluator(patch.surface)
      .evaluate_points(grid.u.data(), grid.v.data(), grid.node_count(), out);
  for (int k = 0; k < int(grid.node_count()); ++k)
    if (!std::isfinite(grid.x[k]) || !std::isfinite(grid.y[k]) || !std::isfinite(grid.z[k]))
      throw_numerical("",
                      "patch " + std::to_string(patch.id) + ": node (" + std::to_string(k % ni) +
                          "," + std::to_string(k / ni) + ")",
                      "the surface evaluates to a non-finite point");
  grid.patch_id = patch.id;
  grid.patch_hash = io::patch_hash(patch);
  grid.periodic_i = region.periodic_i;
  grid.periodic_j = region.periodic_j;
  grid.units = file.units;
  for (int k = 0; k < 4; ++k) grid.sides[k] = region.sides[k].side;
  return grid;
}

// The smallest scaled Jacobian (sg-quality's, Verdict's) of the cells that are not degenerate,
// the four corner cells left out if `skip_corners`.
double min_scaled_jacobian(const io::Grid& g, const io::GridFolds& folds,
                           bool skip_corners = false) {
  double least = 1;
  for (int j = 0; j + 1 < g.nj; ++j)
    for (int i = 0; i + 1 < g.ni; ++i) {
      if (skip_corners && (i == 0 || i + 2 == g.ni) && (j == 0 || j + 2 == g.nj)) continue;
      if (!folds.is_degenerate[size_t(i + (g.ni - 1) * j)])
        least = std::min(least,
                         quality::quad_scaled_jacobian({g.point(i, j), g.point(i + 1, j),
                                                        g.point(i + 1, j + 1), g.point(i, j + 1)}));
    }
  return least;
}

// Whether the four corner cells are convex beyond rounding: a split point on a straight stretch
// of the boundary makes a flat corner (180 degrees) whose sign is rounding, which the smoother
// may then see folded.
bool corner_cells_convex(const io::Grid& g) {
  for (const auto& [i, j] : {std::pair{0, 0}, {g.ni - 2, 0}, {g.ni - 2, g.nj - 2}, {0, g.nj - 2}}) {
    const std::array<Vec3, 4> p = {g.point(i, j), g.point(i + 1, j), g.point(i + 1, j + 1),
                                   g.point(i, j + 1)};
    double size = 0, edge = 1e300;
    for (size_t k = 0; k < 4; ++k) {
      size = std::max(size, norm(p[k]));
      edge = std::min(edge, distance(p[k], p[(k + 1) % 4]));
    }
    const double rounding = kRoundingMargin * std::numeric_limits<double>::epsilon() * size / edge;
    if (!(quality::quad_scaled_jacobian(p) > rounding)) return false;
  }
  return true;
}

template <class T> std::string joined(const std::vector<T>& values) {
  std::ostringstream text;
  for (size_t k = 0; k < values.size(); ++k) text << (k ? "," : "") << values[k];
  return text.str();
}

// The grid of `o` if it is an unfolded choice (not folded in (u,v) nor in space, and not refused
// by face_region), with its min scaled Jacobian.
bool unfolded_choice(const io::PatchFile& file, const io::Patch& patch, const TfiOptions& o,
                     io::Grid& g, io::GridFolds& f) {
  bool uv_folded = false;
  try {
    g = build(file, patch, o, nullptr, &uv_folded);
  } catch (const Error&) { // a choice face_region refuses is not admissible
    return false;
  }
  if (uv_folded) return false;
  f = io::grid_folds(g);
  return f.folded.empty();
}

// The corner choices (face_region.h corner_alternatives): of four corners if one unfolds, else of
// three; among those the largest min scaled Jacobian, the first in the list on a tie. "" when
// none unfolds, else what was taken (and `grid` is its grid).
std::string best_corners(const io::PatchFile& file, const io::Patch& patch,
                         const TfiOptions& options,
                         const std::vector<std::vector<int>>& alternatives, io::Grid& grid) {
  std::vector<int> best;
  double best_quality = -1;
  for (const std::vector<int>& corners : alternatives) {
    if (!best.empty() && corners.size() < best.size()) break; // four corners unfolded: done
    TfiOptions o = options;
    o.region.corners = corners;
    io::Grid g;
    io::GridFolds f;
    if (!unfolded_choice(file, patch, o, g, f)) continue;
    const double quality = min_scaled_jacobian(g, f);
    if (best.empty() || quality > best_quality) best = corners, best_quality = quality, grid = g;
  }
  if (best.empty()) return "";
  return "--corners " + joined(best) +
         (best.size() == 3 ? " (three-sided, collapsed at the third)" : "");
}

// A smooth loop's other split points (face_region.h split_alternatives): the unfolded grids whose
// corner cells are convex beyond rounding; among those the largest min scaled Jacobian of the
// other cells (a corner cell at a split point is nearly flat by construction), the first on a
// tie. "" when none, else what was taken (and `grid` is its grid).
std::string best_split(const io::PatchFile& file, const io::Patch& patch, const TfiOptions& options,
                       const std::vector<std::vector<double>>& alternatives, io::Grid& grid) {
  std::vector<double> best;
  double best_quality = -1;
  for (const std::vector<double>& split : alternatives) {
    TfiOptions o = options;
    o.region.split_at = split;
    io::Grid g;
    io::GridFolds f;
    if (!unfolded_choice(file, patch, o, g, f) || !corner_cells_convex(g)) continue;
    const double quality = min_scaled_jacobian(g, f, true);
    if (best.empty() || quality > best_quality) best = split, best_quality = quality, grid = g;
  }
  return best.empty() ? "" : "--split-at " + joined(best);
}

// The default region, or, when its grid folds, the unfolded grid of another corner choice, else
// (a smooth loop) of other split points. Named corners or split points are kept.
io::Grid build_searching(const io::PatchFile& file, const io::Patch& patch,
                         const TfiOptions& options, std::string* description) {
  io::Grid grid = build(file, patch, options, description);
  if (!options.region.corners.empty() || !options.region.split_at.empty() || !options.corner_search)
    return grid;
  const io::GridFolds folds = io::grid_folds(grid);
  if (folds.folded.empty()) return grid;
  const std::vector<std::vector<int>> corners = corner_alternatives(patch, options.region, &file);
  const std::vector<std::vector<double>> splits = split_alternatives(patch, options.region, &file);
  if (corners.empty() && splits.empty()) return grid;
  std::string taken = best_corners(file, patch, options, corners, grid);
  if (taken.empty()) taken = best_split(file, patch, options, splits, grid);
  if (description) {
    *description += "; the default corners fold " + std::to_string(folds.folded.size()) + " of " +
                    std::to_string((grid.ni - 1) * (grid.nj - 1)) + " cells";
    *description += taken.empty() ? ", and so does every other choice" : ": took " + taken;
  }
  return grid;
}

io::Grid build_named(const io::PatchFile& file, const io::Patch& patch, const TfiOptions& options,
                     const std::string& path_for_messages, std::string* description) {
  try {
    return build_searching(file, patch, options, description);
  } catch (const Error& e) {
    if (!e.file().empty() || path_for_messages.empty()) throw;
    throw Error(e.kind(), path_for_messages, e.place(), e.reason());
  }
}

} // namespace

io::Grid tfi_grid(const io::PatchFile& file, const io::Patch& patch, const TfiOptions& options,
                  const std::string& path_for_messages, std::string* region) {
  return build_named(file, patch, options, path_for_messages, region);
}

std::vector<TfiBatchResult> tfi_grid_all(const io::PatchFile& file, const TfiOptions& options,
                                         int threads, const std::string& path_for_messages) {
  std::vector<TfiBatchResult> results(file.patches.size());
  parallel_for(results.size(), threads, [&](size_t k) {
    TfiBatchResult& r = results[k];
    const io::Patch& patch = file.patches[k];
    r.patch_id = patch.id;
    try {
      r.grid = build_named(file, patch, options, path_for_messages, &r.region);
      r.folds = io::describe_folds(io::grid_folds(r.grid), r.grid);
      r.gridded = true;
    } catch (const Error& e) { // a batch skips the patch and says why
      r.reason = e.reason();
      r.exit_code = exit_code(e.kind());
    }
  });
  return results;
}

} // namespace sg::grid
