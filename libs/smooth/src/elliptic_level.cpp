// The hot loops of the elliptic smoother (see elliptic_level.h). Cost lines are per node and are
// backed by bench/smooth.
#include "elliptic_level.h"

#include "node_kernel.h"
#include "sliding_sides.h"
#include "tridiagonal.h"

#include "surfgrid/nurbs/evaluate.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace sg::smooth::detail {

// ---------------------------------------------------------------------------------------------
// Surface sampler

namespace {
// Shift (u,v) by whole seam offsets (du,dv) so that the dominant coordinate is inside [lo,hi].
void wrap_by_offset(double& u, double& v, double du, double dv, double u_lo, double u_hi,
                    double v_lo, double v_hi) {
  const bool along_u = std::fabs(du) >= std::fabs(dv);
  const double period = along_u ? du : dv;
  if (period == 0) return;
  double& x = along_u ? u : v;
  const double lo = along_u ? u_lo : v_lo, hi = along_u ? u_hi : v_hi;
  const double slack = 1e-12 * std::fabs(period);
  for (int k = 0; k < 3 && x < lo - slack; ++k) {
    const double s = period > 0 ? 1.0 : -1.0;
    u += s * du, v += s * dv;
  }
  for (int k = 0; k < 3 && x > hi + slack; ++k) {
    const double s = period > 0 ? 1.0 : -1.0;
    u -= s * du, v -= s * dv;
  }
}
} // namespace

void SurfaceSampler::to_domain(double& u, double& v) const noexcept {
  if (wrap_i) wrap_by_offset(u, v, off_i_u, off_i_v, u_min, u_max, v_min, v_max);
  if (wrap_j) wrap_by_offset(u, v, off_j_u, off_j_v, u_min, u_max, v_min, v_max);
  u = std::min(std::max(u, u_min), u_max);
  v = std::min(std::max(v, v_min), v_max);
}

nurbs::SurfaceDerivatives SurfaceSampler::derivatives(double u, double v,
                                                      nurbs::SpanHint& hint) const noexcept {
  to_domain(u, v);
  if (!reparam) return evaluator->evaluate(u, v, hint);
  return reparam->derivatives(u, v,
                              [&](double a, double b) { return evaluator->evaluate(a, b, hint); });
}

SurfaceMetric SurfaceSampler::node_metric(double u, double v, const NodeStencil& s,
                                          nurbs::SpanHint& hint) const noexcept {
  const nurbs::SurfaceDerivatives d = derivatives(u, v, hint);
  SurfaceMetric m = knots.empty() && c0_lines.empty()
                        ? surface_metric(d)
                        : surface_metric_in_cell(
                              d, u, v, s.u, s.v, knots,
                              [this](double a, double b) { return derivatives(a, b); }, c0_lines);
  if (average_beltramians) average_over_cell(m, u, v, s);
  return m;
}

void SurfaceSampler::unfold_c0(double u, double v, NodeStencil& s,
                               nurbs::SpanHint& hint) const noexcept {
  unfold_across_c0_lines(derivatives(u, v, hint), u, v, s.u, s.v, c0_lines,
                         [this](double a, double b) { return derivatives(a, b); });
}

void SurfaceSampler::average_over_cell(SurfaceMetric& m, double u, double v,
                                       const NodeStencil& s) const noexcept {
  double bu = 0.5 * m.beltrami_u, bv = 0.5 * m.beltrami_v;
  for (int e : {1, 3, 5, 7}) {
    const SurfaceMetric h = surface_metric(derivatives(u + 0.5 * s.u[e], v + 0.5 * s.v[e]));
    bu += 0.125 * h.beltrami_u, bv += 0.125 * h.beltrami_v;
  }
  if (std::isfinite(bu) && std::isfinite(bv)) m.beltrami_u = bu, m.beltrami_v = bv;
}

// ---------------------------------------------------------------------------------------------
// Level

void Level::gather_at_side(int i, int j, NodeStencil& s) const noexcept {
  const int c = index(i, j);
  const DoubleDouble uc = u[c], vc = v[c];
  // A seam node: neighbours across the seam come from the other side, shifted by the offset.
  for (int b = 0; b < 3; ++b) {
    for (int a = 0; a < 3; ++a) {
      int ii = i + a - 1, jj = j + b - 1;
      double du = 0, dv = 0;
      if (ii < 0 && periodic_i) ii += ni - 1, du -= off_i_u, dv -= off_i_v;
      if (ii > ni - 1 && periodic_i) ii -= ni - 1, du += off_i_u, dv += off_i_v;
      if (jj < 0 && periodic_j) jj += nj - 1, du -= off_j_u, dv -= off_j_v;
      if (jj > nj - 1 && periodic_j) jj -= nj - 1, du += off_j_u, dv += off_j_v;
      ii = std::min(std::max(ii, 0), ni - 1);
      jj = std::min(std::max(jj, 0), nj - 1);
      const int k = index(ii, jj);
      s.u[a + 3 * b] = double((u[k] - uc) + du);
      s.v[a + 3 * b] = double((v[k] - vc) + dv);
    }
  }
}

void Level::gather_cross(int i, int j, double* du, double* dv) const noexcept {
  const int c = index(i, j);
  const DoubleDouble uc = u[c], vc = v[c];
  if (i > 0 && j > 0 && i < ni - 1 && j < nj - 1) {
    const int k[4] = {c - ni, c - 1, c + 1, c + ni};
    for (int a = 0; a < 4; ++a) du[a] = difference(u[k[a]], uc), dv[a] = difference(v[k[a]], vc);
    return;
  }
  NodeStencil s;
  gather(i, j, s);
  for (int a = 0; a < 4; ++a) du[a] = s.u[2 * a + 1], dv[a] = s.v[2 * a + 1];
}

Level fine_level(const io::Grid& g, bool with_metric) {
  Level l;
  l.ni = g.ni, l.nj = g.nj;
  l.periodic_i = g.periodic_i, l.periodic_j = g.periodic_j;
  l.u.assign(g.u.begin(), g.u.end()), l.v.assign(g.v.begin(), g.v.end());
  const int n = g.ni * g.nj;
  l.f_u.assign(n, 0.0), l.f_v.assign(n, 0.0), l.p.assign(n, 0.0), l.q.assign(n, 0.0);
  l.role.assign(n, active);
  if (with_metric) l.metric.assign(n, SurfaceMetric{});
  if (l.periodic_i) {
    l.off_i_u = g.u[g.index(g.ni - 1, 0)] - g.u[0];
    l.off_i_v = g.v[g.index(g.ni - 1, 0)] - g.v[0];
  }
  if (l.periodic_j) {
    l.off_j_u = g.u[g.index(0, g.nj - 1)] - g.u[0];
    l.off_j_v = g.v[g.index(0, g.nj - 1)] - g.v[0];
  }
  for (int j = 0; j < g.nj; ++j)
    for (int i = 0; i < g.ni; ++i) {
      const bool side_i = !l.periodic_i && (i == 0 || i == g.ni - 1);
      const bool side_j = !l.periodic_j && (j == 0 || j == g.nj - 1);
      if (side_i || side_j)
        l.role[l.index(i, j)] = fixed;
      else if ((l.periodic_i && i == g.ni - 1) || (l.periodic_j && j == g.nj - 1))
        l.role[l.index(i, j)] = mirror;
    }
  return l;
}

namespace {
// Whether one of the level's sides is degenerate (its nodes at one surface point: a pole, an
// apex), by the surface points of the side's first, middle and last node against the extent of
// the corners.
bool level_has_pole(const SurfaceSampler& s, const Level& l) {
  auto at = [&](int i, int j) {
    const int k = l.index(i, j);
    return s.derivatives(double(l.u[k]), double(l.v[k])).s;
  };
  const Vec3 c[4] = {at(0, 0), at(l.ni - 1, 0), at(0, l.nj - 1), at(l.ni - 1, l.nj - 1)};
  double extent = 0;
  for (const Vec3& a : c)
    for (const Vec3& b : c) extent = std::max(extent, distance(a, b));
  auto collapsed = [&](int i0, int j0, int i1, int j1) {
    const Vec3 a = at(i0, j0), m = at((i0 + i1) / 2, (j0 + j1) / 2), b = at(i1, j1);
    return std::max(distance(a, m), distance(a, b)) <= 1e-10 * extent;
  };
  return collapsed(0, 0, l.ni - 1, 0) || collapsed(0, l.nj - 1, l.ni - 1, l.nj - 1) ||
         collapsed(0, 0, 0, l.nj - 1) || collapsed(l.ni - 1, 0, l.ni - 1, l.nj - 1);
}
} // namespace

ParameterDomain patch_domain(const io::Patch& patch) {
  if (patch.u_max > patch.u_min && patch.v_max > patch.v_min)
    return {patch.u_min, patch.u_max, patch.v_min, patch.v_max};
  const nurbs::BSplineSurface& s = patch.surface;
  return {s.u_first(), s.u_last(), s.v_first(), s.v_last()};
}

SurfaceSampler make_sampler(const io::Patch& patch, const Level& level, bool knot_cells,
                            std::shared_ptr<const nurbs::SurfaceGridEvaluator> evaluator,
                            std::shared_ptr<const Reparametrization> reparam) {
  SurfaceSampler s;
  s.reparam = reparam;
  s.evaluator = evaluator ? std::move(evaluator)
                          : std::make_shared<const nurbs::SurfaceGridEvaluator>(patch.surface);
  const ParameterDomain d = patch_domain(patch);
  s.u_min = d.u_min, s.u_max = d.u_max, s.v_min = d.v_min, s.v_max = d.v_max;
  s.wrap_i = level.periodic_i, s.wrap_j = level.periodic_j;
  s.off_i_u = level.off_i_u, s.off_i_v = level.off_i_v;
  s.off_j_u = level.off_j_u, s.off_j_v = level.off_j_v;
  if (knot_cells) {
    // A wrapped direction's seam runs along the parameter its offset mostly changes.
    const bool seam_u = (s.wrap_i && std::fabs(s.off_i_u) >= std::fabs(s.off_i_v)) ||
                        (s.wrap_j && std::fabs(s.off_j_u) >= std::fabs(s.off_j_v));
    const bool seam_v = (s.wrap_i && std::fabs(s.off_i_v) > std::fabs(s.off_i_u)) ||
                        (s.wrap_j && std::fabs(s.off_j_v) > std::fabs(s.off_j_u));
    s.knots = c1_knot_lines(patch.surface, s.u_min, s.u_max, s.v_min, s.v_max, seam_u, seam_v);
    // C0 lines: unfolded (surface_metric.h), except on a face with a pole, where the
    // initial grid's controls hold them (docs/method.md "Knot lines: C0 lines").
    if (!level_has_pole(s, level))
      s.c0_lines =
          knot_lines_of_continuity(patch.surface, s.u_min, s.u_max, s.v_min, s.v_max, true);
    auto ends = [](const std::vector<double>& knots, double lo, double hi) {
      std::vector<double> out{lo, hi};
      for (double k : knots)
        if (k > lo && k < hi) out.push_back(k); // repeated knots are harmless
      return out;
    };
    s.c0_lines.ends_u = ends(patch.surface.knots_u, s.u_min, s.u_max);
    s.c0_lines.ends_v = ends(patch.surface.knots_v, s.v_min, s.v_max);
    if (reparam) {
      for (KnotLines* k : {&s.knots, &s.c0_lines}) {
        k->u = reparam->to_s(k->u), k->v = reparam->to_t(k->v);
        k->ends_u = reparam->to_s(k->ends_u), k->ends_v = reparam->to_t(k->ends_v);
      }
    }
  }
  return s;
}

namespace {
// Worker threads kept between calls (starting threads per chunk was 10-20% of a small solve). One
// pool per calling thread (thread_local), so that solvers on different threads never share one;
// joined when that thread ends. The items are claimed in shrinking chunks (guided) by whoever is
// running, the caller included: a worker that wakes late (~100-200 us on this shared machine, a
// sweep is 1-2 ms) or is preempted leaves its share to the others instead of holding them at the
// end. A worker spins briefly for the next call before it sleeps: the calls of a cycle follow
// one another within microseconds, and a futex wake-up is slower than that.
class ChunkPool {
public:
  ~ChunkPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
      ++generation_;
    }
    work_.notify_all();
    for (std::thread& t : workers_) t.join();
  }
  // f(b, e) over [0, count) in chunks, on up to `threads` threads (the caller one of them).
  void run(int count, int threads, const std::function<void(int, int)>& f) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      while (int(workers_.size()) < threads - 1) {
        const int id = int(workers_.size()) + 1;
        workers_.emplace_back([this, id] { work(id); });
      }
      f_ = &f, count_ = count, threads_ = threads, open_ = true;
      next_.store(0, std::memory_order_relaxed);
      generation_.fetch_add(1, std::memory_order_release);
    }
    if (sleeping_.load() > 0) work_.notify_all();
    // An exception of f leaves the rest unclaimed, and is rethrown once the workers are out of f.
    std::exception_ptr error;
    try {
      drain(f, count, threads);
    } catch (...) {
      error = std::current_exception();
      next_.store(count);
    }
    // Close the call: no worker joins it any more; wait for those inside their last chunk.
    std::unique_lock<std::mutex> lock(mutex_);
    open_ = false;
    if (active_ > 0) {
      lock.unlock();
      spin_until([this] { return active_.load(std::memory_order_acquire) == 0; });
      lock.lock();
      done_.wait(lock, [this] { return active_.load() == 0; });
    }
    f_ = nullptr;
    if (error) std::rethrow_exception(error);
  }

private:
  // Spins up to kSpin for ready() (the pause instruction keeps a spinning core polite to its
  // sibling); false if it is not. 30 us: 85% of the gaps between the calls of a 257² run are
  // shorter (80% under 10 us); 20 and 100 us measured alike, no spin 5-15% slower at 65²-257².
  static constexpr auto kSpin = std::chrono::microseconds(30);
  template <class Ready> static bool spin_until(const Ready& ready) {
    const auto until = std::chrono::steady_clock::now() + kSpin;
    for (int k = 0;; ++k) {
      if (ready()) return true;
      if (k % 64 == 63 && std::chrono::steady_clock::now() > until) return false;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
  }
  // Claims chunks of the current call until none is left: a share of what remains, so that the
  // last chunks are small and the threads finish together.
  void drain(const std::function<void(int, int)>& f, int count, int threads) {
    int b = next_.load(std::memory_order_relaxed);
    while (b < count) {
      const int size = std::max(1, (count - b) / (2 * threads));
      if (next_.compare_exchange_weak(b, b + size, std::memory_order_relaxed)) {
        f(b, std::min(count, b + size));
        b = next_.load(std::memory_order_relaxed);
      }
    }
  }
  void work(int id) {
    unsigned long seen = 0;
    for (;;) {
      spin_until([&] { return generation_.load(std::memory_order_acquire) != seen; });
      std::unique_lock<std::mutex> lock(mutex_);
      ++sleeping_;
      work_.wait(lock, [&] { return generation_.load() != seen; });
      --sleeping_;
      if (stop_) return;
      seen = generation_.load();
      if (!open_ || id >= threads_) continue;
      const std::function<void(int, int)>* f = f_;
      const int count = count_, threads = threads_;
      ++active_;
      lock.unlock();
      drain(*f, count, threads);
      lock.lock();
      if (--active_ == 0) done_.notify_one();
    }
  }
  std::mutex mutex_;
  std::condition_variable work_, done_;
  std::vector<std::thread> workers_;
  // The current call (written under mutex_): open_ while workers may still join it.
  const std::function<void(int, int)>* f_ = nullptr;
  int count_ = 0, threads_ = 0;
  bool open_ = false, stop_ = false;
  std::atomic<unsigned long> generation_{0}; // one more per call
  std::atomic<int> next_{0};                 // the first item not yet claimed
  std::atomic<int> active_{0};               // workers inside the current call
  std::atomic<int> sleeping_{0};             // workers waiting on work_
};
} // namespace

void for_chunks(int count, int threads, const std::function<void(int, int)>& f) {
  // Chunks of fewer than kMinChunk items (the lines and rows of the coarsest multigrid levels,
  // ~1 us each) run on the caller's thread. The chunking never changes a result (callers are
  // order-free), only the time.
  constexpr int kMinChunk = 8;
  threads = std::max(1, std::min(threads, count / kMinChunk));
  if (threads == 1) {
    f(0, count);
    return;
  }
  thread_local ChunkPool pool;
  pool.run(count, threads, f);
}

namespace {

// The Newton-on-the-diagonal update of one node (the metric coefficients do not depend on the
// centre node, the Beltramians are lagged).
inline void relax_node(Level& level, const SurfaceSampler& sampler, const SweepSettings& st, int i,
                       int j, nurbs::SpanHint& hint, NodeResidual* seen = nullptr) {
  const int k = level.index(i, j);
  const NodeResidual r =
      seen ? node_residual<true>(level, sampler, st.beltrami_scale, i, j, true, hint)
           : node_residual<false>(level, sampler, st.beltrami_scale, i, j, true, hint);
  const double res_u = r.operator_u - level.f_u[k], res_v = r.operator_v - level.f_v[k];
  if (seen) {
    *seen = r;
    seen->operator_u = res_u, seen->operator_v = res_v;
  }
  if (!(r.diagonal > 0)) return; // a degenerate node: leave it (the fold check reports it)
  DoubleDouble u_new = level.u[k] + st.omega * res_u / r.diagonal;
  DoubleDouble v_new = level.v[k] + st.omega * res_v / r.diagonal;
  if (!finite(u_new) || !finite(v_new)) return; // NaN never enters the grid
  u_new = step_within(level.u[k], u_new, st.u_min, st.u_max);
  v_new = step_within(level.v[k], v_new, st.v_min, st.v_max);
  level.set(i, j, u_new, v_new);
}

} // namespace

void colour_sweep(Level& level, const SurfaceSampler& sampler, const SweepSettings& st) {
  // With a periodic j of odd period, rows 0 and nj-2 share a colour and are neighbours: keep
  // them on one thread so the result cannot depend on the thread count.
  const bool odd_period_j = level.periodic_j && (level.nj - 1) % 2 == 1;
  const int threads = odd_period_j ? 1 : st.threads;
  for (int colour = 0; colour < 4; ++colour) {
    const int ci = colour % 2, cj = colour / 2;
    const int rows = (level.last_row() - cj) / 2 + 1;
    for_chunks(rows, threads, [&](int rb, int re) {
      for (int r = rb; r < re; ++r) {
        const int j = cj + 2 * r;
        nurbs::SpanHint hint;
        for (int i = ci; i <= level.last_column(); i += 2)
          if (level.role[level.index(i, j)] == active) relax_node(level, sampler, st, i, j, hint);
      }
    });
  }
}

namespace {

constexpr double kLineStep = 0.5;

// The squared (u,v) distance from node (i,j) to its nearest edge neighbour when the line
// relaxation updates it: the assembly's `assembled` for the three neighbours that have not moved
// since (the lines either side are of the other parity, the next node on the line comes later)
// and the previous node on the line anew; `reuse` false (at a side, beside a seam, where a
// neighbour wraps or is a mirror the line's first node moved, or with sliding ends, which move the
// line's ends): all four anew. The same bits as gathering all four anew (gather_cross was 5% of a
// run's instructions).
inline double nearest_neighbour2(const Level& level, bool along_i, int i, int j, double assembled,
                                 bool reuse) noexcept {
  double nu[4], nv[4];
  if (!reuse) {
    level.gather_cross(i, j, nu, nv);
    double nearest2 = HUGE_VAL;
    for (int a = 0; a < 4; ++a) nearest2 = std::min(nearest2, nu[a] * nu[a] + nv[a] * nv[a]);
    return nearest2;
  }
  const int c = level.index(i, j), before = along_i ? c - 1 : c - level.ni;
  const double du = difference(level.u[before], level.u[c]);
  const double dv = difference(level.v[before], level.v[c]);
  return std::min(assembled, du * du + dv * dv);
}

// What a line's assembly takes from a node's kernel: the coupling along the line (g22 for a line
// along i, g11 along j) and the squared distance to the nearest edge neighbour but the previous one
// on the line (gather_cross's order: j-1, i-1, i+1, j+1), from the kernel's gather.
inline KeptAssembly::Node line_row(const NodeResidual& r, const double* cross,
                                   bool along_i) noexcept {
  double nearest2 = HUGE_VAL;
  for (int a = 0; a < 4; ++a)
    if (a != (along_i ? 1 : 0))
      nearest2 = std::min(nearest2, cross[a] * cross[a] + cross[4 + a] * cross[4 + a]);
  return {r.operator_u, r.operator_v, r.diagonal, along_i ? r.metric.grid_g22 : r.metric.grid_g11,
          nearest2};
}

// The system of one line of a line sweep (relax_lines): the Newton step of the nodes of the line
// together, with the coupling along the line exact (g22 (u_xixi + P u_xi) for a line along i: g22
// does not depend on the line's own nodes) and the rest lagged as in relax_node. `kept`: the
// line's assembly from the residual pass before (KeptAssembly), instead of the kernel. False if
// no node of the line moves.
bool assemble_line(Level& level, const SurfaceSampler& sampler, const SweepSettings& st,
                   bool along_i, int line, LineSystem& b, bool fresh, const KeptAssembly* kept) {
  const int m = along_i ? level.last_column() + 1 : level.last_row() + 1;
  const bool closed = along_i ? level.periodic_i : level.periodic_j;
  b.resize(m);
  nurbs::SpanHint hint;
  bool any = false;
  // Row t of the line is node k0 + t * stride; a row that does not move solves to 0.
  const int k0 = along_i ? level.index(0, line) : level.index(line, 0);
  const int stride = along_i ? 1 : level.ni;
  const double* control = along_i ? level.p.data() : level.q.data();
  for (int t = 0, k = k0; t < m; ++t, k += stride) {
    const int i = along_i ? t : line, j = along_i ? line : t;
    KeptAssembly::Node n{};
    if (level.role[k] == active) {
      if (kept) {
        n = kept->at(level, i, j);
      } else {
        double cross[8];
        n = line_row(
            node_residual<false>(level, sampler, st.beltrami_scale, i, j, fresh, hint, cross),
            cross, along_i);
      }
    }
    if (!(n.diagonal > 0)) {
      b.lower[t] = b.upper[t] = 0.0, b.diag[t] = 1.0, b.rhs_u[t] = b.rhs_v[t] = 0.0;
      b.moves[t] = 0;
      continue;
    }
    b.nearest2[t] = n.nearest2;
    const double c = 0.5 * control[k];
    b.diag[t] = n.diagonal;
    b.lower[t] = -n.coupling * (1.0 - c);
    b.upper[t] = -n.coupling * (1.0 + c);
    b.rhs_u[t] = n.operator_u - level.f_u[k];
    b.rhs_v[t] = n.operator_v - level.f_v[k];
    b.moves[t] = 1;
    any = true;
  }
  if (!any) return false;
  // The couplings of the second and last-but-one rows to the line's ends (for sliding ends).
  b.end_lower = m >= 3 ? -b.lower[1] : 0.0, b.end_upper = m >= 3 ? -b.upper[m - 2] : 0.0;
  // Couplings to nodes that do not move are dropped (their correction is 0).
  for (int t = 0; t < m; ++t) {
    const int tm = t > 0 ? t - 1 : (closed ? m - 1 : -1);
    const int tp = t < m - 1 ? t + 1 : (closed ? 0 : -1);
    if (tm < 0 || !b.moves[tm] || !b.moves[t]) b.lower[t] = 0.0;
    if (tp < 0 || !b.moves[tp] || !b.moves[t]) b.upper[t] = 0.0;
  }
  return true;
}

// The solved line's step (b.rhs_u, b.rhs_v: the corrections), its sliding ends first
// (slide_line_ends()).
void step_line(Level& level, const SurfaceSampler& sampler, const SweepSettings& st, bool along_i,
               int line, LineSystem& b, const SlidingEnds* ends) {
  const int m = along_i ? level.last_column() + 1 : level.last_row() + 1;
  const bool closed = along_i ? level.periodic_i : level.periodic_j;
  if (ends && !closed)
    slide_line_ends(level, sampler, *ends, along_i, line, m, b.end_lower, b.end_upper, b);
  // Sliding ends moved the line's end nodes since the assembly (nearest_neighbour2); a node on a
  // side or beside a seam, in the line's index or across it, gathers all four anew.
  auto inner = [](int x, int n, bool seam) { return x > 0 && x < n - 1 && !(seam && x == n - 2); };
  const int n_along = along_i ? level.ni : level.nj;
  const bool seam_along = along_i ? level.periodic_i : level.periodic_j;
  const bool reuse = !ends && (along_i ? inner(line, level.nj, level.periodic_j)
                                       : inner(line, level.ni, level.periodic_i));
  const int k0 = along_i ? level.index(0, line) : level.index(line, 0);
  const int stride = along_i ? 1 : level.ni;
  for (int t = 0, k = k0; t < m; ++t, k += stride) {
    if (!b.moves[t]) continue;
    const int i = along_i ? t : line, j = along_i ? line : t;
    // A node moves at most kLineStep of the distance to its nearest neighbour in (u,v): a line
    // that hardly couples to its neighbours (a ring beside an apex) can take a step many times
    // its spacing. The limit almost never acts; a test on squares with a 0.81 margin decides that
    // without hypot, and only a step near it (or a non-finite or tiny one) takes the exact test.
    const double du = b.rhs_u[t] * st.omega, dv = b.rhs_v[t] * st.omega;
    double scale = 1.0;
    const double nearest2 = nearest_neighbour2(level, along_i, i, j, b.nearest2[t],
                                               reuse && inner(t, n_along, seam_along));
    const double step2 = du * du + dv * dv;
    const double limit2 = kLineStep * kLineStep * nearest2;
    if (!(nearest2 > 1e-280 && step2 < 0.81 * limit2)) {
      double nu[4], nv[4];
      level.gather_cross(i, j, nu, nv);
      double nearest = HUGE_VAL;
      for (int a = 0; a < 4; ++a) nearest = std::min(nearest, std::hypot(nu[a], nv[a]));
      const double step = std::hypot(b.rhs_u[t], b.rhs_v[t]) * st.omega;
      scale = step > kLineStep * nearest ? kLineStep * nearest / step : 1.0;
    }
    DoubleDouble u_new = level.u[k] + st.omega * scale * b.rhs_u[t];
    DoubleDouble v_new = level.v[k] + st.omega * scale * b.rhs_v[t];
    if (!finite(u_new) || !finite(v_new)) continue;
    u_new = step_within(level.u[k], u_new, st.u_min, st.u_max);
    v_new = step_within(level.v[k], v_new, st.v_min, st.v_max);
    level.set(i, j, u_new, v_new);
  }
}

// Lines `line` and, if `second` >= 0, `second` (of the same parity: neither reaches the other)
// relaxed; two open lines solve their systems in lockstep (thomas_pair: the recurrences are
// latency-bound, two independent ones fill each other's gaps). The same bits as one by one.
void relax_lines(Level& level, const SurfaceSampler& sampler, const SweepSettings& st, bool along_i,
                 int line, int second, LineSystem (&b)[2], const SlidingEnds* ends, bool fresh,
                 const KeptAssembly* kept) {
  const int m = along_i ? level.last_column() + 1 : level.last_row() + 1;
  const bool closed = along_i ? level.periodic_i : level.periodic_j;
  const bool moves[2] = {assemble_line(level, sampler, st, along_i, line, b[0], fresh, kept),
                         second >= 0 &&
                             assemble_line(level, sampler, st, along_i, second, b[1], fresh, kept)};
  if (moves[0] && moves[1] && !closed) {
    thomas_pair(m, b[0], b[1]);
  } else {
    for (int n = 0; n < 2; ++n) {
      if (!moves[n]) continue;
      if (closed && m >= 3)
        cyclic_thomas(m, b[n]);
      else
        thomas(m, b[n].lower, b[n].diag, b[n].upper, b[n].rhs_u, b[n].rhs_v, b[n].w);
    }
  }
  if (moves[0]) step_line(level, sampler, st, along_i, line, b[0], ends);
  if (moves[1]) step_line(level, sampler, st, along_i, second, b[1], ends);
}

} // namespace

void line_sweep(Level& level, const SurfaceSampler& sampler, const SweepSettings& st, bool along_i,
                const SlidingEnds* ends, bool fresh, const KeptAssembly* kept) {
  // Zebra order: lines of one parity depend only on lines of the other (the 9-point stencil
  // reaches one line either side), so they are solved in parallel without changing a bit. A
  // closed direction across the lines with an odd count pairs the first and last line: one
  // thread then.
  const int lines = along_i ? level.last_row() + 1 : level.last_column() + 1;
  const bool closed_across = along_i ? level.periodic_j : level.periodic_i;
  const bool odd = closed_across && lines % 2 == 1;
  const int threads = odd ? 1 : st.threads;
  // The even rows' assembly kept by the residual pass before (with an odd closed count the last
  // even row sees the first one moved: not then).
  if (!(kept && kept->valid && along_i && !fresh && !ends && !odd)) kept = nullptr;
  for (int parity = 0; parity < 2; ++parity) {
    if (lines <= parity) break;
    const int count = (lines - 1 - parity) / 2 + 1;
    const KeptAssembly* assembled = parity == 0 ? kept : nullptr;
    for_chunks(count, threads, [&](int rb, int re) {
      // Per thread, not per chunk: ~4000 chunks a 257² run allocated and zeroed their own.
      thread_local LineSystem b[2];
      for (int r = rb; r < re; r += 2)
        relax_lines(level, sampler, st, along_i, parity + 2 * r,
                    r + 1 < re ? parity + 2 * r + 2 : -1, b, ends, fresh, assembled);
    });
  }
}

std::pair<double, double> sor_sweep(Level& level, const SurfaceSampler& sampler,
                                    const SweepSettings& st, double weight_u, double weight_v) {
  double sum = 0, rounding = 0;
  nurbs::SpanHint hint;
  for (int j = 0; j <= level.last_row(); ++j)
    for (int i = 0; i <= level.last_column(); ++i) {
      if (level.role[level.index(i, j)] != active) continue;
      NodeResidual r;
      relax_node(level, sampler, st, i, j, hint, &r);
      const double ru = r.operator_u * weight_u, rv = r.operator_v * weight_v;
      const double ou = r.rounding_u * weight_u, ov = r.rounding_v * weight_v;
      sum += ru * ru + rv * rv;
      rounding += ou * ou + ov * ov;
    }
  return {sum, rounding};
}

ResidualNorms level_residual(Level& level, const SurfaceSampler& sampler, bool fresh,
                             double beltrami_scale, int threads, double weight_u, double weight_v,
                             std::vector<double>* r_u, std::vector<double>* r_v,
                             std::vector<double>* n_u, std::vector<double>* n_v, bool with_norms,
                             KeptAssembly* keep) {
  const int nodes = level.ni * level.nj;
  if (keep) keep->nodes.resize(((level.nj + 1) / 2) * level.ni);
  // The outputs are 0 where no residual is taken, zeroed by the rows' threads (on the caller's
  // thread, 4 arrays of the fine level were ~1% of a run).
  std::vector<double>* outputs[] = {r_u, r_v, n_u, n_v};
  auto zero_rows = [&](int jb, int je) {
    for (std::vector<double>* a : outputs)
      if (a) std::fill(a->begin() + level.index(0, jb), a->begin() + level.index(0, je), 0.0);
  };
  for (std::vector<double>* a : outputs)
    if (a) a->resize(nodes);
  std::vector<double> row_res(level.nj, 0.0), row_scale(level.nj, 0.0), row_round(level.nj, 0.0);
  const int rows = level.last_row() + 1;
  zero_rows(rows, level.nj); // a periodic grid's mirror row
  for_chunks(rows, threads, [&](int jb, int je) {
    zero_rows(jb, je);
    for (int j = jb; j < je; ++j) {
      double sr = 0, ss = 0, so = 0;
      nurbs::SpanHint hint;
      const bool kept_row = keep && j % 2 == 0;
      double cross[8];
      double* want_cross = kept_row ? cross : nullptr;
      for (int i = 0; i <= level.last_column(); ++i) {
        const int k = level.index(i, j);
        if (level.role[k] != active) continue;
        const NodeResidual r = with_norms ? node_residual<true>(level, sampler, beltrami_scale, i,
                                                                j, fresh, hint, want_cross)
                                          : node_residual<false>(level, sampler, beltrami_scale, i,
                                                                 j, fresh, hint, want_cross);
        if (kept_row) keep->at(level, i, j) = line_row(r, cross, true);
        const double ru = level.f_u[k] - r.operator_u, rv = level.f_v[k] - r.operator_v;
        if (r_u) (*r_u)[k] = ru, (*r_v)[k] = rv;
        if (n_u) (*n_u)[k] = r.operator_u, (*n_v)[k] = r.operator_v;
        if (!with_norms) continue;
        sr += (ru * weight_u) * (ru * weight_u) + (rv * weight_v) * (rv * weight_v);
        ss += (r.scale_u * weight_u) * (r.scale_u * weight_u) +
              (r.scale_v * weight_v) * (r.scale_v * weight_v);
        so += (r.rounding_u * weight_u) * (r.rounding_u * weight_u) +
              (r.rounding_v * weight_v) * (r.rounding_v * weight_v);
      }
      row_res[j] = sr, row_scale[j] = ss, row_round[j] = so;
    }
  });
  ResidualNorms norms;
  for (int j = 0; j < level.nj; ++j)
    norms.residual += row_res[j], norms.scale += row_scale[j], norms.rounding += row_round[j];
  norms.residual = std::sqrt(norms.residual);
  norms.scale = std::sqrt(norms.scale);
  norms.rounding = std::sqrt(norms.rounding);
  // Mirrors hold their owner's residual (used by the restriction across a seam).
  auto copy_mirrors = [&](std::vector<double>* a) {
    if (!a) return;
    if (level.periodic_i)
      for (int j = 0; j < level.nj; ++j)
        (*a)[level.index(level.ni - 1, j)] = (*a)[level.index(0, j)];
    if (level.periodic_j)
      for (int i = 0; i < level.ni; ++i)
        (*a)[level.index(i, level.nj - 1)] = (*a)[level.index(i, 0)];
  };
  copy_mirrors(r_u), copy_mirrors(r_v), copy_mirrors(n_u), copy_mirrors(n_v);
  if (keep) keep->valid = true;
  return norms;
}

bool side_is_degenerate(const io::Grid& g, io::Side side) {
  if (g.sides[int(side)].kind == io::SideKind::degenerate) return true;
  const bool along_i = side == io::Side::jmin || side == io::Side::jmax;
  const int n = along_i ? g.ni : g.nj;
  const int fixed =
      side == io::Side::imin || side == io::Side::jmin ? 0 : (along_i ? g.nj : g.ni) - 1;
  auto at = [&](int k) { return along_i ? g.point(k, fixed) : g.point(fixed, k); };
  double longest = 0, extent = 0;
  for (int k = 0; k < n; ++k) longest = std::max(longest, distance(at(k), at(0)));
  for (int j = 0; j < g.nj; j += std::max(1, g.nj / 8))
    for (int i = 0; i < g.ni; i += std::max(1, g.ni / 8))
      extent = std::max(extent, distance(g.point(i, j), g.point(0, 0)));
  return longest <= 1e-10 * extent;
}

} // namespace sg::smooth::detail
