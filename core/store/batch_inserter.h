#pragma once
// Writes a ReportBatch in one transaction with prepared statements kept between
// batches. The report tables' statements come from their descriptions (sensor_tables.h). Used by the writer thread, the importers
// and the benchmark. Thread affinity: the thread of its connection.

#include "store/report_batch.h"
#include "store/store_connection.h"

#include <QSqlQuery>
#include <QString>

#include <map>
#include <memory>
#include <utility>

namespace cairn {

class BatchInserter {
 public:
  explicit BatchInserter(StoreConnection &connection) : connection_(connection) {}
  ~BatchInserter();
  BatchInserter(const BatchInserter &) = delete;
  BatchInserter &operator=(const BatchInserter &) = delete;

  /// Writes every row or none: on an error the transaction is rolled back and the message
  /// names the table. The batch is untouched either way, so the caller can retry it.
  QString write(const ReportBatch &batch);
  /// Inserts inside a transaction the caller runs (an import that is all or nothing).
  QString insert(const ReportBatch &batch) { return insertAll(batch); }
  /// Drops the prepared statements; call before the connection closes or reopens.
  void reset();

 private:
  QSqlQuery *statement(const char *table, const QString &sql, int rows, QString *error);
  QString insertAll(const ReportBatch &batch);

  StoreConnection &connection_;
  /// Prepared once per (table, rows per statement).
  std::map<std::pair<const char *, int>, std::unique_ptr<QSqlQuery>> statements_;
};

}  // namespace cairn
