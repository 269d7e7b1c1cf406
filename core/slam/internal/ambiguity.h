#pragma once
// Ambiguity handling of unknown association (nearest neighbour and JCBB): a sighting that
// fits two features standing apart about equally well says nothing about which one it saw.
// Taken anyway, the wrong one turns the robot (MRCLAM: a robot that has just spun round sees
// a tube whose bearing fits landmarks 1 m apart, and one wrong pick turned it by 0.3 rad and
// lost it). Features close together (a cluster fused into one feature, a wall in pieces) are
// no such risk.

#include "slam/ekf_slam_options.h"
#include "slam/internal/association.h"
#include "slam/internal/feature_map.h"

namespace cairn::slam::internal {

/// Marks `ambiguous` every measurement whose second-best candidates within
/// AssociationOptions::ambiguityMargin include a feature farther than ambiguityDistance from
/// the best one, and clears its candidates (it is not lost either: it fits too much, not too
/// little). Candidates must be sorted best first.
void dropAmbiguous(FeatureMap &map, const AssociationOptions &options, ScanAssociation &a);

}  // namespace cairn::slam::internal
