#pragma once
// Plain value types of the 3D view: what the console hands to the scene builder besides
// the SLAM snapshot and the laser scans. No VTK, no Qt, so app/ and tests can fill them.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace cairn::view3d {

struct Rgb {
  double r = 1.0;  ///< 0…1
  double g = 1.0;
  double b = 1.0;
};

/// How range data (scan points, scan walls) are coloured.
enum class ColourMode {
  ByRobot,   ///< one colour per robot (robotColour)
  ByHeight,  ///< a blue→red ramp over SceneOptions::heightRange
  BySensor,  ///< one colour per sensor id
};

/// The default models in resources/models/.
enum class RobotModelKind {
  WheeledIndoor,   ///< wheeled_indoor.obj, TOM3D-like
  TrackedOutdoor,  ///< tracked_outdoor.ply, MERLIN-like
};

/// A sensor on a robot (SPEC §5: x y z roll pitch yaw on the robot), drawn as a small frame.
struct SensorMount {
  int sensor = 0;  ///< id used by addLaserScan and BySensor
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d(0, 0, 0.3);  ///< metres, robot frame
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();          ///< roll, pitch, yaw in radians
};

/// The occupancy grid drawn as the floor.
struct FloorGrid {
  int width = 0;           ///< cells along x
  int height = 0;          ///< cells along y
  double cellSize = 0.05;  ///< metres
  double originX = 0.0;    ///< world x of the outer corner of cell (0, 0)
  double originY = 0.0;
  std::vector<int8_t> cells;  ///< row-major, row 0 at originY; -1 unknown, 0 free … 100 occupied
};

/// A planned path of a robot: waypoints in the world frame, drawn as markers joined by a line.
struct RobotPath {
  std::vector<Eigen::Vector2d> waypoints;
};

/// Options of the scene, with defaults that suit an indoor team.
struct SceneOptions {
  double wallHeight = 1.2;          ///< metres, walls raised from scans and line features
  double wallJoinDistance = 0.20;   ///< metres: neighbouring returns farther apart stay unjoined …
  double wallJoinBeamFactor = 2.0;  ///< … unless closer than this many beam spacings at their range
  double wallCell = 0.05;           ///< metres: a wall piece is added only where none is yet; 0 keeps all
  double maxRange = 30.0;           ///< metres: longer returns are dropped (no-return values)
  double laserHeight = 0.3;         ///< metres, sensor height when a robot has no mount for the sensor
  int chunkPoints = 65536;          ///< points per geometry chunk (one GPU buffer, sealed when full)
  double pointSize = 2.0;           ///< pixels
  /// Metres: a scan point is drawn only when no point is drawn yet in its voxel of this
  /// size; the others are kept (exported) but not drawn. A software renderer pays per
  /// point drawn, and a wall seen a thousand times needs its points drawn once. 0 draws all.
  double pointVoxel = 0.05;
  double planeExtent = 2.0;   ///< metres, side of the square drawn for a plane feature
  double ellipseSigma = 2.0;  ///< covariance ellipses at this many standard deviations
  int ellipseSegments = 32;
  double trajectoryStep = 0.02;                             ///< metres a robot moves before its trajectory gets a point
  Eigen::Vector2d heightRange = Eigen::Vector2d(0.0, 1.2);  ///< metres, ByHeight ramp
  Rgb background{0.11, 0.12, 0.14};
  Rgb featureColour{0.80, 0.80, 0.74};  ///< SLAM line walls and planes
};

/// Distinct colours for robots by id (a fixed palette, so a robot keeps its colour).
Rgb robotColour(int robot);
/// Distinct colours for sensors by id.
Rgb sensorColour(int sensor);

}  // namespace cairn::view3d
