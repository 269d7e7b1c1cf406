#pragma once
// The one angle wrap of the tree. SPEC §7: angles are normalised to (−π, π]; headings that
// a protocol gives in [0, 2π) (USARSim's yaw) use angleInFullTurn.

#include <cmath>
#include <numbers>

namespace cairn {

/// Wraps an angle [rad] into (−π, π].
inline double normaliseAngle(double a) {
  constexpr double twoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a, twoPi);
  if (a <= -std::numbers::pi)
    a += twoPi;
  else if (a > std::numbers::pi)
    a -= twoPi;
  return a;
}

/// Wraps an angle [rad] into [0, 2π).
inline double angleInFullTurn(double a) {
  constexpr double twoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a, twoPi);
  return a < 0 ? a + twoPi : a;
}

}  // namespace cairn
