#include "store/writer_queue.h"

#include <QMutexLocker>

namespace cairn {

bool WriterQueue::push(ReportBatch &&batch, std::size_t *queuedAfter) {
  const std::size_t rows = batch.rowCount();
  QMutexLocker lock(&mutex_);
  if (stats_.queuedRows + stats_.inFlightRows + rows > capacity_) {
    stats_.rejectedRows += rows;
    if (queuedAfter) *queuedAfter = stats_.queuedRows;
    return false;
  }
  queued_.append(std::move(batch));
  stats_.queuedRows += rows;
  stats_.acceptedRows += rows;
  if (queuedAfter) *queuedAfter = stats_.queuedRows;
  return true;
}

ReportBatch WriterQueue::take() {
  QMutexLocker lock(&mutex_);
  ReportBatch out;
  out.append(std::move(queued_));
  stats_.inFlightRows += stats_.queuedRows;
  stats_.queuedRows = 0;
  return out;
}

void WriterQueue::committed(std::size_t rows, bool confirmedByLedger) {
  QMutexLocker lock(&mutex_);
  stats_.inFlightRows -= std::min(rows, stats_.inFlightRows);
  stats_.writtenRows += rows;
  ++stats_.batchesWritten;
  if (confirmedByLedger) ++stats_.commitsConfirmedByLedger;
}

void WriterQueue::refusedByDatabase(std::size_t rows) {
  QMutexLocker lock(&mutex_);
  stats_.inFlightRows -= std::min(rows, stats_.inFlightRows);
  stats_.lostRows += rows;
  stats_.refusedByDatabaseRows += rows;
}

void WriterQueue::failedAttempt() {
  QMutexLocker lock(&mutex_);
  ++stats_.failedAttempts;
}

void WriterQueue::refuse(std::size_t rows) {
  QMutexLocker lock(&mutex_);
  stats_.rejectedRows += rows;
}

std::size_t WriterQueue::abandon() {
  QMutexLocker lock(&mutex_);
  const std::size_t rows = stats_.queuedRows + stats_.inFlightRows;
  stats_.lostRows += rows;
  stats_.queuedRows = stats_.inFlightRows = 0;
  queued_.clear();
  return rows;
}

WriterStatistics WriterQueue::statistics() const {
  QMutexLocker lock(&mutex_);
  return stats_;
}

bool WriterQueue::idle() const {
  QMutexLocker lock(&mutex_);
  return stats_.queuedRows == 0 && stats_.inFlightRows == 0;
}

}  // namespace cairn
