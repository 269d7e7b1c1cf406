#include "widgets/view3d/team_scene_builder.h"

#include "widgets/view3d/covariance_geometry.h"
#include "widgets/view3d/robot_models.h"

#include <vtkAppendPolyData.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkConeSource.h>
#include <vtkLineSource.h>
#include <vtkOBJWriter.h>
#include <vtkPLYWriter.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkSTLWriter.h>
#include <vtkTriangleFilter.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>

namespace cairn::view3d {

namespace {

constexpr double TrajectoryZ = 0.02;  ///< lines on the floor sit a little above it
constexpr double CovarianceZ = 0.03;
constexpr double PathZ = 0.04;
constexpr double FloorZ = -0.005;
constexpr double FrameLength = 0.15;
constexpr double HeadingWedgeLength = 0.6;
// The robot's pin: a downward cone above the default wall height, on a stem down to the
// robot: seen over the walls from any angle, small beside a room.
constexpr double MarkerTipZ = 1.5;
constexpr double MarkerConeHeight = 0.5;
constexpr double MarkerConeRadius = 0.25;

const Rgb PlaneColour{0.55, 0.72, 0.92};
const Rgb CovarianceColour{0.96, 0.80, 0.22};
const Rgb PointFeatureColour{0.96, 0.96, 0.96};
const Rgb SightingColour{0.30, 0.95, 0.95};
constexpr double SightingZ = 1.0;  ///< between the robots' stems, above most walls' tops
const Rgb FloorFree{0.86, 0.86, 0.83};
const Rgb FloorOccupied{0.20, 0.20, 0.23};
const Rgb FloorUnknown{0.42, 0.44, 0.48};
// A sensor frame's x, y and z axes.
const unsigned char SensorAxisColour[3][3] = {{230, 40, 40}, {40, 210, 40}, {50, 90, 240}};

unsigned char byte(double v) { return static_cast<unsigned char>(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5); }

std::uint64_t voxelKey(const Eigen::Vector3f &p, double voxel) {
  const auto index = [voxel](float v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / voxel)) + (1LL << 20)) & 0x1fffffULL;
  };
  return (index(p.x()) << 42) | (index(p.y()) << 21) | index(p.z());
}

std::uint64_t cellKey(double x, double y, double cell) {
  const auto ix = static_cast<std::int64_t>(std::floor(x / cell));
  const auto iy = static_cast<std::int64_t>(std::floor(y / cell));
  return (static_cast<std::uint64_t>(ix + (1LL << 31)) << 32) | static_cast<std::uint64_t>((iy + (1LL << 31)) & 0xffffffffULL);
}

Eigen::Matrix3d rotationRpy(const Eigen::Vector3d &rpy) {
  return (Eigen::AngleAxisd(rpy(2), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy(1), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy(0), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

void unlit(vtkActor *actor) {
  actor->GetProperty()->SetAmbient(1.0);
  actor->GetProperty()->SetDiffuse(0.0);
  actor->GetProperty()->SetSpecular(0.0);
  actor->GetProperty()->LightingOff();
}

/// Copies an overlay's polydata with one "rgb" colour for export.
vtkSmartPointer<vtkPolyData> colouredCopy(vtkPolyData *data, const Rgb &colour) {
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->ShallowCopy(data);
  auto rgb = vtkSmartPointer<vtkUnsignedCharArray>::New();
  rgb->SetName("rgb");
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(data->GetNumberOfPoints());
  const unsigned char c[3] = {byte(colour.r), byte(colour.g), byte(colour.b)};
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i) rgb->SetTypedTuple(i, c);
  copy->GetPointData()->Initialize();
  copy->GetCellData()->Initialize();
  copy->GetPointData()->AddArray(rgb);
  return copy;
}

}  // namespace

Rgb robotColour(int robot) {
  static const Rgb palette[] = {
      {0.90, 0.25, 0.20},  // red
      {0.20, 0.55, 0.95},  // blue
      {0.25, 0.80, 0.30},  // green
      {0.98, 0.62, 0.10},  // orange
      {0.70, 0.35, 0.90},  // purple
      {0.10, 0.80, 0.80},  // cyan
      {0.95, 0.45, 0.70},  // pink
      {0.75, 0.75, 0.25},  // olive
  };
  const int n = static_cast<int>(std::size(palette));
  return palette[((robot - 1) % n + n) % n];
}

Rgb sensorColour(int sensor) {
  static const Rgb palette[] = {
      {0.95, 0.95, 0.30}, {0.30, 0.95, 0.95}, {0.95, 0.30, 0.95}, {0.40, 0.95, 0.40},
      {0.95, 0.55, 0.25}, {0.45, 0.55, 0.95}, {0.95, 0.35, 0.40}, {0.80, 0.80, 0.80},
  };
  const int n = static_cast<int>(std::size(palette));
  return palette[(sensor % n + n) % n];
}

// --- Overlay ------------------------------------------------------------------------------

void TeamSceneBuilder::Overlay::reset() {
  points->Reset();  // keeps the allocation: a redraw of the same size allocates nothing
  verts->Reset();
  lines->Reset();
  polys->Reset();
}

vtkIdType TeamSceneBuilder::Overlay::add(const Eigen::Vector3d &p) { return points->InsertNextPoint(p.x(), p.y(), p.z()); }

void TeamSceneBuilder::Overlay::commit() {
  points->Modified();
  verts->Modified();
  lines->Modified();
  polys->Modified();
  data->Modified();
}

TeamSceneBuilder::Overlay TeamSceneBuilder::makeOverlay(const Rgb &colour, double lineWidth, bool lit) {
  Overlay o;
  o.points = vtkSmartPointer<vtkPoints>::New();
  o.points->SetDataTypeToFloat();
  o.verts = vtkSmartPointer<vtkCellArray>::New();
  o.lines = vtkSmartPointer<vtkCellArray>::New();
  o.polys = vtkSmartPointer<vtkCellArray>::New();
  o.data = vtkSmartPointer<vtkPolyData>::New();
  o.data->SetPoints(o.points);
  o.data->SetVerts(o.verts);
  o.data->SetLines(o.lines);
  o.data->SetPolys(o.polys);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(o.data);
  mapper->StaticOn();
  mapper->ScalarVisibilityOff();
  o.actor = vtkSmartPointer<vtkActor>::New();
  o.actor->SetMapper(mapper);
  o.actor->GetProperty()->SetColor(colour.r, colour.g, colour.b);
  o.actor->GetProperty()->SetLineWidth(static_cast<float>(lineWidth));
  if (lit) {
    o.actor->GetProperty()->SetAmbient(0.35);
    o.actor->GetProperty()->SetDiffuse(0.65);
  } else {
    unlit(o.actor);
  }
  renderer_->AddActor(o.actor);
  keepFloorLast();
  return o;
}

void TeamSceneBuilder::keepFloorLast() {
  if (!floorActor_) return;
  renderer_->RemoveActor(floorActor_);
  renderer_->AddActor(floorActor_);
}

// --- Robot --------------------------------------------------------------------------------

struct TeamSceneBuilder::Robot {
  int id = 0;
  Rgb colour;
  RobotModelKind kind = RobotModelKind::WheeledIndoor;
  std::string modelPath;  ///< empty: the default model of `kind`
  vtkSmartPointer<vtkTransform> transform;
  vtkSmartPointer<vtkPolyDataMapper> modelMapper;
  vtkSmartPointer<vtkActor> model;
  vtkSmartPointer<vtkActor> marker;
  vtkSmartPointer<vtkPolyData> frames;
  vtkSmartPointer<vtkActor> framesActor;
  Overlay covariance;
  Overlay path;
  std::unique_ptr<ChunkedGeometry> points, walls, trajectory;
  /// Points not drawn (their voxel has one), kept for the export, in fixed blocks so
  /// memory grows by whole blocks, linearly.
  struct Kept {
    float xyz[3];
    std::uint8_t sensor;
  };
  std::vector<std::vector<Kept>> kept;
  void keep(const Eigen::Vector3f &p, std::uint8_t sensor) {
    constexpr std::size_t Block = 65536;
    if (kept.empty() || kept.back().size() == Block) {
      kept.emplace_back();
      kept.back().reserve(Block);
    }
    kept.back().push_back({{p.x(), p.y(), p.z()}, sensor});
  }
  std::vector<SensorMount> mounts;
  std::optional<Eigen::Vector3d> pose;
  std::optional<Eigen::Matrix3d> poseCovariance;
  std::optional<Eigen::Vector3f> lastTrajectoryPoint;
};

TeamSceneBuilder::TeamSceneBuilder(vtkRenderer *renderer, SceneOptions options)
    : renderer_(renderer), options_(std::move(options)), modelDirectories_(defaultModelDirectories()) {
  renderer_->SetBackground(options_.background.r, options_.background.g, options_.background.b);
  // The renderer's own headlight only: several lights cost every lit fragment one
  // lighting pass each, and walls are most of the fragments (llvmpipe, 500 000 points
  // and 34 000 wall pieces: 52 ms a frame with a light kit, 23 ms with the headlight).

  heightLut_ = vtkSmartPointer<vtkLookupTable>::New();
  heightLut_->SetHueRange(0.66, 0.0);  // blue (low) → red (high)
  heightLut_->SetTableRange(options_.heightRange(0), options_.heightRange(1));
  heightLut_->SetVectorModeToComponent();
  heightLut_->SetVectorComponent(2);
  heightLut_->Build();

  sensorLut_ = vtkSmartPointer<vtkLookupTable>::New();
  sensorLut_->SetNumberOfTableValues(8);
  sensorLut_->SetTableRange(0, 7);
  for (int i = 0; i < 8; ++i) {
    const Rgb c = sensorColour(i);
    sensorLut_->SetTableValue(i, c.r, c.g, c.b, 1.0);
  }

  featureWalls_ = makeOverlay(options_.featureColour, 1.0, true);
  // A SLAM wall stands where the scans' wall is: see-through, and drawn in front of it.
  featureWalls_.actor->GetProperty()->SetOpacity(0.35);
  featureWalls_.actor->GetMapper()->SetRelativeCoincidentTopologyPolygonOffsetParameters(-2, -2);
  featurePlanes_ = makeOverlay(PlaneColour, 1.0, true);
  featurePlanes_.actor->GetProperty()->SetOpacity(0.35);
  featureOutlines_ = makeOverlay(options_.featureColour, 2.0, false);
  featurePoints_ = makeOverlay(PointFeatureColour, 1.0, false);
  featurePoints_.actor->GetProperty()->SetPointSize(8.0f);
  featurePoints_.actor->GetProperty()->RenderPointsAsSpheresOn();
  featureCovariances_ = makeOverlay(CovarianceColour, 1.5, false);
  sightings_ = makeOverlay(SightingColour, 2.5, false);
}

TeamSceneBuilder::~TeamSceneBuilder() {
  for (auto &[id, r] : robots_) {
    renderer_->RemoveActor(r->model);
    renderer_->RemoveActor(r->marker);
    renderer_->RemoveActor(r->framesActor);
    renderer_->RemoveActor(r->covariance.actor);
    renderer_->RemoveActor(r->path.actor);
  }
  for (Overlay *o : {&featureWalls_, &featurePlanes_, &featureOutlines_, &featurePoints_, &featureCovariances_, &sightings_})
    renderer_->RemoveActor(o->actor);
  if (floorActor_) renderer_->RemoveActor(floorActor_);
}

TeamSceneBuilder::Robot &TeamSceneBuilder::robot(int id) {
  auto it = robots_.find(id);
  if (it != robots_.end()) return *it->second;
  auto r = std::make_unique<Robot>();
  r->id = id;
  r->colour = robotColour(id);
  r->transform = vtkSmartPointer<vtkTransform>::New();
  r->transform->PostMultiply();

  r->modelMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  r->modelMapper->ScalarVisibilityOff();
  r->model = vtkSmartPointer<vtkActor>::New();
  r->model->SetMapper(r->modelMapper);
  r->model->SetUserTransform(r->transform);
  r->model->GetProperty()->SetColor(r->colour.r, r->colour.g, r->colour.b);
  r->model->GetProperty()->SetAmbient(0.4);
  r->model->GetProperty()->SetDiffuse(0.6);
  r->model->GetProperty()->SetSpecular(0.08);
  r->model->GetProperty()->SetSpecularPower(20);
  r->model->SetVisibility(false);  // until it has a pose
  renderer_->AddActor(r->model);

  auto cone = vtkSmartPointer<vtkConeSource>::New();
  cone->SetDirection(0, 0, -1);
  cone->SetHeight(MarkerConeHeight);
  cone->SetRadius(MarkerConeRadius);
  cone->SetResolution(16);
  cone->SetCenter(0, 0, MarkerTipZ + MarkerConeHeight / 2);
  auto stem = vtkSmartPointer<vtkLineSource>::New();
  stem->SetPoint1(0, 0, 0.45);
  stem->SetPoint2(0, 0, MarkerTipZ);
  auto pin = vtkSmartPointer<vtkAppendPolyData>::New();
  pin->AddInputConnection(cone->GetOutputPort());
  pin->AddInputConnection(stem->GetOutputPort());
  auto markerMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  markerMapper->SetInputConnection(pin->GetOutputPort());
  markerMapper->ScalarVisibilityOff();
  r->marker = vtkSmartPointer<vtkActor>::New();
  r->marker->SetMapper(markerMapper);
  r->marker->SetUserTransform(r->transform);
  r->marker->GetProperty()->SetColor(r->colour.r, r->colour.g, r->colour.b);
  r->marker->GetProperty()->SetLineWidth(2.0f);
  // White edges: the pin stands out against its own robot's cloud, drawn in the same colour.
  r->marker->GetProperty()->EdgeVisibilityOn();
  r->marker->GetProperty()->SetEdgeColor(1.0, 1.0, 1.0);
  unlit(r->marker);
  r->marker->SetVisibility(false);
  renderer_->AddActor(r->marker);

  r->frames = vtkSmartPointer<vtkPolyData>::New();
  auto framesMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  framesMapper->SetInputData(r->frames);
  framesMapper->SetScalarModeToUseCellData();
  framesMapper->SetColorModeToDirectScalars();
  r->framesActor = vtkSmartPointer<vtkActor>::New();
  r->framesActor->SetMapper(framesMapper);
  r->framesActor->SetUserTransform(r->transform);
  r->framesActor->GetProperty()->SetLineWidth(3.0f);
  unlit(r->framesActor);
  r->framesActor->SetVisibility(false);
  renderer_->AddActor(r->framesActor);

  r->covariance = makeOverlay(r->colour, 1.5, false);
  r->path = makeOverlay(r->colour, 2.0, false);
  r->path.actor->GetProperty()->SetPointSize(9.0f);
  r->path.actor->GetProperty()->RenderPointsAsSpheresOn();

  const double pointSize = options_.pointSize;
  r->points = std::make_unique<ChunkedGeometry>(renderer_, ChunkedGeometry::Primitive::Points, options_.chunkPoints,
                                                [pointSize](vtkActor *a) {
                                                  unlit(a);
                                                  a->GetProperty()->SetPointSize(static_cast<float>(pointSize));
                                                });
  r->walls =
      std::make_unique<ChunkedGeometry>(renderer_, ChunkedGeometry::Primitive::Quads, options_.chunkPoints, [](vtkActor *a) {
        a->GetProperty()->SetAmbient(0.45);
        a->GetProperty()->SetDiffuse(0.55);
        a->GetProperty()->SetSpecular(0.0);
      });
  r->walls->setScale(1, 1, wallScale_);
  for (ChunkedGeometry *g : {r->points.get(), r->walls.get()}) g->setOnNewChunk([this] { keepFloorLast(); });
  r->trajectory = std::make_unique<ChunkedGeometry>(renderer_, ChunkedGeometry::Primitive::Segments, 4096, [](vtkActor *a) {
    unlit(a);
    a->GetProperty()->SetLineWidth(2.0f);
  });
  r->trajectory->setOnNewChunk([this] { keepFloorLast(); });
  Robot &ref = *r;
  robots_.emplace(id, std::move(r));
  keepFloorLast();
  loadModel(ref);
  applyColouring(ref);
  const auto shown = [this](SceneLayer l) { return layerVisible(l); };
  ref.points->setVisible(shown(SceneLayer::ScanPoints));
  ref.walls->setVisible(shown(SceneLayer::ScanWalls));
  ref.trajectory->setVisible(shown(SceneLayer::Trajectories));
  ref.covariance.actor->SetVisibility(shown(SceneLayer::Covariances));
  ref.path.actor->SetVisibility(shown(SceneLayer::Paths));
  return ref;
}

void TeamSceneBuilder::loadModel(Robot &r) {
  std::string path = r.modelPath;
  if (path.empty()) path = findDefaultModel(r.kind, modelDirectories_);
  vtkSmartPointer<vtkPolyData> model;
  if (!path.empty()) {
    auto cached = modelCache_.find(path);
    if (cached != modelCache_.end()) {
      model = cached->second;
    } else {
      model = loadRobotModel(path, nullptr);
      if (model) modelCache_.emplace(path, model);
    }
  }
  if (!model) model = fallbackRobotModel(r.kind);
  r.modelMapper->SetInputData(model);
}

void TeamSceneBuilder::setModelDirectories(std::vector<std::string> directories) {
  modelDirectories_ = std::move(directories);
  for (auto &[id, r] : robots_)
    if (r->modelPath.empty()) loadModel(*r);
}

void TeamSceneBuilder::setRobotModel(int id, RobotModelKind kind) {
  Robot &r = robot(id);
  r.kind = kind;
  r.modelPath.clear();
  loadModel(r);
}

bool TeamSceneBuilder::setRobotModelFile(int id, const std::string &path, std::string *error) {
  auto model = loadRobotModel(path, error);
  if (!model) return false;
  Robot &r = robot(id);
  modelCache_[path] = model;
  r.modelPath = path;
  r.modelMapper->SetInputData(model);
  return true;
}

void TeamSceneBuilder::setSensorMounts(int id, std::vector<SensorMount> mounts) {
  Robot &r = robot(id);
  r.mounts = std::move(mounts);
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
  colours->SetNumberOfComponents(3);
  for (const auto &mount : r.mounts) {
    const Eigen::Matrix3d rot = rotationRpy(mount.rpy);
    const vtkIdType o = points->InsertNextPoint(mount.position.data());
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d tip = mount.position + FrameLength * rot.col(axis);
      const vtkIdType ids[2] = {o, points->InsertNextPoint(tip.data())};
      lines->InsertNextCell(2, ids);
      colours->InsertNextTypedTuple(SensorAxisColour[axis]);
    }
  }
  r.frames->SetPoints(points);
  r.frames->SetLines(lines);
  r.frames->GetCellData()->SetScalars(colours);
  r.frames->Modified();
  r.framesActor->SetVisibility(r.pose && layerVisible(SceneLayer::SensorFrames) && !r.mounts.empty());
}

void TeamSceneBuilder::setRobotPose(int id, const Eigen::Vector3d &pose) {
  Robot &r = robot(id);
  r.pose = pose;
  r.transform->Identity();
  r.transform->RotateZ(pose(2) * 180.0 / std::numbers::pi);
  r.transform->Translate(pose(0), pose(1), 0.0);
  r.model->SetVisibility(layerVisible(SceneLayer::Robots));
  r.marker->SetVisibility(layerVisible(SceneLayer::Robots));
  r.framesActor->SetVisibility(layerVisible(SceneLayer::SensorFrames) && !r.mounts.empty());

  const Eigen::Vector3f here(static_cast<float>(pose(0)), static_cast<float>(pose(1)), static_cast<float>(TrajectoryZ));
  if (!r.lastTrajectoryPoint) {
    r.lastTrajectoryPoint = here;
  } else if ((here - *r.lastTrajectoryPoint).norm() >= options_.trajectoryStep) {
    r.trajectory->addSegment(*r.lastTrajectoryPoint, here, 0);
    r.trajectory->commit();
    r.lastTrajectoryPoint = here;
  }
  updateRobotCovariance(r);
}

void TeamSceneBuilder::setRobotPose(int id, const Eigen::Vector3d &pose, const Eigen::Matrix3d &covariance) {
  robot(id).poseCovariance = covariance;
  setRobotPose(id, pose);
}

void TeamSceneBuilder::updateRobotCovariance(Robot &r) {
  Overlay &o = r.covariance;
  o.reset();
  if (r.pose && r.poseCovariance) {
    const Eigen::Vector3d &p = *r.pose;
    const auto ring =
        covarianceEllipse(p.head<2>(), r.poseCovariance->topLeftCorner<2, 2>(), options_.ellipseSigma, options_.ellipseSegments);
    if (!ring.empty()) {
      std::vector<vtkIdType> ids;
      for (const auto &q : ring) ids.push_back(o.add({q.x(), q.y(), CovarianceZ}));
      ids.push_back(ids.front());
      o.lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    }
    const double varTheta = (*r.poseCovariance)(2, 2);
    if (varTheta > 0 && std::isfinite(varTheta)) {
      const double spread = std::min(options_.ellipseSigma * std::sqrt(varTheta), std::numbers::pi);
      const vtkIdType centre = o.add({p.x(), p.y(), CovarianceZ});
      for (double s : {-spread, spread}) {
        const double a = p(2) + s;
        const vtkIdType ids[2] = {
            centre, o.add({p.x() + HeadingWedgeLength * std::cos(a), p.y() + HeadingWedgeLength * std::sin(a), CovarianceZ})};
        o.lines->InsertNextCell(2, ids);
      }
    }
  }
  o.commit();
}

std::optional<Eigen::Vector3d> TeamSceneBuilder::robotPose(int id) const {
  auto it = robots_.find(id);
  if (it == robots_.end()) return std::nullopt;
  return it->second->pose;
}

std::vector<int> TeamSceneBuilder::robots() const {
  std::vector<int> ids;
  for (const auto &[id, r] : robots_) ids.push_back(id);
  return ids;
}

Rgb TeamSceneBuilder::colourOf(int id) const {
  auto it = robots_.find(id);
  return it == robots_.end() ? robotColour(id) : it->second->colour;
}

void TeamSceneBuilder::setRobotColour(int id, const Rgb &colour) {
  Robot &r = robot(id);
  r.colour = colour;
  r.model->GetProperty()->SetColor(colour.r, colour.g, colour.b);
  r.marker->GetProperty()->SetColor(colour.r, colour.g, colour.b);
  r.covariance.actor->GetProperty()->SetColor(colour.r, colour.g, colour.b);
  r.path.actor->GetProperty()->SetColor(colour.r, colour.g, colour.b);
  r.trajectory->setColouring(colour, nullptr, nullptr);
  applyColouring(r);
}

// --- Scans --------------------------------------------------------------------------------

void TeamSceneBuilder::addWallPiece(Robot &r, const Eigen::Vector3f &a, const Eigen::Vector3f &b, std::uint8_t sensor) {
  const auto h = static_cast<float>(options_.wallHeight);
  r.walls->addQuad({a.x(), a.y(), 0.0f}, {b.x(), b.y(), 0.0f}, {b.x(), b.y(), h}, {a.x(), a.y(), h}, sensor);
  ++stats_.wallQuads;
}

int TeamSceneBuilder::addLaserScan(const LaserScan &scan, const Eigen::Vector3d &pose, int sensor) {
  Robot &r = robot(scan.robot);
  ++stats_.scans;
  // Sensor frame → world: the mount (if any) on the robot, then the robot's pose.
  Eigen::Isometry3d sensorToWorld = Eigen::Isometry3d::Identity();
  sensorToWorld.translate(Eigen::Vector3d(pose(0), pose(1), 0.0));
  sensorToWorld.rotate(Eigen::AngleAxisd(pose(2), Eigen::Vector3d::UnitZ()));
  bool level = true;  // walls only for a level scanner: a tilted one does not cut walls
  const auto mount =
      std::find_if(r.mounts.begin(), r.mounts.end(), [sensor](const SensorMount &m) { return m.sensor == sensor; });
  if (mount != r.mounts.end()) {
    sensorToWorld.translate(mount->position);
    sensorToWorld.rotate(rotationRpy(mount->rpy));
    level = std::abs(mount->rpy(0)) < 0.09 && std::abs(mount->rpy(1)) < 0.09;
  } else {
    sensorToWorld.translate(Eigen::Vector3d(0, 0, options_.laserHeight));
  }
  const auto tag = static_cast<std::uint8_t>(std::clamp(sensor, 0, 255));
  const double step = std::abs(scan.angleStep);
  const bool dedupe = options_.wallCell > 0;

  int added = 0;
  std::optional<Eigen::Vector3f> previous;  ///< the return of the previous beam, if any
  double previousRange = 0;
  std::vector<std::uint64_t> covered;  ///< cells this scan's walls cover, shared after the scan
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double range = scan.ranges[i];
    if (!std::isfinite(range) || range <= 0 || range > options_.maxRange) {
      ++stats_.droppedReturns;
      previous.reset();
      continue;
    }
    const double angle = scan.angleMin + static_cast<double>(i) * scan.angleStep;
    const Eigen::Vector3d local(range * std::cos(angle), range * std::sin(angle), 0.0);
    const Eigen::Vector3f hit = (sensorToWorld * local).cast<float>();
    if (options_.pointVoxel <= 0 || pointVoxels_.insert(voxelKey(hit, options_.pointVoxel)).second) {
      r.points->addPoint(hit, tag);
      ++stats_.pointsDrawn;
    } else {
      r.keep(hit, tag);
    }
    ++added;
    if (previous && level) {
      const double gap = (hit - *previous).head<2>().norm();
      const double join =
          std::max(options_.wallJoinDistance, options_.wallJoinBeamFactor * std::max(range, previousRange) * step);
      if (gap <= join) {
        if (!dedupe) {
          addWallPiece(r, *previous, hit, tag);
        } else {
          const Eigen::Vector3f mid = 0.5f * (*previous + hit);
          if (wallCells_.count(cellKey(mid.x(), mid.y(), options_.wallCell))) {
            ++stats_.wallQuadsSkipped;
          } else {
            addWallPiece(r, *previous, hit, tag);
            const int samples = 1 + static_cast<int>(std::ceil(gap / (0.5 * options_.wallCell)));
            for (int k = 0; k <= samples; ++k) {
              const Eigen::Vector3f q = *previous + (hit - *previous) * (static_cast<float>(k) / static_cast<float>(samples));
              covered.push_back(cellKey(q.x(), q.y(), options_.wallCell));
            }
          }
        }
      }
    }
    previous = hit;
    previousRange = range;
  }
  wallCells_.insert(covered.begin(), covered.end());
  r.points->commit();
  r.walls->commit();
  stats_.scanPoints += added;
  return added;
}

int TeamSceneBuilder::addPoints(int robotId, const std::vector<Eigen::Vector3f> &worldPoints, int sensor) {
  Robot &r = robot(robotId);
  const auto tag = static_cast<std::uint8_t>(std::clamp(sensor, 0, 255));
  int drawn = 0;
  for (const Eigen::Vector3f &p : worldPoints) {
    if (!p.allFinite()) {
      ++stats_.droppedReturns;
      continue;
    }
    if (options_.pointVoxel <= 0 || pointVoxels_.insert(voxelKey(p, options_.pointVoxel)).second) {
      r.points->addPoint(p, tag);
      ++stats_.pointsDrawn;
      ++drawn;
    } else {
      r.keep(p, tag);
    }
  }
  r.points->commit();
  return drawn;
}

// --- Snapshot -----------------------------------------------------------------------------

void TeamSceneBuilder::applySnapshot(const slam::SlamSnapshot &snapshot) {
  for (const auto &sr : snapshot.robots) setRobotPose(sr.id, sr.pose, sr.covariance);

  for (Overlay *o : {&featureWalls_, &featurePlanes_, &featureOutlines_, &featurePoints_, &featureCovariances_}) o->reset();
  const double h = options_.wallHeight * wallScale_;
  const double k = options_.ellipseSigma;

  for (const auto &line : snapshot.lines) {
    const Eigen::Vector2d a = line.segment.a, b = line.segment.b;
    if (!a.allFinite() || !b.allFinite() || (b - a).norm() < 1e-6) continue;
    const vtkIdType wall[4] = {featureWalls_.add({a.x(), a.y(), 0}), featureWalls_.add({b.x(), b.y(), 0}),
                               featureWalls_.add({b.x(), b.y(), h}), featureWalls_.add({a.x(), a.y(), h})};
    featureWalls_.polys->InsertNextCell(4, wall);
    const vtkIdType top[2] = {featureOutlines_.add({a.x(), a.y(), h}), featureOutlines_.add({b.x(), b.y(), h})};
    featureOutlines_.lines->InsertNextCell(2, top);
    // Uncertainty band: the line's perpendicular σ at each end (δn = δρ − t δα).
    const double alpha = line.params(1);
    const Eigen::Vector2d normal(std::cos(alpha), std::sin(alpha));
    const Eigen::Vector2d along(-std::sin(alpha), std::cos(alpha));
    const double sa = k * lineOffsetSigma(line.covariance, a.dot(along));
    const double sb = k * lineOffsetSigma(line.covariance, b.dot(along));
    if (sa > 0 || sb > 0) {
      vtkIdType band[5];
      const Eigen::Vector2d c0 = a + sa * normal, c1 = b + sb * normal, c2 = b - sb * normal, c3 = a - sa * normal;
      band[0] = featureCovariances_.add({c0.x(), c0.y(), CovarianceZ});
      band[1] = featureCovariances_.add({c1.x(), c1.y(), CovarianceZ});
      band[2] = featureCovariances_.add({c2.x(), c2.y(), CovarianceZ});
      band[3] = featureCovariances_.add({c3.x(), c3.y(), CovarianceZ});
      band[4] = band[0];
      featureCovariances_.lines->InsertNextCell(5, band);
    }
  }
  for (const auto &plane : snapshot.planes) {
    if (!plane.params.allFinite()) continue;
    // The plane's observed extent (its convex boundary) when the filter has one; a square
    // of planeExtent around the foot point otherwise.
    std::vector<Eigen::Vector3d> outline;
    if (plane.boundary.size() >= 3) {
      outline = plane.boundary;
    } else {
      const auto square = planeSquare(plane.params, options_.planeExtent, h / 2);
      outline.assign(square.begin(), square.end());
    }
    const auto corners = static_cast<vtkIdType>(outline.size());
    std::vector<vtkIdType> poly, ring;
    poly.reserve(outline.size());
    ring.reserve(outline.size() + 1);
    for (const Eigen::Vector3d &c : outline) {
      poly.push_back(featurePlanes_.add(c));
      ring.push_back(featureOutlines_.add(c));
    }
    ring.push_back(ring.front());
    featurePlanes_.polys->InsertNextCell(corners, poly.data());
    featureOutlines_.lines->InsertNextCell(corners + 1, ring.data());
    const double sigmaRho = plane.covariance(0, 0) > 0 ? std::sqrt(plane.covariance(0, 0)) : 0.0;
    if (sigmaRho > 0 && std::isfinite(sigmaRho)) {
      const Eigen::Vector3d n = planeNormal(plane.params);
      for (double side : {-1.0, 1.0}) {
        std::vector<vtkIdType> off;
        off.reserve(outline.size() + 1);
        for (const Eigen::Vector3d &c : outline) off.push_back(featureCovariances_.add(c + side * k * sigmaRho * n));
        off.push_back(off.front());
        featureCovariances_.lines->InsertNextCell(corners + 1, off.data());
      }
    }
  }
  for (const auto &point : snapshot.points) {
    if (!point.position.allFinite()) continue;
    const vtkIdType id = featurePoints_.add({point.position.x(), point.position.y(), options_.laserHeight});
    featurePoints_.verts->InsertNextCell(1, &id);
    const auto ring = covarianceEllipse(point.position, point.covariance, k, options_.ellipseSegments);
    if (ring.empty()) continue;
    std::vector<vtkIdType> ids;
    ids.reserve(ring.size() + 1);
    for (const auto &q : ring) ids.push_back(featureCovariances_.add({q.x(), q.y(), CovarianceZ}));
    ids.push_back(ids.front());
    featureCovariances_.lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  for (Overlay *o : {&featureWalls_, &featurePlanes_, &featureOutlines_, &featurePoints_, &featureCovariances_}) o->commit();
  // Each sighting once (a robot sees another many times a second), observer to target.
  sightings_.reset();
  std::set<std::pair<int, int>> drawn;
  for (const auto &s : snapshot.robotSightings) {
    const auto a = robotPose(s.observer), b = robotPose(s.target);
    if (!a || !b || !drawn.insert({s.observer, s.target}).second) continue;
    const vtkIdType line[2] = {sightings_.add({(*a)(0), (*a)(1), SightingZ}), sightings_.add({(*b)(0), (*b)(1), SightingZ})};
    sightings_.lines->InsertNextCell(2, line);
  }
  sightings_.commit();
  sightings_.actor->SetVisibility(layerVisible(SceneLayer::Sightings));
  stats_.sightingsDrawn = static_cast<int>(drawn.size());
  stats_.lineFeatures = static_cast<int>(snapshot.lines.size());
  stats_.planeFeatures = static_cast<int>(snapshot.planes.size());
  stats_.pointFeatures = static_cast<int>(snapshot.points.size());
}

// --- Floor and paths ----------------------------------------------------------------------

void TeamSceneBuilder::setFloor(const FloorGrid &grid) {
  if (grid.width <= 0 || grid.height <= 0 || grid.cellSize <= 0 ||
      grid.cells.size() != static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height)) {
    if (floorActor_) floorActor_->SetVisibility(false);
    stats_.floorCells = stats_.floorOccupied = 0;
    return;
  }
  stats_.floorCells = static_cast<long>(grid.cells.size());
  stats_.floorOccupied = static_cast<long>(std::count_if(grid.cells.begin(), grid.cells.end(), [](int8_t c) { return c >= 50; }));
  if (!floorActor_) {
    floorImage_ = vtkSmartPointer<vtkImageData>::New();
    floorTexture_ = vtkSmartPointer<vtkTexture>::New();
    floorTexture_->SetInputData(floorImage_);
    floorTexture_->InterpolateOff();
    floorTexture_->EdgeClampOn();
    floorPlane_ = vtkSmartPointer<vtkPlaneSource>::New();
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputConnection(floorPlane_->GetOutputPort());
    floorActor_ = vtkSmartPointer<vtkActor>::New();
    floorActor_->SetMapper(mapper);
    floorActor_->SetTexture(floorTexture_);
    unlit(floorActor_);
    renderer_->AddActor(floorActor_);
  }
  int dims[3];
  floorImage_->GetDimensions(dims);
  if (dims[0] != grid.width || dims[1] != grid.height || !floorImage_->GetPointData()->GetScalars()) {
    floorImage_->SetDimensions(grid.width, grid.height, 1);
    floorImage_->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  }
  auto *pixels = static_cast<unsigned char *>(floorImage_->GetScalarPointer());
  for (std::size_t i = 0; i < grid.cells.size(); ++i) {
    const int v = grid.cells[i];
    Rgb c = FloorUnknown;
    if (v >= 0) {
      const double t = std::clamp(v / 100.0, 0.0, 1.0);
      c = {FloorFree.r + t * (FloorOccupied.r - FloorFree.r), FloorFree.g + t * (FloorOccupied.g - FloorFree.g),
           FloorFree.b + t * (FloorOccupied.b - FloorFree.b)};
    }
    pixels[3 * i] = byte(c.r);
    pixels[3 * i + 1] = byte(c.g);
    pixels[3 * i + 2] = byte(c.b);
  }
  floorImage_->Modified();
  const double w = grid.width * grid.cellSize, hgt = grid.height * grid.cellSize;
  floorPlane_->SetOrigin(grid.originX, grid.originY, FloorZ);
  floorPlane_->SetPoint1(grid.originX + w, grid.originY, FloorZ);
  floorPlane_->SetPoint2(grid.originX, grid.originY + hgt, FloorZ);
  floorActor_->SetVisibility(layerVisible(SceneLayer::Floor));
}

void TeamSceneBuilder::setPath(int id, const RobotPath &path) {
  Robot &r = robot(id);
  Overlay &o = r.path;
  o.reset();
  std::vector<vtkIdType> ids;
  for (const auto &w : path.waypoints) {
    if (!w.allFinite()) continue;
    const vtkIdType p = o.add({w.x(), w.y(), PathZ});
    o.verts->InsertNextCell(1, &p);
    ids.push_back(p);
  }
  if (ids.size() >= 2) o.lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  o.commit();
}

// --- Appearance ---------------------------------------------------------------------------

void TeamSceneBuilder::applyColouring(Robot &r) {
  switch (colourMode_) {
    case ColourMode::ByRobot:
      r.points->setColouring(r.colour, nullptr, nullptr);
      r.walls->setColouring(r.colour, nullptr, nullptr);
      break;
    case ColourMode::ByHeight:
      r.points->setColouring(r.colour, heightLut_, ChunkedGeometry::PositionArray);
      r.walls->setColouring(r.colour, heightLut_, ChunkedGeometry::PositionArray);
      break;
    case ColourMode::BySensor:
      r.points->setColouring(r.colour, sensorLut_, ChunkedGeometry::SensorArray);
      r.walls->setColouring(r.colour, sensorLut_, ChunkedGeometry::SensorArray);
      break;
  }
  r.trajectory->setColouring(r.colour, nullptr, nullptr);
}

void TeamSceneBuilder::setColourMode(ColourMode mode) {
  colourMode_ = mode;
  for (auto &[id, r] : robots_) applyColouring(*r);
}

void TeamSceneBuilder::setWallHeight(double metres) {
  if (!(metres > 0) || options_.wallHeight <= 0) return;
  wallScale_ = metres / options_.wallHeight;
  for (auto &[id, r] : robots_) r->walls->setScale(1, 1, wallScale_);
}

bool TeamSceneBuilder::layerVisible(SceneLayer layer) const {
  auto it = visible_.find(layer);
  return it == visible_.end() ? true : it->second;
}

void TeamSceneBuilder::setLayerVisible(SceneLayer layer, bool on) {
  visible_[layer] = on;
  for (auto &[id, r] : robots_) {
    switch (layer) {
      case SceneLayer::ScanPoints: r->points->setVisible(on); break;
      case SceneLayer::ScanWalls: r->walls->setVisible(on); break;
      case SceneLayer::Trajectories: r->trajectory->setVisible(on); break;
      case SceneLayer::Covariances: r->covariance.actor->SetVisibility(on); break;
      case SceneLayer::Paths: r->path.actor->SetVisibility(on); break;
      case SceneLayer::Robots:
        r->model->SetVisibility(on && r->pose.has_value());
        r->marker->SetVisibility(on && r->pose.has_value());
        break;
      case SceneLayer::SensorFrames: r->framesActor->SetVisibility(on && r->pose.has_value() && !r->mounts.empty()); break;
      default: break;
    }
  }
  if (layer == SceneLayer::Features) {
    for (Overlay *o : {&featureWalls_, &featurePlanes_, &featureOutlines_, &featurePoints_}) o->actor->SetVisibility(on);
  }
  if (layer == SceneLayer::Covariances) featureCovariances_.actor->SetVisibility(on);
  if (layer == SceneLayer::Sightings) sightings_.actor->SetVisibility(on);
  if (layer == SceneLayer::Floor && floorActor_) floorActor_->SetVisibility(on);
}

// --- Queries ------------------------------------------------------------------------------

int TeamSceneBuilder::robotAt(double x, double y, double radius) const {
  auto picker = vtkSmartPointer<vtkCellPicker>::New();
  picker->PickFromListOn();
  picker->SetTolerance(0.001);
  bool any = false;
  for (const auto &[id, r] : robots_) {
    if (r->model->GetVisibility()) {
      picker->AddPickList(r->model);
      any = true;
    }
  }
  if (!any) return -1;
  if (picker->Pick(x, y, 0.0, renderer_)) {
    for (const auto &[id, r] : robots_)
      if (picker->GetActor() == r->model.Get()) return id;
  }
  // Nothing under the cursor: the nearest robot whose origin is close on screen.
  int best = -1;
  double bestDistance = radius;
  for (const auto &[id, r] : robots_) {
    if (!r->pose || !r->model->GetVisibility()) continue;
    renderer_->SetWorldPoint((*r->pose)(0), (*r->pose)(1), 0.15, 1.0);
    renderer_->WorldToDisplay();
    const double *d = renderer_->GetDisplayPoint();
    const double distance = std::hypot(d[0] - x, d[1] - y);
    if (distance <= bestDistance) {
      bestDistance = distance;
      best = id;
    }
  }
  return best;
}

SceneStatistics TeamSceneBuilder::statistics() const {
  SceneStatistics s = stats_;
  s.chunks = 0;
  s.geometryBytes = 0;
  for (const auto &[id, r] : robots_) {
    for (const ChunkedGeometry *g : {r->points.get(), r->walls.get(), r->trajectory.get()}) {
      s.chunks += g->chunkCount();
      s.geometryBytes += g->allocatedBytes();
    }
    for (const auto &block : r->kept) s.geometryBytes += block.capacity() * sizeof(Robot::Kept);
  }
  return s;
}

std::optional<std::array<double, 6>> TeamSceneBuilder::bounds() const {
  std::array<double, 6> b{};
  renderer_->ComputeVisiblePropBounds(b.data());
  if (!(b[0] <= b[1]) || !(b[2] <= b[3]) || !(b[4] <= b[5])) return std::nullopt;
  return b;
}

vtkActor *TeamSceneBuilder::robotActor(int id) const {
  auto it = robots_.find(id);
  return it == robots_.end() ? nullptr : it->second->model.Get();
}

vtkActor *TeamSceneBuilder::robotMarker(int id) const {
  auto it = robots_.find(id);
  return it == robots_.end() ? nullptr : it->second->marker.Get();
}

std::string sceneLayerName(SceneLayer layer) {
  switch (layer) {
    case SceneLayer::Robots: return "Robots";
    case SceneLayer::ScanPoints: return "Laser returns (points)";
    case SceneLayer::ScanWalls: return "Laser returns (walls)";
    case SceneLayer::Features: return "SLAM features";
    case SceneLayer::Covariances: return "Uncertainty ellipses";
    case SceneLayer::Trajectories: return "Trajectories";
    case SceneLayer::Paths: return "Planned paths";
    case SceneLayer::Floor: return "Floor (occupancy grid)";
    case SceneLayer::SensorFrames: return "Sensor frames";
    case SceneLayer::Sightings: return "Robot sightings";
  }
  return "?";
}

std::vector<LegendEntry> TeamSceneBuilder::legend() const {
  std::vector<LegendEntry> out;
  const auto shown = [this](SceneLayer l) { return layerVisible(l); };
  bool anyPose = false, anyCovariance = false, anyPath = false, anyMounts = false;
  for (const auto &[id, r] : robots_) {
    anyPose = anyPose || r->pose.has_value();
    anyCovariance = anyCovariance || (r->pose && r->poseCovariance);
    anyPath = anyPath || r->path.points->GetNumberOfPoints() > 0;
    anyMounts = anyMounts || !r->mounts.empty();
  }
  const bool scans = stats_.scans > 0 || stats_.scanPoints > 0;
  const bool scansShown = scans && (shown(SceneLayer::ScanPoints) || shown(SceneLayer::ScanWalls));
  const bool byRobot = colourMode_ == ColourMode::ByRobot;
  // One row per robot: its body and pin, and with the scans coloured by robot its returns too.
  for (const auto &[id, r] : robots_) {
    if (!(r->pose && shown(SceneLayer::Robots)) && !(byRobot && scansShown)) continue;
    out.push_back({"robot " + std::to_string(id) + (byRobot && scansShown ? " and its laser returns" : ""), r->colour,
                   LegendSymbol::Patch, SceneLayer::Robots});
  }
  for (const auto &[id, r] : robots_)
    if (shown(SceneLayer::Trajectories) && r->trajectory->chunkCount() > 0) {
      out.push_back({"trajectory (robot's colour)", r->colour, LegendSymbol::Line, SceneLayer::Trajectories});
      break;
    }
  if (scansShown && colourMode_ == ColourMode::ByHeight) {
    out.push_back({"laser return low (" + std::to_string(int(std::lround(options_.heightRange(0) * 100))) + " cm)",
                   {0.0, 0.0, 1.0},
                   LegendSymbol::Patch,
                   SceneLayer::ScanPoints});
    out.push_back({"laser return high (" + std::to_string(int(std::lround(options_.heightRange(1) * 100))) + " cm)",
                   {1.0, 0.0, 0.0},
                   LegendSymbol::Patch,
                   SceneLayer::ScanPoints});
  }
  if (scansShown && colourMode_ == ColourMode::BySensor) {
    std::map<int, std::string> sensors{{0, "first laser"}};
    for (const auto &[id, r] : robots_)
      for (const SensorMount &m : r->mounts) sensors.try_emplace(m.sensor, m.name);
    for (const auto &[sensor, name] : sensors)
      out.push_back({"sensor " + std::to_string(sensor) + (name.empty() ? "" : " (" + name + ")"), sensorColour(sensor),
                     LegendSymbol::Patch, SceneLayer::ScanPoints});
  }
  if (shown(SceneLayer::Features)) {
    if (stats_.lineFeatures > 0)
      out.push_back({"SLAM wall (line feature)", options_.featureColour, LegendSymbol::Patch, SceneLayer::Features});
    if (stats_.planeFeatures > 0) out.push_back({"plane feature", PlaneColour, LegendSymbol::Patch, SceneLayer::Features});
    if (stats_.pointFeatures > 0)
      out.push_back({"landmark (point feature)", PointFeatureColour, LegendSymbol::Patch, SceneLayer::Features});
  }
  if (shown(SceneLayer::Sightings) && stats_.sightingsDrawn > 0)
    out.push_back({"robot sighting (observer to the robot it saw)", SightingColour, LegendSymbol::Line, SceneLayer::Sightings});
  if (shown(SceneLayer::Covariances)) {
    const std::string sigma = std::to_string(int(std::lround(options_.ellipseSigma)));
    if (stats_.pointFeatures > 0)
      out.push_back({"landmark uncertainty (" + sigma + "σ)", CovarianceColour, LegendSymbol::Line, SceneLayer::Covariances});
    if (anyCovariance)
      out.push_back({"robot uncertainty (" + sigma + "σ, robot's colour)", robots_.begin()->second->colour, LegendSymbol::Line,
                     SceneLayer::Covariances});
  }
  if (shown(SceneLayer::Paths) && anyPath)
    out.push_back({"planned path (robot's colour)", robots_.begin()->second->colour, LegendSymbol::Line, SceneLayer::Paths});
  if (shown(SceneLayer::Floor) && floorActor_ && floorActor_->GetVisibility()) {
    out.push_back({"floor: free", FloorFree, LegendSymbol::Patch, SceneLayer::Floor});
    out.push_back({"floor: occupied", FloorOccupied, LegendSymbol::Patch, SceneLayer::Floor});
    out.push_back({"floor: unknown", FloorUnknown, LegendSymbol::Patch, SceneLayer::Floor});
  }
  if (shown(SceneLayer::SensorFrames) && anyMounts && anyPose) {
    for (int axis = 0; axis < 3; ++axis) {
      const unsigned char *c = SensorAxisColour[axis];
      out.push_back({std::string("sensor frame ") + "xyz" [axis],
                     { c[0] / 255.0, c[1] / 255.0, c[2] / 255.0 },
                     LegendSymbol::Line,
                     SceneLayer::SensorFrames});
    }
  }
  return out;
}

vtkSmartPointer<vtkPolyData> TeamSceneBuilder::accumulatedGeometry() const {
  auto append = vtkSmartPointer<vtkAppendPolyData>::New();
  for (const auto &[id, r] : robots_) {
    r->points->appendTo(append, r->colour);
    r->walls->appendTo(append, r->colour);
    r->trajectory->appendTo(append, r->colour);
    std::size_t count = 0;
    for (const auto &block : r->kept) count += block.size();
    if (count == 0) continue;
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetDataTypeToFloat();
    points->Allocate(static_cast<vtkIdType>(count));
    auto verts = vtkSmartPointer<vtkCellArray>::New();
    verts->AllocateExact(static_cast<vtkIdType>(count), static_cast<vtkIdType>(count));
    for (const auto &block : r->kept) {
      for (const auto &k : block) {
        const vtkIdType i = points->InsertNextPoint(k.xyz[0], k.xyz[1], k.xyz[2]);
        verts->InsertNextCell(1, &i);
      }
    }
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(points);
    data->SetVerts(verts);
    append->AddInputData(colouredCopy(data, r->colour));
  }
  if (featureWalls_.data->GetNumberOfPoints() > 0) append->AddInputData(colouredCopy(featureWalls_.data, options_.featureColour));
  if (featurePlanes_.data->GetNumberOfPoints() > 0) append->AddInputData(colouredCopy(featurePlanes_.data, PlaneColour));
  if (append->GetNumberOfInputConnections(0) == 0) return vtkSmartPointer<vtkPolyData>::New();
  append->Update();
  vtkSmartPointer<vtkPolyData> out = append->GetOutput();
  // Keep only the colours: the other arrays are the view's own bookkeeping.
  vtkSmartPointer<vtkDataArray> rgb = out->GetPointData()->GetArray("rgb");
  out->GetPointData()->Initialize();
  if (rgb) out->GetPointData()->AddArray(rgb);
  return out;
}

bool TeamSceneBuilder::exportMesh(const std::string &path, std::string *error) const {
  const auto fail = [&](const std::string &why) {
    if (error) *error = why;
    return false;
  };
  std::string suffix = std::filesystem::path(path).extension().string();
  std::transform(suffix.begin(), suffix.end(), suffix.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (suffix != ".ply" && suffix != ".stl" && suffix != ".obj")
    return fail("unknown mesh format \"" + suffix + "\": use .ply, .stl or .obj");
  vtkSmartPointer<vtkPolyData> geometry = accumulatedGeometry();
  if (geometry->GetNumberOfPoints() == 0) return fail("the scene has no geometry to export yet");
  int ok = 0;
  if (suffix == ".ply") {
    auto writer = vtkSmartPointer<vtkPLYWriter>::New();
    writer->SetFileName(path.c_str());
    writer->SetInputData(geometry);
    writer->SetFileTypeToBinary();
    writer->SetArrayName("rgb");
    writer->SetColorModeToDefault();
    ok = writer->Write();
  } else if (suffix == ".stl") {
    auto triangles = vtkSmartPointer<vtkTriangleFilter>::New();
    triangles->SetInputData(geometry);
    triangles->PassVertsOff();
    triangles->PassLinesOff();
    triangles->Update();
    if (triangles->GetOutput()->GetNumberOfPolys() == 0) return fail("the scene has no surfaces yet (STL holds triangles only)");
    auto writer = vtkSmartPointer<vtkSTLWriter>::New();
    writer->SetFileName(path.c_str());
    writer->SetInputData(triangles->GetOutput());
    writer->SetFileTypeToBinary();
    ok = writer->Write();
  } else {
    auto writer = vtkSmartPointer<vtkOBJWriter>::New();
    writer->SetFileName(path.c_str());
    writer->SetInputData(geometry);
    ok = writer->Write();
  }
  std::error_code ec;
  if (!ok || !std::filesystem::is_regular_file(path, ec) || std::filesystem::file_size(path, ec) == 0)
    return fail("cannot write " + path);
  return true;
}

}  // namespace cairn::view3d
