#pragma once
// Angle helpers shared by every model. SPEC §7: angles are always normalised to (−π, π].

#include <cmath>
#include <numbers>

namespace cairn::slam {

/// Wraps an angle into (−π, π].
inline double normaliseAngle(double a)
{
    constexpr double twoPi = 2.0 * std::numbers::pi;
    a = std::fmod(a, twoPi);
    if (a <= -std::numbers::pi)
        a += twoPi;
    else if (a > std::numbers::pi)
        a -= twoPi;
    return a;
}

} // namespace cairn::slam
