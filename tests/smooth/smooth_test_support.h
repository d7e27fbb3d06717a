// Shared helpers of the smoother's tests: analytic test surfaces as exact NURBS, grids from
// parameter functions, a (u,v) transfinite interpolation for initial grids, error norms.
#pragma once

#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/bspline.h"

#include <functional>

namespace sg::smooth::test {

struct UV {
  double u = 0, v = 0;
};

io::Patch make_patch(const nurbs::BSplineSurface& surface);

/// A plane z = 0 over [0,1]^2 given by a bicubic B-spline whose poles are F(Greville) for a
/// strongly distorted, non-separable F (clustered and sheared); its boundary curves are the
/// square's sides.
nurbs::BSplineSurface distorted_plane();
/// A quarter cylinder of radius 1 and height `height` (u: angle 0..90 degrees through a rational
/// quadratic whose weights are reweighted by c^k, a Mobius reparametrization that clusters the
/// angle strongly; v: z linear).
nurbs::BSplineSurface distorted_cylinder(double height, double c = 3.0);
/// A full cylinder of radius 1 (closed, not flagged periodic, 9 poles), height `height`.
nurbs::BSplineSurface full_cylinder(double height);
/// A cylinder z in [0,height] over a closed periodic uniform cubic B-spline whose poles lie on the
/// unit circle, bunched (angle 2 pi (k/m + 0.06 sin(2 pi k/m))): C2 everywhere, seam included,
/// strongly non-uniform in speed, flagged periodic_u. Developable: the exact harmonic grid is
/// uniform in arc length along the curve.
nurbs::BSplineSurface closed_cylinder(double height);
/// The unit-speed reparametrization of closed_cylinder's curve: the u where the arc length from
/// u = 0 is `fraction` of the whole (table of 20000 Simpson steps, inverted by bisection).
double closed_cylinder_u_at(const nurbs::BSplineSurface& s, double fraction);
/// The sphere of radius 1 between latitudes lat0 < lat1 (radians), longitudes 0..lon (a
/// revolution; the meridian arc reweighted by c^k).
nurbs::BSplineSurface sphere_zone(double lat0, double lat1, double lon, double c = 2.0);
/// A cone: apex at (0,0,1), base circle radius 1 at z = 0, longitudes 0..lon; the apex is v = 0.
nurbs::BSplineSurface cone(double lon);

/// The sphere zone of bench_smooth and the solver tests: latitudes kZoneLat0..kZoneLat1 (rad),
/// longitudes 0..kZoneLon, meridian reweighted by 2; and the cap from kCapLat to the pole
/// (side jmax collapsed), longitudes 0..kCapLon.
constexpr double kZoneLat0 = 0.15, kZoneLat1 = 1.0, kZoneLon = 1.2;
constexpr double kCapLat = 0.4, kCapLon = 1.3;
io::Patch zone_patch();
io::Patch cap_patch();
/// The Mercator ordinate log tan(pi/4 + lat/2): with longitude, conformal coordinates of the
/// sphere, so a grid uniform in both is the exact harmonic grid.
double mercator(double lat);
/// The zone's n x n start: boundary nodes uniform in longitude and either in Mercator ordinate
/// (`mercator_sides`: the harmonic grid is separable and the TFI is it up to truncation) or in
/// latitude (as sg-tfi makes them: the TFI is O(1) from the harmonic grid); TFI inside.
io::Grid zone_start(const io::Patch& zone, int n, bool mercator_sides);
/// The cap's n x n start: the parallel's nodes uniform in longitude, the meridians' uniform in
/// their parameter, TFI inside.
io::Grid cap_start(const io::Patch& cap, int n);

/// The grid with (u,v) = f(i,j) and x,y,z on the surface.
io::Grid grid_from_uv(const io::Patch& patch, int ni, int nj, const std::function<UV(int, int)>& f);
/// Re-evaluate x,y,z from u,v.
void evaluate_points(const io::Patch& patch, io::Grid& grid);
/// Overwrite the interior (u,v) with the transfinite interpolation of the boundary (u,v) (linear
/// blending; a grid periodic in i blends only between jmin and jmax), then evaluate the points.
void tfi_interior(const io::Patch& patch, io::Grid& grid);
/// The (u,v) of the surface point nearest p (Newton from the hint).
UV invert(const nurbs::BSplineSurface& surface, Vec3 p, UV hint);
/// max over nodes of |grid point - exact(i,j)|.
double max_error(const io::Grid& grid, const std::function<Vec3(int, int)>& exact);

} // namespace sg::smooth::test
