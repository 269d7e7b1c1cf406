#pragma once
// The writer thread's side of ReportWriter: every flush interval it takes what is queued
// and commits it in one transaction. A failed transaction keeps its rows in memory,
// reconnects and retries with back-off; new rows keep queueing up to the bound. Every
// transaction also marks its number in the commit ledger (writer_commits): a COMMIT whose
// reply was lost is looked up there after reconnecting, so its rows are never written twice.
// Thread affinity: the writer thread (moved there by ReportWriter).

#include "store/batch_inserter.h"
#include "store/store_connection.h"
#include "store/writer_queue.h"

#include <QDeadlineTimer>
#include <QObject>
#include <QTimer>

#include <memory>
#include <optional>

namespace cairn {

struct ReportWriterOptions {
  int flushIntervalMs = 100;           ///< the batch interval: rows older than this are on disk
  std::size_t earlyFlushRows = 20000;  ///< write before the interval when this many wait
  std::size_t capacityRows = 500000;   ///< bound on queued + unwritten rows; beyond it submit() refuses
  int retryMinMs = 100;                ///< back-off after a failed write doubles up to retryMaxMs
  int retryMaxMs = 5000;
};

class ReportWriterWorker : public QObject {
  Q_OBJECT
 public:
  ReportWriterWorker(StoreSettings settings, ReportWriterOptions options, WriterQueue *queue);
  ~ReportWriterWorker() override;

 public slots:
  /// Opens the connection, migrates, starts the flush timer. Returns an error message.
  QString open();
  /// Writes what is queued unless a back-off is running.
  void writePending();
  /// Writes now, back-off or not; true when nothing is left unwritten.
  bool writeNow();
  /// A last attempt, then closes. Returns the rows that could not be written (counted as
  /// lostRows in the queue's statistics).
  quint64 close();

 signals:
  void batchWritten(quint64 rows, double milliseconds);
  void writeFailed(const QString &message);
  void recovered();

 private:
  bool attempt();
  /// After a write the database refused for the rows' values: writes the rows it takes
  /// (in smaller transactions) and leaves out the ones it refuses.
  struct WrittenAround {
    std::size_t written = 0;  ///< committed (0 when `error` is set: then counted already)
    std::size_t refused = 0;  ///< dropped
    QString firstRefusal;     ///< the database's reason for the first one
    QString error;            ///< a failure that is no refusal: the unwritten rows are back in inFlight_
  };
  WrittenAround writeAroundRefusedRows();
  QString reconnect();
  /// One transaction with the next ledger mark. A failure at its COMMIT moves `batch` into
  /// unconfirmed_ (the caller must not retry it): it may be committed.
  QString writeMarked(ReportBatch &batch);
  /// Reads the ledger for unconfirmed_: counts its rows as committed, or puts them back in
  /// front of inFlight_ to be written. Empty, or why the ledger could not be read.
  QString resolveUnconfirmed();
  /// After failures, a write went through: back-off reset, recovered() emitted.
  void recover();

  const StoreSettings settings_;
  const ReportWriterOptions options_;
  WriterQueue *queue_;
  std::unique_ptr<StoreConnection> connection_;
  std::unique_ptr<BatchInserter> inserter_;
  ReportBatch inFlight_;      ///< taken from the queue, not committed yet
  const QString writerName_;  ///< this writer's row in the commit ledger
  qint64 lastMark_ = 0;       ///< the last ledger mark used
  struct Unconfirmed {
    qint64 mark = 0;
    ReportBatch rows;
  };
  std::optional<Unconfirmed> unconfirmed_;  ///< the transaction whose COMMIT reply was lost
  QTimer flushTimer_;
  QDeadlineTimer retryAt_;  ///< no attempt before this after a failure
  int retryDelayMs_ = 0;
  bool failing_ = false;
};

}  // namespace cairn
