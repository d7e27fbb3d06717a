#include "surfgrid/quality/metric_table.h"

#include <cmath>
#include <limits>

namespace sg::quality {

const std::vector<MetricInfo>& metric_table() {
  static const std::vector<MetricInfo> table = {
      {"jacobian", "length^2", Worse::low, "verdict",
       "smallest signed corner area (Verdict quad Jacobian)", &CellMetrics::jacobian},
      {"scaled_jacobian", "", Worse::low, "verdict",
       "smallest corner area over its two edge lengths, in [-1,1], 1 best",
       &CellMetrics::scaled_jacobian},
      {"skew", "", Worse::high, "verdict", "|cos| of the angle between the principal axes, 0 best",
       &CellMetrics::skew},
      {"aspect_ratio", "", Worse::high, "verdict", "Verdict quad aspect ratio, 1 best",
       &CellMetrics::aspect_ratio},
      {"taper", "", Worse::high, "verdict",
       "cross derivative over the shorter principal axis, 0 best", &CellMetrics::taper},
      {"warpage", "", Worse::low, "verdict",
       "cube of the smallest cosine between opposite corner normals, 1 = planar",
       &CellMetrics::warpage},
      {"stretch", "", Worse::low, "verdict", "sqrt(2) shortest edge over longest diagonal, 1 best",
       &CellMetrics::stretch},
      {"condition", "", Worse::high, "verdict", "largest corner condition number, 1 best",
       &CellMetrics::condition},
      {"area", "length^2", Worse::low, "verdict", "signed cell area (Verdict quad area)",
       &CellMetrics::area},
      {"equiangle_skew", "", Worse::high, "cfd",
       "max((angle_max-90)/90, (90-angle_min)/90), 0 best", &CellMetrics::equiangle_skew},
      {"orthogonality", "deg", Worse::high, "cfd", "largest |corner angle - 90|",
       &CellMetrics::orthogonality},
      {"area_ratio_i", "", Worse::high, "cfd", "largest area ratio to the i neighbours, 1 best",
       &CellMetrics::area_ratio_i},
      {"area_ratio_j", "", Worse::high, "cfd", "largest area ratio to the j neighbours, 1 best",
       &CellMetrics::area_ratio_j},
      {"growth_ratio", "", Worse::high, "cfd",
       "largest size ratio to the neighbours along the grid lines (|s_xi| in i, |s_eta| in j), 1 "
       "best",
       &CellMetrics::growth_ratio},
      {"length_ratio", "", Worse::far_from_one, "cfd", "|s_xi| / |s_eta| at the cell centre",
       &CellMetrics::length_ratio},
      {"conformality_angle", "", Worse::far_from_zero, "paper",
       "s_xi.s_eta / (|s_xi||s_eta|), Eq. (2.2), 0 best", &CellMetrics::conformality_angle},
      {"conformality_length", "", Worse::high, "paper",
       "|F|s_xi| - |s_eta|| / |s_eta|, F the mean aspect ratio, Eq. (2.3), 0 best",
       &CellMetrics::conformality_length},
      {"param_jacobian", "param^2", Worse::low, "surface",
       "u_xi v_eta - u_eta v_xi at the cell centre; its sign marks folds in (u,v)",
       &CellMetrics::param_jacobian},
      {"surface_distance_centre", "length", Worse::high, "surface",
       "distance of the bilinear cell centre from the surface",
       &CellMetrics::surface_distance_centre},
      {"surface_distance_edge", "length", Worse::high, "surface",
       "largest distance of the 4 edge midpoints from the surface",
       &CellMetrics::surface_distance_edge},
  };
  return table;
}

const MetricInfo* find_metric(const std::string& name) {
  for (const auto& m : metric_table())
    if (m.name == name) return &m;
  return nullptr;
}

double badness(const MetricInfo& metric, double value) {
  switch (metric.worse) {
  case Worse::low:
    return -value;
  case Worse::high:
    return value;
  case Worse::far_from_zero:
    return std::fabs(value);
  case Worse::far_from_one:
    return value > 0 ? std::fabs(std::log(value)) : std::numeric_limits<double>::infinity();
  }
  return value;
}

const char* worse_name(Worse worse) {
  switch (worse) {
  case Worse::low:
    return "low";
  case Worse::high:
    return "high";
  case Worse::far_from_zero:
    return "far_from_zero";
  case Worse::far_from_one:
    return "far_from_one";
  }
  return "high";
}

} // namespace sg::quality
