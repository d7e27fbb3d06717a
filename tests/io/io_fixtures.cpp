#include "io_fixtures.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace sg::test {

std::vector<double> awkward_doubles(size_t count, std::uint64_t seed) {
  const double special[] = {0.1,
                            0.2,
                            0.3,
                            1.0 / 3.0,
                            2.0 / 3.0,
                            -0.0,
                            0.0,
                            1e-310,                                     // subnormal
                            std::numeric_limits<double>::denorm_min(),  // smallest subnormal
                            -std::numeric_limits<double>::denorm_min(), //
                            std::numeric_limits<double>::min(),         // smallest normal
                            std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::max(),
                            std::numeric_limits<double>::epsilon(),
                            1.0 + std::numeric_limits<double>::epsilon(),
                            9007199254740993.0, // 2^53 + 1 (rounds to 2^53)
                            123456789.123456789,
                            5e-324,
                            2.2250738585072009e-308, // largest subnormal
                            1e23,
                            8.41e21,
                            4.35e-5};
  std::mt19937_64 rng(seed);
  std::vector<double> out;
  out.reserve(count);
  for (size_t k = 0; k < count; ++k) {
    if (k < sizeof special / sizeof special[0]) {
      out.push_back(special[k]);
      continue;
    }
    double d;
    do {
      const std::uint64_t bits = rng();
      std::memcpy(&d, &bits, 8);
    } while (!std::isfinite(d));
    // Mix raw bit patterns with values of ordinary magnitude.
    if (k % 3 == 1) {
      int exponent = 0;
      d = 100 * std::frexp(d, &exponent);
    }
    out.push_back(d);
  }
  return out;
}

namespace {

nurbs::BSplineCurve line_pcurve(double u0, double v0, double u1, double v1) {
  nurbs::BSplineCurve c;
  c.degree = 1;
  c.knots = {0, 0, 1, 1};
  c.poles = {{u0, v0, 0}, {u1, v1, 0}};
  return c;
}

nurbs::BSplineCurve cubic_3d(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> r(-10, 10);
  nurbs::BSplineCurve c;
  c.degree = 3;
  c.knots = {0, 0, 0, 0, 0.1, 1, 1, 1, 1};
  for (int k = 0; k < 5; ++k) c.poles.push_back({r(rng), r(rng), r(rng)});
  c.weights = {1, 0.1, 1.0 / 3.0, 2, 1};
  return c;
}

} // namespace

io::PatchFile sample_patch_file(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::vector<double> awkward = awkward_doubles(200, seed);
  io::PatchFile f;
  f.units = "mm";
  f.source_file = "sample.step";
  f.source_sha256 = std::string(64, 'a');
  f.generator = "io_test";

  for (int id = 1; id <= 5; ++id) {
    io::Edge e;
    e.id = id;
    e.tolerance = 1e-7;
    e.t_first = 0;
    e.t_last = 1;
    if (id == 3) {
      e.degenerate = true; // no 3D curve
    } else {
      e.curve = cubic_3d(rng);
    }
    f.edges.push_back(e);
  }

  io::Patch p;
  p.id = 1;
  p.name = "face 1 (bspline)";
  p.source_type = "bspline";
  nurbs::BSplineSurface& s = p.surface;
  s.degree_u = 3;
  s.degree_v = 2;
  s.poles_u = 5;
  s.poles_v = 4;
  s.knots_u = {0, 0, 0, 0, 5e-324, 1, 1, 1, 1}; // a subnormal interior knot
  s.knots_v = {0.1, 0.1, 0.1, 1.0 / 3.0, 0.7, 0.7, 0.7};
  for (int k = 0; k < 20; ++k)
    s.poles.push_back({awkward[3 * k], awkward[3 * k + 1], awkward[3 * k + 2]});
  for (int k = 0; k < 20; ++k) s.weights.push_back(std::abs(awkward[60 + k]) + 1e-300);
  s.periodic_u = false;
  s.periodic_v = true;
  p.u_min = 0;
  p.u_max = 1;
  p.v_min = 0.1;
  p.v_max = 0.7;
  p.reversed = true;
  io::Loop outer;
  outer.outer = true;
  auto use = [](int edge, nurbs::BSplineCurve pc, bool reversed, bool seam) {
    io::EdgeUse u;
    u.edge_id = edge;
    u.pcurve = std::move(pc);
    u.t_first = 0;
    u.t_last = 1;
    u.reversed = reversed;
    u.seam = seam;
    return u;
  };
  outer.edges.push_back(use(1, line_pcurve(0, 0.1, 1, 0.1), false, false));
  outer.edges.push_back(use(2, line_pcurve(1, 0.1, 1, 0.7), false, true));
  outer.edges.push_back(use(3, line_pcurve(1, 0.7, 0, 0.7), false, false));
  outer.edges.push_back(use(2, line_pcurve(0, 0.1, 0, 0.7), true, true));
  p.loops.push_back(outer);
  io::Loop hole;
  hole.outer = false;
  hole.edges.push_back(use(4, line_pcurve(0.4, 0.3, 0.6, 0.3), false, false));
  hole.edges.push_back(use(5, line_pcurve(0.6, 0.3, 0.4, 0.3), false, false));
  p.loops.push_back(hole);
  f.patches.push_back(p);

  io::Patch q;
  q.id = 2;
  q.name = "plane";
  q.source_type = "plane";
  q.surface.degree_u = q.surface.degree_v = 1;
  q.surface.poles_u = q.surface.poles_v = 2;
  q.surface.knots_u = q.surface.knots_v = {0, 0, 1, 1};
  q.surface.poles = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  q.u_max = q.v_max = 1;
  f.patches.push_back(q);
  return f;
}

io::Grid sample_grid(int ni, int nj, std::uint64_t seed) {
  io::Grid g;
  g.resize(ni, nj);
  const size_t n = g.node_count();
  const std::vector<double> values = awkward_doubles(5 * n, seed);
  for (size_t k = 0; k < n; ++k) {
    g.u[k] = values[k];
    g.v[k] = values[n + k];
    g.x[k] = values[2 * n + k];
    g.y[k] = values[3 * n + k];
    g.z[k] = values[4 * n + k];
  }
  g.patch_id = 1;
  g.patch_hash = std::string(64, 'f');
  g.periodic_i = true;
  g.units = "in";
  g.sides[0].kind = io::SideKind::periodic;
  g.sides[1].kind = io::SideKind::periodic;
  g.sides[2].kind = io::SideKind::curves;
  g.sides[2].segments = {{0, 1, 0.1, 1.0 / 3.0}, {0, 2, 5e-324, 1}};
  g.sides[3].kind = io::SideKind::degenerate;
  return g;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), 8 * a.size()) == 0);
}

} // namespace sg::test
