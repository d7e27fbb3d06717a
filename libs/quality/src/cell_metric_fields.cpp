#include "surfgrid/quality/cell_metric_fields.h"

#include "surfgrid/quality/cell_metrics.h"
#include "surfgrid/quality/metric_table.h"

namespace sg::quality {

std::vector<std::pair<std::string, std::vector<double>>> cell_metric_fields(const io::Grid& grid) {
  CellMetrics metrics = cell_metrics(grid);
  std::vector<std::pair<std::string, std::vector<double>>> fields;
  for (const auto& info : metric_table()) {
    auto& values = metrics.*info.field;
    if (!values.empty()) fields.emplace_back(info.name, std::move(values));
  }
  auto flags = [&](const std::vector<CellIndex>& cells) {
    std::vector<double> flag(metrics.cell_count(), 0.0);
    for (const auto& c : cells) flag[metrics.cell_index(c.i, c.j)] = 1.0;
    return flag;
  };
  fields.emplace_back("folded", flags(metrics.folded_cells));
  fields.emplace_back("degenerate", flags(metrics.degenerate_cells));
  return fields;
}

} // namespace sg::quality
