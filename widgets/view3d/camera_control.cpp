#include "widgets/view3d/camera_control.h"

#include <vtkCamera.h>
#include <vtkRenderer.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cairn::view3d::camera {

namespace {

constexpr double Degree = std::numbers::pi / 180.0;
constexpr double MinElevation = -85.0 * Degree;
constexpr double MaxElevation = 90.0 * Degree;

struct Spherical {
  double distance, azimuth, elevation;
};

Spherical sphericalOf(vtkCamera *c) {
  double p[3], f[3];
  c->GetPosition(p);
  c->GetFocalPoint(f);
  const Eigen::Vector3d o(p[0] - f[0], p[1] - f[1], p[2] - f[2]);
  const double d = std::max(o.norm(), 1e-6);
  double azimuth = std::atan2(o.y(), o.x());
  const double horizontal = std::hypot(o.x(), o.y());
  if (horizontal < 1e-9) {  // straight above: the view-up tells the azimuth
    double up[3];
    c->GetViewUp(up);
    azimuth = std::atan2(-up[1], -up[0]);
  }
  return {d, azimuth, std::asin(std::clamp(o.z() / d, -1.0, 1.0))};
}

void place(vtkRenderer *renderer, const Eigen::Vector3d &focal, const Spherical &s) {
  vtkCamera *c = renderer->GetActiveCamera();
  const double e = std::clamp(s.elevation, MinElevation, MaxElevation);
  const Eigen::Vector3d dir(std::cos(e) * std::cos(s.azimuth), std::cos(e) * std::sin(s.azimuth), std::sin(e));
  // The up vector orthogonal to the view direction, continuous up to the top view.
  const Eigen::Vector3d up(-std::sin(e) * std::cos(s.azimuth), -std::sin(e) * std::sin(s.azimuth), std::cos(e));
  const Eigen::Vector3d pos = focal + s.distance * dir;
  c->SetFocalPoint(focal.x(), focal.y(), focal.z());
  c->SetPosition(pos.x(), pos.y(), pos.z());
  c->SetViewUp(up.x(), up.y(), up.z());
  renderer->ResetCameraClippingRange();
}

Eigen::Vector3d focalOf(vtkCamera *c) {
  double f[3];
  c->GetFocalPoint(f);
  return {f[0], f[1], f[2]};
}

double fitDistance(vtkCamera *c, const std::array<double, 6> &b) {
  const double radius = 0.5 * std::sqrt(std::pow(b[1] - b[0], 2) + std::pow(b[3] - b[2], 2) + std::pow(b[5] - b[4], 2));
  const double half = 0.5 * c->GetViewAngle() * Degree;
  return std::max(1.05 * std::max(radius, 0.5) / std::sin(half), 1.0);
}

}  // namespace

void orbit(vtkRenderer *renderer, double azimuthDegrees, double elevationDegrees) {
  vtkCamera *c = renderer->GetActiveCamera();
  Spherical s = sphericalOf(c);
  s.azimuth += azimuthDegrees * Degree;
  s.elevation += elevationDegrees * Degree;
  place(renderer, focalOf(c), s);
}

void pan(vtkRenderer *renderer, double dx, double dy) {
  vtkCamera *c = renderer->GetActiveCamera();
  const int *size = renderer->GetSize();
  const double height = std::max(size[1], 1);
  double worldPerPixel;
  if (c->GetParallelProjection()) {
    worldPerPixel = 2.0 * c->GetParallelScale() / height;
  } else {
    worldPerPixel = 2.0 * c->GetDistance() * std::tan(0.5 * c->GetViewAngle() * Degree) / height;
  }
  double p[3], f[3], up[3];
  c->GetPosition(p);
  c->GetFocalPoint(f);
  c->GetViewUp(up);
  const Eigen::Vector3d forward = (Eigen::Vector3d(f[0], f[1], f[2]) - Eigen::Vector3d(p[0], p[1], p[2])).normalized();
  const Eigen::Vector3d u(up[0], up[1], up[2]);
  const Eigen::Vector3d right = forward.cross(u).normalized();
  // Dragging right moves the scene right: the camera goes left.
  const Eigen::Vector3d shift = worldPerPixel * (-dx * right + dy * u.normalized());
  c->SetPosition(p[0] + shift.x(), p[1] + shift.y(), p[2] + shift.z());
  c->SetFocalPoint(f[0] + shift.x(), f[1] + shift.y(), f[2] + shift.z());
  renderer->ResetCameraClippingRange();
}

void zoom(vtkRenderer *renderer, double factor) {
  if (!(factor > 0)) return;
  vtkCamera *c = renderer->GetActiveCamera();
  if (c->GetParallelProjection())
    c->SetParallelScale(c->GetParallelScale() / factor);
  else if (c->GetDistance() / factor > 0.05)
    c->Dolly(factor);
  renderer->ResetCameraClippingRange();
}

void topView(vtkRenderer *renderer, const std::optional<std::array<double, 6>> &bounds) {
  vtkCamera *c = renderer->GetActiveCamera();
  Eigen::Vector3d focal = focalOf(c);
  double distance = c->GetDistance();
  if (bounds) {
    const auto &b = *bounds;
    focal = {0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), b[4]};
    distance = fitDistance(c, b);
  }
  place(renderer, focal, {distance, -0.5 * std::numbers::pi, MaxElevation});
}

void overview(vtkRenderer *renderer, const std::optional<std::array<double, 6>> &bounds) {
  vtkCamera *c = renderer->GetActiveCamera();
  Eigen::Vector3d focal(0, 0, 0);
  double distance = 12.0;
  if (bounds) {
    const auto &b = *bounds;
    focal = {0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), b[4]};
    distance = fitDistance(c, b);
  }
  place(renderer, focal, {distance, -115.0 * Degree, 50.0 * Degree});
}

void centreOn(vtkRenderer *renderer, const Eigen::Vector3d &point) {
  vtkCamera *c = renderer->GetActiveCamera();
  double p[3], f[3];
  c->GetPosition(p);
  c->GetFocalPoint(f);
  c->SetFocalPoint(point.x(), point.y(), point.z());
  c->SetPosition(p[0] + point.x() - f[0], p[1] + point.y() - f[1], p[2] + point.z() - f[2]);
  renderer->ResetCameraClippingRange();
}

double elevation(vtkRenderer *renderer) { return sphericalOf(renderer->GetActiveCamera()).elevation / Degree; }

}  // namespace cairn::view3d::camera
