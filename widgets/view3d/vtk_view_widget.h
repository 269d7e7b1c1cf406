#pragma once
// The live 3D view: VTK rendered in a Qt6 QOpenGLWidget through vtkGenericOpenGLRenderWindow
// (Debian's VTK Qt module is built against Qt5, so this is our own small bridge; see
// TOOLCHAIN.md). It owns the renderer and the TeamSceneBuilder; data calls only change the
// scene and mark it dirty, and a frame timer (30 Hz at most) redraws when something changed.
// Mouse: left drag orbits, right or middle drag pans, the wheel zooms, a click on a robot
// emits robotPicked, a double click follows it (on empty space: stops following).
// Keys: T top view, R overview, F follow the last picked robot, Esc stop following.
// Thread affinity: the GUI thread. Check openGlUsable() before creating one: Qt's offscreen
// platform crashes on GL widgets.

#include "widgets/view3d/team_scene_builder.h"

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <QImage>
#include <QOpenGLWidget>
#include <QPoint>
#include <QString>
#include <QSurfaceFormat>
#include <QTimer>

#include <memory>

class vtkObject;

namespace cairn::view3d {

class VtkViewWidget : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit VtkViewWidget(SceneOptions options = {}, QWidget *parent = nullptr);
  ~VtkViewWidget() override;

  /// The surface format VTK needs (OpenGL 3.2 core, RGBA8, depth, no multisampling). Set it
  /// with QSurfaceFormat::setDefaultFormat before the QApplication is constructed.
  static QSurfaceFormat defaultFormat();
  /// True when an OpenGL 3.2 context can be created and made current here; otherwise false
  /// and, in `why`, a sentence for the user. On success `why` names the renderer. Needs a
  /// QGuiApplication; never creates a GL widget, so it is safe on any platform.
  static bool openGlUsable(QString *why = nullptr);

  TeamSceneBuilder &scene() { return *scene_; }
  vtkRenderer *renderer() const { return renderer_; }
  vtkGenericOpenGLRenderWindow *renderWindow() const { return window_; }

  // --- Data (each marks the view dirty; the frame timer redraws) -------------------------
  void showSnapshot(const slam::SlamSnapshot &snapshot);
  void addLaserScan(const LaserScan &scan, const Eigen::Vector3d &poseAtScan, int sensor = 0);
  /// World-frame points of a robot (a placed depth cloud); see TeamSceneBuilder::addPoints.
  void addPoints(int robot, const std::vector<Eigen::Vector3f> &worldPoints, int sensor = 0);
  void setRobotPose(int robot, const Eigen::Vector3d &pose);
  void setFloor(const FloorGrid &grid);
  void setPath(int robot, const RobotPath &path);
  /// After changing scene() directly.
  void sceneChanged();
  /// Milliseconds between redraws at most (default 33).
  void setFrameInterval(int milliseconds);

  // --- Camera -----------------------------------------------------------------------------
  void overview();
  void topView();
  void orbit(double azimuthDegrees, double elevationDegrees);
  void pan(double dxPixels, double dyPixels);
  void zoom(double factor);
  /// Keeps a robot at the centre as it moves; −1 stops.
  void followRobot(int robot);
  int followedRobot() const { return followed_; }
  /// The robot at a widget position (logical pixels, origin top left), or −1.
  int robotAt(const QPoint &position) const;

  // --- Export -----------------------------------------------------------------------------
  /// The view as an image (renders first); null when there is no GL context yet.
  QImage screenshot();
  bool saveScreenshot(const QString &path, QString *error = nullptr);
  /// The accumulated map geometry as .ply, .stl or .obj (by the suffix).
  bool exportMesh(const QString &path, QString *error = nullptr) const;

  /// Renders now into the widget's framebuffer, bypassing the frame timer and the event
  /// loop, and waits for the GPU (benchmarks, tests). False without a GL context.
  bool renderNow();
  /// Frames rendered so far.
  long framesRendered() const { return frames_; }

 signals:
  void robotPicked(int robot);
  void followChanged(int robot);

 protected:
  void initializeGL() override;
  void paintGL() override;
  void resizeGL(int w, int h) override;
  void mousePressEvent(QMouseEvent *event) override;
  void mouseMoveEvent(QMouseEvent *event) override;
  void mouseReleaseEvent(QMouseEvent *event) override;
  void mouseDoubleClickEvent(QMouseEvent *event) override;
  void wheelEvent(QWheelEvent *event) override;
  void keyPressEvent(QKeyEvent *event) override;

 private:
  void onMakeCurrent(vtkObject *, unsigned long, void *);
  void onIsCurrent(vtkObject *, unsigned long, void *callData);
  void markDirty();
  void onFrameTimer();
  void syncWindowSize();
  void applyFollow();
  bool firstView();
  QPoint devicePoint(const QPoint &logical) const;

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  std::unique_ptr<TeamSceneBuilder> scene_;  ///< after renderer_: destroyed before it
  QTimer frameTimer_;
  bool dirty_ = true;
  bool viewPlaced_ = false;       ///< the camera was placed on the first data, or by the user
  vtkMTimeType cameraStamp_ = 0;  ///< the camera's time while the view placed it itself
  bool glReady_ = false;
  int followed_ = -1;
  int lastPicked_ = -1;
  long frames_ = 0;
  Qt::MouseButton dragButton_ = Qt::NoButton;
  QPoint pressPosition_;
  QPoint lastPosition_;
  bool dragged_ = false;
};

}  // namespace cairn::view3d
