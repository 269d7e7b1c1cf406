#pragma once
// Writes reports on a thread of its own in batched transactions, so the links and the UI
// never wait on the disk (issue 3). The queue is bounded: when it is full, submit()
// refuses the rows, counts them and emits overloaded() — never a silent loss. Write
// errors (disk full, a lost server) keep the rows in memory and are retried; rows still
// unwritten when the writer stops are counted as lost (statistics().lostRows).
// Thread affinity: create and destroy on one thread; submit() may be called from any.

#include "store/report_writer_worker.h"
#include "store/store_settings.h"
#include "store/writer_queue.h"

#include <QObject>

#include <atomic>

class QThread;

namespace cairn {

class ReportWriter : public QObject {
  Q_OBJECT
 public:
  explicit ReportWriter(StoreSettings settings, ReportWriterOptions options = {}, QObject *parent = nullptr);
  /// stop().
  ~ReportWriter() override;

  /// Opens the database on the writer thread and migrates it; returns the error, empty
  /// on success. After a failure the writer keeps retrying while rows arrive.
  QString start();
  /// Thread-safe. Takes all rows of the batch or, when the queue is full, none (false).
  bool submit(ReportBatch batch);
  /// Writes everything queued, ignoring the back-off; waits up to timeoutMs for it to be
  /// committed. Returns true when nothing is left unwritten.
  bool flush(int timeoutMs = 5000);

  /// Writes what is left (one last attempt), then stops the thread; safe to call twice.
  /// Rows that still could not be written are counted as lostRows and logged with a
  /// warning. Returns the final statistics. submit() refuses rows afterwards.
  WriterStatistics stop();

  WriterStatistics statistics() const { return queue_.statistics(); }
  const ReportWriterOptions &options() const { return options_; }

 signals:
  /// The queue was full; `rejectedRows` is the running total refused so far.
  void overloaded(quint64 rejectedRows, const QString &message);
  void writeFailed(const QString &message);
  void recovered();
  void batchWritten(quint64 rows, double milliseconds);

 private:
  const StoreSettings settings_;
  const ReportWriterOptions options_;
  WriterQueue queue_;
  QThread *thread_ = nullptr;
  ReportWriterWorker *worker_ = nullptr;
  std::atomic<bool> earlyFlushRequested_{false};
  std::atomic<bool> stopped_{false};
  std::atomic<bool> overloadReported_{false};  ///< one signal per overload episode, not per refused batch
};

}  // namespace cairn
