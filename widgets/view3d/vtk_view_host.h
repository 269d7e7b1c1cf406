#pragma once
// Hosts a VtkViewWidget in a native window of its own inside a page. A QOpenGLWidget
// anywhere in a window (shown or not) switches that whole window to OpenGL composition:
// every repaint of any widget uploads the window's pixels as a texture and draws them
// again, which on a software renderer (Mesa llvmpipe) costs the console's UI thread tens
// of milliseconds per frame at 25 Hz (bench_console_latency). Kept in its own top-level
// widget, embedded with QWidget::createWindowContainer, the GL view composites only its
// own pixels and only while it is shown; the rest of the console stays on raster flushes.
// The view is still an ordinary widget for input, focus, picking and screenshots; but a
// QWidget::grab() of the page does not contain it: use grabWithViews().
// Thread affinity: the GUI thread. Create one only where VtkViewWidget::openGlUsable().

#include "widgets/view3d/vtk_view_widget.h"

#include <QPixmap>
#include <QWidget>

namespace cairn::view3d {

class VtkViewHost : public QWidget {
  Q_OBJECT
 public:
  explicit VtkViewHost(SceneOptions options = {}, QWidget *parent = nullptr);
  /// Deletes the view before the window container, which would otherwise delete the
  /// view's window from under it.
  ~VtkViewHost() override;

  VtkViewWidget *view() const { return view_; }

  /// widget->grab() with every shown hosted 3D view inside it painted in place (a grab
  /// of the widgets alone leaves native child windows out).
  static QPixmap grabWithViews(QWidget *widget);

 private:
  VtkViewWidget *view_ = nullptr;
  QWidget *container_ = nullptr;
};

}  // namespace cairn::view3d
