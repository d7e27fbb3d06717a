#include "surfgrid/fit/choose_fairing.h"

#include "surfgrid/core/error.h"

#include <cmath>
#include <optional>

namespace sg::fit {

FairingChoice choose_fairing(LeastSquaresFit& fit) {
  const double m = double(fit.point_count());
  FairingChoice best;
  best.gcv = INFINITY;
  int evaluations = 0;
  std::optional<Error> last_error;
  auto gcv_at = [&](double e) -> double {
    const double lambda = std::pow(10.0, e);
    ++evaluations;
    try {
      nurbs::BSplineSurface s = fit.solve(lambda);
      const double trace = fit.hat_trace();
      const double rss = fit.weighted_residual_sum(s) / 3.0;
      const double dof = m - trace;
      const double g = dof > 0 ? m * rss / (dof * dof) : INFINITY;
      if (g < best.gcv) {
        best.gcv = g;
        best.lambda = lambda;
        best.trace = trace;
        best.surface = std::move(s);
      }
      return g;
    } catch (const Error& error) {
      if (error.kind() != ErrorKind::Numerical) throw;
      last_error = error;
      return INFINITY;
    }
  };
  int best_e = 0;
  double best_g = INFINITY;
  for (int e = -12; e <= 0; ++e) {
    const double g = gcv_at(e);
    if (g < best_g) best_g = g, best_e = e;
  }
  if (!std::isfinite(best_g)) {
    if (last_error) throw *last_error;
    throw_numerical("", "fairing", "GCV found no usable lambda");
  }
  // Golden section on [best_e - 1, best_e + 1].
  const double phi = 0.5 * (std::sqrt(5.0) - 1);
  double a = best_e - 1.0, b = best_e + 1.0;
  double c = b - phi * (b - a), d = a + phi * (b - a);
  double gc = gcv_at(c), gd = gcv_at(d);
  for (int it = 0; it < 8; ++it) {
    if (gc < gd) {
      b = d, d = c, gd = gc;
      c = b - phi * (b - a);
      gc = gcv_at(c);
    } else {
      a = c, c = d, gc = gd;
      d = a + phi * (b - a);
      gd = gcv_at(d);
    }
  }
  best.evaluations = evaluations;
  return best;
}

} // namespace sg::fit
