#include "surfgrid/smooth/boundary_conditions.h"

#include "surfgrid/io/block_grids.h"

#include "surfgrid/core/error.h"

#include <cmath>
#include <sstream>

namespace sg::smooth {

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
    if (side == "shared")
      throw_usage("--bc: '" + item +
                  "': sides shared with another block are held, or float along their CAD edge "
                  "with shared=floating and --blocks MODEL.blocks.json and every block's grid");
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
      continue;
    }
    int k = 0;
    while (k < 4 && side != io::side_name(io::Side(k))) ++k;
    if (k == 4) throw_usage("--bc: '" + item + "': unknown side (imin, imax, jmin, jmax, all)");
    bc[k] = b;
  }
  return bc;
}

std::vector<io::Side> hold_shared_sides(const io::Grid& grid, BoundaryConditions& conditions) {
  std::vector<io::Side> held;
  for (int s = 0; s < 4; ++s)
    if (!grid.sides[size_t(s)].shared.empty() &&
        conditions[size_t(s)].condition == SideCondition::orthogonal) {
      conditions[size_t(s)].condition = SideCondition::dirichlet;
      held.push_back(io::Side(s));
    }
  return held;
}

bool take_shared_floating(std::string& text) {
  std::stringstream items(text);
  std::string item, rest;
  bool found = false;
  while (std::getline(items, item, ','))
    if (item == "shared=floating")
      found = true;
    else
      rest += (rest.empty() ? "" : ",") + item;
  text = rest;
  return found;
}

void keep_shared_nodes(const io::Grid& input, io::Grid& output) {
  for (int s = 0; s < 4; ++s)
    for (const auto& [first, last] : input.sides[size_t(s)].shared)
      for (int k = first; k <= last; ++k) {
        const auto ij = io::side_node(input, io::Side(s), k);
        const int n = input.index(ij[0], ij[1]);
        output.u[size_t(n)] = input.u[size_t(n)], output.v[size_t(n)] = input.v[size_t(n)];
        output.x[size_t(n)] = input.x[size_t(n)], output.y[size_t(n)] = input.y[size_t(n)];
        output.z[size_t(n)] = input.z[size_t(n)];
      }
}

bool all_sides_held(const BoundaryConditions& conditions) {
  for (const SideBoundary& side : conditions)
    if (side.condition == SideCondition::orthogonal ||
        side.condition == SideCondition::dirichlet_orthogonal)
      return false;
  return true;
}

} // namespace sg::smooth
