#pragma once
// `cairn import carmen FILE.log[.gz]`: a CARMEN log as one session (read through zlib, so
// plain and gzip files alike). FLASER → laser_scans (angle_min −π/2, angle_step π/n,
// the CARMEN front-laser convention) and its laser pose → estimated_poses (source
// carmen_flaser); ODOM → odometry (x, y, θ, tv, rv); PARAM → the session's notes as JSON.
// Other messages are counted as skipped; a file without one ODOM or FLASER line (not a
// CARMEN log) or a .gz that is not gzip is refused. All or nothing, like MrclamImporter. ODOM and
// the FLASER ranges are also logged as raw packets of the carmen-robot layout
// (dataset_import.h), so the session replays at the wire's precision (f32 odometry, mm
// ranges, 0.01° angles, times to the millisecond); the laser pose is not a robot report.

#include "store/dataset_import.h"
#include "store/import_summary.h"
#include "store/store_connection.h"

#include <QJsonObject>
#include <QString>

class QFileInfo;

namespace cairn {

class CarmenImporter {
 public:
  explicit CarmenImporter(StoreConnection &connection) : connection_(connection) {}
  ImportSummary run(const QString &path, const QString &sessionName = {});

 private:
  QString importAll(const QString &path, const QString &sessionName, DatasetImport &import);
  /// importAll's last step: an error message or nothing.
  QString saveNotes(qint64 sessionId, const QJsonObject &params, const QFileInfo &info);
  StoreConnection &connection_;
};

}  // namespace cairn
