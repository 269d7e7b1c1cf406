#pragma once
// Camera moves of the 3D view with z up, on a plain vtkRenderer (the widget maps mouse and
// keys to them; tests call them directly). The camera orbits its focal point on a sphere:
// azimuth about z, elevation kept between −85° and 90° (90° is the top view), so it never
// flips over the pole.

#include <Eigen/Core>

#include <array>
#include <optional>

class vtkRenderer;

namespace cairn::view3d::camera {

/// Degrees to turn about the vertical through the focal point, and up or down.
void orbit(vtkRenderer *renderer, double azimuthDegrees, double elevationDegrees);
/// Moves the camera and its focal point in the view plane by a number of pixels.
void pan(vtkRenderer *renderer, double dxPixels, double dyPixels);
/// factor > 1 moves closer (or narrows a parallel view).
void zoom(vtkRenderer *renderer, double factor);
/// Straight down onto the bounds (or the current focal point), x right and y up on screen.
void topView(vtkRenderer *renderer, const std::optional<std::array<double, 6>> &bounds);
/// An oblique view from the south-west that shows all of the bounds.
void overview(vtkRenderer *renderer, const std::optional<std::array<double, 6>> &bounds);
/// Moves camera and focal point together so the focal point is `point` (follow a robot).
void centreOn(vtkRenderer *renderer, const Eigen::Vector3d &point);
/// The camera's elevation in degrees (90 = straight down).
double elevation(vtkRenderer *renderer);

}  // namespace cairn::view3d::camera
