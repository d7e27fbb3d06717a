#include "surfgrid/grid/boundary_distribution.h"

#include "surfgrid/core/error.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <utility>

namespace sg::grid {

namespace {

const double kPi = std::acos(-1.0);

double parse_positive(const std::string& text, const std::string& whole) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value) || value <= 0)
    throw_usage("--dist '" + whole + "': '" + text + "' is not a positive spacing");
  return value;
}

// ---- one-sided: s(x) = 1 + T(d (x - 1)) / T(d), T = tanh (finer than uniform) or tan (coarser).

double one_sided(double d, bool use_tan, double x) {
  if (d == 0) return x;
  return use_tan ? 1.0 + std::tan(d * (x - 1.0)) / std::tan(d)
                 : 1.0 + std::tanh(d * (x - 1.0)) / std::tanh(d);
}

std::vector<double> one_sided_fractions(double first, int n) {
  const int intervals = n - 1;
  const double uniform = 1.0 / intervals;
  std::vector<double> f(n);
  for (int k = 0; k < n; ++k) f[k] = double(k) / intervals;
  if (std::abs(first - uniform) <= 1e-15) return f;
  const bool use_tan = first > uniform;
  // f(1/N) is monotone in d: decreasing from 1/N to 0 (tanh), increasing from 1/N to 1 (tan).
  double lo = 0, hi = use_tan ? 0.5 * kPi * (1 - 1e-15) : 700.0;
  for (int iter = 0; iter < 200; ++iter) {
    const double d = 0.5 * (lo + hi);
    const double value = one_sided(d, use_tan, uniform);
    const bool too_coarse = value > first;
    if (too_coarse == !use_tan)
      lo = d;
    else
      hi = d;
  }
  const double d = 0.5 * (lo + hi);
  for (int k = 1; k < intervals; ++k) f[k] = one_sided(d, use_tan, double(k) / intervals);
  return f;
}

// ---- two-sided (Vinokur 1983): u = (1 + T(d (x - 1/2)) / T(d/2)) / 2, s = u / (A + (1 - A) u).
// d > 0 uses tanh, d < 0 uses tan with |d| < pi, d = 0 is linear; A = exp(a).
// Written without the cancellation in 1 + T/T (which cost every digit of a first spacing near
// 1e-7): u = S(d x) / (2 C(d (x - 1/2)) S(d/2)) and 1 - u the same at 1 - x, with S, C = sinh,
// cosh (or sin, cos for the tan branch). Returns s and 1 - s, each to full relative precision.

std::pair<double, double> two_sided(double d, double a, double x) {
  double u = x, w = 1.0 - x;
  if (d > 1e-9) {
    const double denominator = 2.0 * std::cosh(d * (x - 0.5)) * std::sinh(0.5 * d);
    u = std::sinh(d * x) / denominator, w = std::sinh(d * (1.0 - x)) / denominator;
  } else if (d < -1e-9) {
    const double c = -d, denominator = 2.0 * std::cos(c * (x - 0.5)) * std::sin(0.5 * c);
    u = std::sin(c * x) / denominator, w = std::sin(c * (1.0 - x)) / denominator;
  }
  const double A = std::exp(a), total = A * w + u; // A + (1 - A) u
  return {u / total, A * w / total};
}

std::vector<double> two_sided_fractions(double first, double last, int n) {
  const int intervals = n - 1;
  const double h = 1.0 / intervals;
  // Vinokur's estimate: A = sqrt(last / first), sinh(d)/d = B (or sin(d)/d = B when B < 1).
  const double B = 1.0 / (intervals * std::sqrt(first * last));
  double d = 0;
  if (B > 1.0) {
    double lo = 0, hi = 700;
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (lo + hi);
      (std::sinh(m) / m > B ? hi : lo) = m;
    }
    d = 0.5 * (lo + hi);
  } else if (B < 1.0) {
    double lo = 1e-12, hi = kPi * (1 - 1e-12);
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (lo + hi);
      (std::sin(m) / m < B ? hi : lo) = m;
    }
    d = -0.5 * (lo + hi);
  }
  double a = 0.5 * std::log(last / first);
  auto residual = [&](double dd, double aa, double r[2]) {
    const double f1 = two_sided(dd, aa, h).first, f2 = two_sided(dd, aa, 1.0 - h).second;
    r[0] = std::log(std::max(f1, 1e-300)) - std::log(first);
    r[1] = std::log(std::max(f2, 1e-300)) - std::log(last);
  };
  bool converged = false;
  for (int iter = 0; iter < 200 && !converged; ++iter) {
    double r[2];
    residual(d, a, r);
    if (std::abs(r[0]) < 1e-13 && std::abs(r[1]) < 1e-13) {
      converged = true;
      break;
    }
    // Finite-difference Jacobian (the family is smooth in d and a).
    const double ed = 1e-7 * std::max(1.0, std::abs(d)), ea = 1e-7;
    double rd[2], ra[2];
    residual(d + ed, a, rd);
    residual(d, a + ea, ra);
    const double j00 = (rd[0] - r[0]) / ed, j10 = (rd[1] - r[1]) / ed;
    const double j01 = (ra[0] - r[0]) / ea, j11 = (ra[1] - r[1]) / ea;
    const double det = j00 * j11 - j01 * j10;
    if (!std::isfinite(det) || det == 0) break;
    double sd = -(j11 * r[0] - j01 * r[1]) / det, sa = -(-j10 * r[0] + j00 * r[1]) / det;
    // Damping: keep steps moderate and d inside the tan branch's range.
    const double scale =
        std::min({1.0, 2.0 / std::max(std::abs(sd), 1e-300), 1.0 / std::max(std::abs(sa), 1e-300)});
    sd *= scale, sa *= scale;
    const double norm0 = std::hypot(r[0], r[1]);
    double t = 1.0;
    for (int half = 0; half < 40; ++half, t *= 0.5) {
      const double nd = d + t * sd, na = a + t * sa;
      if (nd <= -kPi * (1 - 1e-12)) continue;
      double rn[2];
      residual(nd, na, rn);
      if (std::isfinite(rn[0]) && std::isfinite(rn[1]) && std::hypot(rn[0], rn[1]) < norm0) {
        d = nd, a = na;
        break;
      }
    }
  }
  if (!converged) {
    double r[2];
    residual(d, a, r);
    converged = std::abs(r[0]) < 1e-10 && std::abs(r[1]) < 1e-10;
  }
  if (!converged) {
    std::ostringstream why;
    why << "a two-sided tanh distribution with " << n << " nodes cannot meet the first and last "
        << "spacings (" << first << " and " << last << " of the side's length)";
    throw_usage(why.str());
  }
  std::vector<double> f(n);
  f[0] = 0, f[n - 1] = 1;
  for (int k = 1; k < intervals; ++k) f[k] = two_sided(d, a, double(k) / intervals).first;
  return f;
}

} // namespace

Distribution parse_distribution(const std::string& text) {
  Distribution d;
  if (text == "arc" || text == "arc-length") return d;
  if (text == "param" || text == "parameter") {
    d.kind = Distribution::Kind::parameter;
    return d;
  }
  const std::string prefix = "tanh:";
  if (text.compare(0, prefix.size(), prefix) != 0)
    throw_usage("--dist '" + text +
                "': expected arc, param, tanh:first=F, tanh:last=L or tanh:first=F,last=L");
  d.kind = Distribution::Kind::tanh;
  std::stringstream rest(text.substr(prefix.size()));
  std::string item;
  while (std::getline(rest, item, ',')) {
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq);
    if (eq == std::string::npos || (key != "first" && key != "last"))
      throw_usage("--dist '" + text + "': '" + item + "' is not first=F or last=L");
    double& value = key == "first" ? d.first : d.last;
    if (!std::isnan(value)) throw_usage("--dist '" + text + "': " + key + " is given twice");
    value = parse_positive(item.substr(eq + 1), text);
  }
  if (std::isnan(d.first) && std::isnan(d.last))
    throw_usage("--dist '" + text + "': tanh needs first=F and/or last=L");
  return d;
}

std::string to_string(const Distribution& d) {
  switch (d.kind) {
  case Distribution::Kind::arc_length:
    return "arc";
  case Distribution::Kind::parameter:
    return "param";
  case Distribution::Kind::tanh:
    break;
  }
  std::ostringstream out;
  out.precision(17);
  out << "tanh:";
  if (!std::isnan(d.first)) out << "first=" << d.first;
  if (!std::isnan(d.first) && !std::isnan(d.last)) out << ",";
  if (!std::isnan(d.last)) out << "last=" << d.last;
  return out.str();
}

std::vector<double> distribution_fractions(const Distribution& dist, int n, double length) {
  if (n < 2) throw_usage("a side needs at least 2 nodes");
  std::vector<double> f(n);
  for (int k = 0; k < n; ++k) f[k] = double(k) / (n - 1);
  if (dist.kind != Distribution::Kind::tanh || n == 2 || !(length > 0)) return f;
  const bool has_first = !std::isnan(dist.first), has_last = !std::isnan(dist.last);
  const double first = has_first ? dist.first / length : 0,
               last = has_last ? dist.last / length : 0;
  std::ostringstream why;
  why.precision(6);
  if ((has_first && first >= 1) || (has_last && last >= 1) || first + last >= 1) {
    why << "--dist " << to_string(dist) << ": the spacings do not fit in a side of length "
        << length;
    throw_usage(why.str());
  }
  if (has_first && has_last)
    f = two_sided_fractions(first, last, n);
  else if (has_first)
    f = one_sided_fractions(first, n);
  else {
    const std::vector<double> g = one_sided_fractions(last, n);
    for (int k = 0; k < n; ++k) f[k] = 1.0 - g[n - 1 - k];
  }
  f.front() = 0, f.back() = 1;
  for (int k = 1; k < n; ++k)
    if (!(f[k] > f[k - 1])) {
      why << "--dist " << to_string(dist) << ": no increasing distribution of " << n
          << " nodes meets these spacings on a side of length " << length;
      throw_usage(why.str());
    }
  return f;
}

std::vector<double> boundary_distribution(const SidePath& path, int n, const Distribution& dist) {
  const double length = path.length();
  const double size = nurbs::bounding_box_diagonal(path.surface().poles);
  std::vector<double> s(n);
  for (int k = 0; k < n; ++k) s[k] = double(k) / (n - 1);
  if (dist.kind == Distribution::Kind::parameter || !(length > 1e-12 * size)) return s;
  const std::vector<double> f = distribution_fractions(dist, n, length);
  for (int k = 1; k + 1 < n; ++k) s[k] = path.s_at_length(f[k] * length);
  return s;
}

} // namespace sg::grid
