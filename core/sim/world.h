#pragma once
// World: the simulator's 2D environment (SPEC §10). Walls come either from an occupancy
// grid (occupied and unknown cells are solid; rays walk the cells with a DDA) or from
// wall segments (a line map; segments sit in a uniform bucket grid that rays walk).
// Frame: metres, x right, y up, the plan's bottom-left corner at the origin — the frame
// of resources/maps' grids. Line maps (image-centre frame) are shifted into it, so the
// grid, the YAML and the line map of one world give the same coordinates.
// Read-only after loading: any number of threads may cast rays at once.
#include "maps/map_result.h"
#include "maps/occupancy_grid.h"

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace cairn::maps {
class LineMap;
}

namespace cairn::sim {

template <class T>
using SimResult = maps::MapResult<T>;

struct Pose2D {
  double x = 0.0;      ///< metres
  double y = 0.0;      ///< metres
  double theta = 0.0;  ///< radians, CCW from +x
};

struct WallSegment {
  double ax = 0, ay = 0, bx = 0, by = 0;  ///< metres
};

/// A point feature seen by the landmark sensor (an RFID tag, a beacon).
struct Landmark {
  int id = 0;
  double x = 0.0, y = 0.0;  ///< metres
};

/// A disc where the compass is deflected (steel, cables) and the field scaled.
struct MagneticZone {
  double x = 0.0, y = 0.0, radius = 1.0;  ///< metres
  double deflectionDeg = 20.0;            ///< added to the heading at the centre, fading to 0 at the rim
  double fieldScale = 1.5;                ///< horizontal field multiplier at the centre
};

struct WallContact {
  double distance = std::numeric_limits<double>::infinity();  ///< metres; infinity: nothing near
  double direction = 0.0;                                     ///< world angle towards the wall
};

/// How a floor plan becomes a grid (core/maps' automatic grid), and how high walls are.
struct WorldLoadOptions {
  double planCmPerPixel = 2.0;  ///< plans: scale (resources/maps' office is 2 cm/px)
  double planCellCm = 10.0;     ///< plans: grid cell size
  double wallHeight = 2.5;      ///< metres, for the depth camera
};

class World {
 public:
  World() = default;
  /// By extension: .xml (MAPINFO grid or LINEMAP, told apart by the root element),
  /// .yaml/.yml (map_server), an image (.png .pgm .jpg .bmp .tif: floor plan through the
  /// automatic grid). Errors name the file and what is wrong with it.
  static SimResult<World> load(const std::string &path, const WorldLoadOptions &options = {});
  static World fromGrid(const maps::OccupancyGrid &grid);
  /// Shifted so the plan's bottom-left corner is the origin (see above).
  static World fromLineMap(const maps::LineMap &map);
  static World fromSegments(std::vector<WallSegment> walls);

  /// Distance along the ray to the first wall, or −1 when none lies within maxRange.
  /// A ray starting inside a wall returns 0.
  double castRay(double x, double y, double angle, double maxRange) const;
  /// The nearest wall within searchRadius (off-grid space counts as wall on grid worlds).
  WallContact nearestWall(double x, double y, double searchRadius) const;
  /// (x, y) lies within the world's extent (a line world's: its walls' box and a 1 m
  /// margin). Off it a line world has no walls at all, so isFree() alone says yes there.
  bool contains(double x, double y) const { return x >= minX_ && x <= maxX_ && y >= minY_ && y <= maxY_; }
  /// A disc of this radius at (x, y) touches no wall.
  bool isFree(double x, double y, double radius) const { return nearestWall(x, y, radius).distance >= radius; }
  /// A free pose near the world's centre for a robot of this radius (spiral search).
  std::optional<Pose2D> freePoseNearCentre(double radius) const;

  double minX() const { return minX_; }
  double minY() const { return minY_; }
  double maxX() const { return maxX_; }
  double maxY() const { return maxY_; }
  bool isGridWorld() const { return isGrid_; }
  std::size_t wallCount() const { return isGrid_ ? solidCells_ : walls_.size(); }
  double wallHeight() const { return wallHeight_; }
  void setWallHeight(double h) { wallHeight_ = h; }

  const std::vector<Landmark> &landmarks() const { return landmarks_; }
  void addLandmark(const Landmark &l) { landmarks_.push_back(l); }
  /// A landmark file (resources/maps/*_landmarks.txt): one "ID X Y" a line, the world
  /// frame in metres, IDs 1–65535 once each (the range_bearing report's barcode is a u16);
  /// '#' starts a comment. Errors name the file, the line and what is wrong.
  static SimResult<std::vector<Landmark>> loadLandmarks(const std::string &path);
  const std::vector<MagneticZone> &magneticZones() const { return zones_; }
  void addMagneticZone(const MagneticZone &z) { zones_.push_back(z); }
  /// Heading deflection (degrees) and horizontal field multiplier at (x, y).
  void magneticDisturbance(double x, double y, double *deflectionDeg, double *fieldScale) const;

 private:
  bool solid(int col, int row) const;
  double castGrid(double x, double y, double angle, double maxRange) const;
  double castSegments(double x, double y, double angle, double maxRange) const;
  void buildBuckets();

  bool isGrid_ = false;
  double minX_ = 0, minY_ = 0, maxX_ = 0, maxY_ = 0;
  double wallHeight_ = 2.5;
  // Grid worlds.
  int cols_ = 0, rows_ = 0;
  double cellW_ = 1.0, cellH_ = 1.0, originX_ = 0.0, originY_ = 0.0;
  std::vector<uint8_t> solid_;  ///< 1 = wall, row-major from the origin
  std::size_t solidCells_ = 0;
  // Segment worlds.
  std::vector<WallSegment> walls_;
  int bucketCols_ = 0, bucketRows_ = 0;
  double bucketSize_ = 1.0;
  std::vector<std::vector<uint32_t>> buckets_;  ///< wall indices per bucket

  std::vector<Landmark> landmarks_;
  std::vector<MagneticZone> zones_;
};

}  // namespace cairn::sim
