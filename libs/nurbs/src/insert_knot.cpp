#include "surfgrid/nurbs/insert_knot.h"

#include "surfgrid/core/error.h"
#include "surfgrid/nurbs/basis.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace sg::nurbs {
namespace {

// One insertion of t, independent of the poles: new pole i = alpha[i] * P[a[i]] + (1 - alpha[i])
// * P[b[i]] (indices into the old poles), and the new knot vector.
struct InsertionPlan {
  std::vector<double> knots;
  std::vector<int> a, b;
  std::vector<double> alpha;
};

int multiplicity(const std::vector<double>& knots, double t) {
  return int(std::count(knots.begin(), knots.end(), t));
}

// Open direction: P&T Eq. (5.15), span k with knots[k] <= t < knots[k+1].
InsertionPlan open_plan(int p, const std::vector<double>& K, int n, double t) {
  const int k = find_span(p, K, n, t);
  InsertionPlan plan;
  plan.knots = K;
  plan.knots.insert(plan.knots.begin() + k + 1, t);
  for (int i = 0; i <= n; ++i) {
    if (i <= k - p) {
      plan.a.push_back(i), plan.b.push_back(i), plan.alpha.push_back(1.0);
    } else if (i <= k) {
      // knots[i] <= knots[k] < knots[k+1] <= knots[i+p]: the denominator is positive.
      plan.a.push_back(i), plan.b.push_back(i - 1);
      plan.alpha.push_back((t - K[i]) / (K[i + p] - K[i]));
    } else {
      plan.a.push_back(i - 1), plan.b.push_back(i - 1), plan.alpha.push_back(1.0);
    }
  }
  return plan;
}

// Periodic direction. The unwrapped knots are K[j] = L(j - p), where L[0..N) are the knots of
// one period [first, last) and L(i + N) = L(i) + period (bspline.h). Inserting t into every
// period gives N + 1 knots per period; with the span k = s + p of t (L[s] <= t < L[s+1]), the
// new cyclic poles are Eq. (5.15) on the window i = k-p+1 .. k-p+N+1 (all indices inside the old
// arrays), continued with period N + 1. The knot indices below k are unchanged, so the domain
// [K[p], K[n]] is too.
InsertionPlan periodic_plan(int p, const std::vector<double>& K, int n, double t) {
  const int N = n - p;
  const double first = K[p], last = K[n], period = last - first;
  t = wrap_parameter(t, first, last, true);
  std::vector<double> L(K.begin() + p, K.begin() + p + N);
  const int s = int(std::upper_bound(L.begin(), L.end(), t) - L.begin()) - 1;
  const int k = s + p;
  std::vector<double> L2 = L;
  L2.insert(L2.begin() + s + 1, t);
  const int N2 = N + 1;
  InsertionPlan plan;
  for (int j = 0; j < n + 1 + p + 1; ++j) {
    const int i = j - p;
    const int w = int(std::floor(double(i) / N2));
    plan.knots.push_back(L2[i - w * N2] + w * period);
  }
  const int lo = k - p + 1; // window [lo, lo + N]
  for (int i = 0; i <= n; ++i) {
    const int iw = lo + (((i - lo) % N2) + N2) % N2;
    if (iw <= k) {
      plan.a.push_back(iw % N), plan.b.push_back((iw - 1) % N);
      plan.alpha.push_back((t - K[iw]) / (K[iw + p] - K[iw]));
    } else {
      plan.a.push_back((iw - 1) % N), plan.b.push_back((iw - 1) % N), plan.alpha.push_back(1.0);
    }
  }
  return plan;
}

InsertionPlan make_plan(int p, const std::vector<double>& K, int n, bool periodic, double t,
                        const std::string& what) {
  if (!std::isfinite(t)) throw_bad_input("", what, "knot to insert is not finite");
  const double first = K[p], last = K[n];
  if (periodic) {
    const double tw = wrap_parameter(t, first, last, true);
    // The multiplicity inside one period; the seam knot appears at first (and last).
    if (multiplicity(K, tw) + 1 > p)
      throw_bad_input("", what,
                      "inserting " + std::to_string(t) + " would raise its multiplicity above " +
                          "the degree " + std::to_string(p));
    return periodic_plan(p, K, n, tw);
  }
  if (!(t > first && t < last))
    throw_bad_input("", what,
                    "knot " + std::to_string(t) + " is outside the open domain (" +
                        std::to_string(first) + ", " + std::to_string(last) + ")");
  if (multiplicity(K, t) + 1 > p)
    throw_bad_input("", what,
                    "inserting " + std::to_string(t) + " would raise its multiplicity above " +
                        "the degree " + std::to_string(p));
  return open_plan(p, K, n, t);
}

// Homogeneous pole (P w, w).
struct HPole {
  Vec3 pw;
  double w;
};

HPole blend(const InsertionPlan& plan, int i, const HPole& a, const HPole& b) {
  const double al = plan.alpha[i];
  if (al == 1.0) return a;
  return {al * a.pw + (1 - al) * b.pw, al * a.w + (1 - al) * b.w};
}

void check_times(int times, const std::string& what) {
  if (times < 1)
    throw_bad_input("", what, "knot insertion count " + std::to_string(times) + " < 1");
}

} // namespace

BSplineCurve insert_knot(const BSplineCurve& curve, double t, int times) {
  check_times(times, "insert_knot");
  BSplineCurve c = curve;
  for (int r = 0; r < times; ++r) {
    const InsertionPlan plan =
        make_plan(c.degree, c.knots, c.pole_count(), c.periodic, t, "insert_knot");
    const bool rational = c.rational();
    std::vector<Vec3> poles;
    std::vector<double> weights;
    for (size_t i = 0; i < plan.alpha.size(); ++i) {
      auto h = [&](int k) {
        const double w = rational ? c.weights[k] : 1.0;
        return HPole{w * c.poles[k], w};
      };
      const HPole q = blend(plan, int(i), h(plan.a[i]), h(plan.b[i]));
      poles.push_back(q.pw / q.w);
      if (rational) weights.push_back(q.w);
    }
    c.knots = plan.knots, c.poles = std::move(poles), c.weights = std::move(weights);
  }
  return c;
}

namespace {

// Insert into direction u (along_u) or v of a surface; rows of the other direction are independent.
BSplineSurface insert_surface(const BSplineSurface& surface, double t, int times, bool along_u) {
  const std::string what = along_u ? "insert_knot_u" : "insert_knot_v";
  check_times(times, what);
  BSplineSurface s = surface;
  for (int r = 0; r < times; ++r) {
    const int p = along_u ? s.degree_u : s.degree_v;
    const int n = along_u ? s.poles_u : s.poles_v;
    const InsertionPlan plan = make_plan(p, along_u ? s.knots_u : s.knots_v, n,
                                         along_u ? s.periodic_u : s.periodic_v, t, what);
    const int nu = along_u ? s.poles_u + 1 : s.poles_u;
    const int nv = along_u ? s.poles_v : s.poles_v + 1;
    const bool rational = s.rational();
    std::vector<Vec3> poles(size_t(nu) * nv);
    std::vector<double> weights(rational ? poles.size() : 0);
    auto h = [&](int i, int j) {
      const double w = s.weight(i, j);
      return HPole{w * s.pole(i, j), w};
    };
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) {
        const int k = along_u ? i : j;
        const HPole q = along_u ? blend(plan, k, h(plan.a[k], j), h(plan.b[k], j))
                                : blend(plan, k, h(i, plan.a[k]), h(i, plan.b[k]));
        poles[i + size_t(nu) * j] = q.pw / q.w;
        if (rational) weights[i + size_t(nu) * j] = q.w;
      }
    if (along_u)
      s.knots_u = plan.knots, s.poles_u = nu;
    else
      s.knots_v = plan.knots, s.poles_v = nv;
    s.poles = std::move(poles), s.weights = std::move(weights);
  }
  return s;
}

} // namespace

BSplineSurface insert_knot_u(const BSplineSurface& surface, double u, int times) {
  return insert_surface(surface, u, times, true);
}

BSplineSurface insert_knot_v(const BSplineSurface& surface, double v, int times) {
  return insert_surface(surface, v, times, false);
}

} // namespace sg::nurbs
