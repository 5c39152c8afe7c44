// Degrees and radians: task files and outputs speak degrees, the code radians.
#pragma once

#include <numbers>

namespace synth {

inline constexpr double Degrees(double radians) { return radians * (180.0 / std::numbers::pi); }
inline constexpr double Radians(double degrees) { return degrees * (std::numbers::pi / 180.0); }

}  // namespace synth
