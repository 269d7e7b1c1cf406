// Offscreen render tests of the 3D scene (VTK render window, OffScreenRendering on, under
// Xvfb): pixels are checked where the camera projection puts the geometry.
#include "widgets/view3d/team_scene_builder.h"
#include "widgets/view3d/view3d_test_helpers.h"

#include <vtkCamera.h>
#include <vtkPolyDataMapper.h>

#include <QTest>

#include <cmath>
#include <numbers>

using namespace cairn;
using namespace cairn::view3d;
using namespace cairn::view3d::testing;

namespace {

constexpr int Width = 400;
constexpr int Height = 300;
constexpr double Degree = std::numbers::pi / 180.0;

struct Stage {
  vtkSmartPointer<vtkRenderWindow> window = vtkSmartPointer<vtkRenderWindow>::New();
  vtkSmartPointer<vtkRenderer> renderer = vtkSmartPointer<vtkRenderer>::New();
  Stage() {
    window->SetOffScreenRendering(1);
    window->SetMultiSamples(0);
    window->SetSize(Width, Height);
    window->AddRenderer(renderer);
  }
  void look(const Eigen::Vector3d &from, const Eigen::Vector3d &at, const Eigen::Vector3d &up) {
    vtkCamera *c = renderer->GetActiveCamera();
    c->SetPosition(from.data());
    c->SetFocalPoint(at.data());
    c->SetViewUp(up.data());
    renderer->ResetCameraClippingRange();
  }
};

}  // namespace

class TestView3dRender : public QObject {
  Q_OBJECT
 private slots:
  void emptySceneRendersTheBackgroundOnly();
  void wallFromAKnownScanAppearsWhereProjected_data();
  void wallFromAKnownScanAppearsWhereProjected();
  void robotModelAppearsAtItsPose();
  void colourByHeightRampsUpTheWall();
  void floorShowsTheGrid();
  void sensorFramesShowTheMountPoses();
};

void TestView3dRender::emptySceneRendersTheBackgroundOnly() {
  Stage stage;
  TeamSceneBuilder scene(stage.renderer);
  stage.look({-5, -5, 5}, {0, 0, 0}, {0, 0, 1});
  const QImage image = renderToImage(stage.window);
  QCOMPARE(image.size(), QSize(Width, Height));
  const Rgb bg = scene.options().background;
  int wrong = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      if (!isColour(image.pixelColor(x, y), bg)) ++wrong;
  QVERIFY2(wrong == 0,
           qPrintable(
               QStringLiteral("%1 pixels are not the background; (0,0) is %2").arg(wrong).arg(describe(image.pixelColor(0, 0)))));
}

void TestView3dRender::wallFromAKnownScanAppearsWhereProjected_data() {
  QTest::addColumn<int>("robot");
  QTest::newRow("robot 1") << 1;
  QTest::newRow("robot 2") << 2;
}

void TestView3dRender::wallFromAKnownScanAppearsWhereProjected() {
  QFETCH(int, robot);
  Stage stage;
  TeamSceneBuilder scene(stage.renderer);
  // The robot at (1, 2) faces +y; the wall stands 3 m ahead: y = 5, x in 1 ± 3 tan 20°.
  const Eigen::Vector3d pose(1.0, 2.0, 90.0 * Degree);
  const LaserScan scan = wallScan(static_cast<uint8_t>(robot), 3.0);
  QCOMPARE(scene.addLaserScan(scan, pose), 41);
  stage.look({1.0, 0.5, 0.6}, {1.0, 5.0, 0.6}, {0, 0, 1});
  const QImage image = renderToImage(stage.window);
  const Rgb colour = robotColour(robot);
  const double h = scene.options().wallHeight;
  const double halfWidth = 3.0 * std::tan(20.0 * Degree);

  // Where each beam hit, independently of the builder: pose ∘ (r cos a, r sin a).
  for (int i : {3, 12, 20, 28, 37}) {
    const double a = scan.angleMin + i * scan.angleStep + pose(2);
    const double r = scan.ranges[static_cast<std::size_t>(i)];
    for (double z : {0.15 * h, 0.5 * h, 0.85 * h}) {
      const Eigen::Vector3d hit(pose(0) + r * std::cos(a), pose(1) + r * std::sin(a), z);
      const QColor c = pixelAt(image, project(stage.renderer, hit));
      QVERIFY2(shadeOf(c, colour), qPrintable(QStringLiteral("beam %1 at z %2: %3").arg(i).arg(z).arg(describe(c))));
    }
  }
  // Above the wall, beyond its ends, below the floor: background.
  const Rgb bg = scene.options().background;
  for (const Eigen::Vector3d &p : {Eigen::Vector3d(1.0, 5.0, h + 0.3), Eigen::Vector3d(1.0 + halfWidth + 0.3, 5.0, 0.5 * h),
                                   Eigen::Vector3d(1.0 - halfWidth - 0.3, 5.0, 0.5 * h), Eigen::Vector3d(1.0, 5.0, -0.3)}) {
    const QColor c = pixelAt(image, project(stage.renderer, p));
    QVERIFY2(isColour(c, bg), qPrintable(QStringLiteral("(%1, %2, %3): %4").arg(p.x()).arg(p.y()).arg(p.z()).arg(describe(c))));
  }
  // The other robot's colour is nowhere.
  const Rgb other = robotColour(robot == 1 ? 2 : 1);
  int others = 0;
  for (int y = 0; y < image.height(); y += 2)
    for (int x = 0; x < image.width(); x += 2)
      if (shadeOf(image.pixelColor(x, y), other, 0.08)) ++others;
  QCOMPARE(others, 0);
}

void TestView3dRender::robotModelAppearsAtItsPose() {
  Stage stage;
  TeamSceneBuilder scene(stage.renderer);
  scene.setRobotModel(3, RobotModelKind::TrackedOutdoor);
  const Eigen::Vector3d pose(2.0, 1.0, 90.0 * Degree);
  scene.setRobotPose(3, pose);
  // The default model file was read (the box stand-in has 6 faces).
  auto *model = vtkPolyData::SafeDownCast(scene.robotActor(3)->GetMapper()->GetInput());
  QVERIFY(model && model->GetNumberOfPolys() > 100);

  // Straight down, parallel projection: what is seen at (x, y) is the model's top there.
  vtkCamera *camera = stage.renderer->GetActiveCamera();
  camera->ParallelProjectionOn();
  camera->SetParallelScale(1.2);
  stage.look({2.0, 1.0, 10.0}, {2.0, 1.0, 0.0}, {0, 1, 0});
  const QImage image = renderToImage(stage.window);
  const Rgb colour = robotColour(3);
  const Rgb bg = scene.options().background;
  const auto world = [&](double mx, double my) {  // model frame → world, at the pose
    const double c = std::cos(pose(2)), s = std::sin(pose(2));
    return Eigen::Vector3d(pose(0) + c * mx - s * my, pose(1) + s * mx + c * my, 0.0);
  };
  // On the model: its centre (hull), the front of the left track, the back of the right one.
  for (const auto &[mx, my] : {std::pair{0.0, 0.0}, std::pair{0.42, 0.30}, std::pair{-0.42, -0.30}}) {
    const QColor c = pixelAt(image, project(stage.renderer, world(mx, my)));
    QVERIFY2(shadeOf(c, colour), qPrintable(QStringLiteral("model (%1, %2): %3").arg(mx).arg(my).arg(describe(c))));
  }
  // Off the model: beside the tracks, ahead of them — true only if the heading is applied.
  for (const auto &[mx, my] : {std::pair{0.0, 0.55}, std::pair{0.0, -0.55}, std::pair{0.65, 0.0}}) {
    const QColor c = pixelAt(image, project(stage.renderer, world(mx, my)));
    QVERIFY2(isColour(c, bg), qPrintable(QStringLiteral("off the model (%1, %2): %3").arg(mx).arg(my).arg(describe(c))));
  }
}

void TestView3dRender::colourByHeightRampsUpTheWall() {
  Stage stage;
  TeamSceneBuilder scene(stage.renderer);
  scene.addLaserScan(wallScan(1, 3.0), {0, 0, 0});
  scene.setLayerVisible(SceneLayer::ScanPoints, false);
  scene.setColourMode(ColourMode::ByHeight);
  stage.look({-0.5, 0.0, 0.6}, {3.0, 0.0, 0.6}, {0, 0, 1});
  const QImage image = renderToImage(stage.window);
  const double h = scene.options().wallHeight;
  const QColor low = pixelAt(image, project(stage.renderer, {3.0, 0.0, 0.05 * h}));
  const QColor high = pixelAt(image, project(stage.renderer, {3.0, 0.0, 0.95 * h}));
  // Blue at the floor, red at the top.
  QVERIFY2(low.blue() > low.red() + 40, qPrintable(describe(low)));
  QVERIFY2(high.red() > high.blue() + 40, qPrintable(describe(high)));
}

void TestView3dRender::floorShowsTheGrid() {
  Stage stage;
  TeamSceneBuilder scene(stage.renderer);
  FloorGrid grid;
  grid.width = 4;
  grid.height = 2;
  grid.cellSize = 1.0;
  grid.originX = 0;
  grid.originY = 0;
  grid.cells = {0, 100, -1, 0, /* row 1 */ 0, 0, 0, 100};
  scene.setFloor(grid);
  vtkCamera *camera = stage.renderer->GetActiveCamera();
  camera->ParallelProjectionOn();
  camera->SetParallelScale(1.5);
  stage.look({2.0, 1.0, 10.0}, {2.0, 1.0, 0.0}, {0, 1, 0});
  const QImage image = renderToImage(stage.window);
  const QColor freeCell = pixelAt(image, project(stage.renderer, {0.5, 0.5, 0}));
  const QColor occupied = pixelAt(image, project(stage.renderer, {1.5, 0.5, 0}));
  const QColor unknown = pixelAt(image, project(stage.renderer, {2.5, 0.5, 0}));
  const QColor occupiedTop = pixelAt(image, project(stage.renderer, {3.5, 1.5, 0}));
  QVERIFY2(freeCell.lightness() > 180, qPrintable(describe(freeCell)));
  QVERIFY2(occupied.lightness() < 80, qPrintable(describe(occupied)));
  QVERIFY2(occupiedTop.lightness() < 80, qPrintable(describe(occupiedTop)));
  QVERIFY2(unknown.lightness() > 80 && unknown.lightness() < 150, qPrintable(describe(unknown)));
}

void TestView3dRender::sensorFramesShowTheMountPoses() {
  Stage stage;
  TeamSceneBuilder scene(stage.renderer);
  scene.setLayerVisible(SceneLayer::Robots, false);  // the frames alone, nothing behind them
  // Two sensors above the robot: A straight, B turned by 90° on the robot (yaw).
  SensorMount a{0, "laser", {0.2, 0.0, 0.8}, {0, 0, 0}};
  SensorMount b{1, "camera", {-0.2, 0.0, 0.8}, {0, 0, 90.0 * Degree}};
  scene.setSensorMounts(4, {a, b});
  const Eigen::Vector3d pose(1.0, 0.0, 90.0 * Degree);  // facing +y
  scene.setRobotPose(4, pose);
  stage.look({-2.0, -2.5, 2.5}, {1.0, 0.0, 0.8}, {0, 0, 1});
  const QImage image = renderToImage(stage.window);

  // Independently of the builder: the mount ⊕ the pose, then each axis rotated by both
  // yaws. Half an axis (0.15 m long) out from the origin is on the axis, away from the
  // other two.
  const auto origin = [&](const SensorMount &m) {
    const double c = std::cos(pose(2)), s = std::sin(pose(2));
    return Eigen::Vector3d(pose(0) + c * m.position.x() - s * m.position.y(), pose(1) + s * m.position.x() + c * m.position.y(),
                           m.position.z());
  };
  const auto axis = [&](const SensorMount &m, int i) {
    const double yaw = pose(2) + m.rpy.z();
    const Eigen::Vector3d dirs[3] = {{std::cos(yaw), std::sin(yaw), 0}, {-std::sin(yaw), std::cos(yaw), 0}, {0, 0, 1}};
    return Eigen::Vector3d(origin(m) + 0.075 * dirs[i]);
  };
  const auto dominant = [](const QColor &c, int channel) {
    const int v[3] = {c.red(), c.green(), c.blue()};
    return v[channel] > v[(channel + 1) % 3] + 70 && v[channel] > v[(channel + 2) % 3] + 70;
  };
  const char *names[3] = {"x (red)", "y (green)", "z (blue)"};
  for (const SensorMount *m : {&a, &b})
    for (int i = 0; i < 3; ++i) {
      const QColor c = pixelAt(image, project(stage.renderer, axis(*m, i)));
      QVERIFY2(dominant(c, i),
               qPrintable(QStringLiteral("%1's %2 axis: %3").arg(QString::fromStdString(m->name), names[i], describe(c))));
    }
  // Where B's x axis would be without its yaw (the robot's heading, +y): nothing.
  const Rgb bg = scene.options().background;
  const Eigen::Vector3d unturned = origin(b) + Eigen::Vector3d(0, 0.075, 0);
  const QColor wrong = pixelAt(image, project(stage.renderer, unturned));
  QVERIFY2(isColour(wrong, bg), qPrintable(describe(wrong)));

  // The toggle hides them all.
  scene.setLayerVisible(SceneLayer::SensorFrames, false);
  const QImage hidden = renderToImage(stage.window);
  for (const SensorMount *m : {&a, &b})
    for (int i = 0; i < 3; ++i) {
      const QColor c = pixelAt(hidden, project(stage.renderer, axis(*m, i)));
      QVERIFY2(isColour(c, bg),
               qPrintable(QStringLiteral("hidden, %1 %2: %3").arg(QString::fromStdString(m->name), names[i], describe(c))));
    }
}

QTEST_GUILESS_MAIN(TestView3dRender)
#include "test_view3d_render.moc"
