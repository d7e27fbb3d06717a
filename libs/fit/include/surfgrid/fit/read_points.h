// read_points: the points sg-fit fits, from a text file (.xyz .txt .csv .pts), a PLY or OFF file
// (CGAL point-set I/O), an ordered text grid (--ordered NIxNJ), or a Plot3D surface grid
// (ni x nj x 1, one block; io/plot3d.h reads it in any layout).
//
// In: a path and ReadPointsOptions. Out: PointCloud, m points in model units (whatever the file
// holds; the tool's --units names them), and for structured input ni x nj with i fastest
// (points[i + ni*j]).
// Text format: one point per line, fields separated by blanks, tabs, commas or semicolons; blank
// lines and lines starting with '#' or '//' are skipped; in a .csv file a first line with no number
// in it is a header and skipped. The x, y, z fields are `columns` (0-based; the tool's --columns is
// 1-based); further fields are ignored.
// Plot3D: .p3d .x .g .grd .fmt, or .xyz when the file is binary or its first line is "ni nj 1"
// and the file holds exactly 3 + 3*ni*nj numbers (`format` forces either reading).
// Errors (sg::Error BadInput, exit 2): unreadable file; a line with a non-numeric field among the
// chosen columns or too few fields ("file: line N: ..."); NaN or Inf; no points; for --ordered, a
// point count other than ni*nj. Cost: one pass, std::from_chars, ~60 ns per number.
// See also: fit_surface.h (the entry), mesh_parameters.cpp (the CGAL reader for .ply/.off).
#pragma once

#include "surfgrid/core/vec3.h"

#include <array>
#include <string>
#include <vector>

namespace sg::fit {

struct PointCloud {
  std::vector<Vec3> points; // m points, model units
  int ni = 0, nj = 0;       // > 0 for structured input: points[i + ni*j]
  bool structured() const { return ni > 0 && nj > 0; }
};

enum class PointsFormat { Auto, Text, Plot3d };

struct ReadPointsOptions {
  PointsFormat format = PointsFormat::Auto; // Auto: by extension and content (see above)
  std::array<int, 3> columns{0, 1, 2};      // 0-based fields holding x, y, z (text files)
  int ordered_ni = 0, ordered_nj = 0;       // > 0: the file is an ordered ni x nj grid, i fastest
};

PointCloud read_points(const std::string& path, const ReadPointsOptions& options = {});

/// Parse text already in memory (`path` only names it in messages).
PointCloud parse_points_text(const std::string& text, const std::string& path,
                             const ReadPointsOptions& options = {});

/// PLY / OFF / other CGAL point-set formats by extension (implemented in mesh_parameters.cpp, the
/// one file that includes CGAL). Throws BadInput when CGAL cannot read the file.
std::vector<Vec3> read_points_cgal(const std::string& path);

} // namespace sg::fit
