// Length units of patch and grid files (DESIGN.md "Files"), one list for every tool.
#pragma once

#include <string>

namespace sg {

/// Millimetres per `unit` (mm 1, cm 10, m 1000, in 25.4, ft 304.8, um 0.001); throws
/// sg::Error(Usage) for an unknown unit name, listing the known ones.
double millimetres_per_unit(const std::string& unit);

} // namespace sg
