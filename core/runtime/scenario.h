#pragma once
// A simulated-team scenario (resources/scenarios/*.json): the world the robots drive in,
// each robot's start pose, noise seed, wheel error and waypoint tour, the true walls the
// map is judged against, and how long a run lasts. Used by the console's demo team and by
// `cairn run`. No widgets; pure data plus a parser whose errors name the file and field.
//
// Format (paths relative to the scenario file):
//   { "name": "thesis-office", "description": "…",
//     "world": "../maps/office_lines.xml",       // any world cairn-robot --world takes
//     "walls": "../maps/office_lines.xml",       // optional LINEMAP of the true walls;
//                                                // default: the world when it is a LINEMAP
//     "landmarks": "../maps/office_landmarks.txt", // optional: tags the range-bearing
//                                                // sensor sees ("ID X Y" lines, world frame)
//     "duration": 120,                           // seconds, optional (default 120)
//     "robots": [ { "id": 1, "start": [1.0, 6.0, 0.0],   // x, y [m], θ [rad]
//                   "seed": 11, "wheel_error": 0.002,     // optional
//                   "sensors": ["laser", "depth"],        // optional: cairn-robot --sensors
//                   "laser_mount": [0.2, 0.0, 5.0],       // optional, also "depth_mount" and
//                                                         // "landmark_mount": x, y [m], yaw [°]
//                   "link_delay": [50, 20],               // optional: latency ± jitter [ms]
//                   "clock_drift_ppm": 80,                // optional: its clock runs fast
//                   "vision": {"rate_hz": 5, "latency_s": 0.2,  // optional, with "vision" in
//                              "sigma_deg": 0.3, "bound_deg": 1,  // sensors: cairn-robot
//                              "dropout": 0.05},                  // --vision (each field optional)
//                   "tour": [[2.45, 6.0], [2.45, 10.0, 1.57], …] } ] }  // [x, y(, θ)]
// A waypoint without θ faces the next waypoint (the last one keeps the previous heading).

#include <QList>
#include <QString>
#include <QStringList>

#include "sim/sensors.h"

#include <Eigen/Core>

#include <optional>

namespace cairn::runtime {

struct ScenarioWaypoint {
  double x = 0.0, y = 0.0, theta = 0.0;  ///< world frame: metres, radians
  bool operator==(const ScenarioWaypoint &) const = default;
};

struct ScenarioRobot {
  int id = 0;
  double x = 0.0, y = 0.0, theta = 0.0;  ///< start pose in the world frame
  std::optional<quint64> seed;           ///< cairn-robot --seed (default: its id)
  std::optional<double> wheelError;      ///< cairn-robot --wheel-error
  QStringList sensors;                   ///< cairn-robot --sensors; empty = its default set
  /// Where the laser sits on the robot: x ahead, y left [m], yaw [rad] (JSON "laser_mount":
  /// [x, y, yaw in degrees]); the simulator scans from there and SLAM and the grid know it.
  std::optional<Eigen::Vector3d> laserMount;
  /// The same for the depth camera ("depth_mount"; its height is the simulator's 0.3 m) and
  /// the landmark reader ("landmark_mount").
  std::optional<Eigen::Vector3d> depthMount, landmarkMount;
  /// Its link's latency and jitter [ms] (JSON "link_delay": [ms, jitter]; cairn-robot
  /// --link-delay) and its clock's drift [ppm] ("clock_drift_ppm"; --clock-drift).
  std::optional<int> linkLatencyMs, linkJitterMs;
  std::optional<double> clockDriftPpm;
  /// The vision heading's frame rate, latency, error and dropout (JSON "vision"; cairn-robot
  /// --vision); unset: the simulator's defaults. Needs "vision" in sensors (`enabled` unused).
  std::optional<sim::VisionHeadingOptions> vision;
  QList<ScenarioWaypoint> tour;  ///< world frame; θ filled in
};

struct Scenario {
  QString path;  ///< the file it was read from (absolute)
  QString name;
  QString description;
  QString worldPath;      ///< absolute
  QString wallsPath;      ///< absolute LINEMAP of the true walls, or empty (no map error then)
  QString landmarksPath;  ///< absolute landmark file (cairn-robot --landmarks), or empty: none
  struct Landmark {
    int id = 0;
    double x = 0.0, y = 0.0;  ///< world frame, metres
  };
  QList<Landmark> landmarks;  ///< read from landmarksPath: the truth of the mapped points
  double duration = 120.0;
  QList<ScenarioRobot> robots;

  const ScenarioRobot *robot(int id) const;
};

/// The sensor names cairn-robot --sensors takes (firmware/host/sensor_set.c), in its order.
const QStringList &scenarioSensorNames();

/// Parses scenario JSON; relative paths are taken from `baseDir`. Errors read
/// "SOURCE: FIELD: what is wrong". Files named are checked to exist; waypoints and start
/// poses are checked to lie inside the world (World::contains: a line world has no walls
/// off its extent) and in its free space (robot radius `robotRadius`); the message names
/// the robot and the position.
std::optional<Scenario> parseScenario(const QByteArray &json, const QString &baseDir, const QString &sourceName, QString *error,
                                      double robotRadius = 0.2);
std::optional<Scenario> loadScenario(const QString &path, QString *error, double robotRadius = 0.2);

/// Where the shipped scenarios live: $CAIRN_SCENARIOS, else share/cairn/scenarios next to
/// the executable's prefix, else the source tree's resources/scenarios. Empty when none.
QString scenarioDirectory();
/// A scenario given by file name, or by the name of a shipped one ("thesis-office").
QString resolveScenarioPath(const QString &nameOrPath);

}  // namespace cairn::runtime
