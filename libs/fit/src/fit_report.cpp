#include "surfgrid/fit/fit_report.h"

#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/sha256.h"
#include "surfgrid/core/tool_main.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace sg::fit {

io::PatchFile fit_patch_file(const FitResult& result, const std::string& source_path,
                             const std::string& units) {
  io::PatchFile file;
  file.units = units;
  if (!source_path.empty()) {
    const auto slash = source_path.find_last_of('/');
    file.source_file = slash == std::string::npos ? source_path : source_path.substr(slash + 1);
    file.source_sha256 = sha256_file(source_path);
  }
  file.generator = std::string("sg-fit ") + version_string();
  io::Patch patch;
  patch.id = 1;
  patch.name = "least-squares fit of " + (file.source_file.empty() ? "points" : file.source_file);
  patch.source_type = "fit";
  patch.surface = result.surface;
  patch.u_min = 0, patch.u_max = 1, patch.v_min = 0, patch.v_max = 1;
  file.patches.push_back(std::move(patch));
  return file;
}

void write_residuals_csv(const std::string& path, const PointCloud& cloud,
                         const FitResult& result) {
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        out << "index,x,y,z,u,v,distance,signed_distance,weight\n";
        char line[512];
        const auto& r = result.closest;
        for (size_t k = 0; k < cloud.points.size(); ++k) {
          const Vec3& p = cloud.points[k];
          const double sd = r.signed_distance.empty() ? r.distance[k] : r.signed_distance[k];
          const double w = result.weights.empty() ? 1.0 : result.weights[k];
          std::snprintf(line, sizeof line, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                        k + 1, p.x, p.y, p.z, r.parameters.u[k], r.parameters.v[k], r.distance[k],
                        sd, w);
          out << line;
        }
      },
      false);
}

namespace {
nlohmann::json stats_json(const ErrorStats& s, double size) {
  return {{"rms", s.rms},
          {"max", s.max},
          {"mean", s.mean},
          {"p95", s.p95},
          {"rms_relative", size > 0 ? s.rms / size : 0.0},
          {"max_relative", size > 0 ? s.max / size : 0.0}};
}
} // namespace

std::string fit_summary_json(const FitResult& result, size_t point_count) {
  const auto& s = result.surface;
  nlohmann::json j = {
      {"points", point_count},
      {"degree", {s.degree_u, s.degree_v}},
      {"poles", {s.poles_u, s.poles_v}},
      {"parametrization", result.parametrization},
      {"knots", result.knot_placement},
      {"lambda", result.lambda},
      {"lambda_rule", result.lambda_auto ? "gcv" : "given"},
      {"corrections", result.corrections},
      {"correction", result.smooth_correction ? "smoothed" : "feet"},
      {"robust_rounds", result.robust_rounds},
      {"robust_scale", result.robust_scale},
      {"refinements", result.refinements},
      {"size", result.size},
      {"before", stats_json(result.before, result.size)},
      {"after", stats_json(result.after, result.size)},
  };
  if (result.lambda_auto) j["gcv"] = result.gcv;
  return j.dump(2);
}

} // namespace sg::fit
