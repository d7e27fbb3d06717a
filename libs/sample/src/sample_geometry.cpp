#include "surfgrid/sample/sample_geometry.h"
#include "surfgrid/core/numbers.h"

#include "surfgrid/core/error.h"
#include "surfgrid/nurbs/evaluate.h"
#include "surfgrid/sample/construct.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace sg::sample {
namespace {

// Clamped uniform knots for `poles` poles of degree p on [0,1].
std::vector<double> clamped_uniform_knots(int poles, int p) {
  std::vector<double> k(size_t(poles + p + 1));
  const int spans = poles - p;
  for (int i = 0; i < int(k.size()); ++i) k[i] = std::clamp(double(i - p) / spans, 0.0, 1.0);
  return k;
}

// Greville abscissa of pole i: where a pole "sits" in the parameter.
double greville(const std::vector<double>& knots, int i, int p) {
  double sum = 0;
  for (int k = 1; k <= p; ++k) sum += knots[i + k];
  return sum / p;
}

// A bicubic patch whose poles are placed by `place(s, t)` at the Greville abscissae.
nurbs::BSplineSurface bicubic_from(int nu, int nv,
                                   const std::function<Vec3(double, double)>& place) {
  nurbs::BSplineSurface s;
  s.degree_u = s.degree_v = 3;
  s.poles_u = nu;
  s.poles_v = nv;
  s.knots_u = clamped_uniform_knots(nu, 3);
  s.knots_v = clamped_uniform_knots(nv, 3);
  s.poles.resize(size_t(nu) * nv);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i)
      s.pole(i, j) = place(greville(s.knots_u, i, 3), greville(s.knots_v, j, 3));
  return s;
}

io::Patch patch_of(int id, const std::string& name, nurbs::BSplineSurface surface,
                   const std::string& source_type) {
  io::Patch p;
  p.id = id;
  p.name = name;
  p.source_type = source_type;
  p.u_min = surface.u_first();
  p.u_max = surface.u_last();
  p.v_min = surface.v_first();
  p.v_max = surface.v_last();
  p.surface = std::move(surface);
  return p;
}

// Fig. 2: an octant of a sphere of radius 50: three real sides and the pole as a collapsed side.
io::PatchFile singular() {
  const double r = 50;
  // Profile from the pole (0,0,r) down to the equator (r,0,0) in the xz plane.
  auto profile = circular_arc({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, r, 0.0, kPi / 2);
  io::PatchFile f;
  f.patches.push_back(patch_of(1, "sphere octant", revolve(profile, kPi / 2), "revolution"));
  return f;
}

// Fig. 3: a tangent-ogive nose (radius 20, length 60), a cylindrical body and a flared skirt,
// each a full revolution (closed in the angle, with a seam).
io::PatchFile rocket() {
  const double radius = 20, nose = 60, body_end = 200, skirt_end = 240, skirt_radius = 30;
  const double ogive = (radius * radius + nose * nose) / (2 * radius); // arc radius, 100
  const Vec3 center{radius - ogive, 0, nose};
  const double tip_angle = std::atan2(-nose, ogive - radius);
  auto nose_profile = circular_arc(center, {1, 0, 0}, {0, 0, 1}, ogive, tip_angle, 0.0);
  io::PatchFile f;
  f.patches.push_back(patch_of(1, "nose", revolve(nose_profile, 2 * kPi), "revolution"));
  f.patches.push_back(
      patch_of(2, "body", revolve(line_curve({radius, 0, nose}, {radius, 0, body_end}), 2 * kPi),
               "revolution"));
  f.patches.push_back(patch_of(
      3, "skirt", revolve(line_curve({radius, 0, body_end}, {skirt_radius, 0, skirt_end}), 2 * kPi),
      "revolution"));
  return f;
}

// Fig. 4: a free-form bicubic with both signs of Gaussian curvature over 100 x 80 mm.
io::PatchFile concave_convex() {
  auto s = bicubic_from(9, 8, [](double a, double b) {
    return Vec3{100 * a, 80 * b,
                12 * std::sin(2 * kPi * a) * std::cos(kPi * b) + 6 * std::cos(kPi * a * b)};
  });
  io::PatchFile f;
  f.patches.push_back(patch_of(1, "concave-convex", std::move(s), "bspline"));
  return f;
}

// Fig. 5: half a torus (a duct bent round 180 degrees): closed around the tube, with a seam.
io::PatchFile periodic() {
  const double bend = 40, tube = 10;
  auto section = circular_arc({bend, 0, 0}, {1, 0, 0}, {0, 0, 1}, tube, 0.0, 2 * kPi);
  io::PatchFile f;
  f.patches.push_back(patch_of(1, "bent duct", revolve(section, kPi), "revolution"));
  return f;
}

// The paper's main argument: a flat 100 x 60 mm rectangle whose parametrization is far from arc
// length (poles clustered towards one corner and sheared), so that TFI in (u,v) is skewed while
// the elliptic grid, which sees the surface metric, is not.
io::PatchFile badly_parametrized() {
  auto cluster = [](double s) { return 0.4 * s + 0.6 * s * s * s; };
  auto s = bicubic_from(8, 8, [&](double a, double b) {
    const double x = cluster(a) + 0.08 * std::sin(kPi * a) * std::sin(2 * kPi * b);
    const double y = cluster(b) + 0.08 * std::sin(kPi * b) * std::sin(2 * kPi * a);
    return Vec3{100 * x, 60 * y, 0};
  });
  io::PatchFile f;
  f.patches.push_back(patch_of(1, "badly parametrized plane", std::move(s), "bspline"));
  return f;
}

struct Entry {
  SampleInfo info;
  io::PatchFile (*make)();
};

const std::vector<Entry>& catalogue() {
  static const std::vector<Entry> entries = {
      {{"singular", "sphere octant with a pole: a collapsed side (paper Fig. 2)"}, singular},
      {{"rocket", "ogive nose, cylindrical body and flared skirt, closed in the angle (Fig. 3)"},
       rocket},
      {{"concave-convex", "free-form bicubic with both signs of curvature (Fig. 4)"},
       concave_convex},
      {{"periodic", "half torus: a bent duct closed around the tube, with a seam (Fig. 5)"},
       periodic},
      {{"badly-parametrized", "flat rectangle with clustered, sheared poles: TFI skews, elliptic "
                              "does not"},
       badly_parametrized},
  };
  return entries;
}

// splitmix64: a tiny generator whose sequence is the same on every platform.
struct Random {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double gaussian() {
    // Box-Muller; 1 - uniform() is in (0, 1] so the log is finite.
    return std::sqrt(-2 * std::log(1 - uniform())) * std::cos(2 * kPi * uniform());
  }
};

} // namespace

std::vector<SampleInfo> sample_list() {
  std::vector<SampleInfo> out;
  for (const Entry& e : catalogue()) out.push_back(e.info);
  return out;
}

io::PatchFile make_sample(const std::string& name) {
  std::string known;
  for (const Entry& e : catalogue()) {
    if (e.info.name == name) {
      io::PatchFile f = e.make();
      f.units = "mm";
      f.source_file = "sg-sample " + name;
      for (io::Patch& p : f.patches) nurbs::validate(p.surface, name + ": " + p.name);
      return f;
    }
    known += (known.empty() ? "" : ", ") + e.info.name;
  }
  throw_usage("unknown sample '" + name + "' (known: " + known + ")");
}

std::vector<Vec3> sample_cloud(const std::string& name, int count, double noise, uint64_t seed) {
  const io::PatchFile f = make_sample(name);
  const io::Patch& p = f.patches.front();
  Random random{seed};
  std::vector<Vec3> points;
  points.reserve(size_t(std::max(count, 0)));
  for (int k = 0; k < count; ++k) {
    const double u = p.u_min + (p.u_max - p.u_min) * random.uniform();
    const double v = p.v_min + (p.v_max - p.v_min) * random.uniform();
    const nurbs::SurfaceDerivatives d = nurbs::evaluate_surface(p.surface, u, v);
    Vec3 normal = cross(d.s_u, d.s_v);
    const double length = norm(normal);
    // Always draw, so that the (u,v) sequence does not depend on the noise level.
    const double offset = noise * random.gaussian();
    points.push_back(length > 0 ? d.s + (offset / length) * normal : d.s);
  }
  return points;
}

} // namespace sg::sample
