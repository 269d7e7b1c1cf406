#pragma once
// Lost-robot recovery (RecoveryOptions): when every measurement of a robot near a mapped
// feature fails the gate for a while, the robot has drifted outside its covariance; process
// noise added to its pose block lets the map re-capture it. While a robot is suspect (half
// way to lost) its tentative features are not validated.

#include "slam/ekf_slam_options.h"
#include "slam/ekf_state.h"
#include "slam/internal/association.h"
#include "slam/internal/feature_record.h"

namespace cairn::slam::internal {

/// Measurements of the scan that matched nothing although a mapped feature was near.
int nearRejections(const ScanAssociation &a);

/// Counts a scan with no match towards "lost"; true when the robot is lost (enough
/// rejections over at least minSecondsLost) and this is the scan's first attempt, i.e. its
/// pose should be widened and the scan associated again.
bool countTowardsLost(RobotRecord &robot, const ScanAssociation &a, double time, int attempt, const RecoveryOptions &options);

/// Adds the recovery noise to the robot's pose block and restarts its count.
void widenPose(EkfState &state, RobotRecord &robot, const RecoveryOptions &options);

/// A robot half way to lost: its new features wait.
bool robotIsSuspect(const RobotRecord &robot, const RecoveryOptions &options);

}  // namespace cairn::slam::internal
