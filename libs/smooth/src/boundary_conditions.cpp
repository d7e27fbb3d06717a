#include "surfgrid/smooth/boundary_conditions.h"

#include "surfgrid/core/error.h"

#include <cmath>
#include <sstream>

namespace sg::smooth {

const char* side_condition_name(SideCondition c) {
  switch (c) {
  case SideCondition::dirichlet:
    return "dirichlet";
  case SideCondition::orthogonal:
    return "orthogonal";
  case SideCondition::dirichlet_orthogonal:
    return "dirichlet-orthogonal";
  case SideCondition::periodic:
    return "periodic";
  case SideCondition::degenerate:
    return "degenerate";
  }
  return "?";
}

BoundaryConditions parse_boundary_conditions(const std::string& text) {
  BoundaryConditions bc{};
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw_usage("--bc: '" + item + "' is not SIDE=KIND (sides imin, imax, jmin, jmax, all)");
    const std::string side = item.substr(0, eq), kind = item.substr(eq + 1);
    SideBoundary b;
    if (kind == "dirichlet") {
      b.condition = SideCondition::dirichlet;
    } else if (kind == "orthogonal") {
      b.condition = SideCondition::orthogonal;
    } else if (kind.rfind("dirichlet-orthogonal:", 0) == 0) {
      b.condition = SideCondition::dirichlet_orthogonal;
      const std::string number = kind.substr(std::string("dirichlet-orthogonal:").size());
      size_t used = 0;
      try {
        b.spacing = std::stod(number, &used);
      } catch (...) {
        used = 0;
      }
      if (used != number.size() || number.empty() || !std::isfinite(b.spacing) || b.spacing <= 0)
        throw_usage("--bc: '" + item + "': the spacing must be a number > 0 (model units)");
    } else {
      throw_usage("--bc: '" + item +
                  "': unknown kind (dirichlet, orthogonal, dirichlet-orthogonal:SPACING)");
    }
    if (side == "all") {
      bc.fill(b);
    } else if (side == "imin") {
      bc[0] = b;
    } else if (side == "imax") {
      bc[1] = b;
    } else if (side == "jmin") {
      bc[2] = b;
    } else if (side == "jmax") {
      bc[3] = b;
    } else {
      throw_usage("--bc: '" + item + "': unknown side (imin, imax, jmin, jmax, all)");
    }
  }
  return bc;
}

} // namespace sg::smooth
