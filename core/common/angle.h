#pragma once
// The one angle wrap of the tree. SPEC §7: angles are normalised to (−π, π]; headings that
// a protocol gives in [0, 2π) (USARSim's yaw) use angleInFullTurn; compass bearings
// (clockwise from north) convert here too.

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

/// A heading θ [rad, counter-clockwise from world +x = east] as a compass bearing
/// [degrees clockwise from north = world +y, in [0, 360)]: how the compass and the vision
/// heading reports give it.
inline double bearingDegreesOfHeading(double theta) {
  const double degrees = std::fmod(90.0 - theta * 180.0 / std::numbers::pi, 360.0);
  return degrees < 0 ? degrees + 360.0 : degrees;
}

/// The inverse: a compass bearing [degrees clockwise from north] as a heading θ [rad,
/// counter-clockwise from east, in (−π, π]].
inline double headingOfBearingDegrees(double degrees) { return normaliseAngle((90.0 - degrees) * std::numbers::pi / 180.0); }

}  // namespace cairn
