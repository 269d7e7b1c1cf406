#pragma once
// The drawing area of the grid editor (issue 7): the floor plan under the occupancy grid,
// painted with the mouse — left button occupied, right free, middle unknown (SPEC §6) —
// with the brush, line, rectangle and flood-fill tools; clicks for the scale's two points,
// the origin, and the path planner's start and goals. Every change of the cells, the scale
// or the origin goes through the QUndoStack as a command (a stroke is one command). The
// cell geometry (brush, line, fill) is cairn_maps' grid_edit; this class only maps the
// mouse to cells and draws.
// Line maps: the Lines tool selects the segment under a click (Shift adds to the selection),
// drags the selection, Delete removes it; the Add line tool draws a new segment.
// Pan: Ctrl + drag with any button, or the Pan tool. Wheel: zoom about the cursor.
// Thread affinity: the GUI thread.

#include "widgets/maps/map_canvas.h"

#include "maps/grid_edit.h"
#include "maps/line_map.h"
#include "maps/occupancy_grid.h"

#include <opencv2/core.hpp>

#include <QImage>
#include <QList>
#include <QPointF>
#include <QRegion>
#include <QString>

#include <algorithm>
#include <optional>
#include <vector>

class QPainter;
class QUndoStack;

namespace cairn::widgets {

/// What an undo step restores besides single cells: the grid, the plan's scale and origin.
struct GridEditorState {
  maps::OccupancyGrid grid;
  double cmPerPixel = 1.0;
  maps::WorldPoint planOrigin;  ///< world position of the plan's bottom-left corner, metres
  maps::LineMap lines;          ///< in its own frame: the centre of the plan it came from
};

class GridEditorCanvas : public MapCanvas {
  Q_OBJECT
 public:
  enum class Tool { Brush, Line, Rectangle, Fill, Pan, ScalePoints, Origin, Start, Goal, SelectLines, AddLine };

  explicit GridEditorCanvas(QUndoStack *undo, QWidget *parent = nullptr);

  // --- Document ---------------------------------------------------------------------------
  /// A CV_8UC1 plan (maps::loadPlanImage); clears nothing else.
  void setPlan(const cv::Mat &plan);
  const cv::Mat &plan() const { return plan_; }
  bool hasPlan() const { return !plan_.empty(); }
  /// The plan's rectangle in the world (x, y = lower-left corner, metres).
  QRectF planRect() const;
  /// Plan pixel (u right, v down) of a world point.
  maps::PlanPixel planPixelAt(QPointF world) const;

  const maps::OccupancyGrid &grid() const { return state_.grid; }
  double cmPerPixel() const { return state_.cmPerPixel; }
  maps::WorldPoint planOrigin() const { return state_.planOrigin; }
  const GridEditorState &state() const { return state_; }
  /// As one undoable step named `text`; `mergeId` ≥ 0 merges with the previous step of the
  /// same id (the live preview of automatic generation is one step however often it reran).
  void changeState(const GridEditorState &state, const QString &text, int mergeId = -1);
  /// Applies `state` without an undo step (the undo commands call this).
  void restoreState(const GridEditorState &state);
  /// Paints cells as one undoable step; returns the number of cells that changed.
  int paint(const std::vector<maps::CellIndex> &cells, maps::CellState state, const QString &text);
  /// Undo commands: replay or revert a cell edit.
  void replayEdit(const maps::GridEdit &edit, bool undo);

  // --- Tools ------------------------------------------------------------------------------
  void setTool(Tool tool);
  Tool tool() const { return tool_; }
  /// The scale tool's points as marked on the plan: none, the first, or both.
  const std::vector<maps::PlanPixel> &scaleMarks() const { return scaleMarks_; }
  void setBrushRadius(int cells) { brushRadius_ = std::max(0, cells); }
  int brushRadius() const { return brushRadius_; }
  void setFilledRectangles(bool filled) { filledRectangles_ = filled; }
  void setPlanOpacity(double opacity);
  double planOpacity() const { return planOpacity_; }
  void setCellLinesVisible(bool visible);
  void fitAll();

  // --- Line map ---------------------------------------------------------------------------
  const maps::LineMap &lines() const { return state_.lines; }
  /// World point of a point in the line map's frame, and back.
  QPointF lineToWorld(maps::WorldPoint frame) const;
  maps::WorldPoint worldToLine(QPointF world) const;
  const std::vector<int> &selectedLines() const { return selectedLines_; }
  void setSelectedLines(const std::vector<int> &indices);
  /// Removes the selected segments (one undo step).
  void deleteSelectedLines();
  /// Joins the two selected segments into one (one undo step); false unless two are selected.
  bool joinSelectedLines();

  // --- Paths ------------------------------------------------------------------------------
  void setStart(std::optional<maps::WorldPoint> start);
  std::optional<maps::WorldPoint> start() const { return start_; }
  void setGoals(const std::vector<maps::WorldPoint> &goals);
  const std::vector<maps::WorldPoint> &goals() const { return goals_; }
  /// The planned path and the cost field (g per cell, +inf unreached) to draw; empty clears.
  void showPlan(const std::vector<maps::WorldPoint> &path, const std::vector<double> &costField);
  const std::vector<maps::WorldPoint> &path() const { return path_; }

  /// The cell under a widget position, if on the grid.
  std::optional<maps::CellIndex> cellAt(QPointF widgetPosition) const;
  /// The status line for a widget position: metres, cell and its state, plan pixel.
  QString describe(QPointF widgetPosition) const;

 signals:
  void gridChanged();
  void stateChanged();  ///< scale or origin too
  void hoverChanged(const QString &description);
  /// Scale tool: the second of two points was clicked.
  void scalePointsPicked(cairn::maps::PlanPixel a, cairn::maps::PlanPixel b);
  void originPicked(cairn::maps::WorldPoint world);
  void startPicked(cairn::maps::WorldPoint world);
  void goalPicked(cairn::maps::WorldPoint world, bool remove);

 protected:
  void paintEvent(QPaintEvent *event) override;
  void mousePressEvent(QMouseEvent *event) override;
  void mouseMoveEvent(QMouseEvent *event) override;
  void mouseReleaseEvent(QMouseEvent *event) override;
  void leaveEvent(QEvent *event) override;
  void keyPressEvent(QKeyEvent *event) override;
  void resizeEvent(QResizeEvent *event) override;
  void wheelEvent(QWheelEvent *event) override;

 private:
  static maps::CellState stateOfButton(Qt::MouseButton button);
  void rebuildGridImage();
  /// The layers are redrawn whole on the next paint (new plan, grid, cost field, opacity).
  void invalidateLayers();
  /// Brings layers_ up to date with the view: whole after a zoom, pan or resize, else the dirty cells.
  void ensureLayers();
  void paintLayers(QPainter &painter, const QRect &clip);
  void updateGridImage(const maps::GridEdit &edit);
  void finishStroke();

  QUndoStack *undo_;
  cv::Mat plan_;
  QImage planImage_;
  GridEditorState state_;
  QImage gridImage_;
  QImage costImage_;
  // Background, plan, grid, cost field and cell lines as drawn for the view below: a frame
  // that changes neither (hover, tools, path) is one blit (bench_grid_editor).
  QImage layers_;
  QPointF layersCentre_;
  double layersScale_ = 0;
  bool layersStale_ = true;
  QRegion layersDirty_;
  std::vector<maps::WorldPoint> path_;
  std::optional<maps::WorldPoint> start_;
  std::vector<maps::WorldPoint> goals_;
  Tool tool_ = Tool::Brush;
  int brushRadius_ = 0;
  bool filledRectangles_ = false;
  double planOpacity_ = 0.6;
  bool cellLines_ = true;
  bool userView_ = false;  ///< the user zoomed or panned: a resize keeps the view, else it refits

  // The gesture in progress.
  Qt::MouseButton button_ = Qt::NoButton;
  bool panning_ = false;
  QPointF lastPosition_;
  std::optional<maps::CellIndex> anchor_;  ///< stroke's last cell, or the line/rectangle start
  std::optional<maps::CellIndex> current_;
  maps::GridEdit stroke_;                    ///< brush: changes so far, pushed on release
  std::vector<maps::PlanPixel> scaleMarks_;  ///< the scale tool's points picked so far (0–2)
  std::vector<int> selectedLines_;
  std::optional<QPointF> lineDragFrom_;  ///< world point where a move or a new line started
  QPointF lineDragTo_;
};

}  // namespace cairn::widgets
