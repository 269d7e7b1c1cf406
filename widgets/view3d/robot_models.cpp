#include "widgets/view3d/robot_models.h"

#include <vtkCubeSource.h>
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkSTLReader.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>

namespace cairn::view3d {

namespace {

template <typename Reader>
vtkSmartPointer<vtkPolyData> readWith(const std::string &path) {
  auto reader = vtkSmartPointer<Reader>::New();
  reader->SetFileName(path.c_str());
  reader->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(reader->GetOutput());
  return out;
}

}  // namespace

vtkSmartPointer<vtkPolyData> loadRobotModel(const std::string &path, std::string *error) {
  const auto fail = [&](const std::string &why) {
    if (error) *error = why;
    return vtkSmartPointer<vtkPolyData>();
  };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return fail("no model file " + path);
  std::string suffix = std::filesystem::path(path).extension().string();
  std::transform(suffix.begin(), suffix.end(), suffix.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  vtkSmartPointer<vtkPolyData> model;
  if (suffix == ".obj")
    model = readWith<vtkOBJReader>(path);
  else if (suffix == ".stl")
    model = readWith<vtkSTLReader>(path);
  else if (suffix == ".ply")
    model = readWith<vtkPLYReader>(path);
  else
    return fail("unknown model format " + suffix + " (OBJ, STL or PLY): " + path);
  if (model->GetNumberOfPoints() == 0 || model->GetNumberOfCells() == 0) return fail("no geometry in the model " + path);
  return model;
}

std::string defaultModelFileName(RobotModelKind kind) {
  return kind == RobotModelKind::TrackedOutdoor ? "tracked_outdoor.ply" : "wheeled_indoor.obj";
}

std::vector<std::string> defaultModelDirectories() {
  std::vector<std::string> dirs;
  if (const char *env = std::getenv("CAIRN_MODELS_DIR"); env && *env) dirs.emplace_back(env);
#ifdef CAIRN_MODELS_INSTALL_DIR
  dirs.emplace_back(CAIRN_MODELS_INSTALL_DIR);
#endif
#ifdef CAIRN_MODELS_SOURCE_DIR
  dirs.emplace_back(CAIRN_MODELS_SOURCE_DIR);
#endif
  return dirs;
}

std::string findDefaultModel(RobotModelKind kind, const std::vector<std::string> &directories) {
  const std::string name = defaultModelFileName(kind);
  for (const auto &dir : directories) {
    std::error_code ec;
    const auto candidate = std::filesystem::path(dir) / name;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate.string();
  }
  return {};
}

vtkSmartPointer<vtkPolyData> fallbackRobotModel(RobotModelKind kind) {
  auto cube = vtkSmartPointer<vtkCubeSource>::New();
  if (kind == RobotModelKind::TrackedOutdoor) {
    cube->SetXLength(0.8);
    cube->SetYLength(0.74);
    cube->SetZLength(0.4);
    cube->SetCenter(0, 0, 0.2);
  } else {
    cube->SetXLength(0.44);
    cube->SetYLength(0.4);
    cube->SetZLength(0.3);
    cube->SetCenter(0, 0, 0.15);
  }
  cube->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(cube->GetOutput());
  return out;
}

}  // namespace cairn::view3d
