#pragma once
// Robot models: OBJ, STL or PLY files in the robot frame (metres, x forward, z up, origin
// on the ground under the centre of rotation), and the defaults in resources/models/.

#include "widgets/view3d/scene_types.h"

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <string>
#include <vector>

namespace cairn::view3d {

/// Reads a model by its suffix (.obj, .stl, .ply, any case). Null and a reason on failure.
vtkSmartPointer<vtkPolyData> loadRobotModel(const std::string &path, std::string *error);

/// File name of a default model, e.g. "wheeled_indoor.obj".
std::string defaultModelFileName(RobotModelKind kind);

/// Where the default models are looked for, in order: $CAIRN_MODELS_DIR, the installed
/// share/cairn/models, the source tree's resources/models.
std::vector<std::string> defaultModelDirectories();

/// The path of a default model in `directories`, or empty when none holds it.
std::string findDefaultModel(RobotModelKind kind, const std::vector<std::string> &directories);

/// A plain box of the robot's size, drawn when no model file can be read.
vtkSmartPointer<vtkPolyData> fallbackRobotModel(RobotModelKind kind);

}  // namespace cairn::view3d
