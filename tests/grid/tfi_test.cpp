#include "surfgrid/grid/distribution_grid.h"
#include "surfgrid/grid/tfi.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace sg::grid;

namespace {

std::vector<double> stretched(int n, double power) {
  std::vector<double> f(n);
  for (int k = 0; k < n; ++k) f[k] = std::pow(double(k) / (n - 1), power);
  return f;
}

} // namespace

TEST_CASE("distribution_grid puts each node on both straight lines", "[grid]") {
  const auto sb = stretched(9, 1.5), st = stretched(9, 0.7), tl = stretched(7, 2.0),
             tr = stretched(7, 1.2);
  const DistributionGrid g = distribution_grid(sb, st, tl, tr);
  for (int j = 0; j < g.nj; ++j)
    for (int i = 0; i < g.ni; ++i) {
      const double s = g.s[g.index(i, j)], t = g.t[g.index(i, j)];
      CHECK(s == Approx(sb[i] + t * (st[i] - sb[i])).margin(1e-15));
      CHECK(t == Approx(tl[j] + s * (tr[j] - tl[j])).margin(1e-15));
    }
  for (int i = 0; i < g.ni; ++i) {
    CHECK(g.s[g.index(i, 0)] == sb[i]);
    CHECK(g.s[g.index(i, g.nj - 1)] == st[i]);
    CHECK(g.t[g.index(i, 0)] == 0.0);
  }
  for (int j = 0; j < g.nj; ++j) {
    CHECK(g.t[g.index(0, j)] == tl[j]);
    CHECK(g.t[g.index(g.ni - 1, j)] == tr[j]);
  }
}

TEST_CASE("tfi reproduces a bilinear map of (s,t)", "[grid]") {
  // Opposite sides with the same distribution: the straight lines are s = const and t = const.
  const auto s = stretched(11, 1.7), t = stretched(6, 0.6);
  const DistributionGrid st = distribution_grid(s, s, t, t);
  auto map = [](double a, double b) {
    return UV{0.3 + 2.0 * a - 0.5 * b + 0.8 * a * b, -1.0 + 0.2 * a + 1.5 * b - 0.4 * a * b};
  };
  std::vector<UV> bottom, top, left, right;
  for (double a : s) bottom.push_back(map(a, 0)), top.push_back(map(a, 1));
  for (double b : t) left.push_back(map(0, b)), right.push_back(map(1, b));
  const ParamGrid g = tfi(bottom, top, left, right, st);
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 11; ++i) {
      const UV want = map(s[i], t[j]);
      CHECK(g.u[i + 11 * j] == Approx(want.u).margin(1e-14));
      CHECK(g.v[i + 11 * j] == Approx(want.v).margin(1e-14));
    }
}

TEST_CASE("tfi keeps the boundary exactly and blends by the distribution grid", "[grid]") {
  const auto sb = stretched(5, 2.0), st = stretched(5, 1.0), t = stretched(4, 1.0);
  const DistributionGrid d = distribution_grid(sb, st, t, t);
  std::vector<UV> bottom, top, left, right;
  for (int i = 0; i < 5; ++i) bottom.push_back({sb[i], 0}), top.push_back({st[i], 1});
  for (int j = 0; j < 4; ++j) left.push_back({0, t[j]}), right.push_back({1, t[j]});
  const ParamGrid g = tfi(bottom, top, left, right, d);
  for (int i = 0; i < 5; ++i) {
    CHECK(g.u[i] == sb[i]);
    CHECK(g.u[i + 15] == st[i]);
  }
  // The boundary (u,v) here equals (s,t) on the boundary, so the interior (u,v) equals (s,t).
  for (int k = 0; k < 20; ++k) {
    CHECK(g.u[k] == Approx(d.s[k]).margin(1e-15));
    CHECK(g.v[k] == Approx(d.t[k]).margin(1e-15));
  }
}
