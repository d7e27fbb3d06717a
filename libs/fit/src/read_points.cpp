#include "surfgrid/fit/read_points.h"

#include "surfgrid/core/error.h"

#include <algorithm>
#include <charconv> // std::from_chars for doubles
#include <cmath>
#include <fstream>
#include <sstream>

namespace sg::fit {
namespace {

std::string lower_extension(const std::string& path) {
  auto dot = path.find_last_of('.');
  auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r';
}

} // namespace

PointCloud parse_points_text(const std::string& text, const std::string& path,
                             const ReadPointsOptions& options) {
  PointCloud cloud;
  const bool csv = lower_extension(path) == "csv";
  const int needed = 1 + std::max({options.columns[0], options.columns[1], options.columns[2]});
  std::vector<std::pair<const char*, const char*>> fields;
  size_t pos = 0;
  long line_number = 0;
  bool seen_data_line = false;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const char* b = text.data() + pos;
    const char* e = text.data() + end;
    pos = end + 1;
    ++line_number;
    fields.clear();
    const char* c = b;
    while (c < e) {
      while (c < e && is_separator(*c)) ++c;
      if (c >= e) break;
      const char* f = c;
      while (c < e && !is_separator(*c)) ++c;
      fields.emplace_back(f, c);
    }
    if (fields.empty()) continue;
    if (*fields[0].first == '#' || (fields[0].second - fields[0].first >= 2 &&
                                    fields[0].first[0] == '/' && fields[0].first[1] == '/'))
      continue;
    const std::string place = "line " + std::to_string(line_number);
    if (int(fields.size()) < needed)
      throw_bad_input(path, place,
                      std::to_string(fields.size()) + " field(s), need at least " +
                          std::to_string(needed) + " (x y z)");
    double xyz[3];
    bool numeric = true;
    for (int k = 0; k < 3 && numeric; ++k) {
      auto [fb, fe] = fields[options.columns[k]];
      if (*fb == '+') ++fb; // from_chars does not take a leading '+'
      auto result = std::from_chars(fb, fe, xyz[k]);
      if (result.ec != std::errc() || result.ptr != fe) numeric = false;
    }
    if (!numeric) {
      if (csv && !seen_data_line) { // a header line of column names
        seen_data_line = true;
        continue;
      }
      throw_bad_input(path, place, "not a number in the x y z columns");
    }
    seen_data_line = true;
    if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
      throw_bad_input(path, place, "NaN or Inf coordinate");
    cloud.points.push_back({xyz[0], xyz[1], xyz[2]});
  }
  if (cloud.points.empty()) throw_bad_input(path, "", "no points");
  if (options.ordered_ni > 0 || options.ordered_nj > 0) {
    const long expect = long(options.ordered_ni) * options.ordered_nj;
    if (options.ordered_ni < 2 || options.ordered_nj < 2)
      throw_bad_input(path, "", "an ordered grid needs at least 2x2 points");
    if (long(cloud.points.size()) != expect)
      throw_bad_input(path, "",
                      "ordered grid " + std::to_string(options.ordered_ni) + "x" +
                          std::to_string(options.ordered_nj) + " needs " + std::to_string(expect) +
                          " points, the file has " + std::to_string(cloud.points.size()));
    cloud.ni = options.ordered_ni;
    cloud.nj = options.ordered_nj;
  }
  return cloud;
}

PointCloud read_points(const std::string& path, const ReadPointsOptions& options) {
  const std::string ext = lower_extension(path);
  if (ext == "ply" || ext == "off") {
    PointCloud cloud;
    cloud.points = read_points_cgal(path);
    for (size_t k = 0; k < cloud.points.size(); ++k)
      if (!is_finite(cloud.points[k]))
        throw_bad_input(path, "point " + std::to_string(k), "NaN or Inf coordinate");
    if (cloud.points.empty()) throw_bad_input(path, "", "no points");
    if (options.ordered_ni > 0) {
      if (long(cloud.points.size()) != long(options.ordered_ni) * options.ordered_nj)
        throw_bad_input(path, "", "point count does not match --ordered");
      cloud.ni = options.ordered_ni;
      cloud.nj = options.ordered_nj;
    }
    return cloud;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_bad_input(path, "", "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_points_text(text.str(), path, options);
}

} // namespace sg::fit
