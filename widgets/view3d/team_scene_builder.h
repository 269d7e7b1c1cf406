#pragma once
// Builds the team's 3D scene in a vtkRenderer, online and incrementally: every laser scan
// appends points and wall pieces to growing chunks (never a rebuild per frame); a SLAM
// snapshot moves the robots and redraws the features (a few hundred, rewritten in place).
// Plain VTK, no Qt: the widget renders it, tests render it in an offscreen window.
// Thread affinity: the thread that renders the renderer (the GUI thread). Feed it copies
// (LaserScan, SlamSnapshot are values) handed over from the workers.

#include "widgets/view3d/chunked_geometry.h"
#include "widgets/view3d/scene_types.h"

#include "protocol/laser_scan_assembler.h"
#include "slam/slam_snapshot.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkPlaneSource.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTexture.h>
#include <vtkTransform.h>
#include <vtkUnsignedCharArray.h>

#include <Eigen/Core>

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

namespace cairn::view3d {

/// Layers that can be shown or hidden.
enum class SceneLayer {
  ScanPoints,
  ScanWalls,
  Features,
  Floor,
  Trajectories,
  Covariances,
  Paths,
  Robots,
  SensorFrames,
  Sightings,
};

/// Every layer, in the order the Layers menu lists them.
inline constexpr SceneLayer kSceneLayers[] = {
    SceneLayer::Robots,       SceneLayer::ScanPoints, SceneLayer::ScanWalls, SceneLayer::Features, SceneLayer::Covariances,
    SceneLayer::Trajectories, SceneLayer::Sightings,  SceneLayer::Paths,     SceneLayer::Floor,    SceneLayer::SensorFrames};
/// "Laser returns", "SLAM features", …: the layer's name for people.
std::string sceneLayerName(SceneLayer layer);

enum class LegendSymbol { Patch, Line };
/// One row of the legend: what a colour means in the scene as drawn now.
struct LegendEntry {
  std::string label;
  Rgb colour;
  LegendSymbol symbol = LegendSymbol::Patch;
  SceneLayer layer = SceneLayer::Robots;
  bool operator==(const LegendEntry &o) const {
    return label == o.label && colour.r == o.colour.r && colour.g == o.colour.g && colour.b == o.colour.b && symbol == o.symbol &&
           layer == o.layer;
  }
};

struct SceneStatistics {
  long scans = 0;                 ///< laser scans added
  long scanPoints = 0;            ///< returns kept as points (drawn or not)
  long pointsDrawn = 0;           ///< of which drawn: the first in their voxel (SceneOptions::pointVoxel)
  long wallQuads = 0;             ///< wall pieces shown
  long wallQuadsSkipped = 0;      ///< wall pieces not added: that part of the wall was there already
  long droppedReturns = 0;        ///< NaN, non-positive or beyond maxRange
  std::size_t chunks = 0;         ///< geometry chunks (actors) of scan data
  std::size_t geometryBytes = 0;  ///< allocated by the chunks' arrays
  int lineFeatures = 0;
  int planeFeatures = 0;
  int pointFeatures = 0;
  int sightingsDrawn = 0;  ///< robot-to-robot observations drawn from the last snapshot
  long floorCells = 0;     ///< cells of the floor grid shown (0: none)
  long floorOccupied = 0;  ///< of which occupied
};

class TeamSceneBuilder {
 public:
  explicit TeamSceneBuilder(vtkRenderer *renderer, SceneOptions options = {});
  ~TeamSceneBuilder();
  TeamSceneBuilder(const TeamSceneBuilder &) = delete;
  TeamSceneBuilder &operator=(const TeamSceneBuilder &) = delete;

  const SceneOptions &options() const { return options_; }
  vtkRenderer *renderer() const { return renderer_; }

  // --- Robots ---------------------------------------------------------------------------
  /// Draws the robot with a default model (every robot starts with the wheeled one).
  void setRobotModel(int robot, RobotModelKind kind);
  /// Draws the robot with a model file (OBJ, STL, PLY); false and a reason when unreadable,
  /// and the robot keeps its model.
  bool setRobotModelFile(int robot, const std::string &path, std::string *error = nullptr);
  /// Where the default models are looked for (defaultModelDirectories() unless set).
  void setModelDirectories(std::vector<std::string> directories);
  /// The sensors on the robot, drawn as frames; a scan of sensor s is placed by mount s.
  void setSensorMounts(int robot, std::vector<SensorMount> mounts);
  /// The robot's current pose (x, y, θ); the trajectory grows when it has moved.
  void setRobotPose(int robot, const Eigen::Vector3d &pose);
  /// … and its covariance (x, y, θ), drawn as an ellipse and a heading wedge.
  void setRobotPose(int robot, const Eigen::Vector3d &pose, const Eigen::Matrix3d &covariance);
  std::optional<Eigen::Vector3d> robotPose(int robot) const;
  std::vector<int> robots() const;
  Rgb colourOf(int robot) const;
  void setRobotColour(int robot, const Rgb &colour);

  // --- Data -----------------------------------------------------------------------------
  /// Appends a scan taken at `poseAtScan` (world x, y, θ of the robot): one point per
  /// return, and wall pieces between neighbouring returns. Returns the points added.
  int addLaserScan(const LaserScan &scan, const Eigen::Vector3d &poseAtScan, int sensor = 0);
  /// Appends points already in the world frame (a depth cloud placed by its robot's pose
  /// and mount), in the robot's colour; thinned by the point voxel like scan points.
  /// Returns the points drawn.
  int addPoints(int robot, const std::vector<Eigen::Vector3f> &worldPoints, int sensor = 0);
  /// Moves the robots to the snapshot's poses and redraws the features: line features as
  /// walls, planes as squares with their boundaries, points as markers; covariances; the
  /// robot-to-robot sightings it lists as lines from the observer to the robot it saw.
  void applySnapshot(const slam::SlamSnapshot &snapshot);
  /// The occupancy grid as the floor (replaces the previous one).
  void setFloor(const FloorGrid &grid);
  /// A robot's planned path (replaces the previous one; empty hides it).
  void setPath(int robot, const RobotPath &path);

  // --- Appearance -----------------------------------------------------------------------
  void setColourMode(ColourMode mode);
  ColourMode colourMode() const { return colourMode_; }
  /// Changes the height of all walls, those drawn already included (scaled, not rebuilt).
  void setWallHeight(double metres);
  void setLayerVisible(SceneLayer layer, bool visible);
  bool layerVisible(SceneLayer layer) const;

  // --- Queries --------------------------------------------------------------------------
  /// The robot under a display position (VTK display coordinates: pixels, origin bottom
  /// left), or −1. A hit on a model wins; otherwise the nearest robot within `radius` px.
  int robotAt(double displayX, double displayY, double radius = 20.0) const;
  SceneStatistics statistics() const;
  /// World bounds of the map geometry (scans, features, floor; robots included), or
  /// nothing when the scene is empty.
  std::optional<std::array<double, 6>> bounds() const;
  /// The accumulated map geometry in the world frame: scan points and walls (with an "rgb"
  /// colour array), line-feature walls, plane squares, trajectories.
  vtkSmartPointer<vtkPolyData> accumulatedGeometry() const;
  /// Writes accumulatedGeometry() by the suffix: .ply (with colours), .stl (triangles
  /// only), .obj. False and a reason on failure.
  bool exportMesh(const std::string &path, std::string *error = nullptr) const;
  /// The actor of a robot's model (tests and picking).
  vtkActor *robotActor(int robot) const;
  /// The robot's marker: a pin in its colour above the walls, so it is found among the
  /// point clouds from any angle (part of the Robots layer).
  vtkActor *robotMarker(int robot) const;
  /// What each colour means in the scene as drawn now: the robots, the scans' colouring,
  /// the features, ellipses, paths and floor present, of the layers shown.
  std::vector<LegendEntry> legend() const;

 private:
  struct Robot;
  /// A small polydata that is rewritten whole when it changes (features, ellipses, paths).
  struct Overlay {
    vtkSmartPointer<vtkPoints> points;
    vtkSmartPointer<vtkCellArray> verts, lines, polys;
    vtkSmartPointer<vtkPolyData> data;
    vtkSmartPointer<vtkActor> actor;
    void reset();
    vtkIdType add(const Eigen::Vector3d &p);
    void commit();
  };

  Robot &robot(int id);
  Overlay makeOverlay(const Rgb &colour, double lineWidth, bool lit);
  void applyColouring(Robot &robot);
  void updateRobotCovariance(Robot &robot);
  void addWallPiece(Robot &robot, const Eigen::Vector3f &a, const Eigen::Vector3f &b, std::uint8_t sensor);
  void loadModel(Robot &robot);
  /// Moves the floor to the end of the renderer's actors: drawn last, its fragments under
  /// the map are rejected by the depth test. Drawn first, Mesa's llvmpipe renders points
  /// over it ten times slower (130 ms instead of 13 ms a frame with 500 000 points).
  void keepFloorLast();

  vtkRenderer *renderer_;
  SceneOptions options_;
  ColourMode colourMode_ = ColourMode::ByRobot;
  std::vector<std::string> modelDirectories_;
  std::map<std::string, vtkSmartPointer<vtkPolyData>> modelCache_;
  std::map<int, std::unique_ptr<Robot>> robots_;
  std::map<SceneLayer, bool> visible_;
  double wallScale_ = 1.0;
  /// Cells (options_.wallCell) already covered by a wall piece, shared by the team: a
  /// wall seen again is not drawn again, so the walls grow with the area, not with time.
  std::unordered_set<std::uint64_t> wallCells_;
  /// Voxels (options_.pointVoxel) that have a drawn point, shared by the team.
  std::unordered_set<std::uint64_t> pointVoxels_;
  vtkSmartPointer<vtkLookupTable> heightLut_;
  vtkSmartPointer<vtkLookupTable> sensorLut_;

  Overlay featureWalls_, featurePlanes_, featureOutlines_, featurePoints_, featureCovariances_, sightings_;
  vtkSmartPointer<vtkImageData> floorImage_;
  vtkSmartPointer<vtkTexture> floorTexture_;
  vtkSmartPointer<vtkPlaneSource> floorPlane_;
  vtkSmartPointer<vtkActor> floorActor_;
  SceneStatistics stats_;
};

}  // namespace cairn::view3d
