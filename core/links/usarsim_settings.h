#pragma once
// What a USARSim link (usarsim_link_worker.h) needs beyond host and port: the robots it
// spawns on the Gamebots server and the geometry that turns Cairn's (v, ω) commands into
// DRIVE wheel spins. Parsed from the query of "usarsim:HOST:PORT?robots=…".

#include <QList>
#include <QString>

#include <optional>

namespace cairn {

struct UsarsimRobot {
  quint8 id = 1;                 ///< the Cairn robot ID its reports carry (1..253)
  double x = 0, y = 0, yaw = 0;  ///< INIT Location and Rotation yaw (metres, radians)
};

struct UsarsimSettings {
  QList<UsarsimRobot> robots;
  QString robotClass = QStringLiteral("USARBot.P2AT");  ///< INIT {ClassName …}
  double wheelBase = 0.35;                              ///< metres: v_R,L = v ± ω b/2
  double wheelRadius = 0.05;                            ///< metres: DRIVE takes wheel spin in rad/s
  double laserMaxRange = 20.0;    ///< a range at or beyond this is "no return" (USARSim reports the maximum)
  double infraredMaxRange = 1.5;  ///< the same for SEN {Type IR} (the built-in server's default ring)
  int velocityTimeoutMs = 1000;   ///< as the firmware: a velocity not refreshed in time stops the robot

  /// Query "robots=1@1,6,0;2@19,6,3.14&class=USARBot.P2AT&wheelbase=0.35&wheelradius=0.05&maxrange=20&irrange=1.5".
  static std::optional<UsarsimSettings> fromQuery(const QString &query, QString *error);
  QString query() const;
};

}  // namespace cairn
