#include "surfgrid/quality/report_html.h"

#include "surfgrid/core/error.h"
#include "surfgrid/core/numbers.h"
#include "surfgrid/core/xml_escaped.h"
#include "surfgrid/quality/metric_table.h"
#include "surfgrid/quality/report_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

namespace sg::quality {

namespace {

std::string num(double x, const char* format = "%.4g") {
  if (std::isnan(x)) return "&ndash;";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

std::string fixed(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.2f", x);
  return buf;
}

// Blue (t = 0, good) through pale yellow to red (t = 1, bad).
std::string colour(double t) {
  if (std::isnan(t)) return "#9e9e9e";
  t = std::clamp(t, 0.0, 1.0);
  const double stops[3][3] = {{49, 54, 149}, {255, 255, 191}, {165, 0, 38}};
  const int k = t < 0.5 ? 0 : 1;
  const double w = t < 0.5 ? t / 0.5 : (t - 0.5) / 0.5;
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x",
                int(std::lround(stops[k][0] + w * (stops[k + 1][0] - stops[k][0]))),
                int(std::lround(stops[k][1] + w * (stops[k + 1][1] - stops[k][1]))),
                int(std::lround(stops[k][2] + w * (stops[k + 1][2] - stops[k][2]))));
  return buf;
}

struct Projection {
  double azimuth = 0, elevation = 0; // degrees
  double ca, sa, ce, se;             // their cosines and sines
  double cx = 0, cy = 0, cz = 0;     // model centre
  double scale = 1, ox = 0, oy = 0;
  void screen(Vec3 p, double& sx, double& sy, double& depth) const {
    const double x = p.x - cx, y = p.y - cy, z = p.z - cz;
    const double X = ca * x - sa * y, Y = sa * x + ca * y;
    sx = ox + scale * X;
    sy = oy - scale * (se * Y + ce * z);
    depth = -ce * Y + se * z; // towards the viewer
  }
};

// The view: azimuth -35, elevation 30 degrees unless that looks at the grid nearly edge-on
// (|cos| between the view direction and the grid's area-weighted mean normal below 0.5); then
// the first of a fixed list of azimuths (steps of 30 deg) and elevations that sees it at least
// that well, or the best of them. A fixed list keeps the picture reproducible.
// Several grids (a whole model) are seen along the mean normal of all their cells.
std::pair<double, double> view_angles(const std::vector<const io::Grid*>& grids) {
  Vec3 normal;
  for (const io::Grid* grid : grids) {
    const io::Grid& g = *grid;
    for (int j = 0; j + 1 < g.nj; ++j)
      for (int i = 0; i + 1 < g.ni; ++i)
        normal +=
            cross(g.point(i + 1, j + 1) - g.point(i, j), g.point(i, j + 1) - g.point(i + 1, j));
  }
  const double length = norm(normal);
  double best_az = -35, best_el = 30, best = -1;
  if (!(length > 0)) return {best_az, best_el};
  normal = normal / length;
  for (double el : {30.0, 50.0, 70.0, -30.0, -50.0})
    for (int k = 0; k < 12; ++k) {
      const double az = -35.0 + 30.0 * k;
      const double a = az * kPi / 180, e = el * kPi / 180;
      const Vec3 towards_viewer = {-std::cos(e) * std::sin(a), -std::cos(e) * std::cos(a),
                                   std::sin(e)};
      const double seen = std::fabs(dot(towards_viewer, normal));
      if (seen >= 0.5) return {az, el};
      if (seen > best) best = seen, best_az = az, best_el = el;
    }
  return {best_az, best_el};
}

Projection fit_projection(const std::vector<const io::Grid*>& grids, double width, double height) {
  Projection pr;
  const auto [az_deg, el_deg] = view_angles(grids);
  pr.azimuth = az_deg, pr.elevation = el_deg;
  const double az = az_deg * kPi / 180, el = el_deg * kPi / 180;
  pr.ca = std::cos(az), pr.sa = std::sin(az), pr.ce = std::cos(el), pr.se = std::sin(el);
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const io::Grid* g : grids)
    for (size_t k = 0; k < g->node_count(); ++k) {
      const double c[3] = {g->x[k], g->y[k], g->z[k]};
      for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], c[d]), hi[d] = std::max(hi[d], c[d]);
    }
  pr.cx = 0.5 * (lo[0] + hi[0]), pr.cy = 0.5 * (lo[1] + hi[1]), pr.cz = 0.5 * (lo[2] + hi[2]);
  double sx_lo = INFINITY, sx_hi = -INFINITY, sy_lo = INFINITY, sy_hi = -INFINITY;
  pr.scale = 1, pr.ox = 0, pr.oy = 0;
  for (const io::Grid* g : grids)
    for (size_t k = 0; k < g->node_count(); ++k) {
      double sx, sy, d;
      pr.screen({g->x[k], g->y[k], g->z[k]}, sx, sy, d);
      sx_lo = std::min(sx_lo, sx), sx_hi = std::max(sx_hi, sx);
      sy_lo = std::min(sy_lo, sy), sy_hi = std::max(sy_hi, sy);
    }
  const double margin = 14;
  const double w = std::max(sx_hi - sx_lo, 1e-300), h = std::max(sy_hi - sy_lo, 1e-300);
  pr.scale = std::min((width - 2 * margin) / w, (height - 2 * margin) / h);
  pr.ox = width / 2 - pr.scale * 0.5 * (sx_lo + sx_hi);
  pr.oy = height / 2 - pr.scale * 0.5 * (sy_lo + sy_hi);
  return pr;
}

// The colour scale: p1..p99 of the badness of the finite values of all grids together, so that
// one outlier does not wash out the rest and side-by-side grids share one scale.
std::pair<double, double> colour_range(const QualityReport& report, const MetricInfo& metric) {
  std::vector<double> bad;
  for (const auto& q : report.grids)
    for (double v : q.cells.*metric.field)
      if (is_usable_value(v)) bad.push_back(badness(metric, v));
  if (bad.empty()) return {0.0, 1.0};
  std::sort(bad.begin(), bad.end());
  return {percentile_of_sorted(bad, 1), percentile_of_sorted(bad, 99)};
}

// Circles on the folded cells (up to 200, labelled with their grid's name when there are
// several grids) and, in a single grid's view, on the worst cells of `metric`.
void mark_cells(const std::vector<const GridQuality*>& grids, const MetricInfo& metric,
                const Projection& pr, std::ostream& out) {
  size_t shown = 0;
  for (const GridQuality* q : grids) {
    const auto& g = q->grid;
    auto mark = [&](int i, int j, const char* stroke, const std::string& label) {
      const Vec3 centre =
          0.25 * (g.point(i, j) + g.point(i + 1, j) + g.point(i + 1, j + 1) + g.point(i, j + 1));
      double sx, sy, d;
      pr.screen(centre, sx, sy, d);
      out << "<circle cx=\"" << fixed(sx) << "\" cy=\"" << fixed(sy)
          << "\" r=\"7\" fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"2\"><title>"
          << xml_escaped(label) << "</title></circle>\n";
    };
    const std::string where = grids.size() > 1 ? q->name + " " : std::string();
    for (const auto& c : q->cells.folded_cells)
      if (shown++ < 200)
        mark(c.i, c.j, "#e0129a",
             where + "folded cell (" + std::to_string(c.i) + "," + std::to_string(c.j) + ")");
    if (grids.size() == 1)
      if (const auto* s = q->find(metric.name))
        for (const auto& w : s->worst)
          mark(w.i, w.j, "#000",
               "worst " + metric.name + " (" + std::to_string(w.i) + "," + std::to_string(w.j) +
                   ") = " + num(w.value));
  }
}

// The colour bar with the metric values at its ends (good on the left), the metric's name (and
// the line stride when not every grid line is drawn) and the view direction.
void legend(const MetricInfo& metric, std::pair<double, double> range, int stride,
            const Projection& pr, double width, double height, std::ostream& out) {
  const double b_lo = range.first, b_hi = range.second;
  const double lx = 14, ly = height - 22, lw = 160;
  out << "<g font-size=\"10\">";
  for (int k = 0; k < 16; ++k)
    out << "<rect x=\"" << fixed(lx + k * lw / 16) << "\" y=\"" << ly << "\" width=\""
        << fixed(lw / 16 + 0.5) << "\" height=\"8\" fill=\"" << colour(k / 15.0) << "\"/>";
  auto value_at = [&](double b) {
    switch (metric.worse) {
    case Worse::low:
      return -b;
    case Worse::far_from_one:
      return std::exp(b); // the larger of the two values with that |log|
    default:
      return b;
    }
  };
  out << "<text x=\"" << lx << "\" y=\"" << ly - 3 << "\">" << num(value_at(b_lo)) << "</text>";
  out << "<text x=\"" << lx + lw << "\" y=\"" << ly - 3 << "\" text-anchor=\"end\">"
      << num(value_at(b_hi)) << "</text>";
  out << "<text x=\"" << lx + lw + 8 << "\" y=\"" << ly + 8 << "\">" << metric.name
      << (metric.worse == Worse::far_from_zero ? " (|value|)" : "")
      << (stride > 1 ? ", every " + std::to_string(stride) + "th line drawn" : "") << "</text>";
  out << "<text x=\"" << width - 8 << "\" y=\"14\" text-anchor=\"end\">view " << num(pr.azimuth)
      << "/" << num(pr.elevation) << " deg</text></g>\n";
}

// The cells of one grid, or of every grid of a model in one view (`grids` > 1: one projection,
// one colour scale, folded cells marked; worst cells are marked only in a single grid's view).
void grid_view(const std::vector<const GridQuality*>& grids, const std::string& title,
               const MetricInfo& metric, std::pair<double, double> range, double width,
               double height, std::ostream& out) {
  const double b_lo = range.first, b_hi = range.second;
  out << "<svg class=\"view\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width
      << "\" height=\"" << height << "\" viewBox=\"0 0 " << width << " " << height << "\">\n";
  out << "<title>" << xml_escaped(title) << " coloured by " << metric.name << "</title>\n";
  size_t cells = 0;
  std::vector<const io::Grid*> nodes;
  for (const GridQuality* q : grids)
    if (!(q->cells.*metric.field).empty())
      cells += q->cells.cell_count(), nodes.push_back(&q->grid);
  if (nodes.empty()) {
    out << "<text x=\"20\" y=\"40\">" << metric.name
        << " not computed for this grid</text></svg>\n";
    return;
  }
  const Projection pr = fit_projection(nodes, width, height);
  auto shade = [&](double v) {
    if (!is_usable_value(v)) return colour(NAN);
    return colour(b_hi > b_lo ? (badness(metric, v) - b_lo) / (b_hi - b_lo) : 0.0);
  };
  const int stride = std::max(1, int(std::ceil(std::sqrt(double(cells) / 40000.0))));
  struct Poly {
    double depth;
    double x[4], y[4];
    double value;
  };
  std::vector<Poly> polys;
  for (const GridQuality* q : grids) {
    const auto& g = q->grid;
    const auto& m = q->cells;
    const auto& values = m.*metric.field;
    if (values.empty()) continue;
    for (int j = 0; j < m.cells_j; j += stride)
      for (int i = 0; i < m.cells_i; i += stride) {
        const int i1 = std::min(i + stride, m.cells_i), j1 = std::min(j + stride, m.cells_j);
        const Vec3 c[4] = {g.point(i, j), g.point(i1, j), g.point(i1, j1), g.point(i, j1)};
        Poly p;
        p.depth = 0;
        for (int k = 0; k < 4; ++k) {
          double d;
          pr.screen(c[k], p.x[k], p.y[k], d);
          p.depth += 0.25 * d;
        }
        p.value = values[m.cell_index(i, j)];
        polys.push_back(p);
      }
  }
  std::stable_sort(polys.begin(), polys.end(),
                   [](const Poly& a, const Poly& b) { return a.depth < b.depth; });
  out << "<g stroke=\"#333\" stroke-width=\"0.3\" stroke-linejoin=\"round\">\n";
  for (const auto& p : polys) {
    out << "<polygon points=\"";
    for (int k = 0; k < 4; ++k) out << (k ? " " : "") << fixed(p.x[k]) << "," << fixed(p.y[k]);
    out << "\" fill=\"" << shade(p.value) << "\"/>\n";
  }
  out << "</g>\n";
  mark_cells(grids, metric, pr, out);
  legend(metric, range, stride, pr, width, height, out);
  out << "</svg>\n";
}

void histogram(const MetricStatistics& s, const std::vector<double>& values, std::ostream& out) {
  const double width = 220, height = 110, left = 8, bottom = 22, top = 16;
  const int bins = 24;
  out << "<svg class=\"hist\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width
      << "\" height=\"" << height << "\" viewBox=\"0 0 " << width << " " << height << "\">";
  out << "<text x=\"" << left << "\" y=\"11\" font-size=\"11\" font-weight=\"bold\">" << s.name
      << "</text>";
  std::vector<int> count(bins, 0);
  const double lo = s.min, hi = s.max;
  for (double v : values) {
    if (!is_usable_value(v)) continue;
    int b = hi > lo ? int((v - lo) / (hi - lo) * bins) : 0;
    count[std::clamp(b, 0, bins - 1)]++;
  }
  const int tallest = std::max(1, *std::max_element(count.begin(), count.end()));
  const double plot_w = width - 2 * left, plot_h = height - bottom - top;
  for (int b = 0; b < bins; ++b) {
    const double h = plot_h * count[b] / tallest;
    out << "<rect x=\"" << fixed(left + b * plot_w / bins) << "\" y=\"" << fixed(top + plot_h - h)
        << "\" width=\"" << fixed(plot_w / bins - 1) << "\" height=\"" << fixed(h)
        << "\" fill=\"#4a6fa5\"><title>" << count[b] << " cells</title></rect>";
  }
  out << "<line x1=\"" << left << "\" y1=\"" << top + plot_h << "\" x2=\"" << left + plot_w
      << "\" y2=\"" << top + plot_h << "\" stroke=\"#333\"/>";
  out << "<text x=\"" << left << "\" y=\"" << height - 8 << "\" font-size=\"10\">" << num(lo)
      << "</text><text x=\"" << left + plot_w << "\" y=\"" << height - 8
      << "\" font-size=\"10\" text-anchor=\"end\">" << num(hi) << "</text>";
  if (s.non_finite)
    out << "<text x=\"" << width / 2 << "\" y=\"" << height - 8
        << "\" font-size=\"10\" text-anchor=\"middle\" fill=\"#b00\">" << s.non_finite
        << " non-finite</text>";
  out << "</svg>\n";
}

void statistics_table(const GridQuality& q, std::ostream& out) {
  out << "<table><thead><tr><th>metric</th><th>min</th><th>p1</th><th>p5</th><th>p50</th>"
         "<th>p95</th><th>p99</th><th>max</th><th>mean</th><th>worst cells (i,j)</th></tr>"
         "</thead><tbody>\n";
  auto row = [&](const MetricStatistics& s) {
    out << "<tr><td>" << s.name << "</td><td>" << num(s.min) << "</td><td>" << num(s.p1)
        << "</td><td>" << num(s.p5) << "</td><td>" << num(s.p50) << "</td><td>" << num(s.p95)
        << "</td><td>" << num(s.p99) << "</td><td>" << num(s.max) << "</td><td>" << num(s.mean)
        << "</td><td>";
    for (size_t k = 0; k < s.worst.size() && k < 3; ++k)
      out << (k ? ", " : "") << "(" << s.worst[k].i << "," << s.worst[k].j << ") "
          << num(s.worst[k].value);
    out << "</td></tr>\n";
  };
  for (const auto& s : q.metrics) row(s);
  row(q.node_orthogonality);
  out << "</tbody></table>\n";
}

} // namespace

// The whole model in one view, its watertightness figures and its gates.
void model_section(const QualityReport& report, const MetricInfo& metric,
                   std::pair<double, double> range, std::ostream& out) {
  const ModelQuality& m = report.model;
  out << "<section class=\"grid\">\n<h2>Model " << xml_escaped(m.blocks_file) << "</h2>\n<p>"
      << m.blocks << " blocks, " << m.interface_nodes
      << " interface nodes, unmatched: <span class=\"" << (m.unmatched ? "fail" : "pass") << "\">"
      << m.unmatched << "</span> (largest gap " << num(m.max_gap)
      << "), undeclared free cell edges: <span class=\""
      << (m.undeclared_free_edges ? "fail" : "pass") << "\">" << m.undeclared_free_edges
      << "</span>, faces left out by the blocking: " << m.skipped_faces << "<br>max interface jump "
      << num(m.max_interface_jump) << ", max growth ratio " << num(m.max_growth_ratio) << "</p>\n";
  for (const auto& r : report.gates)
    if (r.grid == "model")
      out << "<div class=\"" << (r.passed ? "pass" : "fail") << "\">"
          << (r.passed ? "PASS " : "FAIL ") << xml_escaped(r.gate.text) << ": " << num(r.value)
          << "</div>\n";
  std::vector<const GridQuality*> grids;
  for (const GridQuality& q : report.grids) grids.push_back(&q);
  grid_view(grids, "model", metric, range, 940, 620, out);
  out << "</section>\n";
}

void write_html_report(const QualityReport& report, const std::string& color_by,
                       std::ostream& out) {
  const MetricInfo* metric = find_metric(color_by);
  if (!metric) throw_usage("--color-by '" + color_by + "': unknown metric");
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<link rel=\"icon\" href=\"data:,\">\n<title>surfgrid quality report</title>\n<style>\n"
         "body{font-family:sans-serif;margin:16px;color:#222;background:#fff}\n"
         ".grids{display:flex;flex-wrap:wrap;gap:18px;align-items:flex-start}\n"
         ".grid{border:1px solid #ccc;border-radius:6px;padding:10px;background:#fafafa}\n"
         ".grid h2{font-size:16px;margin:0 0 6px 0;word-break:break-all}\n"
         ".hists{display:flex;flex-wrap:wrap;max-width:470px}\n"
         "svg.view{background:#fff;border:1px solid #ddd}\n"
         "table{border-collapse:collapse;font-size:12px;margin:6px 0 18px 0}\n"
         "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}\n"
         "td:first-child,th:first-child{text-align:left}\n"
         ".fail{color:#b00;font-weight:bold}.pass{color:#070}\n"
         "</style>\n</head>\n<body>\n<h1>Grid quality</h1>\n";
  out << "<p>Cells coloured by <b>" << metric->name << "</b> (" << xml_escaped(metric->description)
      << "), blue good, red bad; black circles: its worst cells; magenta circles: folded cells. "
         "Orthographic view from azimuth/elevation (degrees, top right of each picture).</p>\n";
  const auto range = colour_range(report, *metric);
  if (report.has_model) model_section(report, *metric, range, out);
  out << "<div class=\"grids\">\n";
  static const char* main_metrics[] = {"scaled_jacobian",      "skew",
                                       "equiangle_skew",       "orthogonality",
                                       "aspect_ratio",         "area_ratio_i",
                                       "area_ratio_j",         "conformality_angle",
                                       "conformality_length",  "surface_distance_centre",
                                       "surface_distance_edge"};
  for (const auto& q : report.grids) {
    out << "<section class=\"grid\">\n<h2>" << xml_escaped(q.name) << "</h2>\n<p>" << q.ni
        << " &times; " << q.nj << " nodes, " << q.cells.cell_count() << " cells, units "
        << xml_escaped(q.units) << (q.periodic_i ? ", periodic in i" : "")
        << (q.periodic_j ? ", periodic in j" : "") << "<br>folded cells: <span class=\""
        << (q.cells.folded_cells.empty() ? "pass" : "fail") << "\">" << q.cells.folded_cells.size()
        << "</span>, degenerate cells: " << q.cells.degenerate_cells.size()
        << ", mean aspect ratio F: " << num(q.cells.mean_aspect_ratio) << "</p>\n";
    for (const auto& r : report.gates)
      if (r.grid == q.name)
        out << "<div class=\"" << (r.passed ? "pass" : "fail") << "\">"
            << (r.passed ? "PASS " : "FAIL ") << xml_escaped(r.gate.text) << ": " << num(r.value)
            << (r.passed ? "" : " (missed by " + num(r.margin) + ")") << xml_escaped(r.note)
            << "</div>\n";
    grid_view({&q}, q.name, *metric, range, 460, 360, out);
    out << "<div class=\"hists\">\n";
    for (const char* name : main_metrics) {
      const auto* s = q.find(name);
      const auto* info = find_metric(name);
      if (s && info) histogram(*s, q.cells.*info->field, out);
    }
    out << "</div>\n</section>\n";
  }
  out << "</div>\n";
  if (report.grids.size() > 1) {
    out << "<h2>Comparison</h2>\n<p>Worse-side statistic of each metric; differences to "
        << xml_escaped(report.grids[0].name)
        << ".</p>\n<table><thead><tr><th>metric</th><th>stat</th>";
    for (size_t k = 0; k < report.grids.size(); ++k) {
      out << "<th>" << xml_escaped(report.grids[k].name) << "</th>";
      if (k) out << "<th>difference</th>";
    }
    out << "</tr></thead><tbody>\n";
    for (const auto& info : metric_table()) {
      const auto* base = report.grids[0].find(info.name);
      if (!base) continue;
      auto side = [&](const MetricStatistics* s) -> double {
        if (!s) return NAN;
        if (info.worse == Worse::low) return s->min;
        if (info.worse == Worse::far_from_zero)
          return std::max(std::fabs(s->min), std::fabs(s->max));
        return s->max;
      };
      out << "<tr><td>" << info.name << "</td><td>" << worse_side_statistic(info) << "</td>";
      for (size_t k = 0; k < report.grids.size(); ++k) {
        const double v = side(report.grids[k].find(info.name));
        out << "<td>" << num(v) << "</td>";
        if (k) out << "<td>" << num(v - side(base), "%+.4g") << "</td>";
      }
      out << "</tr>\n";
    }
    out << "<tr><td>folded cells</td><td>count</td>";
    for (size_t k = 0; k < report.grids.size(); ++k) {
      out << "<td>" << report.grids[k].cells.folded_cells.size() << "</td>";
      if (k)
        out << "<td>"
            << long(report.grids[k].cells.folded_cells.size()) -
                   long(report.grids[0].cells.folded_cells.size())
            << "</td>";
    }
    out << "</tr>\n</tbody></table>\n";
  }
  for (const auto& q : report.grids) {
    out << "<h2>Statistics: " << xml_escaped(q.name) << "</h2>\n";
    statistics_table(q, out);
  }
  out << "<p>surfgrid sg-quality; metric definitions in docs/quality-report.md.</p>\n"
         "</body>\n</html>\n";
}

} // namespace sg::quality
