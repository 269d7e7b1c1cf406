#include "widgets/view3d/vtk_view_widget.h"

#include "widgets/view3d/camera_control.h"

#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkOpenGLState.h>

#include <QGuiApplication>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QWheelEvent>

#include <cmath>

namespace cairn::view3d {

VtkViewWidget::VtkViewWidget(SceneOptions options, QWidget *parent) : QOpenGLWidget(parent) {
  setFormat(defaultFormat());
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(160, 120);

  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  // Qt owns the context and the framebuffer: VTK renders into its own framebuffer, and
  // paintGL blits that into the widget's (no blit of VTK's own at the end of a frame).
  window_->SetFrameBlitModeToNoBlit();
  window_->SetReadyForRendering(false);
  window_->SetOwnContext(0);
  window_->SetMultiSamples(0);
  window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, this, &VtkViewWidget::onMakeCurrent);
  window_->AddObserver(vtkCommand::WindowIsCurrentEvent, this, &VtkViewWidget::onIsCurrent);

  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  window_->AddRenderer(renderer_);
  scene_ = std::make_unique<TeamSceneBuilder>(renderer_, std::move(options));
  camera::overview(renderer_, std::nullopt);
  cameraStamp_ = renderer_->GetActiveCamera()->GetMTime();

  frameTimer_.setInterval(33);
  connect(&frameTimer_, &QTimer::timeout, this, &VtkViewWidget::onFrameTimer);
  frameTimer_.start();
}

VtkViewWidget::~VtkViewWidget() {
  frameTimer_.stop();
  // GL resources (buffers, shaders) are released in the widget's context.
  if (glReady_ && context()) {
    makeCurrent();
    scene_.reset();
    renderer_->RemoveAllViewProps();
    window_->Finalize();
    doneCurrent();
  }
  scene_.reset();
}

QSurfaceFormat VtkViewWidget::defaultFormat() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
  format.setRedBufferSize(8);
  format.setGreenBufferSize(8);
  format.setBlueBufferSize(8);
  format.setAlphaBufferSize(8);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setSamples(0);
  format.setStereo(false);
  return format;
}

bool VtkViewWidget::openGlUsable(QString *why) {
  const auto answer = [why](bool ok, const QString &text) {
    if (why) *why = text;
    return ok;
  };
  if (!qobject_cast<QGuiApplication *>(QCoreApplication::instance()))
    return answer(false, tr("The 3D view is off: the program runs without a graphical application."));
  const QString platform = QGuiApplication::platformName();
  if (platform == QLatin1String("offscreen") || platform == QLatin1String("minimal"))
    return answer(false, tr("The 3D view is off: the Qt platform \"%1\" has no OpenGL widgets. "
                            "Run on a desktop, or headless under xvfb-run with the xcb platform.")
                             .arg(platform));
  QOpenGLContext context;
  context.setFormat(defaultFormat());
  if (!context.create())
    return answer(false, tr("The 3D view is off: no OpenGL context can be created on the \"%1\" platform.").arg(platform));
  QOffscreenSurface surface;
  surface.setFormat(context.format());
  surface.create();
  if (!surface.isValid()) return answer(false, tr("The 3D view is off: no OpenGL surface can be created."));
  if (!context.makeCurrent(&surface)) return answer(false, tr("The 3D view is off: the OpenGL context cannot be made current."));
  const QSurfaceFormat got = context.format();
  const auto *renderer = reinterpret_cast<const char *>(context.functions()->glGetString(GL_RENDERER));
  const QString name = renderer ? QString::fromLatin1(renderer) : tr("an unknown renderer");
  context.doneCurrent();
  if (got.majorVersion() * 10 + got.minorVersion() < 32)
    return answer(false, tr("The 3D view is off: it needs OpenGL 3.2, this system gives %1.%2 (%3).")
                             .arg(got.majorVersion())
                             .arg(got.minorVersion())
                             .arg(name));
  return answer(true, tr("OpenGL %1.%2 on %3").arg(got.majorVersion()).arg(got.minorVersion()).arg(name));
}

// --- The bridge ---------------------------------------------------------------------------

void VtkViewWidget::onMakeCurrent(vtkObject *, unsigned long, void *) {
  // Not QOpenGLWidget::makeCurrent(): it would rebind Qt's framebuffer behind VTK's state
  // cache (blank image, GL_FRAMEBUFFER_UNSUPPORTED). Only make the context current.
  QOpenGLContext *ctx = context();
  if (ctx && QOpenGLContext::currentContext() != ctx && ctx->surface()) ctx->makeCurrent(ctx->surface());
}

void VtkViewWidget::onIsCurrent(vtkObject *, unsigned long, void *callData) {
  if (callData) *static_cast<bool *>(callData) = context() && QOpenGLContext::currentContext() == context();
}

void VtkViewWidget::syncWindowSize() {
  const qreal ratio = devicePixelRatioF();
  const int w = std::max(1, static_cast<int>(std::lround(width() * ratio)));
  const int h = std::max(1, static_cast<int>(std::lround(height() * ratio)));
  const int *size = window_->GetSize();
  if (size[0] != w || size[1] != h) window_->SetSize(w, h);
}

void VtkViewWidget::initializeGL() {
  vtkOpenGLState *state = window_->GetState();
  state->Reset();
  state->vtkglDepthFunc(GL_LEQUAL);  // Qt leaves GL_LESS; VTK expects LEQUAL
  window_->SetOwnContext(0);
  window_->SetReadyForRendering(true);
  window_->OpenGLInitContext();
  syncWindowSize();
  glReady_ = true;
}

void VtkViewWidget::resizeGL(int, int) {
  syncWindowSize();
  dirty_ = true;
}

void VtkViewWidget::paintGL() {
  if (!glReady_) return;
  syncWindowSize();
  vtkCamera *camera = renderer_->GetActiveCamera();
  if (!viewPlaced_) {
    // Place the camera on the first data, unless someone has moved it meanwhile.
    if (camera->GetMTime() != cameraStamp_)
      viewPlaced_ = true;
    else
      firstView();
  }
  applyFollow();
  renderer_->ResetCameraClippingRange();

  vtkOpenGLState *state = window_->GetState();
  state->Reset();
  state->Push();
  state->vtkglDepthFunc(GL_LEQUAL);
  window_->Render();
  // VTK rendered into its display framebuffer: copy it into the widget's framebuffer.
  state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  window_->BlitDisplayFramebuffer();
  state->Pop();

  // VTK leaves alpha at 0; without this grabFramebuffer() gives a transparent image.
  QOpenGLFunctions *f = context()->functions();
  f->glBindFramebuffer(GL_FRAMEBUFFER, defaultFramebufferObject());
  f->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  f->glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  f->glClear(GL_COLOR_BUFFER_BIT);
  f->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  if (!viewPlaced_) cameraStamp_ = camera->GetMTime();
  dirty_ = false;
  ++frames_;
}

bool VtkViewWidget::renderNow() {
  // What QOpenGLWidget does before paintGL (its context current, its framebuffer bound),
  // without going through the event loop; the window shows the frame at the next update.
  if (!isVisible() || !glReady_ || !context()) return false;
  makeCurrent();
  paintGL();
  context()->functions()->glFinish();
  doneCurrent();
  return true;
}

// --- Data ---------------------------------------------------------------------------------

void VtkViewWidget::markDirty() { dirty_ = true; }

void VtkViewWidget::onFrameTimer() {
  if (dirty_ || followed_ >= 0) update();
}

void VtkViewWidget::setFrameInterval(int milliseconds) { frameTimer_.setInterval(std::max(1, milliseconds)); }

void VtkViewWidget::showSnapshot(const slam::SlamSnapshot &snapshot) {
  scene_->applySnapshot(snapshot);
  markDirty();
}

void VtkViewWidget::addLaserScan(const LaserScan &scan, const Eigen::Vector3d &pose, int sensor) {
  scene_->addLaserScan(scan, pose, sensor);
  markDirty();
}

void VtkViewWidget::addPoints(int robot, const std::vector<Eigen::Vector3f> &worldPoints, int sensor) {
  scene_->addPoints(robot, worldPoints, sensor);
  markDirty();
}

void VtkViewWidget::setRobotPose(int robot, const Eigen::Vector3d &pose) {
  scene_->setRobotPose(robot, pose);
  markDirty();
}

void VtkViewWidget::setFloor(const FloorGrid &grid) {
  scene_->setFloor(grid);
  markDirty();
}

void VtkViewWidget::setPath(int robot, const RobotPath &path) {
  scene_->setPath(robot, path);
  markDirty();
}

void VtkViewWidget::sceneChanged() { markDirty(); }

// --- Camera -------------------------------------------------------------------------------

bool VtkViewWidget::firstView() {
  const auto bounds = scene_->bounds();
  if (!bounds) return false;
  camera::overview(renderer_, bounds);
  viewPlaced_ = true;
  return true;
}

void VtkViewWidget::overview() {
  camera::overview(renderer_, scene_->bounds());
  viewPlaced_ = true;
  update();
}

void VtkViewWidget::topView() {
  camera::topView(renderer_, scene_->bounds());
  viewPlaced_ = true;
  update();
}

void VtkViewWidget::orbit(double azimuthDegrees, double elevationDegrees) {
  camera::orbit(renderer_, azimuthDegrees, elevationDegrees);
  viewPlaced_ = true;
  update();
}

void VtkViewWidget::pan(double dx, double dy) {
  syncWindowSize();
  camera::pan(renderer_, dx * devicePixelRatioF(), dy * devicePixelRatioF());
  viewPlaced_ = true;
  update();
}

void VtkViewWidget::zoom(double factor) {
  camera::zoom(renderer_, factor);
  viewPlaced_ = true;
  update();
}

void VtkViewWidget::followRobot(int robot) {
  if (robot >= 0 && !scene_->robotPose(robot)) robot = -1;
  if (robot == followed_) return;
  followed_ = robot;
  viewPlaced_ = true;
  emit followChanged(robot);
  update();
}

void VtkViewWidget::applyFollow() {
  if (followed_ < 0) return;
  const auto pose = scene_->robotPose(followed_);
  if (pose) camera::centreOn(renderer_, Eigen::Vector3d((*pose)(0), (*pose)(1), 0.0));
}

QPoint VtkViewWidget::devicePoint(const QPoint &p) const {
  // VTK's display coordinates: device pixels, origin at the bottom left.
  const qreal ratio = devicePixelRatioF();
  const int h = static_cast<int>(std::lround(height() * ratio));
  return {static_cast<int>(std::lround(p.x() * ratio)), h - 1 - static_cast<int>(std::lround(p.y() * ratio))};
}

int VtkViewWidget::robotAt(const QPoint &position) const {
  const_cast<VtkViewWidget *>(this)->syncWindowSize();
  const QPoint d = devicePoint(position);
  return scene_->robotAt(d.x(), d.y(), 20.0 * devicePixelRatioF());
}

// A drag across a 1200 px view turns it a full circle; 200 px (a flick) turns it 60°, so a
// small correction of the view stays small.
constexpr double kOrbitDegreesPerPixel = 0.3;
constexpr double kTiltDegreesPerPixel = 0.25;

void VtkViewWidget::mousePressEvent(QMouseEvent *event) {
  dragButton_ = event->button();
  pressPosition_ = lastPosition_ = event->position().toPoint();
  dragged_ = false;
  event->accept();
}

void VtkViewWidget::mouseMoveEvent(QMouseEvent *event) {
  if (dragButton_ == Qt::NoButton) return;
  const QPoint p = event->position().toPoint();
  const QPoint delta = p - lastPosition_;
  lastPosition_ = p;
  if ((p - pressPosition_).manhattanLength() > 3) dragged_ = true;
  if (!dragged_) return;
  if (dragButton_ == Qt::LeftButton && !(event->modifiers() & Qt::ShiftModifier))
    orbit(-kOrbitDegreesPerPixel * delta.x(), kTiltDegreesPerPixel * delta.y());
  else
    pan(delta.x(), delta.y());
  event->accept();
}

void VtkViewWidget::mouseReleaseEvent(QMouseEvent *event) {
  if (event->button() == dragButton_ && event->button() == Qt::LeftButton && !dragged_) {
    const int robot = robotAt(event->position().toPoint());
    if (robot >= 0) {
      lastPicked_ = robot;
      emit robotPicked(robot);
    }
  }
  dragButton_ = Qt::NoButton;
  event->accept();
}

void VtkViewWidget::mouseDoubleClickEvent(QMouseEvent *event) {
  if (event->button() != Qt::LeftButton) return;
  const int robot = robotAt(event->position().toPoint());
  if (robot >= 0) {
    lastPicked_ = robot;
    emit robotPicked(robot);
  }
  followRobot(robot);
  event->accept();
}

void VtkViewWidget::wheelEvent(QWheelEvent *event) {
  const double steps = event->angleDelta().y() / 120.0;
  if (steps != 0) zoom(std::pow(1.15, steps));
  event->accept();
}

void VtkViewWidget::keyPressEvent(QKeyEvent *event) {
  switch (event->key()) {
    case Qt::Key_T: topView(); break;
    case Qt::Key_R: overview(); break;
    case Qt::Key_F: followRobot(followed_ >= 0 ? -1 : lastPicked_); break;
    case Qt::Key_Escape: followRobot(-1); break;
    default: QOpenGLWidget::keyPressEvent(event); return;
  }
  event->accept();
}

// --- Export -------------------------------------------------------------------------------

QImage VtkViewWidget::screenshot() {
  if (!isVisible()) return {};
  return grabFramebuffer();
}

bool VtkViewWidget::saveScreenshot(const QString &path, QString *error) {
  const QImage image = screenshot();
  if (image.isNull()) {
    if (error) *error = tr("No image: the 3D view is not shown or has no OpenGL context.");
    return false;
  }
  if (!image.save(path)) {
    if (error) *error = tr("Cannot write the screenshot %1.").arg(path);
    return false;
  }
  return true;
}

bool VtkViewWidget::exportMesh(const QString &path, QString *error) const {
  std::string why;
  if (scene_->exportMesh(path.toStdString(), &why)) return true;
  if (error) *error = QString::fromStdString(why);
  return false;
}

}  // namespace cairn::view3d
