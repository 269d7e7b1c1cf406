#pragma once
// The reads mapping and the UI need (issue 3): one sensor type across the team, one
// robot, a time window, the latest pose of every robot. Each uses an index of schema.cpp.
// Thread affinity: the thread of its connection.

#include "store/report_rows.h"
#include "store/store_connection.h"

#include <QString>

#include <limits>
#include <optional>
#include <vector>

namespace cairn {

struct ReportFilter {
  std::optional<qint64> sessionId;                          ///< unset: every session
  std::optional<qint64> robotId;                            ///< unset: the whole team
  double fromS = -std::numeric_limits<double>::infinity();  ///< inclusive
  double toS = std::numeric_limits<double>::infinity();     ///< inclusive
  int limit = 0;                                            ///< 0: no limit
  bool newestFirst = false;                                 ///< order by time descending (with limit: the latest N)
};

class ReportQueries {
 public:
  explicit ReportQueries(StoreConnection &connection) : connection_(connection) {}

  // Each returns an error message (empty on success) and fills `rows` ordered by time
  // (oldest first unless filter.newestFirst).
  QString laserScans(const ReportFilter &filter, std::vector<LaserScanRow> *rows);
  QString odometry(const ReportFilter &filter, std::vector<OdometryRow> *rows);
  QString rangeBearing(const ReportFilter &filter, std::vector<RangeBearingRow> *rows);
  /// `table`: estimated_poses or reference_poses.
  QString poses(const QString &table, const ReportFilter &filter, std::vector<PoseRow> *rows);
  /// The newest pose of each robot that has one, by robot ID.
  QString latestPoses(const QString &table, std::optional<qint64> sessionId, std::vector<PoseRow> *rows);
  /// Rows of any report table that match the filter.
  QString count(const QString &table, const ReportFilter &filter, qint64 *rows);
  /// The id of the team's (robot_id NULL) newest map snapshot of `kind` in the session at
  /// or before `timeS`; 0 when there is none. Reads no blob, so it is cheap to ask often.
  QString latestMapSnapshotId(qint64 sessionId, const QString &kind, double timeS, qint64 *id);
  /// One map_snapshots row, blob and all.
  QString mapSnapshot(qint64 id, MapSnapshotRow *row);

 private:
  StoreConnection &connection_;
};

}  // namespace cairn
