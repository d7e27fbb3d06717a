#include "cad_test_support.h"

#include "surfgrid/cad/occt_reference.h"
#include "surfgrid/nurbs/evaluate.h"
#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

namespace sg::test {

std::map<std::string, int> sources_face_counts() {
  std::ifstream in(shared_path("cad/SOURCES.md"));
  std::map<std::string, int> counts;
  std::string line;
  const std::regex row(R"(^\| `([^`]+\.(igs|stp))` \|)");
  const std::regex faces(R"(^ *(\d+) faces?)");
  while (std::getline(in, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, row)) continue;
    // Columns: file, bytes, source, licence, text counts, OCCT read, what it is.
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '|')) cells.push_back(cell);
    if (cells.size() < 7) continue;
    std::smatch f;
    if (std::regex_search(cells[6], f, faces)) counts[m[1]] = std::stoi(f[1]);
  }
  return counts;
}

namespace {

Vec3 on_patch(const io::Patch& p, const nurbs::BSplineCurve& pcurve, double t) {
  const Vec3 uv = nurbs::curve_point(pcurve, t);
  return nurbs::surface_point(p.surface, uv.x, uv.y);
}

} // namespace

PatchCheck check_patches(const std::string& cad_path, const io::PatchFile& file, bool sew) {
  cad::OcctReference ref(cad_path, false, sew);
  PatchCheck check;
  check.model_size = ref.model_size();
  std::map<int, std::vector<std::pair<const io::Patch*, const io::EdgeUse*>>> uses;
  std::map<int, double> own_gaps; // OpenCASCADE's own worst edge gap per face
  for (const io::Patch& p : file.patches) {
    std::vector<std::pair<double, double>> uv;
    std::vector<Vec3> ours;
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        const double u = p.u_min + (p.u_max - p.u_min) * i / 9.0;
        const double v = p.v_min + (p.v_max - p.v_min) * j / 9.0;
        uv.push_back({u, v});
        ours.push_back(nurbs::surface_point(p.surface, u, v));
      }
    const std::vector<Vec3> theirs = ref.converted_face_points(p.id, uv);
    const std::vector<double> gaps = ref.distance_to_original_face_surface(p.id, ours);
    // Points where the patch was extended past the converted surface (extend_surface.h) have
    // no original surface under them: only the point-by-point check applies there.
    const auto b = ref.converted_surface_bounds(p.id);
    for (size_t k = 0; k < ours.size(); ++k) {
      check.max_converted_gap = std::max(check.max_converted_gap, distance(ours[k], theirs[k]));
      const bool inside = uv[k].first >= b[0] && uv[k].first <= b[1] && uv[k].second >= b[2] &&
                          uv[k].second <= b[3];
      if (inside) check.max_original_gap = std::max(check.max_original_gap, gaps[k]);
    }
    // An edge is as good as OpenCASCADE's own edge of this face, or within its tolerance.
    const double own_gap = ref.own_edge_gap(p.id);
    own_gaps[p.id] = own_gap;
    for (const io::Loop& loop : p.loops) {
      double area = 0; // signed area in (u,v) of the loop polygon, shoelace
      Vec3 previous{};
      bool first_point = true;
      Vec3 start{};
      for (const io::EdgeUse& use : loop.edges) {
        uses[use.edge_id].push_back({&p, &use});
        const io::Edge* edge = file.find_edge(use.edge_id);
        const double tol = std::max({edge->tolerance, 1e-7 * check.model_size, 1.05 * own_gap});
        Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
        for (int k = 0; k <= 8; ++k) {
          const double s = k / 8.0;
          const double t = use.t_first + (use.t_last - use.t_first) * s;
          const Vec3 pt = on_patch(p, use.pcurve, t);
          if (edge->curve) {
            const Vec3 q = nurbs::curve_point(*edge->curve, t);
            if (distance(pt, q) / tol > check.max_pcurve_gap) {
              check.max_pcurve_gap = distance(pt, q) / tol;
              check.worst_pcurve = "patch " + std::to_string(p.id) + " edge " +
                                   std::to_string(use.edge_id) + " t " + std::to_string(t);
            }
          }
          lo = {std::min(lo.x, pt.x), std::min(lo.y, pt.y), std::min(lo.z, pt.z)};
          hi = {std::max(hi.x, pt.x), std::max(hi.y, pt.y), std::max(hi.z, pt.z)};
          // polygon in loop direction
          const double ts = use.reversed ? use.t_last + (use.t_first - use.t_last) * s : t;
          const Vec3 uvp = nurbs::curve_point(use.pcurve, ts);
          if (first_point) {
            start = uvp;
            first_point = false;
          } else {
            area += previous.x * uvp.y - uvp.x * previous.y;
          }
          previous = uvp;
        }
        const double size = std::max(p.u_max - p.u_min, p.v_max - p.v_min);
        for (int k = 0; k <= 256; ++k) {
          const Vec3 uv =
              nurbs::curve_point(use.pcurve, use.t_first + (use.t_last - use.t_first) * k / 256.0);
          const double outside =
              std::max({p.u_min - uv.x, uv.x - p.u_max, p.v_min - uv.y, uv.y - p.v_max});
          check.max_outside_domain = std::max(check.max_outside_domain, outside / size);
        }
        if (edge->degenerate)
          check.max_degenerate_spread =
              std::max(check.max_degenerate_spread, distance(lo, hi) / tol);
      }
      area += previous.x * start.y - start.x * previous.y;
      if (loop.outer && area < 0) ++check.bad_outer_orientation;
    }
  }
  for (const auto& [id, list] : uses) {
    const io::Edge* edge = file.find_edge(id);
    if (edge->degenerate) continue;
    const double tol = std::max(edge->tolerance, 1e-7 * check.model_size);
    for (size_t a = 0; a < list.size(); ++a)
      for (size_t b = a + 1; b < list.size(); ++b) {
        if (list[a].first == list[b].first) continue; // a seam: both sides of one patch
        ++check.shared_edges;
        for (int k = 0; k <= 4; ++k) {
          const auto* ua = list[a].second;
          const auto* ub = list[b].second;
          const double ta = ua->t_first + (ua->t_last - ua->t_first) * k / 4.0;
          const double tb = ub->t_first + (ub->t_last - ub->t_first) * k / 4.0;
          const double gap = distance(on_patch(*list[a].first, ua->pcurve, ta),
                                      on_patch(*list[b].first, ub->pcurve, tb));
          // Each side may be off by its face's own allowance.
          const double allowed = std::max(tol, 1.05 * own_gaps[list[a].first->id]) +
                                 std::max(tol, 1.05 * own_gaps[list[b].first->id]);
          check.max_shared_gap = std::max(check.max_shared_gap, gap / allowed);
        }
      }
  }
  return check;
}

} // namespace sg::test
