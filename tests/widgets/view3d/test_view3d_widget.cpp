// The Qt6 ↔ VTK bridge under Xvfb (xcb platform): the widget renders the scene into its
// framebuffer (grabFramebuffer is opaque and shows the wall where projected), picking a
// robot with the mouse emits robotPicked, the camera moves, screenshots and meshes export.
#include "widgets/view3d/camera_control.h"
#include "widgets/view3d/view3d_test_helpers.h"
#include "widgets/view3d/vtk_view_host.h"
#include "widgets/view3d/vtk_view_widget.h"

#include <vtkCamera.h>
#include <vtkPLYReader.h>

#include <QApplication>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QVBoxLayout>
#include <QWindow>

#include <cmath>
#include <numbers>

using namespace cairn;
using namespace cairn::view3d;
using namespace cairn::view3d::testing;

namespace {

constexpr double Degree = std::numbers::pi / 180.0;

void look(vtkRenderer *renderer, const Eigen::Vector3d &from, const Eigen::Vector3d &at) {
  vtkCamera *c = renderer->GetActiveCamera();
  c->SetPosition(from.data());
  c->SetFocalPoint(at.data());
  c->SetViewUp(0, 0, 1);
  renderer->ResetCameraClippingRange();
}

}  // namespace

class TestView3dWidget : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void openGlIsUsableUnderXvfb();
  void rendersTheWallIntoTheFramebuffer();
  void emptyViewIsTheBackground();
  void clickingARobotPicksIt();
  void cameraTopViewOrbitPanZoomFollow();
  void exportsScreenshotAndMesh();
  void redrawsOnlyWhenSomethingChanged();
  void hostedViewRendersInItsOwnWindowAndIsGrabbed();
};

void TestView3dWidget::initTestCase() {
  QString why;
  if (!VtkViewWidget::openGlUsable(&why)) QSKIP(qPrintable(why));
  qInfo("%s", qPrintable(why));
}

void TestView3dWidget::openGlIsUsableUnderXvfb() {
  QString why;
  QVERIFY2(VtkViewWidget::openGlUsable(&why), qPrintable(why));
  QVERIFY(why.startsWith(QLatin1String("OpenGL")));
}

void TestView3dWidget::rendersTheWallIntoTheFramebuffer() {
  VtkViewWidget view;
  view.resize(480, 360);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  view.addLaserScan(wallScan(2, 3.0), {0, 0, 0});
  look(view.renderer(), {-0.5, 0.0, 0.6}, {3.0, 0.0, 0.6});  // a camera set by hand is kept
  const QImage image = view.screenshot();
  QVERIFY(!image.isNull());
  if (const QString dir = qEnvironmentVariable("CAIRN_VIEW3D_DUMP"); !dir.isEmpty())
    image.save(dir + QStringLiteral("/widget-wall.png"));
  const qreal ratio = view.devicePixelRatioF();
  QCOMPARE(image.size(), QSize(static_cast<int>(480 * ratio), static_cast<int>(360 * ratio)));
  // Opaque everywhere: VTK's zero alpha was cleared after the blit.
  for (int y = 0; y < image.height(); y += 17)
    for (int x = 0; x < image.width(); x += 17) QCOMPARE(image.pixelColor(x, y).alpha(), 255);
  const double h = view.scene().options().wallHeight;
  for (double y : {-0.8, 0.0, 0.8}) {
    for (double z : {0.2 * h, 0.8 * h}) {
      const QColor c = pixelAt(image, project(view.renderer(), {3.0, y, z}));
      QVERIFY2(shadeOf(c, robotColour(2)), qPrintable(QStringLiteral("(3, %1, %2): %3").arg(y).arg(z).arg(describe(c))));
    }
  }
  const QColor above = pixelAt(image, project(view.renderer(), {3.0, 0.0, h + 0.2}));
  QVERIFY2(isColour(above, view.scene().options().background), qPrintable(describe(above)));
}

void TestView3dWidget::emptyViewIsTheBackground() {
  VtkViewWidget view;
  view.resize(320, 240);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  const QImage image = view.screenshot();
  QVERIFY(!image.isNull());
  const Rgb bg = view.scene().options().background;
  int wrong = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      if (!isColour(image.pixelColor(x, y), bg) || image.pixelColor(x, y).alpha() != 255) ++wrong;
  QCOMPARE(wrong, 0);
}

void TestView3dWidget::clickingARobotPicksIt() {
  VtkViewWidget view;
  view.resize(480, 360);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  view.setRobotPose(1, {0.0, 0.0, 0.0});
  view.setRobotPose(2, {3.0, 1.0, 0.0});
  look(view.renderer(), {1.5, -5.0, 4.0}, {1.5, 0.5, 0.0});
  QVERIFY(view.renderNow());
  QSignalSpy picked(&view, &VtkViewWidget::robotPicked);
  const qreal ratio = view.devicePixelRatioF();
  const auto widgetPoint = [&](const Eigen::Vector3d &p) {
    const Eigen::Vector2d d = project(view.renderer(), p);
    return QPoint(static_cast<int>(std::lround(d.x() / ratio)),
                  static_cast<int>(std::lround((view.height() * ratio - 1 - d.y()) / ratio)));
  };
  QTest::mouseClick(&view, Qt::LeftButton, {}, widgetPoint({3.0, 1.0, 0.2}));
  QCOMPARE(picked.count(), 1);
  QCOMPARE(picked.at(0).at(0).toInt(), 2);
  QTest::mouseClick(&view, Qt::LeftButton, {}, widgetPoint({0.0, 0.0, 0.2}));
  QCOMPARE(picked.count(), 2);
  QCOMPARE(picked.at(1).at(0).toInt(), 1);
  // Empty floor far from both robots: nothing picked.
  QTest::mouseClick(&view, Qt::LeftButton, {}, QPoint(5, 5));
  QCOMPARE(picked.count(), 2);
  // A double click follows the robot.
  QSignalSpy follow(&view, &VtkViewWidget::followChanged);
  QTest::mouseDClick(&view, Qt::LeftButton, {}, widgetPoint({3.0, 1.0, 0.2}));
  QCOMPARE(view.followedRobot(), 2);
  QVERIFY(follow.count() >= 1);
}

void TestView3dWidget::cameraTopViewOrbitPanZoomFollow() {
  VtkViewWidget view;
  view.resize(400, 300);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  view.addLaserScan(wallScan(1, 3.0), {0, 0, 0});
  view.setRobotPose(1, {0, 0, 0});
  vtkCamera *camera = view.renderer()->GetActiveCamera();

  view.topView();
  QVERIFY(std::abs(camera::elevation(view.renderer()) - 90.0) < 1e-6);
  double up[3];
  camera->GetViewUp(up);
  QVERIFY(std::abs(up[1] - 1.0) < 1e-9);  // y up on screen, x right
  QVERIFY(view.renderNow());

  view.orbit(30.0, -40.0);
  QVERIFY(std::abs(camera::elevation(view.renderer()) - 50.0) < 1e-6);
  view.orbit(0.0, 80.0);  // clamped at the top, never over the pole
  QVERIFY(camera::elevation(view.renderer()) <= 90.0 + 1e-9);

  const double before = camera->GetDistance();
  view.zoom(2.0);
  QVERIFY(std::abs(camera->GetDistance() - before / 2.0) < 1e-6);

  double f0[3], f1[3];
  camera->GetFocalPoint(f0);
  view.pan(50, 0);
  camera->GetFocalPoint(f1);
  QVERIFY(std::hypot(f1[0] - f0[0], f1[1] - f0[1]) > 0.01);

  // Mouse drags do the same as the calls.
  const double elevationBefore = camera::elevation(view.renderer());
  QTest::mousePress(&view, Qt::LeftButton, {}, QPoint(200, 150));
  QMouseEvent move(QEvent::MouseMove, QPointF(200, 110), view.mapToGlobal(QPointF(200, 110)), Qt::LeftButton, Qt::LeftButton,
                   Qt::NoModifier);
  QApplication::sendEvent(&view, &move);
  QTest::mouseRelease(&view, Qt::LeftButton, {}, QPoint(200, 110));
  QVERIFY(std::abs(camera::elevation(view.renderer()) - elevationBefore) > 1.0);

  view.followRobot(1);
  QCOMPARE(view.followedRobot(), 1);
  view.setRobotPose(1, {4.0, -2.0, 0.3});
  const long framesBefore = view.framesRendered();
  QVERIFY(view.renderNow());
  QCOMPARE(view.framesRendered(), framesBefore + 1);
  double f[3];
  camera->GetFocalPoint(f);
  QVERIFY(std::abs(f[0] - 4.0) < 1e-9 && std::abs(f[1] + 2.0) < 1e-9);
  view.followRobot(99);  // unknown: stops following
  QCOMPARE(view.followedRobot(), -1);
}

void TestView3dWidget::exportsScreenshotAndMesh() {
  QTemporaryDir dir;
  VtkViewWidget view;
  view.resize(320, 240);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  view.addLaserScan(wallScan(1, 3.0), {0, 0, 0});
  QString error;
  const QString png = dir.filePath(QStringLiteral("view.png"));
  QVERIFY2(view.saveScreenshot(png, &error), qPrintable(error));
  QImage saved(png);
  QVERIFY(!saved.isNull());
  QVERIFY(saved.width() >= 320);
  const QString ply = dir.filePath(QStringLiteral("map.ply"));
  QVERIFY2(view.exportMesh(ply, &error), qPrintable(error));
  auto reader = vtkSmartPointer<vtkPLYReader>::New();
  reader->SetFileName(qPrintable(ply));
  reader->Update();
  QCOMPARE(reader->GetOutput()->GetNumberOfPolys(), vtkIdType(40));
  QVERIFY(!view.exportMesh(dir.filePath(QStringLiteral("map.3ds")), &error));
  QVERIFY(error.contains(QLatin1String("unknown mesh format")));
}

void TestView3dWidget::redrawsOnlyWhenSomethingChanged() {
  VtkViewWidget view;
  view.resize(320, 240);
  view.setFrameInterval(10);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  QTest::qWait(100);
  const long idle = view.framesRendered();
  QTest::qWait(200);
  QVERIFY(view.framesRendered() - idle <= 1);  // nothing changed: no frames
  for (int i = 0; i < 50; ++i) view.addLaserScan(wallScan(1, 3.0 + 0.1 * i), {0, 0, 0});
  QTRY_VERIFY(view.framesRendered() > idle);
  QVERIFY(view.framesRendered() - idle < 10);  // 50 scans, a few frames
}

void TestView3dWidget::hostedViewRendersInItsOwnWindowAndIsGrabbed() {
  // A page as the console has it: a toolbar-like widget above the hosted view.
  QWidget page;
  auto *layout = new QVBoxLayout(&page);
  layout->setContentsMargins(0, 0, 0, 0);
  auto *above = new QWidget(&page);
  above->setFixedHeight(60);
  above->setAutoFillBackground(true);
  layout->addWidget(above);
  auto *host = new VtkViewHost({}, &page);
  layout->addWidget(host, 1);
  page.resize(480, 420);
  page.show();
  QVERIFY(QTest::qWaitForWindowExposed(&page));
  VtkViewWidget *view = host->view();
  QTRY_VERIFY(view->isVisible());
  // The view has a native window of its own, a child of the page's window (the container
  // hands it to its nearest native ancestor), not a widget composited into the page.
  QVERIFY(view->windowHandle());
  QCOMPARE(view->windowHandle()->parent(), page.windowHandle());
  QVERIFY(view->isWindow());
  QTRY_COMPARE(view->size(), host->size());

  view->addLaserScan(wallScan(2, 3.0), {0, 0, 0});
  look(view->renderer(), {-0.5, 0.0, 0.6}, {3.0, 0.0, 0.6});
  QVERIFY(view->renderNow());
  const QImage frame = view->screenshot();
  QVERIFY(!frame.isNull());
  const qreal ratio = view->devicePixelRatioF();
  const Eigen::Vector2d d = project(view->renderer(), {3.0, 0.0, 0.6});
  const QPoint onWall(static_cast<int>(std::lround(d.x() / ratio)),
                      static_cast<int>(std::lround((view->height() * ratio - 1 - d.y()) / ratio)));
  QVERIFY2(shadeOf(frame.pixelColor(onWall * ratio), robotColour(2)), qPrintable(describe(frame.pixelColor(onWall * ratio))));

  // A grab of the page alone leaves the native view out; grabWithViews paints it in place.
  const QImage grabbed = VtkViewHost::grabWithViews(&page).toImage();
  const QPoint inPage = host->mapTo(&page, onWall);
  const QColor wall = grabbed.pixelColor(inPage * grabbed.devicePixelRatio());
  QVERIFY2(shadeOf(wall, robotColour(2)), qPrintable(describe(wall)));
  const QColor top = grabbed.pixelColor(QPoint(10, 10) * grabbed.devicePixelRatio());
  QVERIFY2(!shadeOf(top, robotColour(2)), qPrintable(describe(top)));
}

int main(int argc, char **argv) {
  QSurfaceFormat::setDefaultFormat(VtkViewWidget::defaultFormat());  // before the application
  QApplication app(argc, argv);
  TestView3dWidget test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_view3d_widget.moc"
