#pragma once
// The occupancy-grid editor and path planner (issue 7, thesis §2.5): open a floor plan,
// set its scale (cm per pixel, or two clicked points and their distance) and origin,
// generate the grid automatically with the two thresholds of SPEC §6 under a live preview,
// paint it by hand (GridEditorCanvas), undo and redo every step, save and open MAPINFO XML,
// ROS map_server YAML + image, and export PNG. Paths: click a start and goals, pick the
// algorithm and heuristic, see the path and the explored cost field with the planning time
// and the expanded cells; "Send to robot" emits the path as a waypoint tour.
// The file formats, the automatic grid and the planner are cairn_maps; the messages shown
// are theirs. Line maps: extract (Canny + Hough) with a live preview, open, save, and edit
// the segments by hand (select, move, delete, add, join). Thread affinity: the GUI thread.

#include "widgets/maps/grid_editor_canvas.h"

#include "maps/automatic_grid.h"
#include "maps/grid_planner.h"
#include "widgets/waypoint_list_widget.h"

#include <QList>
#include <QString>
#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;
class QSpinBox;
class QTimer;
class QUndoStack;

namespace cairn::widgets {

class ConfirmGuard;

class GridEditorWidget : public QWidget {
  Q_OBJECT
 public:
  explicit GridEditorWidget(QWidget *parent = nullptr);

  GridEditorCanvas *canvas() const { return canvas_; }
  QUndoStack *undoStack() const { return undo_; }
  const maps::OccupancyGrid &grid() const { return canvas_->grid(); }

  // --- Files (each returns false and shows the core's message on failure) -----------------
  /// A plan image (PNG, JPEG, BMP, TIFF, PGM).
  bool openPlan(const QString &path);
  /// MAPINFO .xml or map_server .yaml.
  bool openMap(const QString &path);
  /// A grid from elsewhere (the team's online grid) as the document, named `name` in the
  /// undo history and the status line; one undo step, like opening a file.
  void openGrid(const maps::OccupancyGrid &grid, const QString &name);
  /// By the suffix: .xml MAPINFO, .yaml map_server (+ .pgm beside it), .png/.pgm/.bmp image export.
  bool saveMap(const QString &path);
  /// The last error shown, or empty after a success.
  QString errorText() const;
  /// A new empty grid (unknown cells) of cols × rows cells of `cellCm`.
  void newGrid(int cols, int rows, double cellCm);

  // --- Scale, origin, automatic grid --------------------------------------------------------
  void setCmPerPixel(double cmPerPixel);
  /// The scale from two plan pixels and their real distance; false + message if unusable.
  bool setScaleFromPoints(maps::PlanPixel a, maps::PlanPixel b, double metres);
  /// Moves the plan and the grid so that this world point becomes (0, 0).
  void setOriginAt(maps::WorldPoint world);
  maps::AutomaticGridOptions automaticOptions() const;
  void setAutomaticOptions(double cellCm, double freePercent, double unknownPercent);
  void setLivePreview(bool on);
  /// Generates the grid from the plan now (one undo step, merged while the preview runs).
  bool generate();

  // --- Line map ---------------------------------------------------------------------------
  /// Canny + Hough on the plan with the panel's parameters (one undo step, merged while the preview runs).
  bool extractLines();
  bool openLines(const QString &path);
  bool saveLines(const QString &path);

  // --- Paths ----------------------------------------------------------------------------
  void setAlgorithm(maps::SearchAlgorithm algorithm, maps::Heuristic heuristic);
  void setRobotRadius(double metres);
  void setStart(maps::WorldPoint start);
  void addGoal(maps::WorldPoint goal);
  void clearPath();
  /// Plans from the start to the goals now; false + message if it cannot.
  bool planPath();
  /// The last planning summary ("12.4 m · 3 412 cells expanded · 1.8 ms").
  QString planText() const;
  /// The robots the path can be sent to.
  void setRobots(const QList<int> &robots);
  /// The tour "Send to robot" emits: the path's corners after the start, heading along each leg.
  QList<Waypoint> pathTour() const;
  /// "saved as FILE" when nothing changed since the last save, "● unsaved changes" after an edit.
  QString savedStateText() const;

 signals:
  void sendPathRequested(int robot, const QList<cairn::widgets::Waypoint> &tour);

 protected:
  bool eventFilter(QObject *watched, QEvent *event) override;

 private:
  void showSavedState();
  QWidget *buildPanel();
  void showError(const QString &message);
  void showOk(const QString &message);
  void schedulePreview();
  void syncStateFields();
  void replanIfReady();

  QUndoStack *undo_ = nullptr;
  GridEditorCanvas *canvas_ = nullptr;
  QLabel *status_ = nullptr;
  QLabel *saved_ = nullptr;  ///< "saved as …" / "● unsaved changes"
  QString savedAs_;
  ConfirmGuard *confirmGenerate_ = nullptr;
  int generatedAtIndex_ = -1;  ///< undo index right after the last automatic grid
  QLabel *message_ = nullptr;
  QDoubleSpinBox *cmPerPixel_ = nullptr, *originX_ = nullptr, *originY_ = nullptr;
  QDoubleSpinBox *cellCm_ = nullptr, *freePercent_ = nullptr, *unknownPercent_ = nullptr;
  QSpinBox *whiteThreshold_ = nullptr, *brush_ = nullptr;
  QCheckBox *livePreview_ = nullptr, *cellLines_ = nullptr, *filled_ = nullptr;
  QSlider *opacity_ = nullptr;
  QComboBox *algorithm_ = nullptr, *heuristic_ = nullptr, *robot_ = nullptr;
  QDoubleSpinBox *robotRadius_ = nullptr;
  QSpinBox *houghVotes_ = nullptr;
  QDoubleSpinBox *minLineCm_ = nullptr, *maxGapCm_ = nullptr;
  QCheckBox *linePreview_ = nullptr;
  QTimer *linePreviewTimer_ = nullptr;
  QLabel *planLabel_ = nullptr;
  QPushButton *send_ = nullptr;
  QTimer *previewTimer_ = nullptr;
  bool syncing_ = false;
  std::optional<maps::WorldPoint> start_;
  std::vector<maps::WorldPoint> goals_;
  std::vector<maps::WorldPoint> path_;
};

}  // namespace cairn::widgets
