#include "surfgrid/core/units.h"

#include "surfgrid/core/error.h"

#include <map>

namespace sg {

double millimetres_per_unit(const std::string& unit) {
  static const std::map<std::string, double> units = {{"mm", 1.0},  {"cm", 10.0},  {"m", 1000.0},
                                                      {"in", 25.4}, {"ft", 304.8}, {"um", 1e-3}};
  const auto it = units.find(unit);
  if (it == units.end()) throw_usage("unknown unit '" + unit + "' (mm, cm, m, in, ft, um)");
  return it->second;
}

} // namespace sg
