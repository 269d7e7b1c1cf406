#include "console/session_3d_source.h"

#include "common/angle.h"
#include "runtime/map_snapshot_format.h"

#include "store/report_queries.h"
#include "store/schema.h"

#include "widgets/view3d/floor_grid.h"
#include "widgets/view3d/vtk_view_widget.h"

#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cairn::console {

namespace {

constexpr double kPathStepM = 0.10;  // reference path: a waypoint per this many metres
constexpr double kPoseStepM = 0.01;  // poses closer than this (and kPoseStepRad) to the last fed are skipped
constexpr double kPoseStepRad = 0.01;

StoreSettings readOnly(StoreSettings s) {
  s.readOnly = true;
  return s;
}

Eigen::Vector3d vec(const PoseRow &p) { return {p.x, p.y, p.theta}; }

bool moved(const std::optional<Eigen::Vector3d> &last, const Eigen::Vector3d &pose) {
  if (!last) return true;
  const double dTheta = std::abs(normaliseAngle(pose.z() - last->z()));
  return (pose.head<2>() - last->head<2>()).norm() >= kPoseStepM || dTheta >= kPoseStepRad;
}

}  // namespace

Session3dSource::Session3dSource(StoreSettings settings) : settings_(readOnly(std::move(settings))) {}

Session3dSource::~Session3dSource() = default;

QString Session3dSource::listSessions(const StoreSettings &settings, std::vector<ViewableSession> *sessions) {
  sessions->clear();
  StoreConnection c(readOnly(settings));
  if (QString error = c.open(); !error.isEmpty()) return error;
  SchemaState state;
  if (QString error = Schema::inspect(c, &state); !error.isEmpty()) return error;
  if (state.version == 0) return QStringLiteral("%1 is not a Cairn database: it holds no tables").arg(settings.describe());
  QStringList columns;
  for (const char *table : {"laser_scans", "estimated_poses", "reference_poses"})
    columns << QStringLiteral("(SELECT COUNT(*) FROM %1 t WHERE t.session_id = s.id)").arg(QLatin1String(table))
            << QStringLiteral("(SELECT MIN(time_s) FROM %1 t WHERE t.session_id = s.id)").arg(QLatin1String(table))
            << QStringLiteral("(SELECT MAX(time_s) FROM %1 t WHERE t.session_id = s.id)").arg(QLatin1String(table));
  QSqlQuery q(c.database());
  q.setForwardOnly(true);
  if (!q.exec(QStringLiteral("SELECT s.id, s.name, s.source, %1 FROM sessions s ORDER BY s.id")
                  .arg(columns.join(QStringLiteral(", ")))))
    return QStringLiteral("%1: cannot list the sessions: %2").arg(settings.describe(), q.lastError().text());
  while (q.next()) {
    ViewableSession s;
    s.id = q.value(0).toLongLong();
    s.name = q.value(1).toString();
    s.source = q.value(2).toString();
    qint64 *counts[] = {&s.scans, &s.estimatedPoses, &s.referencePoses};
    double first = std::numeric_limits<double>::infinity(), last = -first;
    for (int i = 0; i < 3; ++i) {
      *counts[i] = q.value(3 + 3 * i).toLongLong();
      if (*counts[i] == 0) continue;
      first = std::min(first, q.value(4 + 3 * i).toDouble());
      last = std::max(last, q.value(5 + 3 * i).toDouble());
    }
    if (!std::isfinite(first)) continue;  // nothing to show
    s.firstS = first;
    s.lastS = last;
    sessions->push_back(s);
  }
  return {};
}

QString Session3dSource::open(qint64 sessionId) {
  connection_.reset();
  tracks_.clear();
  viewRobot_.clear();
  std::vector<ViewableSession> sessions;
  if (QString error = listSessions(settings_, &sessions); !error.isEmpty()) return error;
  auto it = std::find_if(sessions.begin(), sessions.end(), [&](const ViewableSession &s) { return s.id == sessionId; });
  if (it == sessions.end())
    return QStringLiteral("%1: session %2 has no poses or laser scans to show").arg(settings_.describe()).arg(sessionId);
  session_ = *it;
  auto connection = std::make_unique<StoreConnection>(settings_);
  if (QString error = connection->open(); !error.isEmpty()) return error;
  QSqlQuery q(connection->database());
  q.setForwardOnly(true);
  q.prepare(QStringLiteral(
      "SELECT r.id, r.network_id, (SELECT COUNT(*) FROM estimated_poses e WHERE e.session_id = ? AND e.robot_id = r.id) "
      "FROM robots r WHERE r.id IN (SELECT robot_id FROM laser_scans WHERE session_id = ? UNION "
      "SELECT robot_id FROM estimated_poses WHERE session_id = ? UNION SELECT robot_id FROM reference_poses WHERE session_id = "
      "?)"));
  for (int i = 0; i < 4; ++i) q.addBindValue(sessionId);
  if (!q.exec())
    return QStringLiteral("%1: cannot read the robots of session %2: %3")
        .arg(settings_.describe())
        .arg(sessionId)
        .arg(q.lastError().text());
  while (q.next()) {
    const qint64 row = q.value(0).toLongLong();
    const int network = q.value(1).isNull() ? 0 : q.value(1).toInt();
    viewRobot_.insert(row, network > 0 ? network : static_cast<int>(row));
    tracks_[row].hasEstimated = q.value(2).toLongLong() > 0;
  }
  connection_ = std::move(connection);
  restart();
  return {};
}

void Session3dSource::restart() {
  shown_ = false;
  shownUntilS_ = 0;
  scansShown_ = posesShown_ = 0;
  featuresShown_ = gridShown_ = {};
  linesShown_ = 0;
  for (auto &[row, track] : tracks_) {
    const bool estimated = track.hasEstimated;
    track = Track{};
    track.hasEstimated = estimated;
  }
}

std::optional<Eigen::Vector3d> Session3dSource::poseAt(const Track &track, double timeS) const {
  auto latest = [timeS](const std::map<double, Eigen::Vector3d> &window,
                        const std::optional<Eigen::Vector3d> &before) -> std::optional<Eigen::Vector3d> {
    auto it = window.upper_bound(timeS);
    if (it != window.begin()) return std::prev(it)->second;
    return before;
  };
  if (auto p = latest(track.estimated, track.lastEstimated)) return p;
  return latest(track.reference, track.lastReference);
}

QString Session3dSource::showUntil(double timeS, view3d::VtkViewWidget *view) {
  if (!connection_) return QStringLiteral("no session is open");
  if (needsRebuild(timeS))
    return QStringLiteral("time %1 lies before what is shown: restart() with an empty view").arg(timeS, 0, 'f', 3);
  ReportFilter window;
  window.sessionId = session_.id;
  window.fromS =
      shown_ ? std::nextafter(shownUntilS_, std::numeric_limits<double>::infinity()) : -std::numeric_limits<double>::infinity();
  window.toS = timeS;
  ReportQueries queries(*connection_);
  std::vector<PoseRow> estimated, reference;
  std::vector<LaserScanRow> scans;
  if (QString error = queries.poses(QStringLiteral("estimated_poses"), window, &estimated); !error.isEmpty()) return error;
  // The robot's map estimate; the pose-fusion filter's dead reckoning beside it would make one track of two.
  std::erase_if(estimated, [](const PoseRow &r) { return r.source == QLatin1String("pose_fusion"); });
  if (QString error = queries.poses(QStringLiteral("reference_poses"), window, &reference); !error.isEmpty()) return error;
  if (QString error = queries.laserScans(window, &scans); !error.isEmpty()) return error;
  shown_ = true;
  shownUntilS_ = timeS;

  // Poses that barely moved are not drawn, but each robot's last one of the window is.
  std::map<qint64, std::optional<Eigen::Vector3d>> fed;  // the last pose given to the view, per robot
  std::map<qint64, const PoseRow *> newest;              // the robot's last pose of the window
  auto feed = [&](qint64 row, const Eigen::Vector3d &pose, const std::vector<float> &covariance, bool always) {
    std::optional<Eigen::Vector3d> &previous = fed[row];
    if (!always && !moved(previous, pose)) return;
    previous = pose;
    if (covariance.size() == 9) {
      Eigen::Matrix3d cov;
      for (int i = 0; i < 9; ++i) cov(i / 3, i % 3) = covariance[static_cast<std::size_t>(i)];
      view->scene().setRobotPose(viewRobot(row), pose, cov);
    } else {
      view->scene().setRobotPose(viewRobot(row), pose);
    }
    ++posesShown_;
  };
  for (std::size_t i = 0; i < estimated.size(); ++i) {
    const PoseRow &p = estimated[i];
    tracks_[p.stamp.robotId].estimated[p.stamp.timeS] = vec(p);
    feed(p.stamp.robotId, vec(p), p.covariance, false);
    newest[p.stamp.robotId] = &p;
  }
  std::map<qint64, bool> pathChanged;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const PoseRow &p = reference[i];
    Track &track = tracks_[p.stamp.robotId];
    track.reference[p.stamp.timeS] = vec(p);
    if (track.hasEstimated) {  // ground truth beside the estimate: drawn as the robot's path
      const Eigen::Vector2d at(p.x, p.y);
      if (track.referencePath.empty() || (at - track.referencePath.back()).norm() >= kPathStepM) {
        track.referencePath.push_back(at);
        pathChanged[p.stamp.robotId] = true;
      }
    } else {
      feed(p.stamp.robotId, vec(p), {}, false);
      newest[p.stamp.robotId] = &p;
    }
  }
  for (const auto &[row, p] : newest)
    if (fed[row] != vec(*p)) feed(row, vec(*p), p->covariance, true);
  for (const auto &[row, changed] : pathChanged) {
    view3d::RobotPath path;
    path.waypoints = tracks_[row].referencePath;
    view->scene().setPath(viewRobot(row), path);
  }
  for (const LaserScanRow &s : scans) {
    const std::optional<Eigen::Vector3d> pose = poseAt(tracks_[s.stamp.robotId], s.stamp.timeS);
    if (!pose) continue;  // no pose yet to place it by
    LaserScan scan;
    scan.robot = static_cast<uint8_t>(std::clamp(viewRobot(s.stamp.robotId), 0, 255));
    scan.angleMin = s.angleMin;
    scan.angleStep = s.angleStep;
    scan.ranges.assign(s.ranges.begin(), s.ranges.end());
    scan.complete = s.complete;
    scan.receivedAt = s.stamp.timeS;
    view->scene().addLaserScan(scan, *pose);
    ++scansShown_;
  }
  // Keep only each robot's latest pose of the window for placing the next window's scans.
  for (auto &[row, track] : tracks_) {
    if (!track.estimated.empty()) track.lastEstimated = track.estimated.rbegin()->second;
    if (!track.reference.empty()) track.lastReference = track.reference.rbegin()->second;
    track.estimated.clear();
    track.reference.clear();
  }
  const QString mapError = showMapUntil(timeS, view);
  view->sceneChanged();
  return mapError;
}

QString Session3dSource::showMapUntil(double timeS, view3d::VtkViewWidget *view) {
  ReportQueries queries(*connection_);
  QStringList errors;
  auto newest = [&](const char *kind, ShownSnapshot *shown, MapSnapshotRow *row) {
    qint64 id = 0;
    if (QString error = queries.latestMapSnapshotId(session_.id, QLatin1String(kind), timeS, &id); !error.isEmpty()) {
      errors << error;
      return false;
    }
    if (id == 0 || id == shown->id) return false;
    if (QString error = queries.mapSnapshot(id, row); !error.isEmpty()) {
      errors << error;
      return false;
    }
    // Tried even when it does not decode: its error is given once, not at every move of
    // the slider, and the map shown (and its time) stays the last good one.
    shown->id = id;
    return true;
  };
  MapSnapshotRow row;
  if (newest(runtime::map_snapshot::kFeaturesKind, &featuresShown_, &row)) {
    QString error;
    if (std::optional<slam::SlamSnapshot> map = runtime::map_snapshot::featuresOf(row.featuresJson, &error)) {
      view->showSnapshot(*map);  // replaces the features shown; its robots list is empty
      linesShown_ = static_cast<int>(map->lines.size());
      featuresShown_.timeS = row.timeS;
    } else {
      errors << QStringLiteral("map snapshot %1 of session %2: %3").arg(featuresShown_.id).arg(session_.id).arg(error);
    }
  }
  if (newest(runtime::map_snapshot::kGridKind, &gridShown_, &row)) {
    QString error;
    if (std::optional<maps::OccupancyGrid> grid = runtime::map_snapshot::gridOf(row.featuresJson, row.cells, &error)) {
      view->setFloor(view3d::floorFromGrid(*grid));
      gridShown_.timeS = row.timeS;
    } else
      errors << QStringLiteral("grid snapshot %1 of session %2: %3").arg(gridShown_.id).arg(session_.id).arg(error);
  }
  return errors.join(QStringLiteral("; "));
}

}  // namespace cairn::console
