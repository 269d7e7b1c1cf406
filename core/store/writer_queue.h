#pragma once
// The bounded hand-over between the threads that produce reports and the writer thread.
// Thread-safe: every member locks one mutex for a few moves, never around disk I/O.

#include "store/report_batch.h"

#include <QMutex>

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace cairn {

struct WriterStatistics {
  quint64 acceptedRows = 0;  ///< taken into the queue
  quint64 rejectedRows = 0;  ///< refused because the queue was full: reported, never silent
  quint64 writtenRows = 0;   ///< committed
  quint64 lostRows =
      0;  ///< accepted but never written: unwritten when the writer stopped (disk full, server gone), or refused by the database
  quint64 refusedByDatabaseRows = 0;  ///< of lostRows: rows the database itself refused (a constraint, a value it cannot hold)
  quint64 batchesWritten = 0;
  quint64 failedAttempts = 0;  ///< transactions that failed and were retried
  /// Of batchesWritten: transactions whose COMMIT reply was lost but which the commit ledger
  /// showed committed, so their rows were not written a second time.
  quint64 commitsConfirmedByLedger = 0;
  std::size_t queuedRows = 0;    ///< accepted, waiting for the next batch
  std::size_t inFlightRows = 0;  ///< taken by the writer, not yet committed (kept across retries)
};

class WriterQueue {
 public:
  explicit WriterQueue(std::size_t capacityRows) : capacity_(capacityRows) {}

  /// Takes every row of `batch` or none: false when queued + in-flight rows would exceed
  /// the capacity. Returns the rows queued after the push in `*queuedAfter`.
  bool push(ReportBatch &&batch, std::size_t *queuedAfter = nullptr);
  /// Everything queued, for the writer; the rows count as in flight until finished().
  ReportBatch take();
  /// The writer committed `rows` of its in-flight rows; `confirmedByLedger`: learnt from the
  /// commit ledger after the COMMIT's reply was lost.
  void committed(std::size_t rows, bool confirmedByLedger = false);
  void failedAttempt();
  /// The database refused `rows` of the in-flight rows for their values: they can never be
  /// written and are dropped, counted as lost (and as refused by the database).
  void refusedByDatabase(std::size_t rows);
  /// Counts `rows` refused outside push() (the writer has stopped).
  void refuse(std::size_t rows);
  /// The writer stopped: every queued and in-flight row is lost. Returns how many.
  std::size_t abandon();

  WriterStatistics statistics() const;
  bool idle() const;  ///< nothing queued and nothing in flight
  std::size_t capacity() const { return capacity_; }

 private:
  const std::size_t capacity_;
  mutable QMutex mutex_;
  ReportBatch queued_;
  WriterStatistics stats_;
};

}  // namespace cairn
