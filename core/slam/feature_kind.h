#pragma once
// The feature kinds of the state vector (SPEC §7) and their parameter counts.

#include <string_view>

namespace cairn::slam {

enum class FeatureKind {
  Point,  ///< (x, y), range-bearing landmark with an optional signature
  Line,   ///< (ρ, α) in Hessian normal form, ρ ≥ 0, with segment end points outside the state
  Plane,  ///< (ρ, θ, φ): θ azimuth of the normal, φ its angle from z
};

constexpr int featureDimension(FeatureKind kind) { return kind == FeatureKind::Plane ? 3 : 2; }

constexpr std::string_view featureKindName(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::Point: return "point";
    case FeatureKind::Line: return "line";
    case FeatureKind::Plane: return "plane";
  }
  return "unknown";
}

}  // namespace cairn::slam
