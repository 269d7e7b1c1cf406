#pragma once
// `cairn import mrclam DIR`: the UTIAS Multi-Robot Cooperative Localization and Mapping
// dataset (formats in its file headers) as one session: odometry (v, ω), range-bearing
// measurements by barcode, robot ground truth as reference poses, landmark ground
// truth, barcodes. All or nothing: one transaction, rolled back on the first bad line.
// Odometry and range-bearing reports are also logged as raw packets of the mrclam-robot
// layout (dataset_import.h), so the session replays.
// Thread affinity: the thread of its connection.

#include "store/dataset_import.h"
#include "store/import_summary.h"
#include "store/store_connection.h"

#include <QString>

namespace cairn {

class MrclamImporter {
 public:
  explicit MrclamImporter(StoreConnection &connection) : connection_(connection) {}
  /// `sessionName` defaults to the folder's name.
  ImportSummary run(const QString &dir, const QString &sessionName = {});

 private:
  QString importAll(const QString &dir, const QString &sessionName, DatasetImport &import);
  StoreConnection &connection_;
};

}  // namespace cairn
