// The demo scene of docs/screenshot-3d.png: two robots (a wheeled indoor one and a tracked
// one) mapping a rectangular office from synthetic laser scans, with the SLAM snapshot's
// line and point features and covariances, the occupancy grid as the floor, trajectories,
// a planned path and the sensor frames. Renders under Xvfb and saves a PNG.
// Usage: xvfb-run -a -s "-screen 0 1600x1000x24" view3d_demo [out.png [width height]]
// Exit code 77 (skipped) without a usable OpenGL context.
#include "widgets/view3d/synthetic_office.h"
#include "widgets/view3d/vtk_view_widget.h"

#include <vtkCamera.h>

#include <QApplication>
#include <QTextStream>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

using namespace cairn;
using namespace cairn::view3d;

namespace {

/// The pose at a fraction (0…1) of the way along a polyline, heading along its segment.
Eigen::Vector3d routePose(const std::vector<Eigen::Vector2d> &route, double fraction) {
  double total = 0;
  for (std::size_t i = 1; i < route.size(); ++i) total += (route[i] - route[i - 1]).norm();
  double s = std::clamp(fraction, 0.0, 1.0) * total;
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Eigen::Vector2d d = route[i] - route[i - 1];
    const double length = d.norm();
    if (s <= length || i + 1 == route.size()) {
      const Eigen::Vector2d p = route[i - 1] + d * (std::min(s, length) / length);
      return {p.x(), p.y(), std::atan2(d.y(), d.x())};
    }
    s -= length;
  }
  return {route.front().x(), route.front().y(), 0.0};
}

}  // namespace

int main(int argc, char **argv) {
  QSurfaceFormat::setDefaultFormat(VtkViewWidget::defaultFormat());
  QApplication app(argc, argv);
  const QStringList args = app.arguments();
  const QString outPath = args.value(1, QStringLiteral("screenshot-3d.png"));
  const int width = args.value(2, QStringLiteral("1280")).toInt();
  const int height = args.value(3, QStringLiteral("800")).toInt();
  QTextStream out(stdout);
  QString why;
  if (!VtkViewWidget::openGlUsable(&why)) {
    out << "view3d_demo: " << why << "\n";
    return 77;
  }

  const auto office = testing::SyntheticOffice::rectangular(16.0, 10.0, 3);
  SceneOptions options;
  options.wallHeight = 1.0;
  VtkViewWidget view(options);
  view.resize(width, height);
  view.show();
  QApplication::processEvents();
  TeamSceneBuilder &scene = view.scene();

  scene.setRobotModel(1, RobotModelKind::WheeledIndoor);
  scene.setRobotModel(2, RobotModelKind::TrackedOutdoor);
  SensorMount laser1{0, "laser", {0.14, 0.0, 0.37}, {0, 0, 0}};
  SensorMount camera1{1, "camera", {0.18, 0.0, 0.30}, {0, 0.3, 0}};
  SensorMount laser2{0, "laser", {0.30, 0.0, 0.41}, {0, 0, 0}};
  SensorMount head2{1, "sensor head", {0.10, 0.0, 0.62}, {0, 0, 0}};
  scene.setSensorMounts(1, {laser1, camera1});
  scene.setSensorMounts(2, {laser2, head2});
  view.setFloor(office.grid(0.1));

  // 80 s of driving at 5 Hz through the doors: robot 1 along the corridor into the south
  // rooms, robot 2 into the north rooms. Scans of 181 beams over 270°, 8 m range, from a
  // jittered pose (a SLAM estimate is never exact).
  std::mt19937 rng(3);
  std::normal_distribution<double> jitter(0.0, 0.01);
  const std::vector<Eigen::Vector2d> route1 = {{1.2, 5.0}, {8.0, 5.0}, {8.0, 2.6},   {6.3, 1.6},   {9.7, 1.6},
                                               {8.0, 2.6}, {8.0, 5.0}, {13.33, 5.0}, {13.33, 2.8}, {12.2, 2.0}};
  const std::vector<Eigen::Vector2d> route2 = {{14.8, 5.2}, {2.67, 5.2}, {2.67, 7.2}, {1.3, 8.6}, {4.1, 8.6},
                                               {2.67, 7.2}, {2.67, 5.2}, {8.0, 5.2},  {8.0, 7.0}, {8.3, 7.7}};
  const double duration = 80.0;
  const auto pose1 = [&](double t) { return routePose(route1, t / duration); };
  const auto pose2 = [&](double t) { return routePose(route2, t / duration); };
  for (int tick = 0; tick <= static_cast<int>(duration / 0.2); ++tick) {
    const double t = tick * 0.2;
    int robot = 1;
    for (const Eigen::Vector3d &truth : {pose1(t), pose2(t)}) {
      const Eigen::Vector3d estimate = truth + Eigen::Vector3d(jitter(rng), jitter(rng), 0.2 * jitter(rng));
      scene.setRobotPose(robot, estimate);
      scene.addLaserScan(office.scan(static_cast<uint8_t>(robot), truth, 181, 1.5 * std::numbers::pi, 8.0), estimate);
      ++robot;
    }
  }

  // The SLAM snapshot at the end: robots with covariances, some walls as line features,
  // landmarks with their ellipses.
  slam::SlamSnapshot snapshot;
  snapshot.time = duration;
  int robot = 1;
  for (const Eigen::Vector3d &p : {pose1(duration), pose2(duration)}) {
    slam::SlamSnapshot::Robot r;
    r.id = robot++;
    r.pose = p;
    r.covariance = Eigen::Matrix3d::Zero();
    r.covariance.topLeftCorner<2, 2>() << 0.020, 0.006, 0.006, 0.010;
    r.covariance(2, 2) = 0.01;
    snapshot.robots.push_back(r);
  }
  int id = 0;
  for (const auto &w : office.walls) {
    if ((w.b - w.a).norm() < 2.0) continue;
    slam::SlamSnapshot::Line line;
    line.id = id++;
    const Eigen::Vector2d d = (w.b - w.a).normalized();
    Eigen::Vector2d n(-d.y(), d.x());
    double rho = n.dot(w.a);
    if (rho < 0) {
      rho = -rho;
      n = -n;
    }
    line.params = {rho, std::atan2(n.y(), n.x())};
    line.covariance << 0.0016, 0.0, 0.0, 0.00002;
    line.segment.a = w.a;
    line.segment.b = w.b;
    snapshot.lines.push_back(line);
  }
  for (const Eigen::Vector2d &p : {Eigen::Vector2d(3.0, 2.0), Eigen::Vector2d(8.5, 1.5), Eigen::Vector2d(13.0, 2.5),
                                   Eigen::Vector2d(4.0, 8.0), Eigen::Vector2d(11.0, 8.5)}) {
    slam::SlamSnapshot::Point point;
    point.id = id++;
    point.position = p;
    point.covariance << 0.04, 0.015, 0.015, 0.02;
    snapshot.points.push_back(point);
  }
  view.showSnapshot(snapshot);
  RobotPath path;
  const Eigen::Vector3d here = pose1(duration);
  path.waypoints = {here.head<2>(), {13.33, 2.8}, {13.33, 5.0}, {10.0, 5.0}, {8.0, 5.0}, {8.0, 6.6}};
  view.setPath(1, path);

  // An oblique view from the south, the office and the team in the frame.
  vtkCamera *camera = view.renderer()->GetActiveCamera();
  camera->SetViewAngle(30.0);
  camera->SetFocalPoint(8.0, 4.4, 0.0);
  camera->SetPosition(6.0, -9.5, 17.0);
  camera->SetViewUp(0, 0, 1);
  camera->OrthogonalizeViewUp();
  view.renderer()->ResetCameraClippingRange();

  QString error;
  if (!view.saveScreenshot(outPath, &error)) {
    out << "view3d_demo: " << error << "\n";
    return 1;
  }
  const SceneStatistics s = scene.statistics();
  out << "view3d_demo: " << why << "; " << s.scans << " scans, " << s.scanPoints << " points, " << s.wallQuads << " wall quads, "
      << s.lineFeatures << " line features, " << s.pointFeatures << " landmarks → " << outPath << "\n";
  return 0;
}
