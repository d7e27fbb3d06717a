// A known non-rational B-spline surface for the structured fit tests: bicubic x biquadratic,
// 7 x 6 poles, non-uniform knots, domain [0,2] x [1,3], a wavy sheet (no height field needed).
#pragma once

#include "surfgrid/nurbs/bspline.h"

#include <cmath>

namespace sg::test {

inline nurbs::BSplineSurface known_surface() {
  nurbs::BSplineSurface s;
  s.degree_u = 3, s.degree_v = 2, s.poles_u = 7, s.poles_v = 6;
  s.knots_u = {0, 0, 0, 0, 0.3, 0.9, 1.2, 2, 2, 2, 2};
  s.knots_v = {1, 1, 1, 1.5, 1.7, 2.6, 3, 3, 3};
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 7; ++i)
      s.poles.push_back({i + 0.2 * std::sin(j), j * 1.3 + 0.1 * i * i,
                         std::cos(0.9 * i) * std::sin(0.7 * j + 0.3) + 0.05 * i * j});
  return s;
}

} // namespace sg::test
