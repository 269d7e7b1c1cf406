#pragma once
// Geometry that only grows (scan points, scan walls, trajectories), kept in chunks of a
// fixed capacity, each its own polydata, mapper and actor. Only the newest chunk changes,
// so a frame re-uploads at most that chunk's buffers: a full chunk is sealed and its GPU
// buffers stay as they are. Capacity is allocated when a chunk opens, so appending never
// reallocates and memory grows by whole chunks, linearly with the data.
// Thread affinity: the thread that renders the renderer (the GUI thread).

#include "widgets/view3d/scene_types.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderer.h>
#include <vtkScalarsToColors.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

class vtkAppendPolyData;

namespace cairn::view3d {

class ChunkedGeometry {
 public:
  enum class Primitive { Points, Quads, Segments };
  /// Point data arrays: the coordinates again as "position" (shares the buffer of the
  /// points, for colouring by height) and "sensor" (uint8), for colouring by sensor.
  static constexpr const char *PositionArray = "position";
  static constexpr const char *SensorArray = "sensor";

  /// `style` is applied to every chunk's actor when it is made (point size, lighting …).
  ChunkedGeometry(vtkRenderer *renderer, Primitive primitive, int chunkPoints, std::function<void(vtkActor *)> style);
  ~ChunkedGeometry();
  ChunkedGeometry(const ChunkedGeometry &) = delete;
  ChunkedGeometry &operator=(const ChunkedGeometry &) = delete;

  void addPoint(const Eigen::Vector3f &p, std::uint8_t sensor);
  /// A quad a-b-c-d (counter-clockwise seen from the front).
  void addQuad(const Eigen::Vector3f &a, const Eigen::Vector3f &b, const Eigen::Vector3f &c, const Eigen::Vector3f &d,
               std::uint8_t sensor);
  void addSegment(const Eigen::Vector3f &a, const Eigen::Vector3f &b, std::uint8_t sensor);
  /// Marks what was appended since the last call as modified (once per batch, not per point).
  void commit();

  /// Colours by the actor's colour (lut == nullptr) or by an array through a lookup table.
  void setColouring(const Rgb &colour, vtkScalarsToColors *lut, const char *array);
  void setVisible(bool visible);
  /// Scales every chunk's actor (the walls' height is changed this way, without a rebuild).
  void setScale(double sx, double sy, double sz);
  /// Applies a function to every chunk's actor, now and to chunks made later.
  void restyle(std::function<void(vtkActor *)> style);
  /// Called after a new chunk's actor was added to the renderer.
  void setOnNewChunk(std::function<void()> callback) { onNewChunk_ = std::move(callback); }

  long pointCount() const { return points_; }
  long cellCount() const { return cells_; }
  std::size_t chunkCount() const { return chunks_.size(); }
  /// Bytes held in the chunks' arrays (allocated capacity), for the memory figures.
  std::size_t allocatedBytes() const;
  /// Adds every non-empty chunk (actor transform applied) to an append filter, with a
  /// "rgb" point array in `colour` so an export keeps the robot's colour.
  void appendTo(vtkAppendPolyData *append, const Rgb &colour) const;
  std::vector<vtkActor *> actors() const;

 private:
  struct Chunk {
    vtkSmartPointer<vtkPolyData> data;
    vtkSmartPointer<vtkPoints> points;
    vtkSmartPointer<vtkCellArray> cells;
    vtkSmartPointer<vtkUnsignedCharArray> sensor;
    vtkSmartPointer<vtkPolyDataMapper> mapper;
    vtkSmartPointer<vtkActor> actor;
    bool dirty = false;
  };
  /// The chunk that takes `needed` more points, opening a new one when the last is full.
  Chunk &room(int needed);
  void applyColour(Chunk &chunk) const;
  void markDirty(Chunk &chunk);

  vtkRenderer *renderer_;
  Primitive primitive_;
  int chunkPoints_;
  std::function<void(vtkActor *)> style_;
  std::function<void()> onNewChunk_;
  std::vector<Chunk> chunks_;
  std::vector<std::size_t> dirty_;
  long points_ = 0;
  long cells_ = 0;
  Rgb colour_;
  vtkSmartPointer<vtkScalarsToColors> lut_;
  const char *array_ = nullptr;
  bool visible_ = true;
  double scale_[3] = {1, 1, 1};
};

}  // namespace cairn::view3d
