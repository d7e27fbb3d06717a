#include "surfgrid/fit/fit_surface.h"

#include "surfgrid/core/error.h"
#include "surfgrid/fit/choose_fairing.h"
#include "surfgrid/fit/fit_knots.h"
#include "surfgrid/fit/least_squares_fit.h"
#include "surfgrid/fit/mesh_parameters.h"
#include "surfgrid/fit/plane_parameters.h"
#include "surfgrid/fit/span_finder.h"
#include "surfgrid/fit/structured_parameters.h"
#include "surfgrid/fit/surface_parameters.h"
#include "surfgrid/nurbs/basis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <thread>

namespace sg::fit {
namespace {

std::vector<double> normalized_knots(const std::vector<double>& k, double first, double last) {
  std::vector<double> out(k.size());
  for (size_t i = 0; i < k.size(); ++i) out[i] = (k[i] - first) / (last - first);
  return out;
}

// The order of the points by the knot-span cell of their parameters (a stable counting sort).
// Point counts are far below 2^32 (4e9 points would be ~100 GB of coordinates).
std::vector<std::uint32_t> cell_order(const nurbs::BSplineSurface& shape,
                                      const PointParameters& par) {
  const int su = shape.poles_u - shape.degree_u, sv = shape.poles_v - shape.degree_v;
  std::vector<std::uint32_t> cell(par.size()), start(size_t(su) * sv + 1, 0), order(par.size());
  const SpanFinder span_u(shape.degree_u, shape.knots_u, shape.poles_u);
  const SpanFinder span_v(shape.degree_v, shape.knots_v, shape.poles_v);
  for (size_t k = 0; k < par.size(); ++k) {
    const int i = span_u(par.u[k]), j = span_v(par.v[k]);
    cell[k] = std::uint32_t((i - shape.degree_u) + su * (j - shape.degree_v));
    ++start[cell[k] + 1];
  }
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  for (size_t k = 0; k < par.size(); ++k) order[start[cell[k]]++] = std::uint32_t(k);
  return order;
}

template <class T>
std::vector<T> permuted(const std::vector<T>& values, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(order.size());
  for (size_t k = 0; k < order.size(); ++k) out[k] = values[order[k]];
  return out;
}

// Back to the input order: out[order[k]] = in[k] for every per-point vector of the result.
void unpermute(FitResult& r, const std::vector<std::uint32_t>& order) {
  auto back = [&](std::vector<double>& values) {
    if (values.size() != order.size()) return;
    std::vector<double> out(values.size());
    for (size_t k = 0; k < order.size(); ++k) out[order[k]] = values[k];
    values.swap(out);
  };
  back(r.parameters.u), back(r.parameters.v), back(r.closest.parameters.u);
  back(r.closest.parameters.v), back(r.closest.distance), back(r.closest.signed_distance);
  back(r.weights);
}

// Whether the residuals of a fit are mostly noise rather than approximation error: the same data
// fitted with half the spans per direction (uniform knots) leave a residual sum hardly larger
// (noise: the ratio is (m - n/4)/(m - n) or so) or many times larger (a degree-p fit's
// approximation error falls like h^(p+1), 16x in the sum for a cubic); the split is at 4x. A
// coarse net that the data cannot determine counts as "not noise" (the raw correction, as before).
// The coarse fit needs only the shape, parameters and weights of the fit it judges, so it can run
// while that fit is factored (FitLoop::run); judge() then compares with the fit.
class NoiseTest {
public:
  NoiseTest(const nurbs::BSplineSurface& shape, const std::vector<Vec3>& points,
            const PointParameters& par, const std::vector<double>& weights) {
    coarse_.degree_u = shape.degree_u, coarse_.degree_v = shape.degree_v;
    coarse_.poles_u = std::max(1, (shape.poles_u - shape.degree_u) / 2) + shape.degree_u;
    coarse_.poles_v = std::max(1, (shape.poles_v - shape.degree_v) / 2) + shape.degree_v;
    coarse_.knots_u = uniform_knots(coarse_.degree_u, coarse_.poles_u);
    coarse_.knots_v = uniform_knots(coarse_.degree_v, coarse_.poles_v);
    coarse_.poles.assign(size_t(coarse_.poles_u) * coarse_.poles_v, Vec3{});
    // Every s-th point, at most 32 per pole of the coarse net (the points are in cell order, so
    // the sample covers the domain evenly): the test needs m >> n, not all of m.
    // (Rounded up: rounded down, 1e5 points on 64x64 sampled 50,000, 64 per pole.)
    const size_t per_sample = 32 * coarse_.poles.size();
    const size_t stride = std::max<size_t>(1, (points.size() + per_sample - 1) / per_sample);
    for (size_t k = 0; k < points.size(); k += stride) {
      sample_.push_back(points[k]);
      sample_par_.u.push_back(par.u[k]), sample_par_.v.push_back(par.v[k]);
      if (!weights.empty()) sample_w_.push_back(weights[k]);
    }
  }

  // The coarse fit's residual sum; any exception is kept for judge() (this may run on a thread).
  void fit_coarse(int threads) noexcept {
    try {
      lsq_ = std::make_unique<LeastSquaresFit>(coarse_, sample_, sample_par_, sample_w_, threads);
      coarse_sum_ = lsq_->weighted_residual_sum(lsq_->solve(0));
    } catch (const Error& error) {
      if (error.kind() != ErrorKind::Numerical) failure_ = std::current_exception();
      determined_ = false;
    } catch (...) {
      failure_ = std::current_exception();
    }
  }

  bool judge(const nurbs::BSplineSurface& fitted) const {
    if (failure_) std::rethrow_exception(failure_);
    return determined_ && coarse_sum_ < 4 * lsq_->weighted_residual_sum(fitted);
  }

private:
  nurbs::BSplineSurface coarse_;
  std::vector<Vec3> sample_;
  PointParameters sample_par_;
  std::vector<double> sample_w_;
  std::unique_ptr<LeastSquaresFit> lsq_;
  double coarse_sum_ = 0;
  bool determined_ = true;
  std::exception_ptr failure_;
};

// The fit of one shape with the given parameters and weights; lambda chosen by GCV on first use.
// Keeps the last fit's normal equations (and its own copy of the parameters and weights they
// refer to) for the parameter correction.
struct Fitter {
  const std::vector<Vec3>& points;
  const FitOptions& options;
  FitResult& result;
  bool lambda_chosen = false;
  PointParameters par_;
  std::vector<double> weights_;
  std::unique_ptr<LeastSquaresFit> lsq_;
  nurbs::BSplineSurface last_; // the last fit
  bool smooth_correction = false;

  // A refit of the same shape after a correction round is warm-started from the last fit
  // (solve_near: conjugate gradients preconditioned by the last factorization).
  nurbs::BSplineSurface fit(const nurbs::BSplineSurface& shape, const PointParameters& par,
                            const std::vector<double>& weights) {
    par_ = par, weights_ = weights;
    auto lsq = std::make_unique<LeastSquaresFit>(shape, points, par_, weights_, options.threads);
    nurbs::BSplineSurface s;
    if (options.fair_auto && !lambda_chosen) {
      FairingChoice choice = choose_fairing(*lsq);
      result.lambda = choice.lambda;
      result.gcv = choice.gcv;
      lambda_chosen = true;
      s = std::move(choice.surface);
    } else if (lsq_ && last_.poles_u == shape.poles_u && last_.poles_v == shape.poles_v) {
      s = lsq->solve_near(result.lambda, *lsq_, last_);
    } else {
      s = lsq->solve(result.lambda);
    }
    lsq_ = std::move(lsq);
    last_ = s;
    result.pivot_ratio = lsq_->pivot_ratio();
    return s;
  }

  // Parameter correction of the last fit (Hoschek & Lasser 1993 §4.4): every point moves to its
  // closest-point foot, or, with `smooth_correction`, by the smoothed shift to its foot (see
  // NoiseTest). On noisy data the raw feet chase the noise: every residual becomes
  // orthogonal, and orthogonal fitting of noisy points is biased towards the convex side (20,000
  // noisy Franke points came out 1.6x farther from the true surface after 3 corrections than with
  // none, bench_fit_noise). The shift smoothed by a least-squares fit in the fit's own spline
  // space and shrunk by its signal share (shrinkage) keeps what a systematic parametrization
  // error contributes and averages the noise away. An outlier (robust weight below 0.5) keeps its
  // parameters or, smoothed, gives no shift of its own and follows the field.
  PointParameters corrected(const PointParameters& feet, const std::vector<double>& robust_w) {
    auto outlier = [&](size_t k) { return !robust_w.empty() && robust_w[k] < 0.5; };
    if (!smooth_correction) {
      PointParameters out = feet;
      for (size_t k = 0; k < feet.size(); ++k)
        if (outlier(k)) out.u[k] = par_.u[k], out.v[k] = par_.v[k];
      return out;
    }
    const size_t m = feet.size();
    std::vector<double> du(m), dv(m);
    for (size_t k = 0; k < m; ++k) {
      du[k] = outlier(k) ? 0.0 : feet.u[k] - par_.u[k];
      dv[k] = outlier(k) ? 0.0 : feet.v[k] - par_.v[k];
    }
    const std::vector<double> raw_u = du, raw_v = dv;
    lsq_->smooth(du, dv);
    const double gain_u = shrinkage(raw_u, du), gain_v = shrinkage(raw_v, dv);
    PointParameters out = par_;
    for (size_t k = 0; k < m; ++k) {
      out.u[k] = std::clamp(par_.u[k] + gain_u * du[k], 0.0, 1.0);
      out.v[k] = std::clamp(par_.v[k] + gain_v * dv[k], 0.0, 1.0);
    }
    return out;
  }

  // The share of a smoothed shift field that is signal, not noise (a Wiener / James-Stein factor):
  // with s^2 the variance of the raw shifts about the smoothed field (m - n degrees of freedom),
  // noise alone gives the smoothed field an energy of about n s^2 (n poles); the factor is
  // max(0, 1 - n s^2 / |smoothed|^2). On a height field with its own (x,y) as parameters the
  // shifts are noise and the correction vanishes; a systematic parametrization error keeps ~1.
  double shrinkage(const std::vector<double>& raw, const std::vector<double>& smoothed) const {
    double signal = 0, residual = 0, weight = 0;
    for (size_t k = 0; k < raw.size(); ++k) {
      const double w = weights_.empty() ? 1.0 : weights_[k];
      signal += w * smoothed[k] * smoothed[k];
      residual += w * (raw[k] - smoothed[k]) * (raw[k] - smoothed[k]);
      weight += w;
    }
    const double n = double(lsq_->pole_count()), m = double(raw.size());
    if (!(signal > 0) || !(m > n)) return 0.0;
    const double noise = n * residual / (m - n);
    return std::max(0.0, 1.0 - noise / signal);
  }
};

// Insert a knot at the middle of every span (in one direction) whose largest error exceeds tol,
// the worst first while the net is below max_poles. Halving a cubic's span divides its error by
// ~16, so a span that misses the tolerance is split at once: at most a quarter of the spans per
// round (as before) took 1e6 Franke points from 8x8 through 10 rounds of 4 fits each to the 32x32
// cap without meeting 1e-3 of the diagonal; every offending span takes 2 rounds to 20x18.
int refine_direction(nurbs::BSplineSurface& shape, bool along_u, const PointParameters& par,
                     const std::vector<double>& distance, double tol, int max_poles) {
  const int p = along_u ? shape.degree_u : shape.degree_v;
  std::vector<double>& knots = along_u ? shape.knots_u : shape.knots_v;
  int& poles = along_u ? shape.poles_u : shape.poles_v;
  const int spans = poles - p;
  std::vector<double> worst(size_t(spans), 0.0);
  for (size_t k = 0; k < distance.size(); ++k) {
    const double t = along_u ? par.u[k] : par.v[k];
    const int s = nurbs::find_span(p, knots, poles, t) - p;
    worst[size_t(s)] = std::max(worst[size_t(s)], distance[k]);
  }
  std::vector<int> order;
  for (int s = 0; s < spans; ++s)
    if (worst[size_t(s)] > tol) order.push_back(s);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return worst[a] > worst[b]; });
  const int room = max_poles - poles;
  const int count = std::min<int>(int(order.size()), room);
  std::vector<double> inserted;
  for (int i = 0; i < count; ++i)
    inserted.push_back(0.5 * (knots[p + order[i]] + knots[p + order[i] + 1]));
  for (double t : inserted) insert_knot(knots, t);
  poles += count;
  return count;
}

// Step 0: the checks of user input that hold for every parametrization.
void check_input(const PointCloud& cloud, const FitOptions& options, const FitBase* base) {
  if (options.degree_u < 1 || options.degree_v < 1 || options.degree_u > nurbs::kMaxDegree ||
      options.degree_v > nurbs::kMaxDegree)
    throw_usage("--degree: each degree must be 1.." + std::to_string(nurbs::kMaxDegree));
  if (options.knots != KnotPlacement::Base &&
      (options.ctrl_u <= options.degree_u || options.ctrl_v <= options.degree_v))
    throw_usage("--ctrl: the net needs more poles than the degree in each direction");
  if ((options.param == Parametrization::Surface || options.knots == KnotPlacement::Base) && !base)
    throw_usage("--param surface and --knots base need --base PATCHES --patch N");
  const bool structured_param = options.param == Parametrization::Chord ||
                                options.param == Parametrization::Centripetal ||
                                options.param == Parametrization::Uniform;
  if (structured_param && !cloud.structured())
    throw_usage("--param chord|centripetal|uniform need structured input (--ordered NIxNJ)");
  for (size_t k = 0; k < cloud.points.size(); ++k)
    if (!is_finite(cloud.points[k]))
      throw_bad_input(options.source, "point " + std::to_string(k + 1), "NaN or Inf coordinate");
}

// Step 2a: degrees and pole counts (and with --knots base the base's knots on [0,1]); no poles
// yet. Throws BadInput for a rational base or fewer points than poles.
nurbs::BSplineSurface net_shape(const FitOptions& options, const FitBase* base, size_t points) {
  const std::string& src = options.source;
  nurbs::BSplineSurface shape;
  if (options.knots == KnotPlacement::Base) {
    const nurbs::BSplineSurface& b = base->surface;
    if (b.rational() && nurbs::rational_weights_differ(b.weights))
      throw_bad_input(src, "--knots base",
                      "the base surface is rational; its knots alone do not "
                      "reproduce it (use --knots uniform|data)");
    shape.degree_u = b.degree_u, shape.degree_v = b.degree_v;
    shape.poles_u = b.poles_u, shape.poles_v = b.poles_v;
    shape.knots_u = normalized_knots(b.knots_u, base->u_min, base->u_max);
    shape.knots_v = normalized_knots(b.knots_v, base->v_min, base->v_max);
  } else {
    shape.degree_u = options.degree_u, shape.degree_v = options.degree_v;
    shape.poles_u = options.ctrl_u, shape.poles_v = options.ctrl_v;
  }
  const size_t poles = size_t(shape.poles_u) * shape.poles_v;
  if (points < poles)
    throw_bad_input(src, "",
                    "fewer points (" + std::to_string(points) + ") than control points (" +
                        std::to_string(poles) + "): use a smaller --ctrl");
  return shape;
}

// Step 1: each point's (u,v) by the chosen parametrization (Auto resolved); the plane
// parameters are moved from `plane` when used. Returns the method used; names it in `result`.
Parametrization initial_parameters(const PointCloud& cloud, const FitOptions& options,
                                   const FitBase* base, PlaneParameters& plane,
                                   PointParameters& par, FitResult& result) {
  const std::vector<Vec3>& points = cloud.points;
  Parametrization method = options.param;
  if (method == Parametrization::Auto)
    method = cloud.structured() ? Parametrization::Chord : Parametrization::Plane;
  switch (method) {
  case Parametrization::Plane:
    par = std::move(plane.parameters);
    result.parametrization = "plane";
    break;
  case Parametrization::Surface: {
    const bool whole_domain = options.knots == KnotPlacement::Base;
    par = surface_parameters(points, base->surface, base->u_min, base->u_max, base->v_min,
                             base->v_max, !whole_domain, options.threads);
    result.parametrization = "surface";
    break;
  }
  case Parametrization::Mesh:
    par = mesh_parameters(points, MeshMap::Authalic, options.source).parameters;
    result.parametrization = "mesh";
    break;
  case Parametrization::Chord:
  case Parametrization::Centripetal:
  case Parametrization::Uniform: {
    const GridSpacing spacing = method == Parametrization::Chord         ? GridSpacing::Chord
                                : method == Parametrization::Centripetal ? GridSpacing::Centripetal
                                                                         : GridSpacing::Uniform;
    par = structured_parameters(points, cloud.ni, cloud.nj, spacing, options.source);
    result.parametrization = method == Parametrization::Chord         ? "chord"
                             : method == Parametrization::Centripetal ? "centripetal"
                                                                      : "uniform";
    break;
  }
  case Parametrization::Auto:
    break;
  }
  return method;
}

// Step 2b: the knots (uniform, or data quantiles of the initial parameters; base knots are set
// already) and zero poles; the shape is validated.
void place_knots(nurbs::BSplineSurface& shape, const FitOptions& options,
                 const PointParameters& par, FitResult& result) {
  if (options.knots == KnotPlacement::Uniform) {
    shape.knots_u = uniform_knots(shape.degree_u, shape.poles_u);
    shape.knots_v = uniform_knots(shape.degree_v, shape.poles_v);
    result.knot_placement = "uniform";
  } else if (options.knots == KnotPlacement::Data) {
    shape.knots_u = data_knots(shape.degree_u, shape.poles_u, par.u);
    shape.knots_v = data_knots(shape.degree_v, shape.poles_v, par.v);
    result.knot_placement = "data";
  } else {
    result.knot_placement = "base";
  }
  shape.poles.assign(size_t(shape.poles_u) * shape.poles_v, Vec3{});
  nurbs::validate(shape, "fit shape");
}

// Steps 3-6 on the points in the order of their knot-span cells: fit, correct, reweight, refine.
// Holds what these steps share; run() leaves the result in `result` (still in cell order).
struct FitLoop {
  const std::vector<Vec3>& points; // in cell order
  const FitOptions& options;
  FitResult& result;
  Parametrization method;
  nurbs::BSplineSurface shape;
  PointParameters par;               // the current parameters
  const PointParameters initial_par; // the first ones (a refined net may restart there)
  std::vector<double> weights;       // robust weights of the accepted fits (empty: none)
  std::function<void(const nurbs::BSplineSurface&, const ErrorStats&)> progress;
  Fitter fitter{points, options, result, false, {}, {}, {}, {}};
  bool first_fit = true;
  // The noise test of the first net, started with its first fit (first_fit_of_run).
  std::unique_ptr<NoiseTest> early_noise_test = nullptr;

  // The surface, its closest points and their statistics after the last accepted fit.
  struct Net {
    nurbs::BSplineSurface surface;
    ClosestPoints cp;
    ErrorStats stats;
  };

  void run() {
    const int max_u = options.max_ctrl_u > 0
                          ? options.max_ctrl_u
                          : std::min(256, std::max(4 * shape.poles_u, shape.poles_u));
    const int max_v = options.max_ctrl_v > 0
                          ? options.max_ctrl_v
                          : std::min(256, std::max(4 * shape.poles_v, shape.poles_v));
    FitResult previous; // the last complete result, restored if a refinement cannot be fitted
    for (;;) {
      Net net;
      if (result.refinements == 0) {
        net.surface = first_fit_of_run();
      } else if (!fit_refined(net.surface)) {
        previous.refinements = result.refinements - 1;
        result = std::move(previous);
        break;
      }
      net.cp = project_points(net.surface, points, par, options.signed_distances, options.threads);
      net.stats = error_stats(net.cp.distance);
      progress(net.surface, net.stats);
      settle(net);
      // ---- 6. refinement
      if (!(options.tolerance > 0) || net.stats.max <= options.tolerance) break;
      int added = refine_direction(shape, true, result.parameters, result.closest.distance,
                                   options.tolerance, max_u);
      added += refine_direction(shape, false, result.parameters, result.closest.distance,
                                options.tolerance, max_v);
      if (added == 0) break;
      if (points.size() < size_t(shape.poles_u) * shape.poles_v) break;
      previous = result;
      shape.poles.assign(size_t(shape.poles_u) * shape.poles_v, Vec3{});
      par = refined_start();
      ++result.refinements;
    }
    if (options.robust != RobustLoss::None) result.weights = weights;
  }

  // The parameters a refined net starts from. Plane and grid-line parameters are a smooth map of
  // the points, and the feet on a coarser net are only worse: near a feature the coarse net does
  // not follow (Franke's narrow dip) they slide sideways, and the finer net inherited that
  // (1e6 points from 8x8: 21x23 after 2 rounds with the max still 3.7x the tolerance, where the
  // initial parameters give 20x18 within it). Mesh and surface parameters carry per-point errors
  // that the last feet have removed.
  const PointParameters& refined_start() const {
    const bool smooth_map = method != Parametrization::Mesh && method != Parametrization::Surface;
    return smooth_map ? initial_par : result.parameters;
  }

  // Knots inserted where the error is largest may leave a span that the data no longer
  // determine. The feet of the last net may have drifted away from a sharp feature that net
  // could not follow (1e6 Franke points from 8x8 stalled at 21x21, 2 poles without data, max 2x
  // the tolerance): the refined net is retried from the initial parameters (then the tolerance
  // is met at 25x25). False if that fails too: the refinement ends with the last good fit; it is
  // not a failure.
  bool fit_refined(nurbs::BSplineSurface& surface) {
    for (int attempt = 0; attempt < 2; ++attempt) {
      try {
        if (attempt == 1) par = initial_par;
        surface = fitter.fit(shape, par, weights);
        return true;
      } catch (const Error& error) {
        if (error.kind() != ErrorKind::Numerical) throw;
      }
    }
    return false;
  }

  // Plane and grid-line parameters are smooth maps of the points, so what the feet move beyond a
  // smooth field is noise when the residuals are; mesh and surface parameters come from
  // per-point projections and carry per-point errors that only the raw feet remove. Decided on
  // the first fit of each net, or with --robust when the weights first settle (on the inliers).
  void choose_correction(const nurbs::BSplineSurface& fitted) {
    if (needs_noise_test()) {
      if (!early_noise_test) {
        early_noise_test =
            std::make_unique<NoiseTest>(fitted, points, fitter.par_, fitter.weights_);
        early_noise_test->fit_coarse(options.threads);
      }
      fitter.smooth_correction = early_noise_test->judge(fitted);
      early_noise_test.reset();
    }
    result.smooth_correction = fitter.smooth_correction;
  }
  bool needs_noise_test() const {
    const bool smooth_map = method != Parametrization::Mesh && method != Parametrization::Surface;
    return smooth_map && options.iterations > 0;
  }

  // The first fit, and without --robust the coarse fit of the noise test on a second thread
  // meanwhile (it needs only the shape and the parameters): the fit's band factorization runs on
  // one core, and a 1e5-point fit on 64x64 spent 12 ms of its 150 on the coarse fit after it. The
  // coarse fit is one extra thread (none with --threads 1: then it runs after the fit, as
  // before); the bits are the same either way.
  nurbs::BSplineSurface first_fit_of_run() {
    if (options.robust != RobustLoss::None || !needs_noise_test() || options.threads == 1)
      return fitter.fit(shape, par, weights);
    early_noise_test = std::make_unique<NoiseTest>(shape, points, par, weights);
    std::thread coarse([test = early_noise_test.get()] { test->fit_coarse(1); });
    struct Join {
      std::thread& t;
      ~Join() { t.join(); }
    } join{coarse};
    return fitter.fit(shape, par, weights);
  }

  // Steps 4-5 on one net, from its first fit `net`: parameter correction and, with --robust,
  // IRLS, until they settle; leaves the last accepted fit in `net` and in `result`.
  void settle(Net& net) {
    const bool robust = options.robust != RobustLoss::None;
    if (first_fit) result.before = net.stats;
    if (!robust) choose_correction(net.surface);
    first_fit = false;
    result.history.push_back(net.stats);
    // With --robust, IRLS first runs with the parameters fixed until the weights settle: a
    // correction on the plain, outlier-pulled surface moves the feet of inliers and outliers
    // sideways, and the fit never recovers (10% outliers on Franke: 0.2 vs 0.0005 RMS to the
    // truth). Then the parameters follow the surface in every further IRLS round.
    int corrections_left = robust && options.iterations > 0
                               ? std::max(options.iterations, options.robust_iterations)
                               : options.iterations;
    int rounds_left = robust ? std::max(options.robust_iterations, options.iterations) : 0;
    RobustWeights rw;
    if (robust) {
      rw = robust_weights(net.cp.distance, options.robust);
      result.robust_scale = rw.scale;
    }
    bool weights_settled = !robust;
    for (;;) {
      const bool correct = corrections_left > 0 && weights_settled;
      if (!correct && !(robust && rounds_left > 0)) break;
      // An outlier's foot point says nothing about where it belongs: it gives no shift of its own
      // (with Huber, whose weights never reach 0, moving outliers sideways along a slope shrinks
      // their residuals and so raises their weights).
      PointParameters next;
      if (correct) next = fitter.corrected(net.cp.parameters, robust ? rw.weights : weights);
      const PointParameters& trial_par = correct ? next : par;
      Net trial;
      trial.surface = fitter.fit(shape, trial_par, robust ? rw.weights : weights);
      trial.cp = project_points(trial.surface, points, trial_par, options.signed_distances,
                                options.threads);
      trial.stats = error_stats(trial.cp.distance);
      progress(trial.surface, trial.stats);
      if (robust) {
        // IRLS: accept every round; stop when the weights settle.
        RobustWeights next_w = robust_weights(trial.cp.distance, options.robust);
        double change = 0;
        for (size_t k = 0; k < next_w.weights.size(); ++k)
          change = std::max(change, std::abs(next_w.weights[k] - rw.weights[k]));
        weights = rw.weights;
        if (correct) par = trial_par, ++result.corrections, --corrections_left;
        net = std::move(trial);
        rw = std::move(next_w);
        result.robust_scale = rw.scale;
        result.history.push_back(net.stats);
        ++result.robust_rounds;
        --rounds_left;
        if (change < 1e-3 && !weights_settled) {
          weights_settled = true;
          choose_correction(net.surface);
          if (corrections_left > 0 && rounds_left > 0) continue;
        }
        if (change < 1e-3 && corrections_left == 0) break;
        if (change < 1e-3 && rounds_left <= 0) break;
        continue;
      }
      // Plain correction: keep the new parameters only if the RMS distance improves.
      if (!(trial.stats.rms < net.stats.rms * (1 - 1e-4))) {
        if (trial.stats.rms < net.stats.rms) {
          par = trial_par, net = std::move(trial);
          ++result.corrections, result.history.push_back(net.stats);
        }
        break;
      }
      par = trial_par, net = std::move(trial);
      ++result.corrections;
      --corrections_left;
      result.history.push_back(net.stats);
    }
    if (robust) weights = rw.weights;
    result.surface = net.surface;
    result.closest = net.cp;
    result.after = net.stats;
    result.parameters = result.closest.parameters;
  }
};

} // namespace

FitResult fit_surface(const PointCloud& cloud, const FitOptions& options, const FitBase* base) {
  const auto started = std::chrono::steady_clock::now();
  check_input(cloud, options, base);
  FitResult result;
  // Rejects coincident and collinear points for every parametrization.
  PlaneParameters plane = plane_parameters(cloud.points, options.source);
  result.size = nurbs::bounding_box_diagonal(cloud.points);
  nurbs::BSplineSurface shape = net_shape(options, base, cloud.points.size());
  PointParameters par;
  const Parametrization method = initial_parameters(cloud, options, base, plane, par, result);
  place_knots(shape, options, par, result);

  // The points in the order of their knot-span cells (the assembly groups them by cell, and
  // reading them in random order costs a few cache misses per point: 1e6 scattered points
  // assembled 4x slower). Undone on return.
  const std::vector<std::uint32_t> perm = cell_order(shape, par);
  const std::vector<Vec3> ordered = permuted(cloud.points, perm);
  par.u = permuted(par.u, perm), par.v = permuted(par.v, perm);
  result.lambda = options.fair_auto ? 0.0 : options.fair;
  result.lambda_auto = options.fair_auto;
  int fits = 0;
  auto progress = [&](const nurbs::BSplineSurface& s, const ErrorStats& e) {
    ++fits;
    if (!options.on_progress) return;
    FitProgress f;
    f.fits = fits, f.corrections = result.corrections, f.robust_rounds = result.robust_rounds;
    f.refinements = result.refinements, f.poles_u = s.poles_u, f.poles_v = s.poles_v;
    f.rms = e.rms, f.max = e.max;
    f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    options.on_progress(f);
  };
  FitLoop loop{ordered, options, result, method, std::move(shape), par, par, {}, progress};
  try {
    loop.run();
  } catch (const Error& error) {
    // The least-squares system knows no file and no options: name the file, leave out advice the
    // user already followed (--knots data), and for a mesh map add the likely cause.
    if (error.kind() != ErrorKind::Numerical || !error.file().empty()) throw;
    std::string reason = error.reason();
    const std::string knots_advice = ", or --knots data";
    if (const size_t at = reason.find(knots_advice);
        options.knots == KnotPlacement::Data && at != std::string::npos)
      reason.erase(at, knots_advice.size());
    const std::string cause = method == Parametrization::Mesh
                                  ? " (--param mesh: the map of the reconstructed mesh left parts "
                                    "of the square without points)"
                                  : "";
    throw_numerical(options.source, error.place(), reason + cause);
  }
  unpermute(result, perm);
  return result;
}

} // namespace sg::fit
