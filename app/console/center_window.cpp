#include "console/center_window.h"

#include "center/deployment.h"
#include "center/secure_datagram.h"
#include "globalmap/map_transform.h"

#include "widgets/center/command_table_widget.h"
#include "widgets/center/coordinator_table_widget.h"
#include "widgets/center/map_pair_table_widget.h"
#include "widgets/confirm_guard.h"
#include "widgets/maps/team_map_view.h"

#include <QComboBox>
#include <QEvent>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <utility>

namespace cairn::console {

namespace {

constexpr int kFrameMs = 250;

QString poseText(const Eigen::Vector3d &p) {
  return QStringLiteral("%1, %2 m, %3°").arg(p.x(), 0, 'f', 2).arg(p.y(), 0, 'f', 2).arg(p.z() * 180.0 / M_PI, 0, 'f', 1);
}

QString commandStatusText(const center::CenterCommand &c, int maxTries) {
  if (!c.status) return c.tries >= maxTries ? QObject::tr("no answer after %1 tries").arg(c.tries) : QObject::tr("sent");
  switch (*c.status) {
    case center::CommandStatus::Accepted: return QObject::tr("acknowledged");
    case center::CommandStatus::Done: return QObject::tr("done");
    case center::CommandStatus::UnknownRobot: return QObject::tr("refused: the coordinator has no such robot");
    case center::CommandStatus::Rejected: return QObject::tr("refused by the coordinator");
    case center::CommandStatus::Failed: return QObject::tr("failed");
  }
  return {};
}

Eigen::Matrix3d poseCovariance(const center::RobotPose &p) {
  const auto &c = p.covariance;  // upper triangle: xx xy xθ yy yθ θθ
  Eigen::Matrix3d m;
  m << c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5];
  return m;
}

/// A view's mouse as the window needs it beside the view's own handling: the first press or
/// wheel ends the automatic fitting (`autoFit`, may be null); a left click that did not drag
/// goes to `clicked`.
class InteractionWatch : public QObject {
 public:
  InteractionWatch(QObject *parent, bool *autoFit, std::function<void(QPointF)> clicked)
      : QObject(parent), autoFit_(autoFit), clicked_(std::move(clicked)) {}
  bool eventFilter(QObject *watched, QEvent *event) override {
    if (autoFit_ && (event->type() == QEvent::Wheel || event->type() == QEvent::MouseButtonPress)) *autoFit_ = false;
    if (auto *mouse = dynamic_cast<QMouseEvent *>(event); mouse && mouse->button() == Qt::LeftButton) {
      if (event->type() == QEvent::MouseButtonPress)
        pressAt_ = mouse->position();
      else if (event->type() == QEvent::MouseButtonRelease && (mouse->position() - pressAt_).manhattanLength() < 4)
        clicked_(mouse->position());
    }
    return QObject::eventFilter(watched, event);
  }

 private:
  bool *autoFit_;
  std::function<void(QPointF)> clicked_;
  QPointF pressAt_;
};

/// The line of `map` nearest to `world` within `tolerance` metres, or −1.
int nearestLine(const slam::SlamSnapshot &map, const Eigen::Vector2d &world, double tolerance, double *distance = nullptr) {
  int best = -1;
  double bestDistance = tolerance;
  for (std::size_t i = 0; i < map.lines.size(); ++i) {
    const slam::LineSegment &s = map.lines[i].segment;
    const double u = std::clamp(s.projectionParameter(world), 0.0, 1.0);
    const double d = (s.a + u * (s.b - s.a) - world).norm();
    if (d <= bestDistance) {
      bestDistance = d;
      best = int(i);
    }
  }
  if (distance) *distance = bestDistance;
  return best;
}

/// The rectangle around every line and robot of a snapshot (empty when it has none).
QRectF boundsOf(const slam::SlamSnapshot &s) {
  QRectF r;
  auto add = [&r](const Eigen::Vector2d &p) { r = r.united(QRectF(p.x() - 0.5, p.y() - 0.5, 1.0, 1.0)); };
  for (const auto &l : s.lines) {
    add(l.segment.a);
    add(l.segment.b);
  }
  for (const auto &robot : s.robots) add(robot.pose.head<2>());
  return r;
}

widgets::TeamMapView *centerMapView(QWidget *parent) {
  auto *view = new widgets::TeamMapView(parent);
  // The center has no floor plan and no scans: features, robots and the coordinators' grids fused.
  for (const auto layer : {widgets::MapLayer::WorldMap, widgets::MapLayer::Scans}) view->setLayerVisible(layer, false);
  return view;
}

}  // namespace

std::optional<center::ControlCenterOptions> centerOptionsFor(const ConsoleOptions &options, QString *error) {
  const auto deployment = center::loadDeployment(center::resolveDeploymentPath(options.centerDeployment), error);
  if (!deployment) return std::nullopt;
  const QString keyPath = options.centerKey.isEmpty() ? deployment->keyPath : options.centerKey;
  if (keyPath.isEmpty()) {
    *error = QStringLiteral("--key: the deployment names no key file, so one is needed (`cairn key FILE` makes one)");
    return std::nullopt;
  }
  const center::KeyLoadResult key = center::loadKeyFile(keyPath);
  if (!key.ok()) {
    *error = key.error;
    return std::nullopt;
  }
  center::ControlCenterOptions o;
  o.deployment = *deployment;
  o.key = *key.key;
  o.port = options.centerPort;
  return o;
}

CenterWindow::CenterWindow(center::ControlCenterOptions options, QWidget *parent)
    : QMainWindow(parent), center_(std::make_unique<center::ControlCenter>(std::move(options))) {
  setWindowTitle(tr("Cairn control center — %1").arg(center_->options().deployment.name));
  buildLayout();
  connect(center_.get(), &center::ControlCenter::globalMapUpdated, this, [this] { mapDirty_ = true; });
  connect(center_.get(), &center::ControlCenter::coordinatorChanged, this, [this] { mapDirty_ = true; });
  frame_ = new QTimer(this);
  frame_->setInterval(kFrameMs);
  connect(frame_, &QTimer::timeout, this, &CenterWindow::refresh);
}

CenterWindow::~CenterWindow() = default;

void CenterWindow::buildLayout() {
  auto *split = new QSplitter(Qt::Horizontal, this);

  // Left: the global map, and a coordinator's local map in its own frame.
  mapTabs_ = new QTabWidget(split);
  globalView_ = centerMapView(mapTabs_);
  globalView_->setRobotColours([this](int robot) { return robotColour(robot); });
  mapTabs_->addTab(globalView_, tr("Global map"));
  auto *localPage = new QWidget(mapTabs_);
  auto *localLayout = new QVBoxLayout(localPage);
  auto *localBar = new QHBoxLayout;
  localChoice_ = new QComboBox(localPage);
  for (const auto &c : center_->options().deployment.coordinators) localChoice_->addItem(tr("coordinator %1").arg(c.id), c.id);
  localNote_ = new QLabel(localPage);
  localNote_->setWordWrap(true);
  localBar->addWidget(new QLabel(tr("Show in its own frame:"), localPage));
  localBar->addWidget(localChoice_);
  localBar->addWidget(localNote_, 1);
  localLayout->addLayout(localBar);
  localView_ = centerMapView(localPage);
  localView_->setRobotColours([this](int robot) { return robotColour(robot); });
  localLayout->addWidget(localView_, 1);
  mapTabs_->addTab(localPage, tr("Local map, own frame"));
  connect(localChoice_, &QComboBox::currentIndexChanged, this, [this] {
    shownLocalVersion_ = -1;
    refreshLocalView(true);
    anchor_->setChecked(false);
    anchorStep();
  });
  globalView_->installEventFilter(new InteractionWatch(this, &autoFit_, [this](QPointF at) {
    if (anchor_->isChecked()) anchorPick(true, at);
  }));
  localView_->installEventFilter(new InteractionWatch(this, nullptr, [this](QPointF at) {
    if (anchor_->isChecked()) anchorPick(false, at);
  }));
  auto *anchorBar = new QHBoxLayout;
  anchor_ = new QPushButton(tr("Anchor by hand"), localPage);
  anchor_->setCheckable(true);
  anchor_->setToolTip(tr("Place the coordinator shown here by two walls it shares with a placed coordinator's map"));
  anchorNote_ = new QLabel(localPage);
  anchorNote_->setWordWrap(true);
  anchorBar->addWidget(anchor_);
  anchorBar->addWidget(anchorNote_, 1);
  localLayout->addLayout(anchorBar);
  connect(anchor_, &QPushButton::toggled, this, [this](bool on) {
    anchorPicks_.clear();
    if (on) editTour_->setChecked(false);  // a click on the global map is a wall now, not a waypoint
    anchorStep();
  });

  // Right: coordinators, map pairs, missions.
  auto *side = new QSplitter(Qt::Vertical, split);
  auto *coordBox = new QGroupBox(tr("Coordinators"), side);
  auto *coordLayout = new QVBoxLayout(coordBox);
  coordinators_ = new widgets::CoordinatorTableWidget(coordBox);
  coordLayout->addWidget(coordinators_);
  pairBox_ = new QGroupBox(side);
  auto *pairLayout = new QVBoxLayout(pairBox_);
  pairs_ = new widgets::MapPairTableWidget(pairBox_);
  pairLayout->addWidget(pairs_);

  auto *missionBox = new QGroupBox(tr("Missions"), side);
  auto *missionLayout = new QVBoxLayout(missionBox);
  robotLabel_ = new QLabel(missionBox);
  missionLayout->addWidget(robotLabel_);
  auto *buttons = new QHBoxLayout;
  editTour_ = new QPushButton(tr("Edit tour"), missionBox);
  editTour_->setCheckable(true);
  editTour_->setToolTip(
      tr("Click on the global map to place the selected robot's waypoints; drag one to move it, right-click to delete it"));
  sendTour_ = new QPushButton(tr("Send tour"), missionBox);
  clearTour_ = new QPushButton(tr("Clear tour"), missionBox);
  stopRobot_ = new QPushButton(tr("Stop robot"), missionBox);
  stopAll_ = new QPushButton(tr("Stop all"), missionBox);
  explore_ = new QPushButton(tr("Explore"), missionBox);
  explore_->setCheckable(true);
  explore_->setToolTip(
      tr("Explore the fused grid with every robot of every placed coordinator: the center sends each one "
         "a tour to a frontier, again every few seconds, until no reachable frontier is left"));
  for (auto *b : {editTour_, sendTour_, clearTour_, stopRobot_, stopAll_, explore_}) buttons->addWidget(b);
  missionLayout->addLayout(buttons);
  exploreNote_ = new QLabel(missionBox);
  exploreNote_->setWordWrap(true);
  missionLayout->addWidget(exploreNote_);
  message_ = new QLabel(missionBox);
  message_->setWordWrap(true);
  message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  missionLayout->addWidget(message_);
  commands_ = new widgets::CommandTableWidget(missionBox);
  missionLayout->addWidget(commands_, 1);
  stopRobotGuard_ = new widgets::ConfirmGuard(stopRobot_, this);
  stopAllGuard_ = new widgets::ConfirmGuard(stopAll_, this);

  side->setStretchFactor(0, 3);
  side->setStretchFactor(1, 2);
  side->setStretchFactor(2, 3);
  split->setStretchFactor(0, 1);
  split->setStretchFactor(1, 1);
  split->setSizes({620, 780});  // the tables' reasons need the room more than the map
  setCentralWidget(split);
  datagrams_ = new QLabel(this);
  statusBar()->addPermanentWidget(datagrams_);

  connect(coordinators_, &widgets::CoordinatorTableWidget::robotSelected, this, &CenterWindow::selectRobot);
  connect(globalView_, &widgets::TeamMapView::robotPicked, this, &CenterWindow::selectRobot);
  connect(editTour_, &QPushButton::toggled, this, [this](bool on) {
    globalView_->setTourEditing(on);
    if (on) anchor_->setChecked(false);
  });
  connect(globalView_, &widgets::TeamMapView::draftWaypointPlaced, this,
          [this](int robot, QPointF world) { setDraft(robot, drafts_[robot] << world); });
  connect(globalView_, &widgets::TeamMapView::draftWaypointMoved, this, [this](int robot, int index, QPointF world) {
    QList<QPointF> d = drafts_[robot];
    if (index >= 0 && index < d.size()) d[index] = world;
    setDraft(robot, d);
  });
  connect(globalView_, &widgets::TeamMapView::draftWaypointDeleted, this, [this](int robot, int index) {
    QList<QPointF> d = drafts_[robot];
    if (index >= 0 && index < d.size()) d.removeAt(index);
    setDraft(robot, d);
  });
  connect(sendTour_, &QPushButton::clicked, this, &CenterWindow::sendTour);
  connect(clearTour_, &QPushButton::clicked, this, [this] {
    if (selected_ >= 0) setDraft(selected_, {});
  });
  connect(stopRobot_, &QPushButton::clicked, this, [this] {
    if (selected_ < 0) return say(tr("Select a robot first (in the table or on the map)."), true);
    if (!stopRobotGuard_->pass(QStringLiteral("stop %1").arg(selected_), tr("stop robot %1").arg(selected_)))
      return say(tr("Click \"Stop robot\" again within %1 s to stop robot %2.")
                     .arg(widgets::ConfirmGuard::kConfirmWindowMs / 1000)
                     .arg(selected_),
                 false);
    stop(selected_);
  });
  connect(stopAll_, &QPushButton::clicked, this, [this] {
    if (!stopAllGuard_->pass(QStringLiteral("stop all"), tr("stop every robot")))
      return say(tr("Click \"Stop all\" again within %1 s to stop every robot of every coordinator.")
                     .arg(widgets::ConfirmGuard::kConfirmWindowMs / 1000),
                 false);
    stop(0);
  });
  connect(explore_, &QPushButton::toggled, this, [this](bool on) {
    if (on == center_->exploration().active) return;  // the window following the center
    if (!on) {
      center_->stopExplore();
      return say(tr("Exploration stopped; every exploring robot was sent a stop."), false);
    }
    if (const QString error = center_->startExplore({}, std::nullopt); !error.isEmpty()) {
      explore_->setChecked(false);
      return say(error, true);
    }
    say(tr("Exploring with every robot of every placed coordinator."), false);
  });
  selectRobot(-1);
  anchorStep();
}

QString CenterWindow::start() {
  const QString error = center_->start();
  if (!error.isEmpty()) {
    say(tr("The center did not start: %1").arg(error), true);
    statusBar()->showMessage(error);
  } else {
    statusBar()->showMessage(tr("listening on UDP port %1").arg(center_->port()));
  }
  frame_->start();
  refresh();
  return error;
}

QString CenterWindow::missionMessage() const { return message_->text(); }
QString CenterWindow::anchorMessage() const { return anchorNote_->text(); }

void CenterWindow::anchorStep() {
  const int b = localChoice_->currentData().toInt();
  if (!anchor_->isChecked()) {
    anchorNote_->setText(tr("Place coordinator %1 by hand: two walls it shares with a placed map.").arg(b));
    return;
  }
  static const char *steps[] = {QT_TR_NOOP("1/4: click a wall of coordinator %1 here, in its own frame."),
                                QT_TR_NOOP("2/4: click the same wall on the global map."),
                                QT_TR_NOOP("3/4: click a second wall of coordinator %1 here, not parallel to the first."),
                                QT_TR_NOOP("4/4: click that wall on the global map.")};
  const QString step = tr(steps[anchorPicks_.size()]);
  anchorNote_->setText(step.contains(QLatin1String("%1")) ? step.arg(b) : step);
}

void CenterWindow::anchorPick(bool global, QPointF widgetPosition) {
  const int b = localChoice_->currentData().toInt();
  const bool wantGlobal = anchorPicks_.size() % 2 == 1;
  if (global != wantGlobal) return;  // a click on the other view: the step says which
  widgets::TeamMapView *view = global ? globalView_ : localView_;
  const QPointF w = view->widgetToWorld(widgetPosition);
  const Eigen::Vector2d world(w.x(), w.y());
  const double tolerance = 8.0 / view->pixelsPerMetre();  // 8 px, as a robot is picked
  const auto &map = center_->globalMap();
  AnchorPick pick;
  if (!global) {
    if (const slam::SlamSnapshot *local = map.localMap(b)) pick = {b, nearestLine(*local, world, tolerance)};
  } else {
    // The wall of a placed coordinator's own map nearest the click (the fused line drawn
    // there merges several; the anchor needs one map's line).
    double best = tolerance;
    const int a = anchorPicks_.size() > 1 ? anchorPicks_[1].coordinator : -1;  // the second pair is of the same map
    for (const int c : map.coordinators()) {
      const globalmap::Placement p = map.placement(c);
      if (c == b || !p.placed() || (a >= 0 && c != a)) continue;
      double d = 0;
      const int line = nearestLine(globalmap::transformSnapshot(*map.localMap(c), p.pose), world, best, &d);
      if (line >= 0) {
        best = d;
        pick = {c, line};
      }
    }
  }
  if (pick.line < 0) {
    anchorNote_->setText(tr("No wall there: click on a drawn wall (%1).").arg(anchorPicks_.size() + 1));
    return;
  }
  anchorPicks_ << pick;
  if (anchorPicks_.size() < 4) return anchorStep();
  const int a = anchorPicks_[1].coordinator;
  using globalmap::FeaturePair;
  const globalmap::Alignment r =
      center_->anchorByHand(a, b, {FeaturePair::Kind::Line, anchorPicks_[1].line, anchorPicks_[0].line},
                            {FeaturePair::Kind::Line, anchorPicks_[3].line, anchorPicks_[2].line});
  anchorPicks_.clear();
  anchor_->setChecked(false);
  anchorNote_->setText(r.aligned() ? tr("Coordinator %1 anchored to coordinator %2 by hand.").arg(b).arg(a)
                                   : tr("Not anchored: %1.").arg(QString::fromStdString(r.reason)));
  mapDirty_ = true;
  refresh();
}
QString CenterWindow::datagramText() const { return datagrams_->text(); }

void CenterWindow::say(const QString &message, bool error) {
  message_->setStyleSheet(error ? QStringLiteral("color: #b00020;") : QString());
  message_->setText(message);
}

QColor CenterWindow::coordinatorColour(int coordinator) const {
  static const QColor palette[] = {QColor(0, 114, 178), QColor(213, 94, 0),  QColor(0, 158, 115), QColor(204, 121, 167),
                                   QColor(230, 159, 0), QColor(86, 180, 233)};  // Okabe–Ito: tells apart for colour-blind eyes
  return coordinator <= 0 ? QColor(120, 120, 120) : palette[(coordinator - 1) % std::size(palette)];
}

QColor CenterWindow::robotColour(int robot) const { return coordinatorColour(center_->coordinatorOf(robot)); }

void CenterWindow::selectRobot(int robot) {
  selected_ = robot;
  globalView_->setSelectedRobot(robot);
  coordinators_->setSelectedRobot(robot);
  const int c = robot >= 0 ? center_->coordinatorOf(robot) : 0;
  robotLabel_->setText(robot < 0 ? tr("No robot selected: pick one in the table or on the map.")
                                 : tr("Robot %1 (coordinator %2)").arg(robot).arg(c));
  for (auto *b : {sendTour_, clearTour_, stopRobot_}) b->setEnabled(robot >= 0);
  globalView_->refresh();
}

QList<QPointF> CenterWindow::draft() const {
  const auto it = drafts_.find(selected_);
  return it == drafts_.end() ? QList<QPointF>{} : it->second;
}

void CenterWindow::setDraft(int robot, const QList<QPointF> &draft) {
  drafts_[robot] = draft;
  globalView_->setDraft(robot, draft);
  globalView_->refresh();
}

void CenterWindow::sendTour() {
  const QList<QPointF> d = draft();
  if (selected_ < 0) return say(tr("Select a robot first (in the table or on the map)."), true);
  if (d.isEmpty())
    return say(tr("The tour of robot %1 is empty: turn on \"Edit tour\" and click waypoints on the global map.").arg(selected_),
               true);
  std::vector<Eigen::Vector3d> waypoints;
  for (int i = 0; i < d.size(); ++i) {
    // Each waypoint faces the next one (the last keeps the heading it arrives with).
    const QPointF from = i == 0 ? d[i] : d[i - 1], to = i == 0 && d.size() > 1 ? d[1] : d[i];
    waypoints.emplace_back(d[i].x(), d[i].y(), std::atan2(to.y() - from.y(), to.x() - from.x()));
  }
  if (const QString error = center_->sendTour(selected_, waypoints); !error.isEmpty())
    return say(tr("Tour not sent: %1.").arg(error), true);
  globalView_->setWaypoints(selected_, d);
  setDraft(selected_, {});
  say(tr("Tour of %1 waypoints sent to robot %2 through coordinator %3.")
          .arg(d.size())
          .arg(selected_)
          .arg(center_->coordinatorOf(selected_)),
      false);
  refreshTables();
}

void CenterWindow::stop(int robot) {
  if (const QString error = center_->stop(robot); !error.isEmpty()) return say(tr("Stop not sent: %1.").arg(error), true);
  if (robot == 0) {
    for (const auto &[id, c] : center_->coordinators())
      for (const auto &[r, pose] : c.poses) globalView_->setWaypoints(r, {});
    say(tr("Stop sent to every robot of every coordinator that has joined."), false);
  } else {
    globalView_->setWaypoints(robot, {});
    say(tr("Stop sent to robot %1.").arg(robot), false);
  }
  refreshTables();
}

std::optional<CenterWindow::GlobalPose> CenterWindow::globalPose(int coordinator, const center::RobotPose &pose) const {
  const globalmap::Placement p = center_->globalMap().placement(coordinator);
  if (!p.placed()) return std::nullopt;
  GlobalPose g;
  globalmap::composeUncertain(p.pose, p.covariance, pose.pose, poseCovariance(pose), g.pose, g.covariance);
  return g;
}

void CenterWindow::refresh() {
  refreshTables();
  // The fused grid is rebuilt on the center's timer, not on a message: its count says when.
  const bool changed = std::exchange(mapDirty_, false) || center_->globalGridRebuilds() != shownGridRebuilds_ ||
                       explore_->isChecked() != center_->exploration().active;
  if (changed) refreshGlobalView();
  refreshLocalView(changed);
  globalView_->refresh();
  localView_->refresh();
}

void CenterWindow::refreshTables() {
  const double now = center_->now();
  const auto &global = center_->globalMap();
  QList<widgets::CoordinatorRow> rows;
  for (const auto &[id, c] : center_->coordinators()) {
    widgets::CoordinatorRow row;
    row.id = id;
    row.colour = coordinatorColour(id);
    if (c.lastHeard < 0)
      row.link = tr("never heard");
    else if (now - c.lastHeard > center_->options().silentAfter)
      row.link = tr("silent %1 s").arg(int(now - c.lastHeard));
    else
      row.link = tr("joined");
    row.restarts = c.restarts;
    row.mapVersion = int(c.receiver.version());
    row.lines = int(c.receiver.map().lines.size());
    row.bytesPerSecond = now > 0 ? double(c.bytesReceived) / now : 0.0;
    const globalmap::Placement p = global.placement(id);
    row.placement = QString::fromLatin1(globalmap::placementName(p.kind));
    if (p.placed()) {
      const Eigen::Vector3d sigma = p.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
      row.transform = QStringLiteral("%1 ± %2 m, %3°")
                          .arg(poseText(p.pose))
                          .arg(sigma.head<2>().maxCoeff(), 0, 'f', 3)
                          .arg(sigma.z() * 180.0 / M_PI, 0, 'f', 2);
    }
    row.reason = QString::fromStdString(p.reason);
    // Its robots as its hello named them, and any it reports poses of (a robot that booted
    // after the hello).
    std::set<int> robots;
    for (const auto &r : c.robots) robots.insert(r.id);
    for (const auto &[r, pose] : c.poses) robots.insert(r);
    for (const int r : robots) {
      widgets::CoordinatorRow::Robot robot{r, {}};
      const auto pose = c.poses.find(r);
      if (pose == c.poses.end())
        robot.pose = tr("no pose yet");
      else if (const auto g = globalPose(id, pose->second))
        robot.pose = poseText(g->pose);
      else
        robot.pose = tr("%1 in its own frame").arg(poseText(pose->second.pose));
      row.robots << robot;
    }
    rows << row;
  }
  coordinators_->showCoordinators(rows);
  if (selected_ >= 0 && coordinators_->selectedRobot() != selected_) coordinators_->setSelectedRobot(selected_);

  QList<widgets::MapPairRow> pairs;
  for (const auto &[key, s] : global.pairStates()) {
    widgets::MapPairRow row;
    row.pair = s.reference < 0 ? tr("%1 → placed maps").arg(s.other) : tr("%1 → %2").arg(s.other).arg(s.reference);
    row.status = QString::fromLatin1(globalmap::statusName(s.alignment.status));
    row.walls = s.alignment.best.walls;
    row.secondWalls = s.alignment.second.walls;
    if (s.alignment.second.score() > 0)
      row.second =
          QStringLiteral("%1 m, %2°").arg(s.alignment.secondDistance, 0, 'f', 2).arg(s.alignment.secondHeadingDeg, 0, 'f', 1);
    row.reason = QString::fromStdString(s.alignment.reason);
    pairs << row;
  }
  pairs_->showPairs(pairs);
  // An empty table must not look like a fault: with every frame known nothing is aligned.
  pairBox_->setTitle(!pairs.isEmpty()                            ? tr("Fusion of local maps (per pair)")
                     : center_->options().deployment.framesKnown ? tr("Fusion of local maps: none needed, every frame is known")
                                                                 : tr("Fusion of local maps: nothing tried yet"));

  QList<widgets::CommandRow> commands;
  for (const auto &[id, c] : center_->commands()) {
    widgets::CommandRow row;
    row.id = int(id);
    row.coordinator = c.coordinator;
    row.tries = c.tries;
    row.status = commandStatusText(c, center_->options().commandTries);
    if (const auto *w = std::get_if<center::Waypoints>(&c.message)) {
      row.robot = QString::number(w->robot);
      row.what = tr("tour of %1 waypoints").arg(w->waypoints.size());
    } else if (const auto *s = std::get_if<center::Stop>(&c.message)) {
      row.robot = s->robot ? QString::number(s->robot) : tr("all");
      row.what = tr("stop");
    }
    commands << row;
  }
  commands_->showCommands(commands);

  const auto &d = center_->datagramCounters();
  datagrams_->setText(tr("datagrams: %1 accepted · refused: %2 bad tag, %3 replayed, %4 stale session, %5 unknown sender, %6 too "
                         "short, %7 misdirected")
                          .arg(d.accepted)
                          .arg(d.badTag)
                          .arg(d.replayed)
                          .arg(d.staleSession)
                          .arg(d.unknownSender)
                          .arg(d.tooShort)
                          .arg(d.misdirected));
}

QString CenterWindow::exploreText() const {
  const center::ExploreMission &m = center_->exploration();
  if (m.plans == 0 && !m.active) return {};
  const double freeM2 = m.freeArea.empty() ? 0.0 : m.freeArea.back().second;
  return tr("Exploration %1: %2 plans, %3 tours sent, %4 m² of the fused grid seen free, %5 robots unstuck; %6")
      .arg(m.done     ? tr("done")
           : m.active ? tr("running")
                      : tr("stopped"))
      .arg(m.plans)
      .arg(m.toursSent)
      .arg(freeM2, 0, 'f', 0)
      .arg(m.stuck)
      .arg(QString::fromStdString(m.reason));
}

void CenterWindow::refreshGlobalView() {
  slam::SlamSnapshot view = center_->globalMap().fused();
  view.robots.clear();
  for (const auto &[id, c] : center_->coordinators())
    for (const auto &[robot, pose] : c.poses)
      if (const auto g = globalPose(id, pose)) view.robots.push_back({robot, g->pose, g->covariance});
  globalView_->showSnapshot(view);
  const center::ExploreMission &mission = center_->exploration();
  if (center_->globalGridRebuilds() != shownGridRebuilds_ || mission.planRevision != shownPlanRevision_) {
    shownGridRebuilds_ = center_->globalGridRebuilds();
    shownPlanRevision_ = mission.planRevision;
    const maps::OccupancyGrid &grid = center_->globalGrid();
    globalView_->setOnlineGrid(grid);
    // The last plan's frontiers onto the grid as it is now (it may have grown since).
    std::vector<maps::FrontierRegion> regions;
    if (mission.active)
      for (const auto &f : mission.frontiers) {
        maps::FrontierRegion r;
        for (const maps::WorldPoint &p : f.cells)
          if (const auto c = grid.cellAt(p)) r.cells.push_back(*c);
        const auto goal = f.target ? grid.cellAt(*f.target) : std::nullopt;
        if (r.cells.empty() || !goal) continue;
        r.nearestCell = *goal;
        r.centre = *f.target;
        regions.push_back(std::move(r));
      }
    globalView_->setFrontiers(regions);
  }
  exploreNote_->setText(exploreText());
  for (const auto &[robot, tour] : mission.tours) {
    QList<QPointF> drawn;
    for (const maps::WorldPoint &p : tour) drawn.append({p.x, p.y});
    globalView_->setWaypoints(robot, drawn);
  }
  if (explore_->isChecked() != mission.active) {
    explore_->setChecked(mission.active);
    if (mission.done) say(tr("Exploration done: %1").arg(QString::fromStdString(mission.reason)), false);
  }
  if (autoFit_)
    if (const QRectF r = boundsOf(view); !r.isEmpty()) globalView_->fitRect(r);
}

void CenterWindow::refreshLocalView(bool changed) {
  const int c = localChoice_->currentData().toInt();
  const auto state = center_->coordinators().find(c);
  const int version = state == center_->coordinators().end() ? -1 : int(state->second.receiver.version());
  const globalmap::Placement p = center_->globalMap().placement(c);
  localNote_->setText(
      p.placed() ? tr("placed (%1) in the global map").arg(QString::fromLatin1(globalmap::placementName(p.kind)))
                 : tr("not placed: %1").arg(QString::fromStdString(p.reason.empty() ? std::string("no map yet") : p.reason)));
  if (c == shownLocal_ && version == shownLocalVersion_ && !changed) return;
  const bool fit = c != shownLocal_ || shownLocalVersion_ <= 0;  // a new choice, or its first map
  shownLocal_ = c;
  shownLocalVersion_ = version;
  slam::SlamSnapshot view;
  if (const slam::SlamSnapshot *local = center_->globalMap().localMap(c)) view = *local;
  view.robots.clear();
  if (state != center_->coordinators().end())
    for (const auto &[robot, pose] : state->second.poses) view.robots.push_back({robot, pose.pose, poseCovariance(pose)});
  localView_->showSnapshot(view);
  if (fit)
    if (const QRectF r = boundsOf(view); !r.isEmpty()) localView_->fitRect(r);
}

}  // namespace cairn::console
