// The Verdict quadrilateral quality metrics, with the definitions VTK's vtkMeshQuality uses (VTK
// 9.1, which implements Verdict: Stimpson, Ernst, Knupp, Pébay & Thompson, "The Verdict Geometric
// Quality Library", Sandia report SAND2007-1751). Written from the published definitions; the
// test tests/quality/verdict_quad_test.cpp checks every value against vtkMeshQuality to 1e-9.
//
// In: one quad, corners p[0..3] in counter-clockwise order (for a grid cell (i,j): (i,j), (i+1,j),
// (i+1,j+1), (i,j+1)), model units. The quad may be non-planar (a surface grid cell).
// Notation: edges L0 = p1-p0, L1 = p2-p1, L2 = p3-p2, L3 = p0-p3; principal axes
// X1 = (p1+p2)-(p0+p3), X2 = (p2+p3)-(p0+p1); cross derivative X12 = (p0+p2)-(p1+p3);
// centre normal n = unit(X1 x X2); signed corner areas a_k = n . (L_{k-1} x L_k) (a_0 uses L3 x
// L0). Out (all dimensionless except jacobian, area: model units^2; angles: degrees):
//   quad_jacobian        min_k a_k                                    (ideal: |L|^2 of a square)
//   quad_scaled_jacobian min_k a_k / (|L_{k-1}| |L_k|), in [-1,1]      (ideal 1)
//   quad_skew            |unit(X1) . unit(X2)|, in [0,1]              (ideal 0)
//   quad_aspect_ratio    max|L| (|L0|+|L1|+|L2|+|L3|) / (2 (|L0xL1| + |L2xL3|))   (ideal 1)
//   quad_taper           |X12| / min(|X1|,|X2|)                       (ideal 0)
//   quad_warpage         min(m0.m2, m1.m3)^3, m_k the unit corner normals  (ideal 1: planar; this
//                        is what VTK 9.1 reports, not 1 - that)
//   quad_stretch         sqrt(2) min|L| / max(|p2-p0|, |p3-p1|)       (ideal 1)
//   quad_condition       max_k (|p_k-p_{k+1}|^2 + |p_k-p_{k-1}|^2) / (2 a_k)  (ideal 1)
//   quad_area            (a_0+a_1+a_2+a_3)/4: the signed area (exact for a planar quad)
//   quad_min_max_angle   the smallest and largest corner angles (degrees); if some a_k < 0
//                        (a non-convex quad) the largest is reported as 360 - largest
//   quad_equiangle_skew  max((max_angle-90)/90, (90-min_angle)/90), in [0,1] (Verdict's; ideal 0;
//                        not in vtkMeshQuality 9.1). A zero-length edge gives 1 here.
//   (quad_min_max_angle with a zero-length edge returns {360, 0}, as Verdict does.)
// Degenerate input follows Verdict: a length or area below 1e-30 gives the documented limit value
// (aspect ratio, taper 1e30; condition 5e29 when a corner area is below 1e-30; scaled Jacobian 0;
// skew 0; warpage 1e-30), and a "collapsed" quad (p3 == p2 exactly, a triangle) gives the
// triangle's values for jacobian (2 x area), scaled Jacobian and condition, as vtkMeshQuality does.
// Preconditions: finite coordinates. noexcept. Cost: ~100 flops per metric, no allocation. See
// also: cell_metrics.h (all metrics of a grid), docs/quality-report.md (definitions table).
#pragma once

#include "surfgrid/core/vec3.h"

#include <array>
#include <utility>

namespace sg::quality {

using QuadCorners = std::array<Vec3, 4>;

/// Verdict's limit for lengths and areas treated as zero, and its "infinite" value.
constexpr double kVerdictTiny = 1.0e-30;
constexpr double kVerdictHuge = 1.0e+30;

/// Signed corner areas a_0..a_3 against the centre normal (see above).
std::array<double, 4> quad_signed_corner_areas(const QuadCorners& p) noexcept;

double quad_jacobian(const QuadCorners& p) noexcept;
double quad_scaled_jacobian(const QuadCorners& p) noexcept;
double quad_skew(const QuadCorners& p) noexcept;
double quad_aspect_ratio(const QuadCorners& p) noexcept;
double quad_taper(const QuadCorners& p) noexcept;
double quad_warpage(const QuadCorners& p) noexcept;
double quad_stretch(const QuadCorners& p) noexcept;
double quad_condition(const QuadCorners& p) noexcept;
double quad_area(const QuadCorners& p) noexcept;
/// {smallest, largest} corner angle in degrees.
std::pair<double, double> quad_min_max_angle(const QuadCorners& p) noexcept;
double quad_equiangle_skew(const QuadCorners& p) noexcept;

} // namespace sg::quality
