#include "widgets/maps/grid_editor_canvas.h"

#include "maps/line_map_edit.h"

#include <QCursor>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QUndoCommand>
#include <QUndoStack>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cairn::widgets {

namespace {
// Free is tinted green and unknown blue-grey: over a plan's black wall line a white free
// tint looked grey, the colour of unknown. The plan still shows through both.
const QColor kFree(110, 215, 130, 70);
const QColor kOccupied(20, 20, 24, 215);
const QColor kUnknown(120, 130, 175, 165);
constexpr double kMinCellLinePx = 6.0;  // cell outlines only when cells are this big on screen

/// A stroke, a line, a rectangle or a fill: the cells that changed. Already applied when
/// pushed, so the first redo() does nothing.
class CellEditCommand : public QUndoCommand {
 public:
  CellEditCommand(GridEditorCanvas *canvas, maps::GridEdit edit, const QString &text)
      : QUndoCommand(text), canvas_(canvas), edit_(std::move(edit)) {}
  void undo() override { canvas_->replayEdit(edit_, true); }
  void redo() override {
    if (first_) {
      first_ = false;
      return;
    }
    canvas_->replayEdit(edit_, false);
  }

 private:
  GridEditorCanvas *canvas_;
  maps::GridEdit edit_;
  bool first_ = true;
};

/// A new grid, scale or origin (automatic generation, opening a map, the scale tool).
class StateCommand : public QUndoCommand {
 public:
  StateCommand(GridEditorCanvas *canvas, GridEditorState before, GridEditorState after, const QString &text, int mergeId)
      : QUndoCommand(text), canvas_(canvas), before_(std::move(before)), after_(std::move(after)), mergeId_(mergeId) {}
  void undo() override { canvas_->restoreState(before_); }
  void redo() override { canvas_->restoreState(after_); }
  int id() const override { return mergeId_; }
  bool mergeWith(const QUndoCommand *other) override {
    if (other->id() != mergeId_ || mergeId_ < 0) return false;
    after_ = static_cast<const StateCommand *>(other)->after_;
    return true;
  }

 private:
  GridEditorCanvas *canvas_;
  GridEditorState before_, after_;
  int mergeId_;
};

const char *stateName(maps::CellState s) {
  switch (s) {
    case maps::CellState::Free: return "free";
    case maps::CellState::Occupied: return "occupied";
    case maps::CellState::Unknown: return "unknown";
  }
  return "?";
}

/// Blue (cheap) → green → red (expensive), as the thesis's cost-field figures.
QRgb costColour(double t) {
  const double hue = (1.0 - std::clamp(t, 0.0, 1.0)) * 240.0;
  return qPremultiply(QColor::fromHsvF(float(hue / 360.0), 0.85f, 1.0f, 0.55f).rgba());
}
}  // namespace

GridEditorCanvas::GridEditorCanvas(QUndoStack *undo, QWidget *parent) : MapCanvas(parent), undo_(undo) {
  setObjectName(QStringLiteral("gridEditorCanvas"));
}

// --- Document -----------------------------------------------------------------------------

void GridEditorCanvas::setPlan(const cv::Mat &plan) {
  plan_ = plan.clone();
  planImage_ =
      plan_.empty()
          ? QImage()
          : QImage(plan_.data, plan_.cols, plan_.rows, static_cast<qsizetype>(plan_.step), QImage::Format_Grayscale8).copy();
  invalidateLayers();
}

QRectF GridEditorCanvas::planRect() const {
  if (plan_.empty()) return {};
  const double s = state_.cmPerPixel / 100.0;
  return {state_.planOrigin.x, state_.planOrigin.y, plan_.cols * s, plan_.rows * s};
}

maps::PlanPixel GridEditorCanvas::planPixelAt(QPointF world) const {
  const double s = state_.cmPerPixel / 100.0;
  return {(world.x() - state_.planOrigin.x) / s, plan_.rows - (world.y() - state_.planOrigin.y) / s};
}

void GridEditorCanvas::changeState(const GridEditorState &state, const QString &text, int mergeId) {
  undo_->push(new StateCommand(this, state_, state, text, mergeId));  // push() calls redo()
}

void GridEditorCanvas::restoreState(const GridEditorState &state) {
  if (state.lines.segments().size() != state_.lines.segments().size()) selectedLines_.clear();
  const bool newGrid = state.grid.cols() != state_.grid.cols() || state.grid.rows() != state_.grid.rows() ||
                       state.grid.cells() != state_.grid.cells();
  state_ = state;
  rebuildGridImage();
  if (newGrid) {
    costImage_ = QImage();  // the plan was on the old cells
    path_.clear();
  }
  emit gridChanged();
  emit stateChanged();
}

int GridEditorCanvas::paint(const std::vector<maps::CellIndex> &cells, maps::CellState state, const QString &text) {
  maps::GridEdit edit = maps::paintCells(state_.grid, cells, state);
  if (edit.empty()) return 0;
  updateGridImage(edit);
  const int changed = int(edit.size());
  undo_->push(new CellEditCommand(this, std::move(edit), text));
  emit gridChanged();
  return changed;
}

void GridEditorCanvas::replayEdit(const maps::GridEdit &edit, bool undo) {
  if (undo)
    maps::revertEdit(state_.grid, edit);
  else
    maps::applyEdit(state_.grid, edit);
  updateGridImage(edit);
  emit gridChanged();
}

void GridEditorCanvas::rebuildGridImage() {
  gridImage_ = gridImage(state_.grid, kFree, kOccupied, kUnknown);
  invalidateLayers();
}

void GridEditorCanvas::updateGridImage(const maps::GridEdit &edit) {
  if (gridImage_.width() != state_.grid.cols() || gridImage_.height() != state_.grid.rows()) return rebuildGridImage();
  if (edit.empty()) return;
  const QRgb f = qPremultiply(kFree.rgba()), o = qPremultiply(kOccupied.rgba()), u = qPremultiply(kUnknown.rgba());
  int c0 = state_.grid.cols(), c1 = -1, r0 = state_.grid.rows(), r1 = -1;
  for (const maps::CellChange &c : edit) {
    const maps::CellIndex cell = state_.grid.cellOfIndex(c.index);
    const maps::CellState s = state_.grid.cells()[c.index];
    reinterpret_cast<QRgb *>(gridImage_.scanLine(state_.grid.rows() - 1 - cell.row))[cell.col] = s == maps::CellState::Free ? f
                                                                                                 : s == maps::CellState::Occupied
                                                                                                     ? o
                                                                                                     : u;
    c0 = std::min(c0, cell.col), c1 = std::max(c1, cell.col), r0 = std::min(r0, cell.row), r1 = std::max(r1, cell.row);
  }
  // Only the changed cells' rectangle is redrawn into the layers and repainted.
  const maps::OccupancyGrid &g = state_.grid;
  const QPointF a = worldToWidget({g.origin().x + c0 * g.cellWidth(), g.origin().y + r0 * g.cellHeight()});
  const QPointF b = worldToWidget({g.origin().x + (c1 + 1) * g.cellWidth(), g.origin().y + (r1 + 1) * g.cellHeight()});
  const QRect changed = QRectF(a, b).normalized().toAlignedRect().adjusted(-2, -2, 2, 2).intersected(rect());
  layersDirty_ += changed;
  update(changed);
}

void GridEditorCanvas::invalidateLayers() {
  layersStale_ = true;
  update();
}

// --- Tools --------------------------------------------------------------------------------

void GridEditorCanvas::setTool(Tool tool) {
  tool_ = tool;
  scaleMarks_.clear();
  anchor_.reset();
  setCursor(tool == Tool::Pan ? Qt::OpenHandCursor : Qt::CrossCursor);
  update();
}

void GridEditorCanvas::setPlanOpacity(double opacity) {
  planOpacity_ = std::clamp(opacity, 0.0, 1.0);
  invalidateLayers();
}

void GridEditorCanvas::setCellLinesVisible(bool visible) {
  cellLines_ = visible;
  invalidateLayers();
}

void GridEditorCanvas::fitAll() {
  QRectF world = planRect();
  if (!state_.grid.empty()) world = world.isEmpty() ? gridRect(state_.grid) : world.united(gridRect(state_.grid));
  if (!world.isEmpty()) fitRect(world);
}

void GridEditorCanvas::setStart(std::optional<maps::WorldPoint> start) {
  start_ = start;
  update();
}

void GridEditorCanvas::setGoals(const std::vector<maps::WorldPoint> &goals) {
  goals_ = goals;
  update();
}

void GridEditorCanvas::showPlan(const std::vector<maps::WorldPoint> &path, const std::vector<double> &costField) {
  path_ = path;
  costImage_ = QImage();
  const maps::OccupancyGrid &g = state_.grid;
  if (costField.size() == g.cellCount() && !costField.empty()) {
    double maxCost = 0;
    for (const double c : costField)
      if (std::isfinite(c)) maxCost = std::max(maxCost, c);
    costImage_ = QImage(g.cols(), g.rows(), QImage::Format_ARGB32_Premultiplied);
    costImage_.fill(Qt::transparent);
    for (int row = 0; row < g.rows(); ++row) {
      auto *line = reinterpret_cast<QRgb *>(costImage_.scanLine(g.rows() - 1 - row));
      for (int col = 0; col < g.cols(); ++col) {
        const double c = costField[g.indexOf({col, row})];
        if (std::isfinite(c)) line[col] = costColour(maxCost > 0 ? c / maxCost : 0.0);
      }
    }
  }
  invalidateLayers();
}

QPointF GridEditorCanvas::lineToWorld(maps::WorldPoint f) const {
  const maps::LineMap &l = state_.lines;
  const double s = l.cmPerPixel() / 100.0;
  return {state_.planOrigin.x + l.imageWidth() * s / 2 + f.x, state_.planOrigin.y + l.imageHeight() * s / 2 + f.y};
}

maps::WorldPoint GridEditorCanvas::worldToLine(QPointF w) const {
  const QPointF zero = lineToWorld({0, 0});
  return {w.x() - zero.x(), w.y() - zero.y()};
}

void GridEditorCanvas::setSelectedLines(const std::vector<int> &indices) {
  selectedLines_.clear();
  for (int i : indices)
    if (i >= 0 && i < int(state_.lines.segments().size()) &&
        std::find(selectedLines_.begin(), selectedLines_.end(), i) == selectedLines_.end())
      selectedLines_.push_back(i);
  update();
}

void GridEditorCanvas::deleteSelectedLines() {
  if (selectedLines_.empty()) return;
  GridEditorState s = state_;
  std::vector<int> doomed = selectedLines_;
  std::sort(doomed.rbegin(), doomed.rend());
  for (int i : doomed) s.lines.segments().erase(s.lines.segments().begin() + i);
  selectedLines_.clear();
  changeState(s, doomed.size() == 1 ? tr("Delete a line") : tr("Delete %1 lines").arg(doomed.size()));
}

bool GridEditorCanvas::joinSelectedLines() {
  if (selectedLines_.size() != 2) return false;
  GridEditorState s = state_;
  auto &segments = s.lines.segments();
  const int a = std::min(selectedLines_[0], selectedLines_[1]), b = std::max(selectedLines_[0], selectedLines_[1]);
  segments[std::size_t(a)] = maps::joinSegments(segments[std::size_t(a)], segments[std::size_t(b)]);
  segments.erase(segments.begin() + b);
  changeState(s, tr("Join lines"));
  selectedLines_ = {a};
  update();
  return true;
}

std::optional<maps::CellIndex> GridEditorCanvas::cellAt(QPointF widgetPosition) const {
  if (state_.grid.empty()) return std::nullopt;
  const QPointF w = widgetToWorld(widgetPosition);
  return state_.grid.cellAt({w.x(), w.y()});
}

QString GridEditorCanvas::describe(QPointF widgetPosition) const {
  const QPointF w = widgetToWorld(widgetPosition);
  QString text = tr("x %1 m, y %2 m").arg(w.x(), 0, 'f', 2).arg(w.y(), 0, 'f', 2);
  if (const auto cell = cellAt(widgetPosition))
    text += tr(" · cell (%1, %2) %3").arg(cell->col).arg(cell->row).arg(QLatin1String(stateName(state_.grid.at(*cell))));
  else if (!state_.grid.empty())
    text += tr(" · off the grid");
  if (hasPlan()) {
    const maps::PlanPixel p = planPixelAt(w);
    if (p.u >= 0 && p.v >= 0 && p.u < plan_.cols && p.v < plan_.rows)
      text += tr(" · plan px (%1, %2)").arg(int(p.u)).arg(int(p.v));
  }
  return text;
}

// --- Mouse --------------------------------------------------------------------------------

maps::CellState GridEditorCanvas::stateOfButton(Qt::MouseButton button) {
  switch (button) {
    case Qt::RightButton: return maps::CellState::Free;
    case Qt::MiddleButton: return maps::CellState::Unknown;
    default: return maps::CellState::Occupied;
  }
}

void GridEditorCanvas::mousePressEvent(QMouseEvent *event) {
  if (button_ != Qt::NoButton) return;  // one gesture at a time; other buttons wait
  button_ = event->button();
  lastPosition_ = event->position();
  const QPointF world = widgetToWorld(event->position());
  if (tool_ == Tool::Pan || (event->modifiers() & Qt::ControlModifier)) {
    panning_ = true;
    userView_ = true;
    setCursor(Qt::ClosedHandCursor);
    return;
  }
  const std::optional<maps::CellIndex> cell = cellAt(event->position());
  switch (tool_) {
    case Tool::Brush:
      if (!cell) break;
      anchor_ = cell;
      stroke_ = maps::paintCells(state_.grid, maps::brushCells(state_.grid, *cell, brushRadius_), stateOfButton(button_));
      updateGridImage(stroke_);
      break;
    case Tool::Line:
    case Tool::Rectangle:
      anchor_ = cell;
      current_ = cell;
      update();
      break;
    case Tool::Fill:
      if (cell) paint(maps::floodFillCells(state_.grid, *cell), stateOfButton(button_), tr("Flood fill"));
      break;
    case Tool::ScalePoints:
      if (!hasPlan() || button_ != Qt::LeftButton) break;
      // Both points stay marked once picked (while the distance is asked and after), until
      // the next first point or another tool.
      if (scaleMarks_.size() != 1) {
        scaleMarks_ = {planPixelAt(world)};
        update();
      } else {
        scaleMarks_.push_back(planPixelAt(world));
        update();
        emit scalePointsPicked(scaleMarks_[0], scaleMarks_[1]);
      }
      break;
    case Tool::Origin:
      if (button_ == Qt::LeftButton) emit originPicked({world.x(), world.y()});
      break;
    case Tool::Start:
      if (button_ == Qt::LeftButton) emit startPicked({world.x(), world.y()});
      break;
    case Tool::Goal: emit goalPicked({world.x(), world.y()}, button_ == Qt::RightButton); break;
    case Tool::SelectLines: {
      if (button_ != Qt::LeftButton) break;
      const int hit = maps::nearestSegment(state_.lines, worldToLine(world), 8.0 / pixelsPerMetre());
      const bool add = event->modifiers() & Qt::ShiftModifier;
      const bool wasSelected = std::find(selectedLines_.begin(), selectedLines_.end(), hit) != selectedLines_.end();
      if (hit < 0) {
        if (!add) selectedLines_.clear();
      } else if (add) {
        if (wasSelected)
          selectedLines_.erase(std::find(selectedLines_.begin(), selectedLines_.end(), hit));
        else
          selectedLines_.push_back(hit);
      } else if (!wasSelected) {
        selectedLines_ = {hit};
      }
      if (hit >= 0 && !selectedLines_.empty()) lineDragFrom_ = lineDragTo_ = world;  // a drag moves the selection
      update();
      break;
    }
    case Tool::AddLine:
      if (button_ == Qt::LeftButton) lineDragFrom_ = lineDragTo_ = world;
      break;
    case Tool::Pan: break;
  }
}

void GridEditorCanvas::mouseMoveEvent(QMouseEvent *event) {
  emit hoverChanged(describe(event->position()));
  if (panning_) {
    panPixels(event->position() - lastPosition_);
    lastPosition_ = event->position();
    return;
  }
  if (button_ == Qt::NoButton) {
    if (scaleMarks_.size() == 1) update();  // the rubber band follows
    lastPosition_ = event->position();
    return;
  }
  lastPosition_ = event->position();
  if (lineDragFrom_) {
    lineDragTo_ = widgetToWorld(event->position());
    update();
    return;
  }
  const std::optional<maps::CellIndex> cell = cellAt(event->position());
  if (!cell) return;
  if (tool_ == Tool::Brush && anchor_) {
    if (*cell == *anchor_) return;
    // The segment since the last event, so a fast stroke leaves no gaps.
    maps::GridEdit more =
        maps::paintCells(state_.grid, maps::lineCells(state_.grid, *anchor_, *cell, brushRadius_), stateOfButton(button_));
    updateGridImage(more);
    stroke_.insert(stroke_.end(), more.begin(), more.end());
    anchor_ = cell;
  } else if ((tool_ == Tool::Line || tool_ == Tool::Rectangle) && anchor_) {
    current_ = cell;
    update();
  }
}

void GridEditorCanvas::mouseReleaseEvent(QMouseEvent *event) {
  if (event->button() != button_) return;
  if (panning_) {
    panning_ = false;
    setCursor(tool_ == Tool::Pan ? Qt::OpenHandCursor : Qt::CrossCursor);
  } else if (lineDragFrom_) {
    const QPointF to = widgetToWorld(event->position());
    const QPointF from = *lineDragFrom_;
    lineDragFrom_.reset();
    const double dragged = std::hypot(to.x() - from.x(), to.y() - from.y()) * pixelsPerMetre();
    if (dragged >= 3.0) {  // a click is a selection, not a move
      GridEditorState s = state_;
      if (tool_ == Tool::AddLine) {
        s.lines.add(maps::LineMapSegment::fromEndPoints(worldToLine(from), worldToLine(to)));
        changeState(s, tr("Add a line"));
        selectedLines_ = {int(s.lines.segments().size()) - 1};
      } else {
        for (int i : selectedLines_)
          s.lines.segments()[std::size_t(i)] =
              maps::movedSegment(s.lines.segments()[std::size_t(i)], to.x() - from.x(), to.y() - from.y());
        const std::vector<int> keep = selectedLines_;
        changeState(s, tr("Move lines"));
        selectedLines_ = keep;
      }
    }
    update();
  } else if (tool_ == Tool::Brush) {
    finishStroke();
  } else if ((tool_ == Tool::Line || tool_ == Tool::Rectangle) && anchor_) {
    const maps::CellIndex end = cellAt(event->position()).value_or(current_.value_or(*anchor_));
    const auto cells = tool_ == Tool::Line ? maps::lineCells(state_.grid, *anchor_, end, brushRadius_)
                                           : maps::rectangleCells(state_.grid, *anchor_, end, filledRectangles_, brushRadius_);
    paint(cells, stateOfButton(button_), tool_ == Tool::Line ? tr("Line") : tr("Rectangle"));
    anchor_.reset();
    current_.reset();
    update();
  }
  button_ = Qt::NoButton;
}

void GridEditorCanvas::finishStroke() {
  anchor_.reset();
  if (stroke_.empty()) return;
  undo_->push(new CellEditCommand(this, std::move(stroke_), tr("Paint")));
  stroke_.clear();
  emit gridChanged();
}

void GridEditorCanvas::resizeEvent(QResizeEvent *event) {
  MapCanvas::resizeEvent(event);
  if (!userView_) fitAll();  // e.g. a document opened before the tab was first shown
}

void GridEditorCanvas::wheelEvent(QWheelEvent *event) {
  userView_ = true;
  MapCanvas::wheelEvent(event);
}

void GridEditorCanvas::keyPressEvent(QKeyEvent *event) {
  if ((event->key() == Qt::Key_Delete || event->key() == Qt::Key_Backspace) && !selectedLines_.empty()) {
    deleteSelectedLines();
    return;
  }
  MapCanvas::keyPressEvent(event);
}

void GridEditorCanvas::leaveEvent(QEvent *event) {
  MapCanvas::leaveEvent(event);
  emit hoverChanged(QString());
}

// --- Drawing ------------------------------------------------------------------------------

void GridEditorCanvas::ensureLayers() {
  const bool sameView = layers_.size() == size() && layersCentre_ == viewCentre() && layersScale_ == pixelsPerMetre();
  if (sameView && !layersStale_ && layersDirty_.isEmpty()) return;
  QRect clip = rect();
  if (sameView && !layersStale_) {
    clip = layersDirty_.boundingRect();
  } else if (layers_.size() != size()) {
    layers_ = QImage(size(), QImage::Format_RGB32);  // opaque: the blit is a copy
  }
  layersDirty_ = QRegion();
  layersStale_ = false;
  layersCentre_ = viewCentre();
  layersScale_ = pixelsPerMetre();
  if (layers_.isNull()) return;
  QPainter painter(&layers_);
  painter.setClipRect(clip);
  paintLayers(painter, clip);
}

void GridEditorCanvas::paintLayers(QPainter &painter, const QRect &clip) {
  painter.fillRect(clip, QColor(60, 62, 68));
  const QRectF gridWorld = gridRect(state_.grid);
  if (!gridWorld.isEmpty())
    painter.fillRect(
        QRectF(worldToWidget(gridWorld.bottomLeft()), worldToWidget(gridWorld.topRight())).normalized().intersected(clip),
        Qt::white);
  drawWorldImage(painter, planImage_, planRect(), planOpacity_, clip);
  drawWorldImage(painter, gridImage_, gridWorld, 1.0, clip);
  drawWorldImage(painter, costImage_, gridWorld, 1.0, clip);

  const maps::OccupancyGrid &g = state_.grid;
  const double s = pixelsPerMetre();
  if (cellLines_ && !g.empty() && g.cellWidth() * s >= kMinCellLinePx && g.cellHeight() * s >= kMinCellLinePx) {
    // Straight into the pixels: axis-aligned 1 px lines, blended by hand. QPainter's
    // cosmetic lines went span by span (130 lines across the view: ~15 ms of CPU).
    painter.end();
    const QRect gridPx =
        QRectF(worldToWidget(gridWorld.bottomLeft()), worldToWidget(gridWorld.topRight())).normalized().toAlignedRect();
    const QRect area = clip.intersected(gridPx).intersected(layers_.rect());
    const QRgb colour = qPremultiply(QColor(90, 120, 200, 90).rgba());
    const uint alpha = qAlpha(colour);
    auto blend = [&](QRgb &d) {
      d = qRgba(qRed(colour) + qRed(d) * (255 - alpha) / 255, qGreen(colour) + qGreen(d) * (255 - alpha) / 255,
                qBlue(colour) + qBlue(d) * (255 - alpha) / 255, alpha + qAlpha(d) * (255 - alpha) / 255);
    };
    if (!area.isEmpty()) {
      const QPointF topLeft = widgetToWorld(area.topLeft()),
                    bottomRight = widgetToWorld(QPointF(area.right() + 1, area.bottom() + 1));
      const int c0 = std::max(0, int(std::floor((topLeft.x() - g.origin().x) / g.cellWidth())));
      const int c1 = std::min(g.cols(), int(std::ceil((bottomRight.x() - g.origin().x) / g.cellWidth())));
      const int r0 = std::max(0, int(std::floor((bottomRight.y() - g.origin().y) / g.cellHeight())));
      const int r1 = std::min(g.rows(), int(std::ceil((topLeft.y() - g.origin().y) / g.cellHeight())));
      for (int c = c0; c <= c1; ++c) {
        const int x = int(std::floor(worldToWidget({g.origin().x + c * g.cellWidth(), 0}).x()));
        if (x < area.left() || x > area.right()) continue;
        for (int y = area.top(); y <= area.bottom(); ++y) blend(reinterpret_cast<QRgb *>(layers_.scanLine(y))[x]);
      }
      for (int r = r0; r <= r1; ++r) {
        const int y = int(std::floor(worldToWidget({0, g.origin().y + r * g.cellHeight()}).y()));
        if (y < area.top() || y > area.bottom()) continue;
        auto *line = reinterpret_cast<QRgb *>(layers_.scanLine(y));
        for (int x = area.left(); x <= area.right(); ++x) blend(line[x]);
      }
    }
    painter.begin(&layers_);
    painter.setClipRect(clip);
  }
  if (!gridWorld.isEmpty()) {
    painter.setPen(QPen(QColor(40, 90, 200), 1.5));
    painter.setBrush(Qt::NoBrush);
    painter.drawRect(QRectF(worldToWidget(gridWorld.bottomLeft()), worldToWidget(gridWorld.topRight())).normalized());
  }
}

void GridEditorCanvas::paintEvent(QPaintEvent *event) {
  // The plan, the grid, the cost field and the cell lines come from layers_, redrawn only
  // when the view or their content changed (a brush stroke redraws the changed cells'
  // rectangle); every frame blits the exposed rectangle and draws the overlays on top.
  ensureLayers();
  QPainter painter(this);
  painter.drawImage(event->rect(), layers_, event->rect());
  const maps::OccupancyGrid &g = state_.grid;

  painter.setRenderHint(QPainter::Antialiasing, true);
  // Origin axes: x red, y green, 1 m.
  const QPointF o = worldToWidget({0, 0});
  painter.setPen(QPen(QColor(220, 40, 40), 2));
  painter.drawLine(o, worldToWidget({1, 0}));
  painter.setPen(QPen(QColor(30, 170, 60), 2));
  painter.drawLine(o, worldToWidget({0, 1}));

  // Tool previews.
  auto cellRect = [&](maps::CellIndex c) {
    const maps::WorldPoint p{g.origin().x + c.col * g.cellWidth(), g.origin().y + c.row * g.cellHeight()};
    return QRectF(worldToWidget({p.x, p.y + g.cellHeight()}), worldToWidget({p.x + g.cellWidth(), p.y})).normalized();
  };
  if (anchor_ && current_ && (tool_ == Tool::Line || tool_ == Tool::Rectangle)) {
    painter.setPen(QPen(QColor(255, 140, 0), 2, Qt::DashLine));
    painter.setBrush(Qt::NoBrush);
    if (tool_ == Tool::Line)
      painter.drawLine(cellRect(*anchor_).center(), cellRect(*current_).center());
    else
      painter.drawRect(cellRect(*anchor_).united(cellRect(*current_)));
  }
  if (!scaleMarks_.empty()) {
    const double sc = state_.cmPerPixel / 100.0;
    std::vector<QPointF> marks;
    for (const maps::PlanPixel &p : scaleMarks_)
      marks.push_back(worldToWidget({state_.planOrigin.x + p.u * sc, state_.planOrigin.y + (plan_.rows - p.v) * sc}));
    painter.setPen(QPen(QColor(255, 0, 200), 2));
    painter.setBrush(Qt::NoBrush);
    painter.drawLine(marks.front(), marks.size() == 2 ? marks.back() : QPointF(mapFromGlobal(QCursor::pos())));
    for (std::size_t i = 0; i < marks.size(); ++i) {
      // A ringed cross, so the exact pixel shows, and its number.
      const QPointF &m = marks[i];
      painter.setPen(QPen(QColor(255, 255, 255), 4));
      painter.drawEllipse(m, 7, 7);
      painter.setPen(QPen(QColor(255, 0, 200), 2));
      painter.drawEllipse(m, 7, 7);
      painter.drawLine(m - QPointF(11, 0), m + QPointF(11, 0));
      painter.drawLine(m - QPointF(0, 11), m + QPointF(0, 11));
      painter.drawText(m + QPointF(10, -10), QString::number(i + 1));
    }
  }

  // Line map: segments in blue, the selection in orange, a move or a new line as it is dragged.
  const QPointF shift = lineDragFrom_ && tool_ == Tool::SelectLines ? lineDragTo_ - *lineDragFrom_ : QPointF();
  for (std::size_t i = 0; i < state_.lines.segments().size(); ++i) {
    const maps::LineMapSegment &seg = state_.lines.segments()[i];
    const bool selected = std::find(selectedLines_.begin(), selectedLines_.end(), int(i)) != selectedLines_.end();
    const QPointF a = lineToWorld(seg.start) + (selected ? shift : QPointF()),
                  b = lineToWorld(seg.end) + (selected ? shift : QPointF());
    painter.setPen(
        QPen(selected ? QColor(255, 140, 0) : QColor(30, 110, 230), selected ? 3.5 : 2.0, Qt::SolidLine, Qt::RoundCap));
    painter.drawLine(worldToWidget(a), worldToWidget(b));
  }
  if (lineDragFrom_ && tool_ == Tool::AddLine) {
    painter.setPen(QPen(QColor(255, 140, 0), 2.5, Qt::DashLine));
    painter.drawLine(worldToWidget(*lineDragFrom_), worldToWidget(lineDragTo_));
  }

  // Path, start and goals.
  if (path_.size() > 1) {
    QPolygonF poly;
    for (const maps::WorldPoint &p : path_) poly << worldToWidget({p.x, p.y});
    painter.setPen(QPen(QColor(255, 255, 255), 5, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    painter.drawPolyline(poly);
    painter.setPen(QPen(QColor(200, 0, 160), 2.5, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    painter.drawPolyline(poly);
  }
  if (start_) {
    painter.setPen(QPen(Qt::black, 1.5));
    painter.setBrush(QColor(30, 200, 60));
    painter.drawEllipse(worldToWidget({start_->x, start_->y}), 7, 7);
  }
  painter.setBrush(QColor(230, 40, 40));
  for (std::size_t i = 0; i < goals_.size(); ++i) {
    const QPointF p = worldToWidget({goals_[i].x, goals_[i].y});
    painter.setPen(QPen(Qt::black, 1.5));
    painter.drawRect(QRectF(p - QPointF(6, 6), QSizeF(12, 12)));
    painter.setPen(Qt::white);
    painter.drawText(p + QPointF(9, -6), QString::number(i + 1));
  }
}

}  // namespace cairn::widgets
