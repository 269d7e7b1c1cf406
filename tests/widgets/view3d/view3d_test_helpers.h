#pragma once
// Pixel helpers of the 3D view's render tests: read a VTK window, project world points.

#include "protocol/laser_scan_assembler.h"
#include "widgets/view3d/scene_types.h"

#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <Eigen/Core>

#include <QColor>
#include <QImage>
#include <QString>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cairn::view3d::testing {

/// A wall `distance` ahead of the robot, seen by beams from −20° to 20°, one a degree.
inline LaserScan wallScan(uint8_t robot, double distance) {
  constexpr double degree = 3.14159265358979323846 / 180.0;
  LaserScan s;
  s.robot = robot;
  s.angleMin = -20.0 * degree;
  s.angleStep = 1.0 * degree;
  for (int i = 0; i <= 40; ++i) s.ranges.push_back(distance / std::cos(s.angleMin + i * s.angleStep));
  return s;
}

/// Display position (pixels, origin bottom left) of a world point.
inline Eigen::Vector2d project(vtkRenderer *renderer, const Eigen::Vector3d &p) {
  renderer->SetWorldPoint(p.x(), p.y(), p.z(), 1.0);
  renderer->WorldToDisplay();
  const double *d = renderer->GetDisplayPoint();
  return {d[0], d[1]};
}

/// The pixel of a QImage (origin top left) at a VTK display position.
inline QColor pixelAt(const QImage &image, const Eigen::Vector2d &display) {
  const int x = static_cast<int>(std::lround(display.x()));
  const int y = image.height() - 1 - static_cast<int>(std::lround(display.y()));
  if (x < 0 || y < 0 || x >= image.width() || y >= image.height()) return {};
  return image.pixelColor(x, y);
}

/// Renders a VTK window and reads its pixels into a QImage (origin top left).
inline QImage renderToImage(vtkRenderWindow *window) {
  window->Render();
  const int *size = window->GetSize();
  const int w = size[0], h = size[1];
  unsigned char *pixels = window->GetPixelData(0, 0, w - 1, h - 1, 0);
  QImage image(w, h, QImage::Format_RGB888);
  for (int y = 0; y < h; ++y)  // VTK rows run bottom up
    std::copy_n(pixels + static_cast<std::size_t>(y) * static_cast<std::size_t>(w) * 3, static_cast<std::size_t>(w) * 3,
                image.scanLine(h - 1 - y));
  delete[] pixels;
  // CAIRN_VIEW3D_DUMP=dir keeps every rendered image, to look at a failing test.
  if (const QString dir = qEnvironmentVariable("CAIRN_VIEW3D_DUMP"); !dir.isEmpty()) {
    static int count = 0;
    image.save(QStringLiteral("%1/render-%2.png").arg(dir).arg(++count, 2, 10, QLatin1Char('0')));
  }
  return image;
}

inline QString describe(const QColor &c) { return QStringLiteral("(%1, %2, %3)").arg(c.red()).arg(c.green()).arg(c.blue()); }

/// True when `c` is the colour `expected` up to shading: the same hue (channels in the same
/// proportions within `tolerance`) and not dark.
inline bool shadeOf(const QColor &c, const Rgb &expected, double tolerance = 0.12) {
  const double m = std::max({c.redF(), c.greenF(), c.blueF()});
  const double em = std::max({expected.r, expected.g, expected.b});
  if (m < 0.25) return false;
  return std::abs(c.redF() / m - expected.r / em) < tolerance && std::abs(c.greenF() / m - expected.g / em) < tolerance &&
         std::abs(c.blueF() / m - expected.b / em) < tolerance;
}

inline bool isColour(const QColor &c, const Rgb &expected, int tolerance = 2) {
  return std::abs(c.red() - static_cast<int>(std::lround(expected.r * 255))) <= tolerance &&
         std::abs(c.green() - static_cast<int>(std::lround(expected.g * 255))) <= tolerance &&
         std::abs(c.blue() - static_cast<int>(std::lround(expected.b * 255))) <= tolerance;
}

}  // namespace cairn::view3d::testing
