#pragma once
// The team robots in the database (issue 6, the robot wizard): a robot's row in robots,
// its sensors with mount poses, its protocol layout and the team_robots row that gives
// it a radio ID and a link. Each save is one transaction: all of it or nothing.
// Thread affinity: the thread of its connection.

#include "fleet/robot_definition.h"
#include "store/store_connection.h"

#include <QList>

#include <optional>

namespace cairn {

class RobotCatalog {
 public:
  explicit RobotCatalog(StoreConnection &connection) : connection_(connection) {}

  /// The robot with that radio ID, or nullopt (error set when the query failed).
  std::optional<RobotDefinition> teamRobot(int networkId, QString *error = nullptr);
  /// Every team robot, by ID.
  QList<RobotDefinition> teamRobots(QString *error = nullptr);
  /// Adds the stored IDs and every robot name to `roster`; returns an error message.
  QString fillRoster(TeamRoster *roster);
  /// Stores `robot`; `replacing` is the ID it had when edited (0: a new robot). A layout
  /// stored before under the same name and version must be the same layout. Returns the
  /// robots.id of the robot.
  IdResult saveTeamRobot(const RobotDefinition &robot, int replacing, double nowS);

 private:
  StoreConnection &connection_;
};

}  // namespace cairn
