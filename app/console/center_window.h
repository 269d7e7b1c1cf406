#pragma once
// The control-center window (`cairn --center DEPLOYMENT`, issue 17): owns a
// center::ControlCenter on the GUI thread and shows what it holds — the global map with
// every placed coordinator's robots at their global poses (placement ⊕ pose, with
// covariance), an unplaced coordinator's local map in its own frame, every coordinator's
// link and placement, the fusion state of each pair of local maps and the datagram
// counters — and sends tours and stops through it. Tables and map are redrawn by one
// timer from the center's state; nothing is drawn per datagram.
// Thread affinity: the GUI thread (the center is event-driven; its global-map update is
// bounded — see app/console/README.md for the measured cost).

#include "center/control_center.h"
#include "console/console_options.h"

#include <QList>
#include <QMainWindow>
#include <QPointF>

#include <map>
#include <memory>
#include <optional>

class QCheckBox;
class QComboBox;
class QGroupBox;
class QLabel;
class QPushButton;
class QTabWidget;
class QTimer;

namespace cairn::widgets {
class TeamMapView;
class CoordinatorTableWidget;
class MapPairTableWidget;
class CommandTableWidget;
class ConfirmGuard;
}  // namespace cairn::widgets

namespace cairn::console {

/// The center's options from `--center`, `--key` and `--port`: the deployment and its key
/// loaded; empty with `*error` set ("--key: …") when either cannot be read.
std::optional<center::ControlCenterOptions> centerOptionsFor(const ConsoleOptions &options, QString *error);

class CenterWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit CenterWindow(center::ControlCenterOptions options, QWidget *parent = nullptr);
  ~CenterWindow() override;

  /// Starts the center (binds its port) and the redraw timer. Empty, or why not (also shown).
  QString start();

  center::ControlCenter &center() { return *center_; }
  widgets::TeamMapView *globalView() const { return globalView_; }
  widgets::TeamMapView *localView() const { return localView_; }
  widgets::CoordinatorTableWidget *coordinatorTable() const { return coordinators_; }
  widgets::MapPairTableWidget *pairTable() const { return pairs_; }
  widgets::CommandTableWidget *commandTable() const { return commands_; }
  QPushButton *editTourButton() const { return editTour_; }
  QPushButton *sendTourButton() const { return sendTour_; }
  QPushButton *stopRobotButton() const { return stopRobot_; }
  QPushButton *stopAllButton() const { return stopAll_; }
  QPushButton *anchorButton() const { return anchor_; }
  /// Checked while the center explores the fused grid with every robot.
  QPushButton *exploreButton() const { return explore_; }
  /// The anchor tool's instruction or result.
  QString anchorMessage() const;
  /// Anchor tool: a click at a widget position of the own-frame view (`global` false) or of
  /// the global map; the tool takes it as the next wall of its four (what a mouse click does).
  void anchorPick(bool global, QPointF widgetPosition);
  /// What the exploration is doing (empty before the first).
  QString exploreText() const;
  /// The mission tools' last message (what was sent, or why not).
  QString missionMessage() const;
  QString datagramText() const;
  int selectedRobot() const { return selected_; }
  void selectRobot(int robot);
  /// The selected robot's draft tour (global frame).
  QList<QPointF> draft() const;
  /// Brings the tables and views up to date now (the timer does it four times a second).
  void refresh();

 private:
  void buildLayout();
  void refreshTables();
  void refreshGlobalView();
  void refreshLocalView(bool changed);
  void setDraft(int robot, const QList<QPointF> &draft);
  void sendTour();
  void stop(int robot);
  void say(const QString &message, bool error);
  void anchorStep();
  QColor coordinatorColour(int coordinator) const;
  QColor robotColour(int robot) const;
  /// The robot's pose and covariance in the global frame; empty while its coordinator is unplaced.
  struct GlobalPose {
    Eigen::Vector3d pose;
    Eigen::Matrix3d covariance;
  };
  std::optional<GlobalPose> globalPose(int coordinator, const center::RobotPose &pose) const;

  std::unique_ptr<center::ControlCenter> center_;
  widgets::TeamMapView *globalView_ = nullptr;
  widgets::TeamMapView *localView_ = nullptr;
  QComboBox *localChoice_ = nullptr;
  QLabel *localNote_ = nullptr;
  QTabWidget *mapTabs_ = nullptr;
  widgets::CoordinatorTableWidget *coordinators_ = nullptr;
  widgets::MapPairTableWidget *pairs_ = nullptr;
  QGroupBox *pairBox_ = nullptr;
  widgets::CommandTableWidget *commands_ = nullptr;
  QLabel *robotLabel_ = nullptr;
  QLabel *message_ = nullptr;
  QLabel *datagrams_ = nullptr;
  QPushButton *editTour_ = nullptr;
  QPushButton *sendTour_ = nullptr;
  QPushButton *clearTour_ = nullptr;
  QPushButton *stopRobot_ = nullptr;
  QPushButton *stopAll_ = nullptr;
  QPushButton *explore_ = nullptr;
  QLabel *exploreNote_ = nullptr;  ///< the exploration's state: plans, tours, free area, the last plan's reason
  int shownGridRebuilds_ = -1;
  int shownPlanRevision_ = -1;
  widgets::ConfirmGuard *stopRobotGuard_ = nullptr;
  widgets::ConfirmGuard *stopAllGuard_ = nullptr;
  QPushButton *anchor_ = nullptr;
  QLabel *anchorNote_ = nullptr;
  /// The walls picked so far, in order: the unplaced map's (own frame), then the placed
  /// map's (global view), twice.
  struct AnchorPick {
    int coordinator = -1;
    int line = -1;
  };
  QList<AnchorPick> anchorPicks_;
  QTimer *frame_ = nullptr;
  int selected_ = -1;
  std::map<int, QList<QPointF>> drafts_;
  bool mapDirty_ = true;  ///< the global map or a pose changed since the views were drawn
  bool autoFit_ = true;   ///< fit the views to the map until the operator moves them
  int shownLocal_ = -1;   ///< the coordinator the own-frame view shows
  int shownLocalVersion_ = -1;
};

}  // namespace cairn::console
