// Mathematical constants, defined once (C++17 has no std::numbers, and M_PI is not standard C++).
#pragma once

namespace sg {

inline constexpr double kPi = 3.14159265358979323846;

} // namespace sg
