#pragma once
// Several coordinators writing into one central database at once (issue 17), as the
// test and the benchmark run them: each its own settings (tagged with its name), its own
// session and robots, its own ReportWriter (thread and connection).

#include "store/report_batch.h"
#include "store/store_connection.h"
#include "store/store_settings.h"

#include <QString>

#include <map>
#include <vector>

namespace cairn::test {

struct CoordinatorTeam {
  QString name;
  StoreSettings settings;  ///< the shared database's, with coordinator = name
  qint64 session = 0;
  std::vector<qint64> robots;
};

/// Migrates the database (as each coordinator does on start), creates the coordinator's
/// session and `robots` robots named after it. Returns the error, empty on success.
QString makeCoordinatorTeam(const StoreSettings &database, const QString &name, int robots, CoordinatorTeam *team);

/// `rows` odometry rows of the team's robots in turn, times from t0 at 100 Hz.
ReportBatch teamOdometry(const CoordinatorTeam &team, int rows, double t0);
/// `scans` laser scans of `beams` ranges, times from t0 at 50 Hz.
ReportBatch teamLaserScans(const CoordinatorTeam &team, int scans, int beams, double t0);

/// The rows of `table` by the coordinator whose session they belong to.
QString rowsByCoordinator(StoreConnection &connection, const QString &table, std::map<QString, qint64> *rows);

}  // namespace cairn::test
