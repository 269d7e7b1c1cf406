#include "widgets/maps/grid_editor_widget.h"

#include "widgets/confirm_guard.h"

#include "maps/grid_image.h"
#include "maps/line_extractor.h"
#include "maps/line_map_format.h"
#include "maps/map_server_format.h"
#include "maps/mapinfo_format.h"
#include "maps/plan_image.h"
#include "maps/world_path_planner.h"

#include <QAction>
#include <QActionGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QSpinBox>
#include <QStyle>
#include <QTimer>
#include <QTime>
#include <QAbstractSpinBox>
#include <QEvent>
#include <QToolBar>
#include <QUndoStack>
#include <QVBoxLayout>

#include <cmath>

namespace cairn::widgets {

namespace {
constexpr int kPreviewMergeId = 1;  // successive automatic generations are one undo step
constexpr int kLinePreviewMergeId = 2;
constexpr int kPreviewDelayMs = 120;  // spin box changes settle before the plan is classified

QDoubleSpinBox *spin(double min, double max, double value, int decimals, const QString &suffix, QWidget *parent) {
  auto *s = new QDoubleSpinBox(parent);
  s->setRange(min, max);
  s->setDecimals(decimals);
  s->setValue(value);
  s->setSuffix(suffix);
  s->setKeyboardTracking(false);
  return s;
}
}  // namespace

GridEditorWidget::GridEditorWidget(QWidget *parent) : QWidget(parent) {
  setObjectName(QStringLiteral("gridEditor"));
  undo_ = new QUndoStack(this);
  canvas_ = new GridEditorCanvas(undo_, this);
  previewTimer_ = new QTimer(this);
  previewTimer_->setSingleShot(true);
  previewTimer_->setInterval(kPreviewDelayMs);
  connect(previewTimer_, &QTimer::timeout, this, [this] {
    if (canvas_->hasPlan()) generate();
  });

  // Tool bar: files, undo/redo, tools.
  auto *bar = new QToolBar(this);
  bar->setObjectName(QStringLiteral("gridEditorToolbar"));
  bar->addAction(tr("Open plan…"), this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Open a floor plan"), QString(),
                                                      tr("Plans (*.png *.jpg *.jpeg *.bmp *.tif *.tiff *.pgm)"));
    if (!path.isEmpty()) openPlan(path);
  });
  bar->addAction(tr("Open map…"), this, [this] {
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Open an occupancy grid"), QString(), tr("Grids (*.xml *.yaml *.yml)"));
    if (!path.isEmpty()) openMap(path);
  });
  bar->addAction(tr("Save map…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Save the occupancy grid"), QStringLiteral("map.xml"),
                                                      tr("MAPINFO XML (*.xml);;ROS map_server (*.yaml);;PNG image (*.png)"));
    if (!path.isEmpty()) saveMap(path);
  });
  bar->addSeparator();
  // Fixed labels (what would be undone is the tooltip), so the buttons after them stay put.
  QAction *undo = bar->addAction(tr("Undo"), undo_, &QUndoStack::undo);
  undo->setObjectName(QStringLiteral("gridUndo"));
  undo->setShortcut(QKeySequence::Undo);
  undo->setEnabled(false);
  QAction *redo = bar->addAction(tr("Redo"), undo_, &QUndoStack::redo);
  redo->setObjectName(QStringLiteral("gridRedo"));
  redo->setShortcut(QKeySequence::Redo);
  redo->setEnabled(false);
  connect(undo_, &QUndoStack::canUndoChanged, undo, &QAction::setEnabled);
  connect(undo_, &QUndoStack::canRedoChanged, redo, &QAction::setEnabled);
  connect(undo_, &QUndoStack::undoTextChanged, undo, [undo](const QString &t) { undo->setToolTip(tr("Undo %1").arg(t)); });
  connect(undo_, &QUndoStack::redoTextChanged, redo, [redo](const QString &t) { redo->setToolTip(tr("Redo %1").arg(t)); });
  // Saved or not, at a glance.
  saved_ = new QLabel(this);
  saved_->setObjectName(QStringLiteral("gridSavedState"));
  saved_->setContentsMargins(8, 0, 8, 0);
  bar->addWidget(saved_);
  connect(undo_, &QUndoStack::cleanChanged, this, &GridEditorWidget::showSavedState);
  connect(undo_, &QUndoStack::indexChanged, this, &GridEditorWidget::showSavedState);
  // The tools on a row of their own: with the files they overflowed a 1400 px window.
  auto *toolBar = new QToolBar(this);
  toolBar->setObjectName(QStringLiteral("gridEditorTools"));
  auto *tools = new QActionGroup(this);
  const QList<QPair<QString, GridEditorCanvas::Tool>> toolList{{tr("Brush"), GridEditorCanvas::Tool::Brush},
                                                               {tr("Line"), GridEditorCanvas::Tool::Line},
                                                               {tr("Rectangle"), GridEditorCanvas::Tool::Rectangle},
                                                               {tr("Fill"), GridEditorCanvas::Tool::Fill},
                                                               {tr("Pan"), GridEditorCanvas::Tool::Pan},
                                                               {tr("Scale points"), GridEditorCanvas::Tool::ScalePoints},
                                                               {tr("Origin"), GridEditorCanvas::Tool::Origin},
                                                               {tr("Start"), GridEditorCanvas::Tool::Start},
                                                               {tr("Goals"), GridEditorCanvas::Tool::Goal},
                                                               {tr("Lines"), GridEditorCanvas::Tool::SelectLines},
                                                               {tr("Add line"), GridEditorCanvas::Tool::AddLine}};
  for (const auto &[name, tool] : toolList) {
    QAction *a = toolBar->addAction(name);
    a->setCheckable(true);
    a->setChecked(tool == GridEditorCanvas::Tool::Brush);
    a->setObjectName(QStringLiteral("tool") + QString(name).remove(QLatin1Char(' ')));
    tools->addAction(a);
    const GridEditorCanvas::Tool t = tool;
    connect(a, &QAction::triggered, canvas_, [this, t] { canvas_->setTool(t); });
  }
  toolBar->addSeparator();
  toolBar->addAction(tr("Fit"), canvas_, &GridEditorCanvas::fitAll);

  status_ = new QLabel(this);
  status_->setObjectName(QStringLiteral("gridEditorStatus"));
  status_->setContentsMargins(6, 2, 6, 2);
  connect(canvas_, &GridEditorCanvas::hoverChanged, status_, &QLabel::setText);

  auto *centre = new QVBoxLayout;
  centre->setContentsMargins(0, 0, 0, 0);
  centre->setSpacing(0);
  centre->addWidget(bar);
  centre->addWidget(toolBar);
  centre->addWidget(canvas_, 1);
  centre->addWidget(status_);
  auto *layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addLayout(centre, 1);
  layout->addWidget(buildPanel());

  connect(canvas_, &GridEditorCanvas::stateChanged, this, &GridEditorWidget::syncStateFields);
  connect(canvas_, &GridEditorCanvas::gridChanged, this, [this] {
    if (!path_.empty() || planLabel_->text().contains(tr("no path"))) replanIfReady();
  });
  connect(canvas_, &GridEditorCanvas::scalePointsPicked, this, [this](maps::PlanPixel a, maps::PlanPixel b) {
    bool ok = false;
    const double metres =
        QInputDialog::getDouble(this, tr("Scale"), tr("Real distance between the two points (m):"), 1.0, 0.001, 1e6, 3, &ok);
    if (ok) setScaleFromPoints(a, b, metres);
  });
  connect(canvas_, &GridEditorCanvas::originPicked, this, &GridEditorWidget::setOriginAt);
  connect(canvas_, &GridEditorCanvas::startPicked, this, &GridEditorWidget::setStart);
  connect(canvas_, &GridEditorCanvas::goalPicked, this, [this](maps::WorldPoint p, bool remove) {
    if (!remove) return addGoal(p);
    // Right click: the goal nearest to the click goes.
    if (goals_.empty()) return;
    std::size_t nearest = 0;
    for (std::size_t i = 1; i < goals_.size(); ++i)
      if (std::hypot(goals_[i].x - p.x, goals_[i].y - p.y) < std::hypot(goals_[nearest].x - p.x, goals_[nearest].y - p.y))
        nearest = i;
    goals_.erase(goals_.begin() + static_cast<std::ptrdiff_t>(nearest));
    canvas_->setGoals(goals_);
    replanIfReady();
  });
  syncStateFields();
}

QWidget *GridEditorWidget::buildPanel() {
  auto *panel = new QWidget(this);
  auto *v = new QVBoxLayout(panel);

  message_ = new QLabel(panel);
  message_->setObjectName(QStringLiteral("gridEditorMessage"));
  message_->setWordWrap(true);
  message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  v->addWidget(message_);

  auto *planBox = new QGroupBox(tr("Plan"), panel);
  auto *pf = new QFormLayout(planBox);
  cmPerPixel_ = spin(0.001, 10000, 1.0, 3, tr(" cm/px"), planBox);
  cmPerPixel_->setObjectName(QStringLiteral("cmPerPixel"));
  originX_ = spin(-1e5, 1e5, 0, 2, tr(" m"), planBox);
  originY_ = spin(-1e5, 1e5, 0, 2, tr(" m"), planBox);
  opacity_ = new QSlider(Qt::Horizontal, planBox);
  opacity_->setRange(0, 100);
  opacity_->setValue(int(canvas_->planOpacity() * 100));
  pf->addRow(tr("Scale"), cmPerPixel_);
  pf->addRow(tr("Plan origin x"), originX_);
  pf->addRow(tr("Plan origin y"), originY_);
  pf->addRow(tr("Plan opacity"), opacity_);
  connect(cmPerPixel_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
    if (!syncing_) setCmPerPixel(v);
  });
  auto originEdited = [this] {
    if (syncing_) return;
    GridEditorState s = canvas_->state();
    const double dx = originX_->value() - s.planOrigin.x, dy = originY_->value() - s.planOrigin.y;
    s.planOrigin = {originX_->value(), originY_->value()};
    s.grid.setOrigin({s.grid.origin().x + dx, s.grid.origin().y + dy});
    canvas_->changeState(s, tr("Move the origin"));
  };
  connect(originX_, &QDoubleSpinBox::valueChanged, this, originEdited);
  connect(originY_, &QDoubleSpinBox::valueChanged, this, originEdited);
  connect(opacity_, &QSlider::valueChanged, this, [this](int v) { canvas_->setPlanOpacity(v / 100.0); });
  v->addWidget(planBox);

  auto *autoBox = new QGroupBox(tr("Automatic grid"), panel);
  auto *af = new QFormLayout(autoBox);
  const maps::AutomaticGridOptions defaults;
  cellCm_ = spin(0.1, 10000, defaults.cellWidthCm, 1, tr(" cm"), autoBox);
  cellCm_->setObjectName(QStringLiteral("cellSize"));
  freePercent_ = spin(0, 100, defaults.freePercent, 1, tr(" %"), autoBox);
  unknownPercent_ = spin(0, 100, defaults.unknownPercent, 1, tr(" %"), autoBox);
  whiteThreshold_ = new QSpinBox(autoBox);
  whiteThreshold_->setRange(1, 255);
  whiteThreshold_->setValue(defaults.whiteThreshold);
  livePreview_ = new QCheckBox(tr("Live preview"), autoBox);
  livePreview_->setChecked(true);
  auto *generateButton = new QPushButton(tr("Generate"), autoBox);
  generateButton->setObjectName(QStringLiteral("generate"));
  af->addRow(tr("Cell size"), cellCm_);
  af->addRow(tr("Free if white ≥"), freePercent_);
  af->addRow(tr("Unknown if white ≥"), unknownPercent_);
  af->addRow(tr("White pixel ≥ gray"), whiteThreshold_);
  af->addRow(livePreview_, generateButton);
  for (QDoubleSpinBox *s : {cellCm_, freePercent_, unknownPercent_})
    connect(s, &QDoubleSpinBox::valueChanged, this, &GridEditorWidget::schedulePreview);
  connect(whiteThreshold_, &QSpinBox::valueChanged, this, &GridEditorWidget::schedulePreview);
  confirmGenerate_ = new ConfirmGuard(generateButton, this);
  connect(generateButton, &QPushButton::clicked, this, [this] {
    // Hand edits since the last automatic grid would be replaced: ask once.
    const bool handEdits = undo_->index() != generatedAtIndex_ && generatedAtIndex_ >= 0;
    const QString hazard =
        handEdits ? tr("Generate replaces the hand edits made since the last automatic grid (Undo brings them back)") : QString();
    if (!confirmGenerate_->pass(QStringLiteral("generate"), hazard)) {
      showError(tr("%1. Click Generate again to go on.").arg(hazard));
      return;
    }
    generate();
  });
  v->addWidget(autoBox);

  auto *paintBox = new QGroupBox(tr("Paint"), panel);
  auto *bf = new QFormLayout(paintBox);
  auto *buttons = new QLabel(tr("Left button occupied · right free · middle unknown"), paintBox);
  buttons->setWordWrap(true);
  bf->addRow(buttons);
  brush_ = new QSpinBox(paintBox);
  brush_->setRange(0, 50);
  brush_->setSuffix(tr(" cells radius"));
  filled_ = new QCheckBox(tr("Filled rectangles"), paintBox);
  cellLines_ = new QCheckBox(tr("Cell outlines"), paintBox);
  cellLines_->setChecked(true);
  bf->addRow(tr("Brush"), brush_);
  bf->addRow(filled_);
  bf->addRow(cellLines_);
  connect(brush_, &QSpinBox::valueChanged, canvas_, &GridEditorCanvas::setBrushRadius);
  connect(filled_, &QCheckBox::toggled, canvas_, &GridEditorCanvas::setFilledRectangles);
  connect(cellLines_, &QCheckBox::toggled, canvas_, &GridEditorCanvas::setCellLinesVisible);
  v->addWidget(paintBox);

  auto *lineBox = new QGroupBox(tr("Line map"), panel);
  auto *lf = new QFormLayout(lineBox);
  const maps::LineExtractionOptions lineDefaults;
  houghVotes_ = new QSpinBox(lineBox);
  houghVotes_->setRange(1, 1000);
  houghVotes_->setValue(lineDefaults.houghVotes);
  minLineCm_ = spin(0.1, 10000, 50, 1, tr(" cm"), lineBox);
  maxGapCm_ = spin(0, 10000, 10, 1, tr(" cm"), lineBox);
  linePreview_ = new QCheckBox(tr("Live preview"), lineBox);
  auto *extract = new QPushButton(tr("Extract"), lineBox);
  auto *openLinesButton = new QPushButton(tr("Open…"), lineBox);
  auto *saveLinesButton = new QPushButton(tr("Save…"), lineBox);
  auto *deleteLines = new QPushButton(tr("Delete selected"), lineBox);
  auto *joinLines = new QPushButton(tr("Join two selected"), lineBox);
  lf->addRow(tr("Hough votes"), houghVotes_);
  lf->addRow(tr("Minimum length"), minLineCm_);
  lf->addRow(tr("Maximum gap"), maxGapCm_);
  lf->addRow(linePreview_, extract);
  lf->addRow(openLinesButton, saveLinesButton);
  lf->addRow(deleteLines, joinLines);
  linePreviewTimer_ = new QTimer(this);
  linePreviewTimer_->setSingleShot(true);
  linePreviewTimer_->setInterval(kPreviewDelayMs);
  connect(linePreviewTimer_, &QTimer::timeout, this, &GridEditorWidget::extractLines);
  auto scheduleLines = [this] {
    if (linePreview_->isChecked() && canvas_->hasPlan()) linePreviewTimer_->start();
  };
  connect(houghVotes_, &QSpinBox::valueChanged, this, scheduleLines);
  connect(minLineCm_, &QDoubleSpinBox::valueChanged, this, scheduleLines);
  connect(maxGapCm_, &QDoubleSpinBox::valueChanged, this, scheduleLines);
  connect(extract, &QPushButton::clicked, this, &GridEditorWidget::extractLines);
  connect(openLinesButton, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Open a line map"), QString(), tr("Line maps (*.xml)"));
    if (!path.isEmpty()) openLines(path);
  });
  connect(saveLinesButton, &QPushButton::clicked, this, [this] {
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Save the line map"), QStringLiteral("lines.xml"), tr("Line maps (*.xml)"));
    if (!path.isEmpty()) saveLines(path);
  });
  connect(deleteLines, &QPushButton::clicked, canvas_, &GridEditorCanvas::deleteSelectedLines);
  connect(joinLines, &QPushButton::clicked, this, [this] {
    if (!canvas_->joinSelectedLines()) showError(tr("join: select exactly two segments (Lines tool, Shift + click)"));
  });
  v->addWidget(lineBox);

  auto *pathBox = new QGroupBox(tr("Path"), panel);
  auto *qf = new QFormLayout(pathBox);
  algorithm_ = new QComboBox(pathBox);
  algorithm_->setObjectName(QStringLiteral("algorithm"));
  // Every algorithm and heuristic of maps::GridPlanner, its defaults first (JPS, octile).
  // JPS expands jump points only, so its cost field is sparse: A* shows the explored region.
  algorithm_->addItem(tr("Jump point search"), int(maps::SearchAlgorithm::JumpPointSearch));
  algorithm_->addItem(tr("A*"), int(maps::SearchAlgorithm::AStar));
  algorithm_->addItem(tr("Dijkstra"), int(maps::SearchAlgorithm::Dijkstra));
  algorithm_->addItem(tr("Greedy best-first"), int(maps::SearchAlgorithm::GreedyBestFirst));
  algorithm_->setItemData(
      0, tr("A* over jump points: A*'s optimal path, far fewer expansions; the cost field holds the jump points only"),
      Qt::ToolTipRole);
  heuristic_ = new QComboBox(pathBox);
  heuristic_->setObjectName(QStringLiteral("heuristic"));
  heuristic_->addItem(tr("Octile"), int(maps::Heuristic::Octile));
  heuristic_->addItem(tr("Euclidean"), int(maps::Heuristic::Euclidean));
  heuristic_->addItem(tr("Chebyshev"), int(maps::Heuristic::Chebyshev));
  heuristic_->addItem(tr("Manhattan (not admissible)"), int(maps::Heuristic::Manhattan));
  robotRadius_ = spin(0, 5, 0.0, 2, tr(" m"), pathBox);
  planLabel_ = new QLabel(tr("Start tool: click the start; Goals tool: click goals (right click removes)."), pathBox);
  planLabel_->setObjectName(QStringLiteral("planLabel"));
  planLabel_->setWordWrap(true);
  auto *clear = new QPushButton(tr("Clear path"), pathBox);
  robot_ = new QComboBox(pathBox);
  robot_->setObjectName(QStringLiteral("pathRobot"));
  send_ = new QPushButton(tr("Send to robot"), pathBox);
  send_->setObjectName(QStringLiteral("sendPath"));
  send_->setEnabled(false);
  qf->addRow(tr("Algorithm"), algorithm_);
  qf->addRow(tr("Heuristic"), heuristic_);
  qf->addRow(tr("Robot radius"), robotRadius_);
  qf->addRow(planLabel_);
  qf->addRow(clear);
  qf->addRow(robot_, send_);
  connect(algorithm_, &QComboBox::currentIndexChanged, this, [this] {
    heuristic_->setEnabled(algorithm_->currentData().toInt() != int(maps::SearchAlgorithm::Dijkstra));
    replanIfReady();
  });
  connect(heuristic_, &QComboBox::currentIndexChanged, this, &GridEditorWidget::replanIfReady);
  connect(robotRadius_, &QDoubleSpinBox::valueChanged, this, &GridEditorWidget::replanIfReady);
  connect(clear, &QPushButton::clicked, this, &GridEditorWidget::clearPath);
  connect(send_, &QPushButton::clicked, this, [this] {
    if (robot_->currentIndex() >= 0 && !path_.empty()) emit sendPathRequested(robot_->currentData().toInt(), pathTour());
  });
  v->addWidget(pathBox);
  v->addStretch(1);

  // The wheel scrolls the panel; it changes a spin box or a list only once that has been clicked.
  for (QAbstractSpinBox *box : panel->findChildren<QAbstractSpinBox *>()) {
    box->setFocusPolicy(Qt::StrongFocus);
    box->installEventFilter(this);
  }
  for (QComboBox *box : panel->findChildren<QComboBox *>()) {
    box->setFocusPolicy(Qt::StrongFocus);
    box->installEventFilter(this);
  }
  auto *scroll = new QScrollArea(this);
  scroll->setWidget(panel);
  scroll->setWidgetResizable(true);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  scroll->setObjectName(QStringLiteral("gridEditorPanel"));
  // As wide as the panel's rows ask for (their size hints, at this font and style) plus the
  // vertical scroll bar, so no field or button is clipped; taller panels scroll.
  const int scrollBar = scroll->style()->pixelMetric(QStyle::PM_ScrollBarExtent, nullptr, scroll);
  scroll->setFixedWidth(panel->sizeHint().width() + scrollBar + 2 * scroll->frameWidth());
  return scroll;
}

// --- Messages -------------------------------------------------------------------------------

void GridEditorWidget::showError(const QString &message) {
  message_->setStyleSheet(QStringLiteral("color: #c01010;"));
  message_->setText(message);
}

void GridEditorWidget::showOk(const QString &message) {
  message_->setStyleSheet(QString());
  message_->setText(message);
}

QString GridEditorWidget::errorText() const { return message_->styleSheet().isEmpty() ? QString() : message_->text(); }

// --- Files ----------------------------------------------------------------------------------

bool GridEditorWidget::openPlan(const QString &path) {
  auto plan = maps::loadPlanImage(path.toStdString());
  if (!plan) {
    showError(QString::fromStdString(plan.error()));
    return false;
  }
  canvas_->setPlan(plan.value());
  showOk(tr("plan %1: %2 × %3 px").arg(QFileInfo(path).fileName()).arg(plan->cols).arg(plan->rows));
  if (canvas_->grid().empty() || livePreview_->isChecked()) generate();
  canvas_->fitAll();
  return true;
}

bool GridEditorWidget::openMap(const QString &path) {
  const std::string file = path.toStdString();
  maps::OccupancyGrid grid;
  if (path.endsWith(QLatin1String(".yaml"), Qt::CaseInsensitive) || path.endsWith(QLatin1String(".yml"), Qt::CaseInsensitive)) {
    auto r = maps::readMapServerYaml(file);
    if (!r) {
      showError(QString::fromStdString(r.error()));
      return false;
    }
    grid = std::move(r.value().grid);
  } else {
    auto r = maps::readMapInfoFile(file);
    if (!r) {
      showError(QString::fromStdString(r.error()));
      return false;
    }
    grid = std::move(r.value());
  }
  openGrid(grid, QFileInfo(path).fileName());
  return true;
}

void GridEditorWidget::openGrid(const maps::OccupancyGrid &grid, const QString &name) {
  GridEditorState s = canvas_->state();
  s.grid = grid;
  // A map opened by hand replaces the generated one: stop the preview from overwriting it.
  {
    const QSignalBlocker block(livePreview_);
    livePreview_->setChecked(false);
  }
  canvas_->changeState(s, tr("Open %1").arg(name));
  showOk(tr("%1: %2 × %3 cells of %4 × %5 cm")
             .arg(name)
             .arg(s.grid.cols())
             .arg(s.grid.rows())
             .arg(s.grid.cellWidth() * 100, 0, 'g', 4)
             .arg(s.grid.cellHeight() * 100, 0, 'g', 4));
  canvas_->fitAll();
}

bool GridEditorWidget::saveMap(const QString &path) {
  const maps::OccupancyGrid &g = canvas_->grid();
  if (g.empty()) {
    showError(tr("nothing to save: the grid is empty (open a plan or a map first)"));
    return false;
  }
  const QString suffix = QFileInfo(path).suffix().toLower();
  maps::MapStatus status;
  if (suffix == QLatin1String("xml"))
    status = maps::writeMapInfoFile(g, path.toStdString());
  else if (suffix == QLatin1String("yaml") || suffix == QLatin1String("yml"))
    status = maps::writeMapServerYaml(g, path.toStdString());
  else if (suffix == QLatin1String("png") || suffix == QLatin1String("pgm") || suffix == QLatin1String("bmp"))
    status = maps::writeGridImage(g, path.toStdString());
  else
    status = maps::MapStatus::failure(path.toStdString() + ": unknown format '." + suffix.toStdString() +
                                      "'; use .xml (MAPINFO), .yaml (map_server) or .png");
  if (!status) {
    showError(QString::fromStdString(status.error));
    return false;
  }
  savedAs_ = QFileInfo(path).fileName();
  undo_->setClean();
  showSavedState();
  showOk(tr("saved %1 at %2").arg(savedAs_, QTime::currentTime().toString(QStringLiteral("HH:mm:ss"))));
  return true;
}

void GridEditorWidget::showSavedState() {
  if (undo_->isClean() && !savedAs_.isEmpty()) {
    saved_->setText(tr("saved as %1").arg(savedAs_));
    saved_->setStyleSheet(QString());
  } else if (undo_->count() > 0 && !undo_->isClean()) {
    saved_->setText(tr("● unsaved changes"));
    saved_->setStyleSheet(QStringLiteral("color: #b05000;"));
  } else {
    saved_->clear();
  }
}

QString GridEditorWidget::savedStateText() const { return saved_->text(); }

void GridEditorWidget::newGrid(int cols, int rows, double cellCm) {
  GridEditorState s = canvas_->state();
  s.grid = maps::OccupancyGrid(cols, rows, cellCm / 100.0, cellCm / 100.0, s.planOrigin);
  canvas_->changeState(s, tr("New grid"));
  canvas_->fitAll();
}

// --- Scale, origin, automatic grid ----------------------------------------------------------

void GridEditorWidget::setCmPerPixel(double cmPerPixel) {
  if (!(cmPerPixel > 0) || std::abs(cmPerPixel - canvas_->cmPerPixel()) < 1e-12) return;
  GridEditorState s = canvas_->state();
  s.cmPerPixel = cmPerPixel;
  canvas_->changeState(s, tr("Scale %1 cm/px").arg(cmPerPixel));
  schedulePreview();
}

bool GridEditorWidget::setScaleFromPoints(maps::PlanPixel a, maps::PlanPixel b, double metres) {
  const auto scale = maps::cmPerPixelFromTwoPoints(a, b, metres);
  if (!scale) {
    showError(QString::fromStdString(scale.error()));
    return false;
  }
  setCmPerPixel(scale.value());
  showOk(tr("scale %1 cm/px from %2 m between the points").arg(scale.value(), 0, 'g', 5).arg(metres));
  return true;
}

void GridEditorWidget::setOriginAt(maps::WorldPoint world) {
  GridEditorState s = canvas_->state();
  s.planOrigin = {s.planOrigin.x - world.x, s.planOrigin.y - world.y};
  s.grid.setOrigin({s.grid.origin().x - world.x, s.grid.origin().y - world.y});
  canvas_->changeState(s, tr("Set the origin"));
  showOk(tr("origin moved to the clicked point"));
}

maps::AutomaticGridOptions GridEditorWidget::automaticOptions() const {
  maps::AutomaticGridOptions o;
  o.cellWidthCm = o.cellHeightCm = cellCm_->value();
  o.freePercent = freePercent_->value();
  o.unknownPercent = unknownPercent_->value();
  o.whiteThreshold = whiteThreshold_->value();
  o.cmPerPixel = canvas_->cmPerPixel();
  o.origin = canvas_->planOrigin();
  return o;
}

void GridEditorWidget::setAutomaticOptions(double cellCm, double freePercent, double unknownPercent) {
  cellCm_->setValue(cellCm);
  freePercent_->setValue(freePercent);
  unknownPercent_->setValue(unknownPercent);
}

void GridEditorWidget::setLivePreview(bool on) { livePreview_->setChecked(on); }

void GridEditorWidget::schedulePreview() {
  if (livePreview_->isChecked() && canvas_->hasPlan()) previewTimer_->start();
}

bool GridEditorWidget::generate() {
  previewTimer_->stop();
  if (!canvas_->hasPlan()) {
    showError(tr("automatic grid: open a plan image first"));
    return false;
  }
  auto grid = maps::automaticGridFromPlan(canvas_->plan(), automaticOptions());
  if (!grid) {
    showError(QString::fromStdString(grid.error()));
    return false;
  }
  GridEditorState s = canvas_->state();
  s.grid = std::move(grid.value());
  canvas_->changeState(s, tr("Automatic grid"), kPreviewMergeId);
  generatedAtIndex_ = undo_->index();
  showOk(tr("automatic grid: %1 × %2 cells · %3 free · %4 occupied · %5 unknown")
             .arg(s.grid.cols())
             .arg(s.grid.rows())
             .arg(s.grid.count(maps::CellState::Free))
             .arg(s.grid.count(maps::CellState::Occupied))
             .arg(s.grid.count(maps::CellState::Unknown)));
  return true;
}

void GridEditorWidget::syncStateFields() {
  syncing_ = true;
  cmPerPixel_->setValue(canvas_->cmPerPixel());
  originX_->setValue(canvas_->planOrigin().x);
  originY_->setValue(canvas_->planOrigin().y);
  syncing_ = false;
}

// --- Line map -------------------------------------------------------------------------------

bool GridEditorWidget::extractLines() {
  linePreviewTimer_->stop();
  if (!canvas_->hasPlan()) {
    showError(tr("line extraction: open a plan image first"));
    return false;
  }
  maps::LineExtractionOptions o;
  o.cmPerPixel = canvas_->cmPerPixel();
  o.houghVotes = houghVotes_->value();
  o.houghMinLengthPx = minLineCm_->value() / o.cmPerPixel;
  o.merge.minLengthPx = o.houghMinLengthPx;
  o.houghMaxGapPx = maxGapCm_->value() / o.cmPerPixel;
  auto lines = maps::extractLineMap(canvas_->plan(), o);
  if (!lines) {
    showError(QString::fromStdString(lines.error()));
    return false;
  }
  GridEditorState s = canvas_->state();
  s.lines = std::move(lines.value());
  canvas_->changeState(s, tr("Extract lines"), kLinePreviewMergeId);
  showOk(tr("%1 line segments extracted").arg(s.lines.segments().size()));
  return true;
}

bool GridEditorWidget::openLines(const QString &path) {
  auto lines = maps::readLineMapFile(path.toStdString());
  if (!lines) {
    showError(QString::fromStdString(lines.error()));
    return false;
  }
  GridEditorState s = canvas_->state();
  s.lines = std::move(lines.value());
  canvas_->changeState(s, tr("Open %1").arg(QFileInfo(path).fileName()));
  showOk(tr("%1: %2 line segments").arg(QFileInfo(path).fileName()).arg(s.lines.segments().size()));
  return true;
}

bool GridEditorWidget::saveLines(const QString &path) {
  const maps::MapStatus status = maps::writeLineMapFile(canvas_->lines(), path.toStdString());
  if (!status) {
    showError(QString::fromStdString(status.error));
    return false;
  }
  showOk(tr("saved %1 (%2 segments)").arg(QFileInfo(path).fileName()).arg(canvas_->lines().segments().size()));
  return true;
}

// --- Paths ----------------------------------------------------------------------------------

void GridEditorWidget::setAlgorithm(maps::SearchAlgorithm algorithm, maps::Heuristic heuristic) {
  algorithm_->setCurrentIndex(algorithm_->findData(int(algorithm)));
  heuristic_->setCurrentIndex(heuristic_->findData(int(heuristic)));
}

void GridEditorWidget::setRobotRadius(double metres) { robotRadius_->setValue(metres); }

void GridEditorWidget::setStart(maps::WorldPoint start) {
  start_ = start;
  canvas_->setStart(start);
  replanIfReady();
}

void GridEditorWidget::addGoal(maps::WorldPoint goal) {
  goals_.push_back(goal);
  canvas_->setGoals(goals_);
  replanIfReady();
}

void GridEditorWidget::clearPath() {
  start_.reset();
  goals_.clear();
  path_.clear();
  canvas_->setStart(std::nullopt);
  canvas_->setGoals({});
  canvas_->showPlan({}, {});
  planLabel_->setText(tr("path cleared"));
  send_->setEnabled(false);
}

void GridEditorWidget::replanIfReady() {
  if (start_ && !goals_.empty() && !canvas_->grid().empty()) planPath();
}

bool GridEditorWidget::planPath() {
  path_.clear();
  send_->setEnabled(false);
  if (!start_ || goals_.empty()) {
    planLabel_->setText(tr("no path: click a start and at least one goal"));
    canvas_->showPlan({}, {});
    return false;
  }
  maps::PlanningGridOptions gridOptions;
  gridOptions.robotRadiusMetres = robotRadius_->value();
  maps::WorldPathPlanner planner(canvas_->grid(), gridOptions);
  maps::GridPlannerOptions options;
  options.algorithm = static_cast<maps::SearchAlgorithm>(algorithm_->currentData().toInt());
  options.heuristic = static_cast<maps::Heuristic>(heuristic_->currentData().toInt());
  auto result = planner.plan(*start_, goals_, options);
  if (!result) {
    planLabel_->setText(tr("no path: %1").arg(QString::fromStdString(result.error())));
    canvas_->showPlan({}, {});
    return false;
  }
  path_ = result->points;
  canvas_->showPlan(path_, result->plan.costField);
  const bool jumpPoints = options.algorithm == maps::SearchAlgorithm::JumpPointSearch;
  planLabel_->setText(tr("%1 (%2) to goal %3: %4 m · %5 %6 expanded · %7 ms")
                          .arg(QLatin1String(maps::toString(options.algorithm)))
                          .arg(options.algorithm == maps::SearchAlgorithm::Dijkstra
                                   ? tr("no heuristic")
                                   : QLatin1String(maps::toString(options.heuristic)))
                          .arg(result->plan.goalIndex + 1)
                          .arg(result->lengthMetres, 0, 'f', 2)
                          .arg(result->plan.expandedCells)
                          .arg(jumpPoints ? tr("jump points") : tr("cells"))
                          .arg(result->plan.planningMs, 0, 'f', 2));
  send_->setEnabled(robot_->count() > 0);
  return true;
}

QString GridEditorWidget::planText() const { return planLabel_->text(); }

void GridEditorWidget::setRobots(const QList<int> &robots) {
  QList<int> now;
  for (int i = 0; i < robot_->count(); ++i) now << robot_->itemData(i).toInt();
  if (now == robots) return;
  const int current = robot_->currentData().toInt();
  robot_->clear();
  for (int r : robots) robot_->addItem(tr("robot %1").arg(r), r);
  if (const int i = robot_->findData(current); i >= 0) robot_->setCurrentIndex(i);
  send_->setEnabled(!path_.empty() && robot_->count() > 0);
}

QList<Waypoint> GridEditorWidget::pathTour() const {
  QList<Waypoint> tour;
  const std::vector<maps::WorldPoint> corners = maps::pathCorners(path_);
  for (std::size_t i = 1; i < corners.size(); ++i)
    tour.append({corners[i].x, corners[i].y, std::atan2(corners[i].y - corners[i - 1].y, corners[i].x - corners[i - 1].x)});
  return tour;
}

bool GridEditorWidget::eventFilter(QObject *watched, QEvent *event) {
  if (event->type() == QEvent::Wheel)
    if (auto *w = qobject_cast<QWidget *>(watched); w && !w->hasFocus()) {
      event->ignore();  // to the scroll area
      return true;
    }
  return QWidget::eventFilter(watched, event);
}

}  // namespace cairn::widgets
