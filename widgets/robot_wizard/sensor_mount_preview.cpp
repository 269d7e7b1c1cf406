#include "widgets/robot_wizard/sensor_mount_preview.h"

#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace cairn::widgets {

SensorMountPreview::SensorMountPreview(QWidget *parent) : QWidget(parent) {
  setObjectName(QStringLiteral("sensorPreview"));
  setMinimumSize(220, 180);
}

void SensorMountPreview::showRobot(const RobotDefinition &robot, int selectedSensor) {
  robot_ = robot;
  selected_ = selectedSensor;
  update();
}

void SensorMountPreview::paintEvent(QPaintEvent *) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), palette().base());
  const PhysicalParameters &phys = robot_.physical;
  // Fit the footprint and every sensor with a margin.
  double extent = std::max({phys.lengthM, phys.widthM, 0.1}) / 2;
  for (const SensorDefinition &s : robot_.sensors) extent = std::max({extent, std::abs(s.mount.x), std::abs(s.mount.y)});
  extent *= 1.35;
  const double scale = std::min(width(), height()) / (2 * extent);
  p.translate(width() / 2.0, height() / 2.0);
  auto at = [scale](double x, double y) { return QPointF(x * scale, -y * scale); };

  // Grid every 10 cm, metre lines darker.
  p.setPen(QPen(palette().mid().color(), 0));
  for (int i = -int(extent * 10); i <= int(extent * 10); ++i) {
    p.setPen(QPen(i % 10 == 0 ? palette().mid().color() : palette().midlight().color(), 0));
    p.drawLine(at(i / 10.0, -extent), at(i / 10.0, extent));
    p.drawLine(at(-extent, i / 10.0), at(extent, i / 10.0));
  }
  const QRectF body(at(-phys.lengthM / 2, phys.widthM / 2), at(phys.lengthM / 2, -phys.widthM / 2));
  p.setPen(QPen(QColor(0x30, 0x50, 0x80), 2));
  p.setBrush(QColor(0x90, 0xb0, 0xe0, 120));
  if (robot_.robotClass == QLatin1String("aerial")) {
    p.drawEllipse(body);
  } else {
    p.drawRoundedRect(body, 4, 4);
    p.setBrush(QColor(0x30, 0x30, 0x30));
    const double r = phys.wheelDiameterM / 2, w = std::max(0.02, phys.wheelDiameterM / 4);
    for (double side : {1.0, -1.0})
      p.drawRect(QRectF(at(-r, side * phys.wheelBaseM / 2 + w / 2), at(r, side * phys.wheelBaseM / 2 - w / 2)));
  }
  // Forward arrow.
  p.setPen(QPen(QColor(0x30, 0x50, 0x80), 2));
  p.drawLine(at(0, 0), at(phys.lengthM / 2 * 0.8, 0));
  p.drawLine(at(phys.lengthM / 2 * 0.8, 0), at(phys.lengthM / 2 * 0.6, phys.widthM * 0.1));
  p.drawLine(at(phys.lengthM / 2 * 0.8, 0), at(phys.lengthM / 2 * 0.6, -phys.widthM * 0.1));

  for (qsizetype i = 0; i < robot_.sensors.size(); ++i) {
    const SensorDefinition &s = robot_.sensors[i];
    const bool chosen = i == selected_;
    const QColor colour = chosen ? QColor(0xd0, 0x40, 0x10) : QColor(0x10, 0x80, 0x30);
    const QPointF c = at(s.mount.x, s.mount.y);
    const double ray = extent * 0.25;
    p.setPen(QPen(colour, chosen ? 2.5 : 1.5));
    p.drawLine(c, at(s.mount.x + ray * std::cos(s.mount.yaw), s.mount.y + ray * std::sin(s.mount.yaw)));
    p.setBrush(colour);
    p.drawEllipse(c, chosen ? 5 : 4, chosen ? 5 : 4);
    p.setPen(palette().text().color());
    p.drawText(c + QPointF(6, -6), s.name);
  }
  p.resetTransform();
  p.setPen(palette().text().color());
  p.drawText(QPointF(6, height() - 6), tr("top view · x forward → · grid 10 cm"));
}

}  // namespace cairn::widgets
