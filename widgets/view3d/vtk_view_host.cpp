#include "widgets/view3d/vtk_view_host.h"

#include <QPainter>
#include <QVBoxLayout>
#include <QWindow>

namespace cairn::view3d {

VtkViewHost::VtkViewHost(SceneOptions options, QWidget *parent) : QWidget(parent) {
  view_ = new VtkViewWidget(std::move(options));  // no parent: a top-level of its own
  view_->setObjectName(QStringLiteral("view3d"));
  view_->winId();  // creates its QWindow, reparented into the container below
  container_ = QWidget::createWindowContainer(view_->windowHandle(), this);
  container_->setObjectName(QStringLiteral("view3dContainer"));
  container_->setMinimumSize(view_->minimumSize());
  container_->setFocusPolicy(Qt::StrongFocus);  // focus goes on to the view (its keys)
  auto *layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(container_);
}

VtkViewHost::~VtkViewHost() {
  // The container owns the window it embeds, but that window belongs to the view's
  // widget: deleting the view first leaves the container nothing to delete.
  delete view_;
  view_ = nullptr;
}

QPixmap VtkViewHost::grabWithViews(QWidget *widget) {
  QPixmap picture = widget->grab();
  QPainter painter(&picture);
  for (VtkViewHost *host : widget->findChildren<VtkViewHost *>()) {
    if (!host->isVisible() || !host->view_) continue;
    const QImage frame = host->view_->screenshot();
    if (frame.isNull()) continue;
    const QPoint at = host->container_->mapTo(widget, QPoint(0, 0));
    painter.drawImage(QRectF(QPointF(at), QSizeF(host->container_->size())), frame);
  }
  return picture;
}

}  // namespace cairn::view3d
