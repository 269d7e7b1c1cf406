#pragma once
// The one sender of waypoint tours and control modes to the team's robots: the console's
// Waypoints tab and map editor, the scenario tours of the window and of `cairn run`, and
// later the control center's missions all go through it.
//
// Tours are given in the world frame. The firmware's waypoint controller steers by dead
// reckoning, which drifts with every systematic wheel error; so the controller keeps each
// robot's map→odometry correction C = S ⊕ D⁻¹ (the odometry frame's pose in the world: SLAM
// pose S ⊖ the dead-reckoning pose D it was estimated from; the start pose until SLAM has
// estimated it) and sends the waypoints as C⁻¹ ⊕ waypoint. When C moves the robot's
// corrected pose by more than correctionDistance / correctionAngle from the C the robot's
// list was made with, the tour's remaining waypoints are uploaded again (a new Waypoints list
// replaces the firmware's), at most once per correctionInterval. Which waypoint the robot is
// on comes from its WaypointNavigationData reports (index into the list last uploaded;
// reports until that upload's Ack belong to the old list).
//
// A robot that restarts (a BootUp with a new boot count) or falls silent (the Coordinator's
// robotSilent) while it drives a tour has the tour interrupted: tourInterrupted with the
// waypoint it had reached, and the robot is told to stop (Mode manual, then Velocity 0).
// Nothing of the tour is sent again by itself: a restarted robot has lost its waypoint list
// and started its dead reckoning anew, so the rest of the tour in the old odometry frame
// would send it to the wrong places; a silent one may be stalled, or beyond its radio.
// Reports after the interruption do not move the tour on; a new tour (sendTour, setTour)
// replaces it. The firmware itself boots into manual mode with an empty list.
//
// A bumper contact on the tour (an Error report bumper_contact) stops the robot in the
// firmware, which then holds its navigation while the bumper is pressed: the robot is
// backed off (Mode manual, Velocity −backOffSpeed for backOffSeconds, Velocity 0) and the
// rest of its tour sent again with the autonomous mode. A robot left against a wall would
// otherwise wait there for good.
//
// A robot without a waypoint module of its own (CoordinatorNavigation::serves) is given its
// list and mode by the coordinator's stand-in for that module instead of packets; it holds
// them at once (no Acks to wait for) and reports its progress as the module would.
//
// Commands are found by name in the robot's layout (Waypoints, Mode, Ack): no packet number
// is written here. Thread affinity: the Coordinator's thread.

#include "runtime/coordinator_navigation.h"
#include "runtime/scenario.h"
#include "runtime/waypoint_commands.h"

#include <QHash>
#include <QList>
#include <QObject>
#include <QString>

#include <Eigen/Core>

#include <optional>

namespace cairn {
class Coordinator;
struct DecodedReport;
}  // namespace cairn

namespace cairn::runtime {

struct TourControllerOptions {
  bool poseCorrection = true;        ///< false: tours stay in the odometry frame of the start pose
  double correctionDistance = 0.05;  ///< [m] re-send when the correction moves the robot this much …
  double correctionAngle = 2.0 * 3.14159265358979323846 / 180.0;  ///< [rad] … or turns it this much
  double correctionInterval = 1.0;                                ///< [s] between two uploads of one robot at least
  /// A robot whose bumper stopped it on its tour (the firmware then holds its navigation
  /// while the bumper is pressed) backs off at this speed for backOffSeconds, then drives
  /// the rest of its tour again; 0: it waits for the operator.
  double backOffSpeed = 0.1;    ///< [m/s]
  double backOffSeconds = 1.5;  ///< [s]: 15 cm at 0.1 m/s, clear of the firmware's 25 cm stop distance once turned
};

/// How far a robot is along its tour; a plain copy.
struct TourProgress {
  int waypoints = 0;  ///< in the tour (world frame)
  int reached = 0;    ///< waypoints the robot reported done
  int uploads = 0;    ///< Waypoints lists sent (the first one included)
  int listStart = 0;  ///< tour index of the robot's list[0] (a re-sent rest starts later)
  bool finished = false;
  bool interrupted = false;  ///< stopped by a restart or a silence of the robot (tourInterrupted); not re-sent
  int backOffs = 0;          ///< bumper contacts backed off from
  /// Sent, not finished, not interrupted: the robot is meant to be driving it.
  bool running() const { return waypoints > 0 && !finished && !interrupted && reached < waypoints; }
};

class TourController : public QObject {
  Q_OBJECT
 public:
  TourController(Coordinator *coordinator, TourControllerOptions options, QObject *parent = nullptr);

  /// Times are seconds since this epoch time [ms] (the runtime's time 0).
  void setTimeOrigin(qint64 epochMs) { originMs_ = epochMs; }
  /// The robot's start pose in the world: its correction C until SLAM estimates one.
  void setStartPose(int robot, const Eigen::Vector3d &pose) { startPoses_.insert(robot, pose); }
  /// The robot's latest raw dead-reckoning pose (its odometry frame).
  void setDeadReckoning(int robot, const Eigen::Vector3d &pose) { lastDeadReckoning_.insert(robot, pose); }
  /// SLAM's correction C for the robot; re-sends the rest of its tour when C moved enough.
  void setCorrection(int robot, const Eigen::Vector3d &correction);

  /// A scenario tour: sent with the autonomous mode when the robot is heard (at once if it is).
  void setTour(int robot, const QList<ScenarioWaypoint> &tour);
  /// The operator's tour (world frame), sent now without changing the mode (an empty tour
  /// clears the robot's list). Returns what failed, empty when every packet went out.
  QString sendTour(int robot, const QList<ScenarioWaypoint> &tour);
  /// Sends the Mode command. Returns what failed, empty when it went out.
  QString sendMode(int robot, ControlMode mode);
  /// No more commands from here on (the runtime shuts down).
  void stop() { stopped_ = true; }

  /// C: SLAM's map→odometry correction, or the start pose before SLAM has one.
  std::optional<Eigen::Vector3d> odometryCorrection(int robot) const;
  /// The last dead-reckoning pose fed (odometry frame).
  std::optional<Eigen::Vector3d> deadReckoning(int robot) const {
    const auto dr = lastDeadReckoning_.constFind(robot);
    return dr == lastDeadReckoning_.constEnd() ? std::nullopt : std::optional<Eigen::Vector3d>(*dr);
  }
  /// The last dead-reckoning pose put into the world frame by C, and by the start pose only
  /// (what the robot would believe without correction).
  std::optional<Eigen::Vector3d> correctedPose(int robot) const;
  std::optional<Eigen::Vector3d> uncorrectedPose(int robot) const;
  TourProgress tourProgress(int robot) const;
  /// Robots SLAM has given a correction.
  QList<int> correctedRobots() const { return correction_.keys(); }
  /// The coordinator's waypoint module for robots without one.
  const CoordinatorNavigation &coordinatorNavigation() const { return navigation_; }

 signals:
  /// A scenario tour went out with the autonomous mode.
  void tourSent(int robot, int waypoints);
  /// Every Waypoints packet of the last upload was acknowledged: the robot holds the list.
  void tourHeld(int robot, int waypoints);
  void modeTaken(int robot);
  /// The robot answered `command` ("Waypoints", "Mode") with a non-zero status.
  void commandRefused(int robot, const QString &command, const QString &statusName);
  /// The robot reported waypoint `index` of its tour (world-frame numbering) done at `time`.
  void waypointReached(int robot, int index, double time);
  /// The remaining waypoints went out again, moved by a changed correction.
  void tourResent(int robot, int remaining);
  /// The robot restarted or fell silent while driving: the tour is stopped after `reached`
  /// waypoints and the robot told to stop; `reason` says what happened, for people.
  void tourInterrupted(int robot, int reached, const QString &reason);
  /// The robot's bumper stopped it on its tour; it backs off, then its tour goes on.
  void backingOff(int robot);
  void problem(const QString &message);

 private:
  struct Tour {
    QList<ScenarioWaypoint> waypoints;  ///< world frame
    int first = 0;                      ///< tour index of the robot's list[0]
    int reached = 0;                    ///< tour waypoints done
    int uploads = 0;
    int acksPending = 0;                                   ///< Waypoints packets of the last upload not acknowledged yet
    int uploadedCount = 0;                                 ///< length of the list last uploaded
    double sentAt = -1e9;                                  ///< [s] of the last upload
    Eigen::Vector3d correction = Eigen::Vector3d::Zero();  ///< C the last upload was made with
    bool finished = false;
    bool interrupted = false;
    bool backingOff = false;
    int backOffs = 0;
  };

  void onRobotHeard(int robot);
  /// Stops the tour being driven (not a finished one) and the robot; `what` ends up in the reason.
  void interrupt(int robot, const QString &what);
  void onAck(int robot, int command, int status);
  void onNavigationReport(const DecodedReport &report);
  /// A bumper contact on the tour: back off, then the rest of the tour again.
  void onErrorReport(const DecodedReport &report);
  /// The robot's list index and length at `receivedAtMs`, from its module or the stand-in.
  void onNavigationProgress(int robot, int index, int count, qint64 receivedAtMs);
  /// The correction a new upload uses: C, or the start pose alone without pose correction.
  Eigen::Vector3d uploadCorrection(int robot) const;
  /// Uploads tour[reached…] in the odometry frame of `correction`; what failed, or empty.
  QString uploadWaypoints(int robot, const Eigen::Vector3d &correction);
  void resendIfCorrectionMoved(int robot);
  /// The name of the robot's command packet numbered `type` ("" when unknown).
  QString commandName(int robot, int type) const;
  QString ackStatusName(int robot, int status) const;
  double now() const;

  Coordinator *coordinator_;
  TourControllerOptions options_;
  qint64 originMs_ = 0;
  bool stopped_ = false;
  QHash<int, Eigen::Vector3d> startPoses_;
  QHash<int, QList<ScenarioWaypoint>> waiting_;    ///< scenario tours of robots not heard yet
  QHash<int, Tour> driving_;                       ///< tours sent, by robot
  QHash<int, Eigen::Vector3d> correction_;         ///< C per robot, once SLAM has estimated it
  QHash<int, Eigen::Vector3d> lastDeadReckoning_;  ///< raw, odometry frame
  CoordinatorNavigation navigation_;
};

}  // namespace cairn::runtime
