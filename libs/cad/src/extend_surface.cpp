#include "extend_surface.h"

#include <array>
#include <vector>

namespace sg::cad {
namespace {

using H = std::array<double, 4>; // homogeneous pole: w x, w y, w z, w

// Extend the lower end of one curve (knots t, homogeneous poles q) to a_new < t[p].
void extend_lower(int p, std::vector<double>& t, std::vector<H>& q, double a_new) {
  std::vector<H> fresh(size_t(p) + 1);
  for (int i = 0; i <= p; ++i) {
    std::vector<double> args; // the blossom's arguments for new pole i
    for (int k = 0; k < p - i; ++k) args.push_back(a_new);
    for (int k = 1; k <= i; ++k) args.push_back(t[size_t(p + k)]);
    std::vector<H> d(q.begin(), q.begin() + p + 1);
    for (int r = 1; r <= p; ++r)
      for (int j = p; j >= r; --j) {
        const double alpha =
            (args[size_t(r - 1)] - t[size_t(j)]) / (t[size_t(j + p + 1 - r)] - t[size_t(j)]);
        for (int c = 0; c < 4; ++c)
          d[size_t(j)][c] = (1 - alpha) * d[size_t(j - 1)][c] + alpha * d[size_t(j)][c];
      }
    fresh[size_t(i)] = d[size_t(p)];
  }
  for (int i = 0; i <= p; ++i) {
    q[size_t(i)] = fresh[size_t(i)];
    t[size_t(i)] = a_new;
  }
}

void extend_curve(int p, std::vector<double>& t, std::vector<H>& q, double lo, double hi) {
  const size_t n = q.size();
  if (lo < t[size_t(p)]) extend_lower(p, t, q, lo);
  if (hi > t[n]) { // mirror, extend the lower end, mirror back
    std::vector<double> m(t.rbegin(), t.rend());
    for (double& x : m) x = -x;
    std::vector<H> r(q.rbegin(), q.rend());
    extend_lower(p, m, r, -hi);
    for (size_t i = 0; i < t.size(); ++i) t[i] = -m[t.size() - 1 - i];
    for (size_t i = 0; i < n; ++i) q[i] = r[n - 1 - i];
  }
}

bool clamped(int p, const std::vector<double>& t, int n) {
  for (int i = 1; i <= p; ++i)
    if (t[size_t(i)] != t[0] || t[size_t(n + i)] != t[size_t(n)]) return false;
  return true;
}

} // namespace

bool extend_surface(nurbs::BSplineSurface& s, double u_lo, double u_hi, double v_lo, double v_hi) {
  const bool do_u = !s.periodic_u && (u_lo < s.u_first() || u_hi > s.u_last()) &&
                    clamped(s.degree_u, s.knots_u, s.poles_u);
  const bool do_v = !s.periodic_v && (v_lo < s.v_first() || v_hi > s.v_last()) &&
                    clamped(s.degree_v, s.knots_v, s.poles_v);
  if (!do_u && !do_v) return false;
  std::vector<H> h(s.poles.size());
  for (size_t k = 0; k < h.size(); ++k) {
    const double w = s.weights.empty() ? 1.0 : s.weights[k];
    h[k] = {s.poles[k].x * w, s.poles[k].y * w, s.poles[k].z * w, w};
  }
  std::vector<double> ku = s.knots_u, kv = s.knots_v;
  if (do_u)
    for (int j = 0; j < s.poles_v; ++j) {
      std::vector<H> row(h.begin() + j * s.poles_u, h.begin() + (j + 1) * s.poles_u);
      ku = s.knots_u;
      extend_curve(s.degree_u, ku, row, u_lo, u_hi);
      std::copy(row.begin(), row.end(), h.begin() + j * s.poles_u);
    }
  if (do_v)
    for (int i = 0; i < s.poles_u; ++i) {
      std::vector<H> column;
      for (int j = 0; j < s.poles_v; ++j) column.push_back(h[size_t(i + s.poles_u * j)]);
      kv = s.knots_v;
      extend_curve(s.degree_v, kv, column, v_lo, v_hi);
      for (int j = 0; j < s.poles_v; ++j) h[size_t(i + s.poles_u * j)] = column[size_t(j)];
    }
  for (const H& x : h)
    if (!(x[3] > 0)) return false; // would need a weight <= 0: keep the surface as it was
  s.knots_u = ku;
  s.knots_v = kv;
  for (size_t k = 0; k < h.size(); ++k) {
    s.poles[k] = {h[k][0] / h[k][3], h[k][1] / h[k][3], h[k][2] / h[k][3]};
    if (!s.weights.empty()) s.weights[k] = h[k][3];
  }
  return true;
}

} // namespace sg::cad
