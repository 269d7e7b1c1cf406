#include "slam/internal/lost_robot_recovery.h"

#include <Eigen/Core>

namespace cairn::slam::internal {

int nearRejections(const ScanAssociation &a) {
  int count = 0;
  for (size_t i = 0; i < a.size(); ++i)
    if (a.choice[i] < 0 && a.near[i]) ++count;
  return count;
}

bool countTowardsLost(RobotRecord &robot, const ScanAssociation &a, double time, int attempt, const RecoveryOptions &ro) {
  const bool anyMatch = a.anyMatch();
  const int rejections = nearRejections(a);
  if (anyMatch || rejections == 0 || !ro.enabled) return false;
  // Every measurement near a mapped feature failed: count towards "lost".
  if (robot.rejectedInARow == 0) robot.firstRejected = time;
  robot.rejectedInARow += rejections;
  return !(attempt > 0 || robot.rejectedInARow < ro.rejectedInARow || time - robot.lastAccepted < ro.minSecondsLost);
}

void widenPose(EkfState &state, RobotRecord &robot, const RecoveryOptions &ro) {
  Eigen::MatrixXd Q = Eigen::Matrix3d::Zero();
  Q.diagonal() << ro.positionSigma * ro.positionSigma, ro.positionSigma * ro.positionSigma, ro.headingSigma * ro.headingSigma;
  state.addToDiagonalBlock(robot.offset, Q);
  robot.rejectedInARow = 0;
}

bool robotIsSuspect(const RobotRecord &robot, const RecoveryOptions &ro) {
  return ro.enabled && robot.rejectedInARow * 2 >= ro.rejectedInARow;
}

}  // namespace cairn::slam::internal
