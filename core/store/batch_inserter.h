#pragma once
// Writes a ReportBatch in one transaction. On PostgreSQL each table's rows go in one
// binary COPY (postgres_copy.h); on SQLite in multi-row INSERTs of kRowsPerStatement rows
// (and one of the remainder), prepared once and kept between batches. The report tables'
// columns come from their descriptions (sensor_tables.h). Used by the writer thread, the
// importers and the benchmark. Thread affinity: the thread of its connection.

#include "store/report_batch.h"
#include "store/schema.h"
#include "store/store_connection.h"

#include <QSqlQuery>
#include <QString>

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <utility>
#include <vector>

namespace cairn {

class BatchInserter {
 public:
  /// Rows per INSERT statement (SQLite): one statement for many rows saves SQLite's
  /// per-statement work; 64 rows of the widest table stay far below its 32766 parameters.
  static constexpr int kRowsPerStatement = 64;

  explicit BatchInserter(StoreConnection &connection) : connection_(connection) {}
  ~BatchInserter();
  BatchInserter(const BatchInserter &) = delete;
  BatchInserter &operator=(const BatchInserter &) = delete;

  /// A report writer's number for one transaction, written with its rows into the commit
  /// ledger (writer_commits), so the outcome of a COMMIT whose reply was lost can be read.
  struct CommitMark {
    QString writer;    ///< unique per writer instance
    qint64 batch = 0;  ///< increases with every transaction of that writer
  };

  /// Writes every row or none: on an error the transaction is rolled back and the message
  /// names the table. The batch is untouched either way, so the caller can retry it. With
  /// a mark, the ledger row of mark->writer is set to mark->batch in the same transaction.
  QString write(const ReportBatch &batch, const CommitMark *mark = nullptr);
  /// Whether the last write() failed at its COMMIT: the server may have committed and the
  /// reply been lost, so the rows may be in the database. committedBatch() tells.
  bool lastErrorAtCommit() const { return errorAtCommit_; }
  /// The last batch number `writer` committed by the ledger, 0 for none; an empty *error
  /// on success.
  qint64 committedBatch(const QString &writer, QString *error);
  /// Whether the last write() or insert() failed because the database refused values of the
  /// rows (a constraint, a value its column cannot hold) rather than could not write them
  /// (disk full, connection lost): the same rows will never be written, however often tried.
  bool lastErrorRefusedValues() const { return refusedValues_; }
  /// Inserts inside a transaction the caller runs (an import that is all or nothing).
  QString insert(const ReportBatch &batch) { return insertAll(batch); }
  /// Drops the prepared statements; call before the connection closes or reopens.
  void reset();

 private:
  QSqlQuery *statement(const char *table, const QString &sql, int rows, QString *error);
  QString insertAll(const ReportBatch &batch);
  /// The values of one foreign-key column in a batch's rows of one table (COPY path).
  struct ReferencedKeys {
    const ForeignKey *key;
    int column;  ///< its index among the inserted columns
    std::vector<qint64> ids;
  };
  static std::vector<ReferencedKeys> referencedKeys(const char *table, const QString &columns);
  /// Checks and locks the parent rows `keys` refers to, skipping those already in `verified`.
  QString checkReferences(const char *table, ReferencedKeys &keys, std::set<std::pair<QString, qint64>> *verified);

  StoreConnection &connection_;
  /// Prepared once per (table, rows per statement).
  std::map<std::pair<const char *, int>, std::unique_ptr<QSqlQuery>> statements_;
  /// PostgreSQL: whether the connection may turn the foreign-key triggers off (asked once).
  std::optional<bool> skipTriggers_;
  bool errorAtCommit_ = false;
  bool refusedValues_ = false;
};

}  // namespace cairn
