// The 3D scene without rendering: geometry built from scans and snapshots, chunk growth,
// export and model files, and the no-GL check (this test runs on Qt's offscreen platform).
#include "widgets/view3d/covariance_geometry.h"
#include "widgets/view3d/robot_models.h"
#include "widgets/view3d/team_scene_builder.h"
#include "widgets/view3d/vtk_view_widget.h"

#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkPointData.h>
#include <vtkSTLReader.h>

#include <QApplication>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>
#include <limits>
#include <numbers>

using namespace cairn;
using namespace cairn::view3d;

namespace {

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

/// A scan of a straight wall `distance` ahead of the robot, beams from −20° to 20°.
LaserScan wallScan(uint8_t robot, double distance, int beams = 41) {
  LaserScan s;
  s.robot = robot;
  s.angleMin = -20.0 * std::numbers::pi / 180.0;
  s.angleStep = 40.0 * std::numbers::pi / 180.0 / (beams - 1);
  for (int i = 0; i < beams; ++i) s.ranges.push_back(distance / std::cos(s.angleMin + i * s.angleStep));
  return s;
}

double maxZ(vtkPolyData *data) {
  double b[6];
  data->GetBounds(b);
  return b[5];
}

}  // namespace

namespace {
/// A wall feature x = 2 m, from y = −1 to 1 m.
slam::SlamSnapshot::Line wallAtTwoMetres() {
  slam::SlamSnapshot::Line line;
  line.params = {2.0, 0.0};
  line.covariance = Eigen::Matrix2d::Identity() * 1e-4;
  line.segment.a = {2.0, -1.0};
  line.segment.b = {2.0, 1.0};
  return line;
}

/// A point feature with 0.2 m standard deviation on each axis.
slam::SlamSnapshot::Point landmarkAt(double x, double y) {
  slam::SlamSnapshot::Point point;
  point.position = {x, y};
  point.covariance = Eigen::Matrix2d::Identity() * 0.04;
  return point;
}
}  // namespace

class TestView3dScene : public QObject {
  Q_OBJECT
 private slots:
  void ellipseHasTheCovarianceAxes();
  void ellipseOfABadCovarianceIsEmpty();
  void lineSigmaGrowsAlongTheLine();
  void planeSquareLiesOnThePlane();
  void planeWithBoundaryIsDrawnAsItsPolygon();
  void scanMakesPointsAndJoinedWalls();
  void missingReturnsAndGapsSplitTheWall();
  void wallSeenAgainIsNotDrawnAgain();
  void sensorMountPlacesTheScan();
  void chunksGrowLinearlyAndSeal();
  void snapshotRedrawsFeaturesInPlace();
  void legendNamesWhatIsDrawnAndRobotsHaveMarkers();
  void robotSightingsAreLinesBetweenTheRobots();
  void wallHeightScalesTheWallsDrawnAlready();
  void exportsPlyStlObj();
  void exportRefusesUnknownFormatsAndEmptyScenes();
  void loadsModelFilesAndReportsBadOnes();
  void defaultModelsAreFound();
  void openGlIsReportedUnusableOnTheOffscreenPlatform();
};

void TestView3dScene::ellipseHasTheCovarianceAxes() {
  Eigen::Matrix2d c;
  c << 4.0, 0.0, 0.0, 1.0;  // σx = 2, σy = 1
  const auto ring = covarianceEllipse({1.0, 1.0}, c, 2.0, 64);
  QCOMPARE(ring.size(), std::size_t(64));
  double maxX = 0, maxY = 0;
  for (const auto &p : ring) {
    maxX = std::max(maxX, std::abs(p.x() - 1.0));
    maxY = std::max(maxY, std::abs(p.y() - 1.0));
    // Every point lies on the 2σ ellipse: (x/4)² + (y/2)² = 1.
    QVERIFY(std::abs(std::pow((p.x() - 1) / 4, 2) + std::pow((p.y() - 1) / 2, 2) - 1) < 1e-9);
  }
  QVERIFY(std::abs(maxX - 4.0) < 1e-9);
  QVERIFY(std::abs(maxY - 2.0) < 1e-2);
}

void TestView3dScene::ellipseOfABadCovarianceIsEmpty() {
  Eigen::Matrix2d negative;
  negative << -1.0, 0.0, 0.0, 1.0;
  QVERIFY(covarianceEllipse({0, 0}, negative, 2.0, 32).empty());
  Eigen::Matrix2d nan = Eigen::Matrix2d::Constant(NaN);
  QVERIFY(covarianceEllipse({0, 0}, nan, 2.0, 32).empty());
}

void TestView3dScene::lineSigmaGrowsAlongTheLine() {
  Eigen::Matrix2d c;
  c << 0.01, 0.0, 0.0, 0.0004;  // σρ = 0.1, σα = 0.02
  QVERIFY(std::abs(lineOffsetSigma(c, 0.0) - 0.1) < 1e-12);
  QVERIFY(std::abs(lineOffsetSigma(c, 5.0) - std::sqrt(0.01 + 25 * 0.0004)) < 1e-12);
}

void TestView3dScene::planeSquareLiesOnThePlane() {
  const Eigen::Vector3d wall(2.0, 0.0, std::numbers::pi / 2);  // x = 2
  const auto square = planeSquare(wall, 1.0, 0.6);
  QCOMPARE(square.size(), std::size_t(4));
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto &p : square) {
    QVERIFY(std::abs(p.x() - 2.0) < 1e-9);
    centre += p / 4;
  }
  QVERIFY((centre - Eigen::Vector3d(2, 0, 0.6)).norm() < 1e-9);
  const Eigen::Vector3d floor(0.0, 0.0, 0.0);  // z = 0
  for (const auto &p : planeSquare(floor, 2.0, 0.6)) QVERIFY(std::abs(p.z()) < 1e-9);
}

void TestView3dScene::scanMakesPointsAndJoinedWalls() {
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  TeamSceneBuilder scene(renderer);
  QCOMPARE(scene.addLaserScan(wallScan(1, 3.0), {0, 0, 0}), 41);
  const SceneStatistics s = scene.statistics();
  QCOMPARE(s.scanPoints, 41L);
  QCOMPARE(s.wallQuads, 40L);  // 40 gaps between 41 neighbouring returns on one wall
  QCOMPARE(s.scans, 1L);
  // Points at the laser height, walls from the floor to the wall height.
  auto geometry = scene.accumulatedGeometry();
  QCOMPARE(geometry->GetNumberOfVerts(), vtkIdType(41));
  QCOMPARE(geometry->GetNumberOfPolys(), vtkIdType(40));
  QVERIFY(std::abs(maxZ(geometry) - scene.options().wallHeight) < 1e-5);
  double b[6];
  geometry->GetBounds(b);
  QVERIFY(std::abs(b[0] - 3.0) < 1e-5 && std::abs(b[1] - 3.0) < 1e-5);  // all on x = 3
  QVERIFY(std::abs(b[3] - 3.0 * std::tan(20.0 * std::numbers::pi / 180)) < 1e-4);
}

void TestView3dScene::missingReturnsAndGapsSplitTheWall() {
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  TeamSceneBuilder scene(renderer);
  LaserScan s = wallScan(1, 3.0);
  s.ranges[10] = NaN;    // no return: two pieces on either side are not joined
  s.ranges[20] = 6.0;    // a return far behind the wall: a depth jump, not a wall
  s.ranges[30] = -1.0;   // invalid
  s.ranges[31] = 100.0;  // beyond maxRange
  QCOMPARE(scene.addLaserScan(s, {0, 0, 0}), 38);
  const SceneStatistics st = scene.statistics();
  QCOMPARE(st.droppedReturns, 3L);
  // 40 gaps, minus 2 around the NaN, 2 around the jump, 3 around the two invalid returns.
  QCOMPARE(st.wallQuads, 33L);
}

void TestView3dScene::wallSeenAgainIsNotDrawnAgain() {
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  TeamSceneBuilder scene(renderer);
  scene.addLaserScan(wallScan(1, 3.0), {0, 0, 0});
  scene.addLaserScan(wallScan(2, 3.0), {0, 0, 0});  // another robot, the same wall
  SceneStatistics s = scene.statistics();
  QCOMPARE(s.scanPoints, 82L);                                               // every return is kept as a point …
  QCOMPARE(s.pointsDrawn, 41L);                                              // … drawn once where they coincide …
  QCOMPARE(s.wallQuads, 40L);                                                // … and the wall is there once
  QCOMPARE(scene.accumulatedGeometry()->GetNumberOfVerts(), vtkIdType(82));  // the export has all
  QCOMPARE(s.wallQuadsSkipped, 40L);

  SceneOptions keepAll;
  keepAll.wallCell = 0;
  TeamSceneBuilder every(renderer, keepAll);
  every.addLaserScan(wallScan(1, 3.0), {0, 0, 0});
  every.addLaserScan(wallScan(1, 3.0), {0, 0, 0});
  QCOMPARE(every.statistics().wallQuads, 80L);
}

void TestView3dScene::sensorMountPlacesTheScan() {
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  TeamSceneBuilder scene(renderer);
  SensorMount mount;
  mount.sensor = 2;
  mount.position = {0.5, 0.0, 0.8};
  mount.rpy = {0, 0, std::numbers::pi / 2};  // looking left
  scene.setSensorMounts(4, {mount});
  LaserScan s;
  s.robot = 4;
  s.angleMin = 0;
  s.angleStep = 0.01;
  s.ranges = {2.0};
  // Robot at (1, 1) facing +y: the sensor sits at (1, 1.5, 0.8) and looks towards −x.
  scene.addLaserScan(s, {1.0, 1.0, std::numbers::pi / 2}, 2);
  auto geometry = scene.accumulatedGeometry();
  QCOMPARE(geometry->GetNumberOfPoints(), vtkIdType(1));
  double p[3];
  geometry->GetPoint(0, p);
  QVERIFY(std::abs(p[0] - (-1.0)) < 1e-5);
  QVERIFY(std::abs(p[1] - 1.5) < 1e-5);
  QVERIFY(std::abs(p[2] - 0.8) < 1e-5);
}

void TestView3dScene::chunksGrowLinearlyAndSeal() {
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  SceneOptions options;
  options.chunkPoints = 1024;
  TeamSceneBuilder scene(renderer, options);
  std::size_t bytesAfterFirst = 0;
  for (int i = 0; i < 250; ++i) {
    // Walls far apart so each scan adds new wall pieces too.
    scene.addLaserScan(wallScan(1, 3.0), {0.0, 10.0 * i, 0.0});
    if (i == 0) bytesAfterFirst = scene.statistics().geometryBytes;
  }
  const SceneStatistics s = scene.statistics();
  QCOMPARE(s.scanPoints, 250L * 41);
  // Points: 10 250 / 1024 → 11 chunks; walls: 4 points each, 40 000 points → 40 chunks;
  // the trajectory has none (no pose was set).
  QCOMPARE(s.chunks, std::size_t(11 + 40));
  QVERIFY(bytesAfterFirst > 0);
  // Memory is whole chunks: about (chunks) × (bytes of one chunk), no slack growth.
  const double perPoint = static_cast<double>(s.geometryBytes) / (11 * 1024 + 40 * 1024);
  QVERIFY2(perPoint < 40.0, qPrintable(QString::number(perPoint)));
  QVERIFY(renderer->GetActors()->GetNumberOfItems() >= 51);
}

void TestView3dScene::snapshotRedrawsFeaturesInPlace() {
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  TeamSceneBuilder scene(renderer);
  slam::SlamSnapshot snap;
  slam::SlamSnapshot::Robot r;
  r.id = 2;
  r.pose = {1.0, 2.0, 0.5};
  r.covariance = Eigen::Matrix3d::Identity() * 0.01;
  snap.robots.push_back(r);
  snap.lines.push_back(wallAtTwoMetres());
  slam::SlamSnapshot::Plane plane;
  plane.params = {3.0, std::numbers::pi / 2, std::numbers::pi / 2};
  plane.covariance = Eigen::Matrix3d::Identity() * 1e-4;
  snap.planes.push_back(plane);
  snap.points.push_back(landmarkAt(-1.0, 0.5));

  scene.applySnapshot(snap);
  QVERIFY(scene.robotPose(2).has_value());
  QVERIFY((*scene.robotPose(2) - r.pose).norm() < 1e-12);
  auto first = scene.accumulatedGeometry();
  // The line's wall (a quad) and the plane's square (a quad) are exported.
  QCOMPARE(first->GetNumberOfPolys(), vtkIdType(2));
  const int actors = renderer->GetActors()->GetNumberOfItems();
  for (int i = 0; i < 5; ++i) scene.applySnapshot(snap);
  QCOMPARE(scene.accumulatedGeometry()->GetNumberOfPolys(), vtkIdType(2));  // redrawn, not appended
  QCOMPARE(renderer->GetActors()->GetNumberOfItems(), actors);
  QCOMPARE(scene.statistics().lineFeatures, 1);
  QCOMPARE(scene.statistics().planeFeatures, 1);
  QCOMPARE(scene.statistics().pointFeatures, 1);
}

// Issue 21: a legend for the 3D view that follows the layers and the scene, and a marker
// per robot so it is found among the point clouds.
void TestView3dScene::robotSightingsAreLinesBetweenTheRobots() {
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  TeamSceneBuilder scene(renderer);
  slam::SlamSnapshot snap;
  snap.robots.push_back({1, Eigen::Vector3d(0, 0, 0), Eigen::Matrix3d::Identity() * 1e-3});
  snap.robots.push_back({2, Eigen::Vector3d(3, 1, 0), Eigen::Matrix3d::Identity() * 1e-3});
  // Robot 2 saw robot 1 three times, robot 1 saw robot 2 once, and a robot not in the map saw 1.
  for (int k = 0; k < 3; ++k) snap.robotSightings.push_back({2, 1, 0.1 * k});
  snap.robotSightings.push_back({1, 2, 0.2});
  snap.robotSightings.push_back({9, 1, 0.2});
  scene.applySnapshot(snap);
  QCOMPARE(scene.statistics().sightingsDrawn, 2);
  QStringList labels;
  for (const LegendEntry &e : scene.legend()) labels << QString::fromStdString(e.label);
  QVERIFY(labels.contains(QStringLiteral("robot sighting (observer to the robot it saw)")));
  scene.setLayerVisible(SceneLayer::Sightings, false);
  labels.clear();
  for (const LegendEntry &e : scene.legend()) labels << QString::fromStdString(e.label);
  QVERIFY(!labels.contains(QStringLiteral("robot sighting (observer to the robot it saw)")));
  // The next snapshot without sightings clears them.
  snap.robotSightings.clear();
  scene.applySnapshot(snap);
  QCOMPARE(scene.statistics().sightingsDrawn, 0);
}

void TestView3dScene::legendNamesWhatIsDrawnAndRobotsHaveMarkers() {
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  TeamSceneBuilder scene(renderer);
  QVERIFY(scene.legend().empty());
  const auto labels = [&scene] {
    QStringList out;
    for (const LegendEntry &e : scene.legend()) out << QString::fromStdString(e.label);
    return out;
  };
  scene.setRobotPose(3, {0.5, 0.0, 0.0});
  QVERIFY(scene.robotMarker(3));
  QVERIFY(scene.robotMarker(3)->GetVisibility());
  QCOMPARE(labels(), QStringList{QStringLiteral("robot 3")});
  const Rgb swatch = scene.legend()[0].colour, colour = robotColour(3);
  QVERIFY(swatch.r == colour.r && swatch.g == colour.g && swatch.b == colour.b);
  // The marker stands above the walls (default 1.2 m), centred on the robot.
  double b[6];
  scene.robotMarker(3)->GetBounds(b);
  QVERIFY2(b[5] > 1.2 && std::abs((b[0] + b[1]) / 2 - 0.5) < 1e-6, qPrintable(QString::number(b[5])));

  scene.addLaserScan(wallScan(3, 2.0), {0.5, 0.0, 0.0});
  QVERIFY2(labels().contains(QStringLiteral("robot 3 and its laser returns")), qPrintable(labels().join(QLatin1Char('|'))));
  scene.setRobotPose(3, {1.5, 0.0, 0.0});
  QVERIFY(labels().contains(QStringLiteral("trajectory (robot's colour)")));
  slam::SlamSnapshot snap;
  snap.lines.push_back(wallAtTwoMetres());
  snap.points.push_back(landmarkAt(-1.0, 0.5));
  scene.applySnapshot(snap);
  QVERIFY(labels().contains(QStringLiteral("SLAM wall (line feature)")));
  QVERIFY(labels().contains(QStringLiteral("landmark (point feature)")));
  QVERIFY(labels().contains(QStringLiteral("landmark uncertainty (2σ)")));
  QVERIFY(!labels().contains(QStringLiteral("plane feature")));  // none in the map

  // A hidden layer leaves the legend; the scans' colouring changes their rows.
  scene.setLayerVisible(SceneLayer::Features, false);
  QVERIFY(!labels().contains(QStringLiteral("SLAM wall (line feature)")));
  scene.setColourMode(ColourMode::ByHeight);
  QVERIFY2(labels().contains(QStringLiteral("laser return high (120 cm)")), qPrintable(labels().join(QLatin1Char('|'))));
  QVERIFY(labels().contains(QStringLiteral("robot 3")));
  scene.setLayerVisible(SceneLayer::Robots, false);
  QVERIFY(!scene.robotMarker(3)->GetVisibility());
  QVERIFY(!labels().contains(QStringLiteral("robot 3")));
  // Every layer has a name for the Layers menu.
  for (SceneLayer layer : kSceneLayers) QVERIFY(sceneLayerName(layer) != "?");
}

void TestView3dScene::planeWithBoundaryIsDrawnAsItsPolygon() {
  // A plane feature with an observed extent is drawn as that convex polygon (issue 8:
  // "plane features as polygons with their boundaries"), not as the default square.
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  TeamSceneBuilder scene(renderer);
  slam::SlamSnapshot snap;
  slam::SlamSnapshot::Plane plane;
  plane.params = {3.0, 0.0, std::numbers::pi / 2};  // the wall x = 3
  plane.covariance = Eigen::Matrix3d::Identity() * 1e-4;
  plane.boundary = {{3.0, -1.0, 0.0}, {3.0, 1.5, 0.0}, {3.0, 2.0, 1.0}, {3.0, 0.5, 1.8}, {3.0, -1.0, 1.2}};
  snap.planes.push_back(plane);
  scene.applySnapshot(snap);
  auto geometry = scene.accumulatedGeometry();
  QCOMPARE(geometry->GetNumberOfPolys(), vtkIdType(1));
  vtkIdType n = 0;
  const vtkIdType *ids = nullptr;
  geometry->GetPolys()->InitTraversal();
  QVERIFY(geometry->GetPolys()->GetNextCell(n, ids));
  QCOMPARE(n, vtkIdType(plane.boundary.size()));
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    geometry->GetPoint(ids[i], p);
    QVERIFY((Eigen::Vector3d(p[0], p[1], p[2]) - plane.boundary[static_cast<std::size_t>(i)]).norm() < 1e-6);
  }
}

void TestView3dScene::wallHeightScalesTheWallsDrawnAlready() {
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  TeamSceneBuilder scene(renderer);
  scene.addLaserScan(wallScan(1, 3.0), {0, 0, 0});
  scene.setLayerVisible(SceneLayer::ScanPoints, false);
  scene.setWallHeight(2.4);
  QVERIFY(std::abs(maxZ(scene.accumulatedGeometry()) - 2.4) < 1e-5);
}

void TestView3dScene::exportsPlyStlObj() {
  QTemporaryDir dir;
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  TeamSceneBuilder scene(renderer);
  scene.addLaserScan(wallScan(1, 3.0), {0, 0, 0});
  scene.addLaserScan(wallScan(2, 2.0), {0, 0, std::numbers::pi});
  std::string error;

  const std::string ply = dir.filePath("map.ply").toStdString();
  QVERIFY2(scene.exportMesh(ply, &error), error.c_str());
  auto plyReader = vtkSmartPointer<vtkPLYReader>::New();
  plyReader->SetFileName(ply.c_str());
  plyReader->Update();
  QCOMPARE(plyReader->GetOutput()->GetNumberOfPolys(), vtkIdType(80));
  QCOMPARE(plyReader->GetOutput()->GetNumberOfPoints(), vtkIdType(82 + 80 * 4));
  vtkDataArray *colours = plyReader->GetOutput()->GetPointData()->GetScalars();
  QVERIFY(colours);
  // The first point is robot 1's: its colour survives the export.
  const Rgb red = robotColour(1);
  QVERIFY(std::abs(colours->GetComponent(0, 0) - std::round(red.r * 255)) <= 1);
  QVERIFY(std::abs(colours->GetComponent(0, 2) - std::round(red.b * 255)) <= 1);

  const std::string stl = dir.filePath("map.stl").toStdString();
  QVERIFY2(scene.exportMesh(stl, &error), error.c_str());
  auto stlReader = vtkSmartPointer<vtkSTLReader>::New();
  stlReader->SetFileName(stl.c_str());
  stlReader->Update();
  QCOMPARE(stlReader->GetOutput()->GetNumberOfPolys(), vtkIdType(160));  // two triangles a quad

  const std::string obj = dir.filePath("map.obj").toStdString();
  QVERIFY2(scene.exportMesh(obj, &error), error.c_str());
  auto objReader = vtkSmartPointer<vtkOBJReader>::New();
  objReader->SetFileName(obj.c_str());
  objReader->Update();
  QCOMPARE(objReader->GetOutput()->GetNumberOfPolys(), vtkIdType(80));
}

void TestView3dScene::exportRefusesUnknownFormatsAndEmptyScenes() {
  QTemporaryDir dir;
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  TeamSceneBuilder scene(renderer);
  std::string error;
  QVERIFY(!scene.exportMesh(dir.filePath("empty.ply").toStdString(), &error));
  QVERIFY(error.find("no geometry") != std::string::npos);
  scene.addLaserScan(wallScan(1, 3.0), {0, 0, 0});
  QVERIFY(!scene.exportMesh(dir.filePath("map.dxf").toStdString(), &error));
  QVERIFY(error.find("unknown mesh format") != std::string::npos);
  QVERIFY(!scene.exportMesh("/nonexistent-dir/map.ply", &error));
  QVERIFY(error.find("cannot write") != std::string::npos);
}

void TestView3dScene::loadsModelFilesAndReportsBadOnes() {
  QTemporaryDir dir;
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  TeamSceneBuilder scene(renderer);
  scene.addLaserScan(wallScan(1, 3.0), {0, 0, 0});
  const std::string stl = dir.filePath("walls.stl").toStdString();
  QVERIFY(scene.exportMesh(stl, nullptr));
  std::string error;
  QVERIFY2(scene.setRobotModelFile(2, stl, &error), error.c_str());
  QCOMPARE(vtkPolyData::SafeDownCast(scene.robotActor(2)->GetMapper()->GetInput())->GetNumberOfPolys(),
           vtkIdType(80));  // the STL: 40 wall quads, two triangles each

  QVERIFY(!scene.setRobotModelFile(2, dir.filePath("missing.obj").toStdString(), &error));
  QVERIFY(error.find("no model file") != std::string::npos);
  QFile junk(dir.filePath("junk.ply"));
  QVERIFY(junk.open(QIODevice::WriteOnly));
  junk.write("not a ply file\n");
  junk.close();
  QVERIFY(!scene.setRobotModelFile(2, junk.fileName().toStdString(), &error));
  QVERIFY(!error.empty());
  // The robot kept the model it had.
  QCOMPARE(vtkPolyData::SafeDownCast(scene.robotActor(2)->GetMapper()->GetInput())->GetNumberOfPolys(),
           vtkIdType(80));  // the STL: 40 wall quads, two triangles each
}

void TestView3dScene::defaultModelsAreFound() {
  const auto dirs = defaultModelDirectories();
  for (RobotModelKind kind : {RobotModelKind::WheeledIndoor, RobotModelKind::TrackedOutdoor}) {
    const std::string path = findDefaultModel(kind, dirs);
    QVERIFY2(!path.empty(), defaultModelFileName(kind).c_str());
    std::string error;
    auto model = loadRobotModel(path, &error);
    QVERIFY2(model, error.c_str());
    QVERIFY(model->GetNumberOfPolys() > 100);
    double b[6];
    model->GetBounds(b);
    QVERIFY(b[4] > -1e-6 && b[4] < 0.01);  // stands on the ground
    QVERIFY(b[1] - b[0] > 0.3 && b[1] - b[0] < 1.2);
  }
}

void TestView3dScene::openGlIsReportedUnusableOnTheOffscreenPlatform() {
  if (QGuiApplication::platformName() != QLatin1String("offscreen")) QSKIP("runs on Qt's offscreen platform only");
  QString why;
  QVERIFY(!VtkViewWidget::openGlUsable(&why));
  QVERIFY2(why.contains(QLatin1String("offscreen")), qPrintable(why));
}

QTEST_MAIN(TestView3dScene)
#include "test_view3d_scene.moc"
