#include "surfgrid/cad/write_sample_step.h"

#include "surfgrid/cad/export_step_iges.h"
#include "surfgrid/core/error.h"

namespace sg::cad {

void write_sample_step(const std::vector<nurbs::BSplineSurface>& surfaces,
                       const std::vector<std::string>& names, const std::string& path,
                       const std::string& unit) {
  if (!names.empty() && names.size() != surfaces.size())
    throw_bad_input(path, "",
                    std::to_string(names.size()) + " names for " + std::to_string(surfaces.size()) +
                        " surfaces");
  io::PatchFile file;
  file.units = unit;
  for (size_t i = 0; i < surfaces.size(); ++i) {
    nurbs::validate(surfaces[i], "surface " + std::to_string(i + 1));
    io::Patch& p = file.patches.emplace_back();
    p.id = int(i) + 1;
    p.name = names.empty() ? "" : names[i];
    p.surface = surfaces[i];
    p.u_min = p.surface.u_first();
    p.u_max = p.surface.u_last();
    p.v_min = p.surface.v_first();
    p.v_max = p.surface.v_last();
  }
  export_step_iges(file, path, CadFormat::step);
}

} // namespace sg::cad
