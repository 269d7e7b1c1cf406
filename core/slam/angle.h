#pragma once
// The filter's angles are normalised to (−π, π] by the tree's one wrap (common/angle.h).

#include "common/angle.h"

namespace cairn::slam {
using cairn::normaliseAngle;
}  // namespace cairn::slam
