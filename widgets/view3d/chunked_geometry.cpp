#include "widgets/view3d/chunked_geometry.h"

#include <vtkAppendPolyData.h>
#include <vtkPointData.h>
#include <vtkProperty.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>

#include <algorithm>

namespace cairn::view3d {

namespace {

int pointsPerCell(ChunkedGeometry::Primitive primitive) {
  switch (primitive) {
    case ChunkedGeometry::Primitive::Points: return 1;
    case ChunkedGeometry::Primitive::Quads: return 4;
    case ChunkedGeometry::Primitive::Segments: return 2;
  }
  return 1;
}

}  // namespace

ChunkedGeometry::ChunkedGeometry(vtkRenderer *renderer, Primitive primitive, int chunkPoints,
                                 std::function<void(vtkActor *)> style)
    : renderer_(renderer),
      primitive_(primitive),
      chunkPoints_(std::max(chunkPoints, 4 * pointsPerCell(primitive))),
      style_(std::move(style)) {}

ChunkedGeometry::~ChunkedGeometry() {
  for (auto &chunk : chunks_) renderer_->RemoveActor(chunk.actor);
}

ChunkedGeometry::Chunk &ChunkedGeometry::room(int needed) {
  if (!chunks_.empty()) {
    Chunk &last = chunks_.back();
    if (last.points->GetNumberOfPoints() + needed <= chunkPoints_) return last;
  }
  const int perCell = pointsPerCell(primitive_);
  Chunk chunk;
  chunk.points = vtkSmartPointer<vtkPoints>::New();
  chunk.points->SetDataTypeToFloat();
  chunk.points->Allocate(chunkPoints_);
  chunk.points->GetData()->SetName(PositionArray);
  chunk.cells = vtkSmartPointer<vtkCellArray>::New();
  chunk.cells->Use32BitStorage();
  chunk.cells->AllocateExact(chunkPoints_ / perCell, chunkPoints_);
  chunk.sensor = vtkSmartPointer<vtkUnsignedCharArray>::New();
  chunk.sensor->SetName(SensorArray);
  chunk.sensor->Allocate(chunkPoints_);
  chunk.data = vtkSmartPointer<vtkPolyData>::New();
  chunk.data->SetPoints(chunk.points);
  switch (primitive_) {
    case Primitive::Points: chunk.data->SetVerts(chunk.cells); break;
    case Primitive::Quads: chunk.data->SetPolys(chunk.cells); break;
    case Primitive::Segments: chunk.data->SetLines(chunk.cells); break;
  }
  chunk.data->GetPointData()->AddArray(chunk.points->GetData());
  chunk.data->GetPointData()->AddArray(chunk.sensor);
  chunk.mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  chunk.mapper->SetInputData(chunk.data);
  chunk.mapper->StaticOn();  // no pipeline upstream: skip the update pass
  chunk.actor = vtkSmartPointer<vtkActor>::New();
  chunk.actor->SetMapper(chunk.mapper);
  chunk.actor->SetVisibility(visible_);
  chunk.actor->SetScale(scale_);
  if (style_) style_(chunk.actor);
  applyColour(chunk);
  renderer_->AddActor(chunk.actor);
  chunks_.push_back(std::move(chunk));
  if (onNewChunk_) onNewChunk_();
  return chunks_.back();
}

void ChunkedGeometry::markDirty(Chunk &chunk) {
  if (!chunk.dirty) {
    chunk.dirty = true;
    dirty_.push_back(static_cast<std::size_t>(&chunk - chunks_.data()));
  }
}

void ChunkedGeometry::addPoint(const Eigen::Vector3f &p, std::uint8_t sensor) {
  Chunk &chunk = room(1);
  const vtkIdType id = chunk.points->InsertNextPoint(p.x(), p.y(), p.z());
  chunk.sensor->InsertNextValue(sensor);
  chunk.cells->InsertNextCell(1, &id);
  ++points_;
  ++cells_;
  markDirty(chunk);
}

void ChunkedGeometry::addQuad(const Eigen::Vector3f &a, const Eigen::Vector3f &b, const Eigen::Vector3f &c,
                              const Eigen::Vector3f &d, std::uint8_t sensor) {
  Chunk &chunk = room(4);
  vtkIdType ids[4];
  const Eigen::Vector3f *corners[4] = {&a, &b, &c, &d};
  for (int i = 0; i < 4; ++i) {
    ids[i] = chunk.points->InsertNextPoint(corners[i]->x(), corners[i]->y(), corners[i]->z());
    chunk.sensor->InsertNextValue(sensor);
  }
  chunk.cells->InsertNextCell(4, ids);
  points_ += 4;
  ++cells_;
  markDirty(chunk);
}

void ChunkedGeometry::addSegment(const Eigen::Vector3f &a, const Eigen::Vector3f &b, std::uint8_t sensor) {
  Chunk &chunk = room(2);
  vtkIdType ids[2];
  ids[0] = chunk.points->InsertNextPoint(a.x(), a.y(), a.z());
  ids[1] = chunk.points->InsertNextPoint(b.x(), b.y(), b.z());
  chunk.sensor->InsertNextValue(sensor);
  chunk.sensor->InsertNextValue(sensor);
  chunk.cells->InsertNextCell(2, ids);
  points_ += 2;
  ++cells_;
  markDirty(chunk);
}

void ChunkedGeometry::commit() {
  for (std::size_t index : dirty_) {
    Chunk &chunk = chunks_[index];
    chunk.points->Modified();
    chunk.sensor->Modified();
    chunk.cells->Modified();
    chunk.data->Modified();
    chunk.dirty = false;
  }
  dirty_.clear();
}

void ChunkedGeometry::applyColour(Chunk &chunk) const {
  chunk.actor->GetProperty()->SetColor(colour_.r, colour_.g, colour_.b);
  if (lut_ && array_) {
    chunk.mapper->SetLookupTable(lut_);
    chunk.mapper->UseLookupTableScalarRangeOn();
    chunk.mapper->SetScalarModeToUsePointFieldData();
    chunk.mapper->SelectColorArray(array_);
    chunk.mapper->SetColorModeToMapScalars();
    chunk.mapper->ScalarVisibilityOn();
  } else {
    chunk.mapper->ScalarVisibilityOff();
  }
}

void ChunkedGeometry::setColouring(const Rgb &colour, vtkScalarsToColors *lut, const char *array) {
  colour_ = colour;
  lut_ = lut;
  array_ = array;
  for (auto &chunk : chunks_) applyColour(chunk);
}

void ChunkedGeometry::setVisible(bool visible) {
  visible_ = visible;
  for (auto &chunk : chunks_) chunk.actor->SetVisibility(visible);
}

void ChunkedGeometry::setScale(double sx, double sy, double sz) {
  scale_[0] = sx;
  scale_[1] = sy;
  scale_[2] = sz;
  for (auto &chunk : chunks_) chunk.actor->SetScale(scale_);
}

void ChunkedGeometry::restyle(std::function<void(vtkActor *)> style) {
  style_ = std::move(style);
  if (!style_) return;
  for (auto &chunk : chunks_) style_(chunk.actor);
}

std::size_t ChunkedGeometry::allocatedBytes() const {
  std::size_t bytes = 0;
  for (const auto &chunk : chunks_) {
    bytes += static_cast<std::size_t>(chunk.points->GetData()->GetActualMemorySize()) * 1024;
    bytes += static_cast<std::size_t>(chunk.cells->GetActualMemorySize()) * 1024;
    bytes += static_cast<std::size_t>(chunk.sensor->GetActualMemorySize()) * 1024;
  }
  return bytes;
}

void ChunkedGeometry::appendTo(vtkAppendPolyData *append, const Rgb &colour) const {
  const auto byte = [](double v) { return static_cast<unsigned char>(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5); };
  for (const auto &chunk : chunks_) {
    const vtkIdType n = chunk.points->GetNumberOfPoints();
    if (n == 0) continue;
    auto copy = vtkSmartPointer<vtkPolyData>::New();
    copy->ShallowCopy(chunk.data);
    auto rgb = vtkSmartPointer<vtkUnsignedCharArray>::New();
    rgb->SetName("rgb");
    rgb->SetNumberOfComponents(3);
    rgb->SetNumberOfTuples(n);
    const unsigned char c[3] = {byte(colour.r), byte(colour.g), byte(colour.b)};
    for (vtkIdType i = 0; i < n; ++i) rgb->SetTypedTuple(i, c);
    copy->GetPointData()->AddArray(rgb);
    if (scale_[0] != 1 || scale_[1] != 1 || scale_[2] != 1) {
      auto transform = vtkSmartPointer<vtkTransform>::New();
      transform->Scale(scale_);
      auto filter = vtkSmartPointer<vtkTransformPolyDataFilter>::New();
      filter->SetInputData(copy);
      filter->SetTransform(transform);
      filter->Update();
      copy = filter->GetOutput();
    }
    append->AddInputData(copy);
  }
}

std::vector<vtkActor *> ChunkedGeometry::actors() const {
  std::vector<vtkActor *> out;
  out.reserve(chunks_.size());
  for (const auto &chunk : chunks_) out.push_back(chunk.actor);
  return out;
}

}  // namespace cairn::view3d
