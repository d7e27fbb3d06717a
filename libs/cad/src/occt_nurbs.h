// occt_nurbs (internal to libs/cad): OpenCASCADE B-splines <-> nurbs::BSplineSurface/Curve.
//
// OpenCASCADE stores a periodic B-spline with n distinct poles and a knot vector of one period;
// nurbs/bspline.h stores it unwrapped: n + p poles (the last p repeat the first p) and
// n + 2p + 1 knots t_i, domain [t_p, t_{n+p}]. With one period of flat knots s_0..s_{n-1} (the
// first knot k_1 repeated m_1 times, ...) extended by the period T, t_i = s_{i-p+m_1-1}, and
// pole j is OpenCASCADE's pole (j mod n) + 1; this is the flat sequence OpenCASCADE itself
// builds (BSplCLib::KnotSequence, periodic), checked by tests/cad/occt_nurbs_test.cpp.
// Weights are copied when they differ (rational_weights_differ), whatever IsURational() says.
// `scale` multiplies the poles (unit conversion). The reverse conversions rebuild OpenCASCADE
// objects from ours (periodic ones as periodic); they throw sg::Error(Output) when OpenCASCADE
// rejects the data.
#pragma once

#include "surfgrid/nurbs/bspline.h"

#include <Geom2d_BSplineCurve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>

namespace sg::cad {

nurbs::BSplineSurface to_nurbs(const Geom_BSplineSurface& surface, double scale = 1.0);
nurbs::BSplineCurve to_nurbs(const Geom_BSplineCurve& curve, double scale = 1.0);
nurbs::BSplineCurve to_nurbs(const Geom2d_BSplineCurve& curve);

Handle(Geom_BSplineSurface) to_occt(const nurbs::BSplineSurface& surface, double scale = 1.0);
Handle(Geom_BSplineCurve) to_occt(const nurbs::BSplineCurve& curve, double scale = 1.0);
Handle(Geom2d_BSplineCurve) to_occt_2d(const nurbs::BSplineCurve& curve);

} // namespace sg::cad
