#pragma once
// The waypoint module run by the coordinator for a robot that has none of its own (a
// USARSim robot behind a `usarsim:` link, a custom robot that only takes velocities): its
// boot-up module mask lacks waypoint_navigation while its layout has the Velocity command.
// The tour controller hands such a robot's waypoint list (in its odometry frame, as it would
// upload it) and mode here instead of sending Waypoints and Mode packets; on each of the
// robot's DeadReckoningData reports the firmware's own three-phase controller
// (cr_waypoint_control, SPEC §9, with the module's default settings) turns the pose into a
// Velocity command, so tours, modes and teleop behave the same over every link. Progress is
// reported as the module's WaypointNavigationData would report it.
//
// The modes as the firmware has them: in manual mode nothing is sent (teleop drives); in
// semi-autonomous mode a Velocity command from anyone else (teleop) holds the controller
// off while it is fresh (the firmware's 1 s velocity timeout); switching to manual, and the
// end of the list, send one zero velocity. Thread affinity: the Coordinator's thread.

#include "runtime/scenario.h"
#include "runtime/waypoint_commands.h"

#include <QHash>
#include <QList>
#include <QObject>

namespace cairn {
class Coordinator;
struct DecodedReport;
}  // namespace cairn

namespace cairn::runtime {

/// What the module would report: WaypointNavigationData's fields.
struct CoordinatorNavigationState {
  ControlMode mode = ControlMode::Manual;
  int phase = 0;  ///< 0 idle, 1 turn to the goal, 2 drive, 3 turn to the heading
  int index = 0;  ///< the waypoint being approached; == count when done
  int count = 0;
  double distance = 0;  ///< [m] to the current waypoint
  long velocityCommands = 0;
};

class CoordinatorNavigation : public QObject {
  Q_OBJECT
 public:
  /// The most waypoints a list holds, as on the firmware (CR_MAX_WAYPOINTS).
  static int maxWaypoints();

  explicit CoordinatorNavigation(Coordinator *coordinator, QObject *parent = nullptr);

  /// Whether the coordinator steers the robot: it was heard, its boot-up module mask has no
  /// waypoint_navigation bit, and its layout can be sent a Velocity command.
  bool serves(int robot) const;
  /// The Waypoints command: replaces (append false) or extends the robot's list, in its
  /// odometry frame. Returns what was refused (the list would be too long), or empty.
  QString setWaypoints(int robot, const QList<ScenarioWaypoint> &list, bool append);
  /// The Mode command.
  void setMode(int robot, ControlMode mode);
  CoordinatorNavigationState state(int robot) const;

 signals:
  /// After every step that moved the index on, and on each new list: as the module's report.
  void progress(int robot, int index, int count, double receivedAtMs);

 private:
  struct Robot {
    QList<ScenarioWaypoint> list;
    CoordinatorNavigationState state;
    bool stopped = true;          ///< the last velocity sent was zero
    qint64 othersVelocityMs = 0;  ///< when someone else (teleop) last sent it a Velocity command
  };
  /// The firmware's velocity timeout: a command this old is no longer fresh.
  static constexpr qint64 kVelocityFreshMs = 1000;
  void onReport(const DecodedReport &report);
  void stop(int robot, Robot &r);
  QString sendVelocity(int robot, double v, double w);

  Coordinator *coordinator_;
  QHash<int, Robot> robots_;
  bool sending_ = false;  ///< inside our own sendVelocity: not someone else's command
};

}  // namespace cairn::runtime
