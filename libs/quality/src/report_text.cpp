#include "surfgrid/quality/report_text.h"

#include "surfgrid/quality/metric_table.h"
#include "surfgrid/quality/quality_gate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace sg::quality {

namespace {

std::string number(double x) {
  char buf[32];
  if (std::isnan(x)) return "-";
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

std::string cells_text(const std::vector<CellIndex>& cells, size_t limit = 8) {
  std::string s;
  for (size_t k = 0; k < cells.size() && k < limit; ++k)
    s += (k ? " (" : "(") + std::to_string(cells[k].i) + "," + std::to_string(cells[k].j) + ")";
  if (cells.size() > limit) s += " ...";
  return s;
}

void row(std::ostream& out, const MetricStatistics& s) {
  char buf[256];
  std::string worst = "-";
  if (!s.worst.empty())
    worst = "(" + std::to_string(s.worst[0].i) + "," + std::to_string(s.worst[0].j) + ") " +
            number(s.worst[0].value);
  std::snprintf(buf, sizeof buf, "%-24s %10s %10s %10s %10s %10s %10s %10s %10s  %s",
                s.name.c_str(), number(s.min).c_str(), number(s.p1).c_str(), number(s.p5).c_str(),
                number(s.p50).c_str(), number(s.p95).c_str(), number(s.p99).c_str(),
                number(s.max).c_str(), number(s.mean).c_str(), worst.c_str());
  out << buf;
  if (s.non_finite) out << "  [" << s.non_finite << " non-finite]";
  out << "\n";
}

double worse_side(const MetricStatistics& s, const MetricInfo& info) {
  if (info.worse == Worse::low) return s.min;
  if (info.worse == Worse::far_from_zero) return std::max(std::fabs(s.min), std::fabs(s.max));
  return s.max;
}

// The gates' results; only the failed ones when `failed_only`.
void write_gates(const QualityReport& report, std::ostream& out, bool failed_only) {
  for (const auto& r : report.gates) {
    if (failed_only && r.passed) continue;
    out << (r.passed ? "PASS " : "FAIL ") << r.gate.text << " on " << r.grid << ": ";
    if (std::isnan(r.value))
      out << r.note << "\n";
    else
      out << "value " << number(r.value) << (r.passed ? "" : ", missed by " + number(r.margin))
          << "\n";
  }
}

// One paragraph: does the model close up, and how does the spacing jump across interfaces.
void write_model(const QualityReport& report, std::ostream& out) {
  if (!report.has_model) return;
  const ModelQuality& m = report.model;
  out << "model " << m.blocks_file << ": " << m.blocks << " blocks, " << m.interface_nodes
      << " interface nodes, " << m.unmatched << " unmatched (largest gap " << number(m.max_gap)
      << ", " << number(m.max_gap_relative) << " of the model size), " << m.undeclared_free_edges
      << " undeclared free cell edges, " << m.open_by_omission << " open by omitted blocks, "
      << m.skipped_faces << " faces left out by the blocking\n"
      << "  max interface jump " << number(m.max_interface_jump)
      << (m.worst_interface.empty() ? "" : " (" + m.worst_interface + ")") << ", max growth ratio "
      << number(m.max_growth_ratio) << "\n";
}

} // namespace

const char* worse_side_statistic(const MetricInfo& metric) {
  if (metric.worse == Worse::low) return "min";
  if (metric.worse == Worse::far_from_zero) return "max|.|";
  return "max";
}

void write_text_report(const QualityReport& report, std::ostream& out) {
  for (const auto& g : report.grids) {
    out << "grid " << g.name << ": " << g.ni << " x " << g.nj << " nodes, " << g.cells.cell_count()
        << " cells, units " << g.units << (g.periodic_i ? ", periodic in i" : "")
        << (g.periodic_j ? ", periodic in j" : "") << "\n";
    out << "  folded cells: " << g.cells.folded_cells.size();
    if (!g.cells.folded_cells.empty()) out << "  " << cells_text(g.cells.folded_cells);
    out << "\n  degenerate cells: " << g.cells.degenerate_cells.size();
    if (!g.cells.degenerate_cells.empty()) out << "  " << cells_text(g.cells.degenerate_cells);
    out << "\n  mean aspect ratio F (2.3): " << number(g.cells.mean_aspect_ratio) << "\n";
    char head[256];
    std::snprintf(head, sizeof head, "%-24s %10s %10s %10s %10s %10s %10s %10s %10s  %s\n",
                  "metric", "min", "p1", "p5", "p50", "p95", "p99", "max", "mean",
                  "worst cell (i,j)");
    out << head;
    for (const auto& s : g.metrics) row(out, s);
    row(out, g.node_orthogonality);
    out << "\n";
  }
  if (report.grids.size() > 1) {
    out << "comparison (worse-side statistic; difference to " << report.grids[0].name << ")\n";
    char buf[512];
    std::snprintf(buf, sizeof buf, "%-24s %-7s", "metric", "stat");
    out << buf;
    for (size_t k = 0; k < report.grids.size(); ++k) {
      std::snprintf(buf, sizeof buf, " %12s", ("grid " + std::to_string(k + 1)).c_str());
      out << buf;
      if (k) {
        std::snprintf(buf, sizeof buf, " %12s", ("diff " + std::to_string(k + 1)).c_str());
        out << buf;
      }
    }
    out << "\n";
    for (const auto& info : metric_table()) {
      const auto* first = report.grids[0].find(info.name);
      if (!first) continue;
      std::snprintf(buf, sizeof buf, "%-24s %-7s", info.name.c_str(), worse_side_statistic(info));
      out << buf;
      const double base = worse_side(*first, info);
      for (size_t k = 0; k < report.grids.size(); ++k) {
        const auto* s = report.grids[k].find(info.name);
        const double v = s ? worse_side(*s, info) : NAN;
        std::snprintf(buf, sizeof buf, " %12s", number(v).c_str());
        out << buf;
        if (k) {
          std::snprintf(buf, sizeof buf, " %12s", number(v - base).c_str());
          out << buf;
        }
      }
      out << "\n";
    }
    for (size_t k = 0; k < report.grids.size(); ++k)
      out << "  grid " << k + 1 << " = " << report.grids[k].name << "\n";
    out << "\n";
  }
  write_model(report, out);
  write_gates(report, out, false);
}

void write_summary_report(const QualityReport& report, std::ostream& out) {
  size_t width = 4;
  for (const auto& g : report.grids) width = std::max(width, g.name.size());
  char buf[512];
  std::snprintf(buf, sizeof buf, "%-*s %11s %6s %6s %9s %9s %9s %9s %9s\n", int(width), "grid",
                "nodes", "folded", "degen", "min sJac", "max eqsk", "mean orth", "max orth",
                "max arat");
  out << buf;
  auto stat = [](const GridQuality& g, const char* metric, double MetricStatistics::*field) {
    const MetricStatistics* s = g.find(metric);
    return s ? (*s).*field : NAN;
  };
  for (const auto& g : report.grids) {
    const std::string nodes = std::to_string(g.ni) + "x" + std::to_string(g.nj);
    const double area_ratio = std::fmax(stat(g, "area_ratio_i", &MetricStatistics::max),
                                        stat(g, "area_ratio_j", &MetricStatistics::max));
    std::snprintf(buf, sizeof buf, "%-*s %11s %6zu %6zu %9s %9s %9s %9s %9s\n", int(width),
                  g.name.c_str(), nodes.c_str(), g.cells.folded_cells.size(),
                  g.cells.degenerate_cells.size(),
                  number(stat(g, "scaled_jacobian", &MetricStatistics::min)).c_str(),
                  number(stat(g, "equiangle_skew", &MetricStatistics::max)).c_str(),
                  number(stat(g, "orthogonality", &MetricStatistics::mean)).c_str(),
                  number(stat(g, "orthogonality", &MetricStatistics::max)).c_str(),
                  number(area_ratio).c_str());
    out << buf;
  }
  write_model(report, out);
  write_gates(report, out, true);
}

} // namespace sg::quality
