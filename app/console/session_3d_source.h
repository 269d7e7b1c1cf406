#pragma once
// A recorded session as a source of the 3D view (issue 8; the thesis's add-in queried the
// poses and range data of a session from the database): the session's estimated and
// reference poses and its laser scans, read through ReportQueries by time range and per
// robot, shown up to a time the slider sets. Moving forward appends only the rows between
// the time shown and the new one (the view grows as it does live); moving back needs the
// scene rebuilt once, from an empty view the owner hands over (a scene only grows).
// Scans are placed at their robot's latest estimated pose at or before the scan, else at
// its latest reference pose. A robot with estimated poses shows its reference (ground
// truth) trajectory as its path; one with reference poses only is driven by them.
// The team's map is the newest map snapshot (issue 15: SLAM lines, planes and points, and
// the online occupancy grid as the floor) at or before the time shown, so a recorded live
// session shows its map as it grew.
// Thread affinity: the GUI thread (its connection is that thread's).

#include "store/report_rows.h"
#include "store/store_connection.h"

#include <Eigen/Core>

#include <QHash>
#include <QString>

#include <map>
#include <optional>
#include <memory>
#include <vector>

namespace cairn::view3d {
class VtkViewWidget;
}

namespace cairn::console {

/// A session the 3D view can show: one with poses or laser scans.
struct ViewableSession {
  qint64 id = 0;
  QString name;
  QString source;
  double firstS = 0, lastS = 0;  ///< time of its first and last pose or scan
  qint64 scans = 0, estimatedPoses = 0, referencePoses = 0;
};

class Session3dSource {
 public:
  explicit Session3dSource(StoreSettings settings);
  ~Session3dSource();

  /// Every session with poses or laser scans, oldest first. Returns an error message.
  static QString listSessions(const StoreSettings &settings, std::vector<ViewableSession> *sessions);

  /// Opens the database read-only and the session; nothing is shown yet.
  QString open(qint64 sessionId);
  const ViewableSession &session() const { return session_; }
  bool isOpen() const { return connection_ != nullptr; }

  /// True when showing `timeS` needs an empty view (it lies before what is shown).
  bool needsRebuild(double timeS) const { return shown_ && timeS < shownUntilS_; }
  /// The view was replaced by an empty one: the next showUntil() starts from the beginning.
  void restart();
  /// Shows everything up to `timeS` (seconds since the epoch) in `view`: appends the rows
  /// after the time shown so far. Call restart() with a fresh view first when needsRebuild().
  QString showUntil(double timeS, view3d::VtkViewWidget *view);
  double shownUntilS() const { return shownUntilS_; }
  qint64 scansShown() const { return scansShown_; }
  qint64 posesShown() const { return posesShown_; }
  /// The time of the map snapshot shown (features, and the grid), 0 when none is.
  double featuresShownAtS() const { return featuresShown_.timeS; }
  double gridShownAtS() const { return gridShown_.timeS; }
  /// Lines of the features snapshot shown.
  int linesShown() const { return linesShown_; }
  /// The view's robot ID of a robots row: its radio ID, or the row ID when it has none.
  int viewRobot(qint64 robotRow) const { return viewRobot_.value(robotRow, static_cast<int>(robotRow)); }

 private:
  struct Track {
    bool hasEstimated = false;
    std::map<double, Eigen::Vector3d> estimated, reference;  ///< poses of the current window
    std::optional<Eigen::Vector3d> lastEstimated, lastReference;
    std::vector<Eigen::Vector2d> referencePath;
  };
  std::optional<Eigen::Vector3d> poseAt(const Track &track, double timeS) const;
  /// Shows the newest map snapshots at or before timeS when they are not the ones shown.
  QString showMapUntil(double timeS, view3d::VtkViewWidget *view);

  struct ShownSnapshot {
    qint64 id = 0;     ///< the newest row tried
    double timeS = 0;  ///< the time of the one shown (the last that decoded)
  };

  const StoreSettings settings_;
  std::unique_ptr<StoreConnection> connection_;
  ViewableSession session_;
  QHash<qint64, int> viewRobot_;
  std::map<qint64, Track> tracks_;  ///< by robots row
  bool shown_ = false;
  double shownUntilS_ = 0;
  qint64 scansShown_ = 0, posesShown_ = 0;
  ShownSnapshot featuresShown_, gridShown_;
  int linesShown_ = 0;
};

}  // namespace cairn::console
