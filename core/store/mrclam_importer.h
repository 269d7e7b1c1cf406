#pragma once
// `cairn import mrclam DIR`: the UTIAS Multi-Robot Cooperative Localization and Mapping
// dataset (formats in its file headers) as one session: odometry (v, ω), range-bearing
// measurements by barcode, robot ground truth as reference poses, landmark ground
// truth, barcodes. All or nothing: one transaction, rolled back on the first bad line or
// missing file (robots 1..N, N the highest RobotN_*.dat, each with its three files).
// Odometry and range-bearing reports are also logged as raw packets of the mrclam-robot
// layout (dataset_import.h), so the session replays.
// Thread affinity: the thread of its connection.

#include "store/dataset_import.h"
#include "store/import_summary.h"
#include "store/store_connection.h"

#include <QDir>
#include <QHash>
#include <QString>

namespace cairn {

class MrclamImporter {
 public:
  explicit MrclamImporter(StoreConnection &connection) : connection_(connection) {}
  /// `sessionName` defaults to the folder's name.
  ImportSummary run(const QString &dir, const QString &sessionName = {});

 private:
  QString importAll(const QString &dir, const QString &sessionName, DatasetImport &import);
  // The steps of importAll, in order; each returns an error message or nothing.
  static QString checkFolder(const QDir &dir, const QString &dirPath, int &robotCount);
  static QString addRobots(int robotCount, DatasetImport &import, QHash<int, DatasetRobot> &robots);
  QString importBarcodes(const QDir &dir, const QHash<int, DatasetRobot> &robots, DatasetImport &import,
                         QHash<qint64, qint64> &subjectOfBarcode);
  QString importLandmarks(const QDir &dir, DatasetImport &import);
  static QString importRobotLogs(const QDir &dir, int n, const DatasetRobot &robot, const QHash<qint64, qint64> &subjectOfBarcode,
                                 DatasetImport &import);
  StoreConnection &connection_;
};

}  // namespace cairn
