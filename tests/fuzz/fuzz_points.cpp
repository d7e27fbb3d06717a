// Fuzz fit::parse_points_text (sg-fit's text point files: .xyz .txt .csv, --columns, --ordered).
// The first byte picks the options (column order, ordered grid size), the rest is the file. An
// accepted cloud has at least one point, all finite, and for --ordered exactly ni*nj of them.
// read_points_cgal (PLY/OFF through CGAL) is not part of this build: a stub refuses it.
#include "fuzz_common.h"

#include "surfgrid/fit/read_points.h"

#include <cstdint>

namespace sg::fit {
std::vector<Vec3> read_points_cgal(const std::string& path) {
  throw Error(ErrorKind::BadInput, path, "", "CGAL formats are not in the fuzz build");
}
} // namespace sg::fit

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const uint8_t mode = data[0];
  sg::fit::ReadPointsOptions options;
  if (mode & 1) options.columns = {2, 0, 1};
  if (mode & 2) options.columns = {3, 4, 5};
  if (mode & 4) {
    options.ordered_ni = 2 + (mode >> 4 & 3);
    options.ordered_nj = 2 + (mode >> 6 & 3);
  }
  const char* name = (mode & 8) ? "fuzz.csv" : "fuzz.xyz";
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  sg::fit::PointCloud cloud;
  try {
    cloud = sg::fit::parse_points_text(text, name, options);
  } catch (const sg::Error& e) {
    sg::fuzz::check_refusal(e, name);
    return 0;
  }
  sg::fuzz::check(!cloud.points.empty(), "accepted a file with no points");
  for (const auto& p : cloud.points)
    sg::fuzz::check(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z),
                    "accepted a non-finite point");
  if (options.ordered_ni > 0)
    sg::fuzz::check(cloud.points.size() == size_t(options.ordered_ni) * options.ordered_nj &&
                        cloud.ni == options.ordered_ni && cloud.nj == options.ordered_nj,
                    "ordered cloud of the wrong size");
  return 0;
}
