#include "surfgrid/fit/point_distances.h"

#include "surfgrid/core/parallel.h"
#include "surfgrid/fit/span_finder.h"
#include "surfgrid/nurbs/basis.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/nurbs/project.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace sg::fit {

namespace {

// A non-rational surface of degrees P x Q in power form per knot-span cell: S(u,v) =
// sum_ab C_ab (u - u_i)^a (v - v_j)^b, the Taylor coefficients of the basis at the span starts
// contracted with the poles. Evaluating S and its first and second derivatives is then two Horner
// passes (~200 multiply-adds for a bicubic) instead of two basis recurrences and the pole sums.
template <int P, int Q> class PowerForm {
public:
  // Cell rows in parallel (each cell is its own sum): 4,096 poles took as long to convert as
  // 30,000 points to project, on one core.
  PowerForm(const nurbs::BSplineSurface& s, int threads)
      : s_(s), span_u_(P, s.knots_u, s.poles_u), span_v_(Q, s.knots_v, s.poles_v) {
    su_ = s.poles_u - P, sv_ = s.poles_v - Q;
    const SpanBasis tu(P, s.knots_u, s.poles_u), tv(Q, s.knots_v, s.poles_v);
    coef_.assign(size_t(su_) * sv_ * (P + 1) * (Q + 1), Vec3{});
    parallel_blocks(size_t(sv_), 8, threads, [&](size_t, size_t first, size_t last) {
      for (int j = int(first); j < int(last); ++j)
        for (int i = 0; i < su_; ++i) {
          Vec3* c = coef_.data() + (size_t(i) + size_t(su_) * j) * (P + 1) * (Q + 1);
          for (int b = 0; b <= Q; ++b)
            for (int a = 0; a <= P; ++a) {
              Vec3 sum;
              for (int cc = 0; cc <= Q; ++cc)
                for (int r = 0; r <= P; ++r)
                  sum +=
                      (tu.coefficient(i, r, a) * tv.coefficient(j, cc, b)) * s.pole(i + r, j + cc);
              c[a + (P + 1) * b] = sum;
            }
        }
    });
  }

  // S, S_u, S_v, S_uu, S_uv, S_vv at (u,v) in the domain.
  void evaluate(double u, double v, nurbs::SurfaceDerivatives& d) const {
    const int i = span_u_(u) - P, j = span_v_(v) - Q;
    const double t = u - s_.knots_u[size_t(i) + P], w = v - s_.knots_v[size_t(j) + Q];
    const Vec3* c = coef_.data() + (size_t(i) + size_t(su_) * j) * (P + 1) * (Q + 1);
    Vec3 d0[P + 1], d1[P + 1], d2[P + 1]; // per power of t: the v polynomial and its derivatives
    for (int a = 0; a <= P; ++a) {
      Vec3 f = c[a + (P + 1) * Q], f1, f2;
      for (int b = Q - 1; b >= 0; --b) {
        f2 = f2 * w + 2.0 * f1;
        f1 = f1 * w + f;
        f = f * w + c[a + (P + 1) * b];
      }
      d0[a] = f, d1[a] = f1, d2[a] = f2;
    }
    auto horner = [&](const Vec3* g, Vec3& f, Vec3& f1, Vec3& f2) {
      f = g[P], f1 = Vec3{}, f2 = Vec3{};
      for (int a = P - 1; a >= 0; --a) {
        f2 = f2 * t + 2.0 * f1;
        f1 = f1 * t + f;
        f = f * t + g[a];
      }
    };
    Vec3 unused;
    horner(d0, d.s, d.s_u, d.s_uu);
    horner(d1, d.s_v, d.s_uv, unused);
    Vec3 f1;
    horner(d2, d.s_vv, f1, unused);
  }

private:
  const nurbs::BSplineSurface& s_;
  SpanFinder span_u_, span_v_;
  int su_ = 0, sv_ = 0;
  std::vector<Vec3> coef_;
};

// Newton on |S - p|^2 / 2 from the hint with the full Hessian (Gauss-Newton where it is not
// positive definite), steps clamped to the domain, a coordinate held on a side whose gradient
// points outward. Converged when a step is below `tol`; false if not within `max_iterations`, or if
// the distance ends above the hint's (the caller then takes nurbs::project_point).
template <int P, int Q>
bool newton_foot(const PowerForm<P, Q>& form, Vec3 p, double& u, double& v, double& distance,
                 double lo_u, double hi_u, double lo_v, double hi_v, double tol,
                 int max_iterations) {
  nurbs::SurfaceDerivatives d;
  double start = INFINITY;
  for (int it = 0; it < max_iterations; ++it) {
    form.evaluate(u, v, d);
    const Vec3 r = d.s - p;
    const double f = dot(r, r);
    if (it == 0) start = f;
    const double gu = dot(r, d.s_u), gv = dot(r, d.s_v);
    double huu = dot(d.s_u, d.s_u) + dot(r, d.s_uu), huv = dot(d.s_u, d.s_v) + dot(r, d.s_uv);
    double hvv = dot(d.s_v, d.s_v) + dot(r, d.s_vv);
    if (!(huu > 0 && huu * hvv - huv * huv > 0))
      huu = dot(d.s_u, d.s_u), huv = dot(d.s_u, d.s_v), hvv = dot(d.s_v, d.s_v);
    const bool fix_u = (u <= lo_u && gu > 0) || (u >= hi_u && gu < 0);
    const bool fix_v = (v <= lo_v && gv > 0) || (v >= hi_v && gv < 0);
    double du = 0, dv = 0;
    if (!fix_u && !fix_v) {
      const double det = huu * hvv - huv * huv;
      if (!(det > 0)) return false;
      du = -(hvv * gu - huv * gv) / det, dv = -(huu * gv - huv * gu) / det;
    } else if (!fix_u) {
      if (!(huu > 0)) return false;
      du = -gu / huu;
    } else if (!fix_v) {
      if (!(hvv > 0)) return false;
      dv = -gv / hvv;
    }
    const double nu = std::clamp(u + du, lo_u, hi_u), nv = std::clamp(v + dv, lo_v, hi_v);
    const double step = std::max(std::abs(nu - u), std::abs(nv - v));
    if (step <= tol) {
      distance = std::sqrt(f);
      return f <= start * (1 + 1e-12);
    }
    // Quadratic convergence: after a step below 1e-7 the next would be ~1e-14. Take it and the
    // distance of the linear model r + S_u du + S_v dv (its error, |S_uu| du^2 / 2 ~ 1e-14, is far
    // below any fit's distances) instead of another evaluation: a third fewer per point.
    if (step <= 1e-7 * (hi_u - lo_u)) {
      const Vec3 rn = r + (nu - u) * d.s_u + (nv - v) * d.s_v;
      const double fn = dot(rn, rn);
      u = nu, v = nv, distance = std::sqrt(fn);
      return fn <= start * (1 + 1e-12);
    }
    u = nu, v = nv;
  }
  return false;
}

} // namespace

ClosestPoints project_points(const nurbs::BSplineSurface& surface, const std::vector<Vec3>& points,
                             const PointParameters& hints, bool signed_distance, int threads) {
  const size_t m = points.size();
  ClosestPoints out;
  out.parameters.u.resize(m);
  out.parameters.v.resize(m);
  out.distance.resize(m);
  if (signed_distance) out.signed_distance.resize(m);
  nurbs::ProjectOptions options;
  options.parameter_tolerance = 1e-12; // 1e-12 of the unit domain: far below any fit error
  options.max_iterations = 20;
  // Bicubic non-rational (every default fit): Newton on the power form from the hint, the general
  // projection where that does not converge. Other degrees: the general projection.
  std::unique_ptr<PowerForm<3, 3>> form;
  if (surface.degree_u == 3 && surface.degree_v == 3 && !surface.rational())
    form = std::make_unique<PowerForm<3, 3>>(surface, threads);
  const double lo_u = surface.knots_u[3], hi_u = surface.knots_u[size_t(surface.poles_u)];
  const double lo_v = surface.knots_v[3], hi_v = surface.knots_v[size_t(surface.poles_v)];
  parallel_blocks(m, 8192, threads, [&](size_t, size_t first, size_t last) {
    for (size_t k = first; k < last; ++k) {
      double u = std::clamp(hints.u[k], lo_u, hi_u), v = std::clamp(hints.v[k], lo_v, hi_v);
      double distance = 0;
      if (form && newton_foot(*form, points[k], u, v, distance, lo_u, hi_u, lo_v, hi_v,
                              options.parameter_tolerance * (hi_u - lo_u), 12)) {
        out.parameters.u[k] = u, out.parameters.v[k] = v, out.distance[k] = distance;
      } else {
        const nurbs::SurfaceProjection pr =
            nurbs::project_point(surface, points[k], hints.u[k], hints.v[k], options);
        out.parameters.u[k] = pr.u, out.parameters.v[k] = pr.v, out.distance[k] = pr.distance;
      }
      if (signed_distance) {
        const nurbs::SurfaceDerivatives d =
            nurbs::evaluate_surface(surface, out.parameters.u[k], out.parameters.v[k]);
        const double side = dot(points[k] - d.s, cross(d.s_u, d.s_v));
        out.signed_distance[k] = side < 0 ? -out.distance[k] : out.distance[k];
      }
    }
  });
  return out;
}

ErrorStats error_stats(const std::vector<double>& distances) {
  ErrorStats s;
  s.count = distances.size();
  if (distances.empty()) return s;
  double sum2 = 0, sum = 0;
  for (double d : distances) sum2 += d * d, sum += d, s.max = std::max(s.max, d);
  s.rms = std::sqrt(sum2 / double(distances.size()));
  s.mean = sum / double(distances.size());
  std::vector<double> sorted = distances;
  const size_t rank = size_t(std::ceil(0.95 * double(sorted.size()))) - 1;
  std::nth_element(sorted.begin(), sorted.begin() + rank, sorted.end());
  s.p95 = sorted[rank];
  return s;
}

} // namespace sg::fit
