#include "surfgrid/fit/read_points.h"

#include "surfgrid/core/error.h"
#include "surfgrid/core/read_bytes.h"
#include "surfgrid/io/plot3d.h"

#include <algorithm>
#include <charconv> // std::from_chars for doubles
#include <cmath>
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

namespace {

// Is a .xyz file a Plot3D grid? Binary content, or an ASCII header "ni nj 1" followed by exactly
// 3*ni*nj numbers.
bool looks_like_plot3d(const std::string& text) {
  const size_t probe = std::min<size_t>(text.size(), 4096);
  for (size_t i = 0; i < probe; ++i) {
    const unsigned char c = text[i];
    if (c == 0 || (c < 32 && c != '\n' && c != '\r' && c != '\t')) return true;
  }
  std::istringstream in(text);
  std::string first;
  std::getline(in, first);
  std::istringstream header(first);
  long ni = 0, nj = 0, nk = 0;
  std::string extra;
  if (!(header >> ni >> nj >> nk) || (header >> extra) || nk != 1 || ni < 2 || nj < 2) return false;
  if (first.find('.') != std::string::npos || first.find('e') != std::string::npos) return false;
  size_t count = 0;
  bool in_number = false;
  for (size_t i = first.size(); i < text.size(); ++i) {
    const bool sep =
        text[i] == ' ' || text[i] == '\n' || text[i] == '\t' || text[i] == '\r' || text[i] == ',';
    if (!sep && !in_number) ++count;
    in_number = !sep;
  }
  return count == size_t(3 * ni * nj);
}

PointCloud plot3d_cloud(const std::string& path) {
  const io::Plot3dFile file = io::read_plot3d(path);
  if (file.blocks.size() != 1)
    throw_bad_input(path, "",
                    "a Plot3D file with " + std::to_string(file.blocks.size()) +
                        " blocks: sg-fit fits one surface block (split the file)");
  const io::Plot3dBlock& b = file.blocks[0];
  if (b.nk != 1 || b.ni < 2 || b.nj < 2)
    throw_bad_input(path, "block 1", "not a surface grid (need ni x nj x 1, ni, nj >= 2)");
  PointCloud cloud;
  cloud.ni = b.ni, cloud.nj = b.nj;
  cloud.points.resize(b.node_count());
  for (size_t k = 0; k < cloud.points.size(); ++k) {
    cloud.points[k] = {b.x[k], b.y[k], b.z[k]};
    if (!is_finite(cloud.points[k]))
      throw_bad_input(path, "node " + std::to_string(k + 1), "NaN or Inf coordinate");
  }
  return cloud;
}

} // namespace

PointCloud read_points(const std::string& path, const ReadPointsOptions& options) {
  const std::string ext = lower_extension(path);
  if (options.format == PointsFormat::Plot3d ||
      (options.format == PointsFormat::Auto &&
       (ext == "p3d" || ext == "x" || ext == "g" || ext == "grd" || ext == "fmt")))
    return plot3d_cloud(path);
  if (options.format != PointsFormat::Text && (ext == "ply" || ext == "off")) {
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
  const std::string text = read_file_bytes(path);
  if (options.format == PointsFormat::Auto && ext == "xyz" && looks_like_plot3d(text))
    return plot3d_cloud(path);
  return parse_points_text(text, path, options);
}

} // namespace sg::fit
