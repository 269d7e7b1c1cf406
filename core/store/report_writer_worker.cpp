#include "store/report_writer_worker.h"

#include "store/schema.h"

#include <QElapsedTimer>
#include <QUuid>

namespace cairn {

ReportWriterWorker::ReportWriterWorker(StoreSettings settings, ReportWriterOptions options, WriterQueue *queue)
    : settings_(std::move(settings)),
      options_(options),
      queue_(queue),
      writerName_(QUuid::createUuid().toString(QUuid::WithoutBraces)),
      flushTimer_(this),
      retryAt_(QDeadlineTimer(0)),
      retryDelayMs_(options.retryMinMs) {
  flushTimer_.setInterval(options_.flushIntervalMs);
  connect(&flushTimer_, &QTimer::timeout, this, &ReportWriterWorker::writePending);
}

ReportWriterWorker::~ReportWriterWorker() {
  inserter_.reset();
  connection_.reset();
}

QString ReportWriterWorker::reconnect() {
  inserter_.reset();  // prepared statements belong to the old connection
  connection_ = std::make_unique<StoreConnection>(settings_);
  if (QString error = Schema::openAndMigrate(*connection_); !error.isEmpty()) {
    connection_.reset();
    return error;
  }
  inserter_ = std::make_unique<BatchInserter>(*connection_);
  return {};
}

QString ReportWriterWorker::open() {
  const QString error = reconnect();
  flushTimer_.start();  // even after a failure: rows queue up and the timer retries
  if (!error.isEmpty()) {
    failing_ = true;
    retryAt_.setRemainingTime(retryDelayMs_);
  }
  return error;
}

void ReportWriterWorker::writePending() {
  if (!retryAt_.hasExpired()) return;
  attempt();
}

bool ReportWriterWorker::writeNow() {
  attempt();
  return queue_->idle();
}

bool ReportWriterWorker::attempt() {
  QElapsedTimer clock;
  clock.start();
  QString error;
  if (unconfirmed_) {  // first learn whether the transaction whose reply was lost committed
    if (!inserter_) error = reconnect();
    if (error.isEmpty()) error = resolveUnconfirmed();
  }
  if (error.isEmpty()) {
    inFlight_.append(queue_->take());  // after a failure, new rows join the kept ones in one transaction
    if (inFlight_.empty()) {
      if (failing_) recover();  // the ledger said the last commit reached the database
      return true;
    }
    if (!inserter_) error = reconnect();
    if (error.isEmpty()) error = writeMarked(inFlight_);
  }
  std::size_t rows = inFlight_.rowCount();
  if (!error.isEmpty() && inserter_ && inserter_->lastErrorRefusedValues()) {
    // Retrying rows the database refuses would hold every later row back for ever: find
    // them, drop them (counted as lost), write the others.
    const WrittenAround around = writeAroundRefusedRows();
    error = around.error;
    rows = around.written;
    if (around.refused > 0) {
      queue_->refusedByDatabase(around.refused);
      emit writeFailed(QStringLiteral("%1 rows were refused by %2 and are dropped (counted as lost): %3")
                           .arg(around.refused)
                           .arg(settings_.describe(), around.firstRefusal));
    }
  }
  if (!error.isEmpty()) {
    queue_->failedAttempt();
    // Reopen before the next try: a lost PostgreSQL connection does not come back by itself.
    inserter_.reset();
    connection_.reset();
    failing_ = true;
    const std::size_t kept = inFlight_.rowCount() + (unconfirmed_ ? unconfirmed_->rows.rowCount() : 0);
    emit writeFailed(QStringLiteral("writing %1 rows to %2 failed: %3; the rows are kept in memory, retrying in %4 ms%5")
                         .arg(kept)
                         .arg(settings_.describe(), error)
                         .arg(retryDelayMs_)
                         .arg(unconfirmed_ ? QStringLiteral(" (whether the last commit reached the database is read from "
                                                            "its commit ledger first, so no row is written twice)")
                                           : QString()));
    retryAt_.setRemainingTime(retryDelayMs_);
    retryDelayMs_ = std::min(retryDelayMs_ * 2, options_.retryMaxMs);
    return false;
  }
  inFlight_.clear();
  queue_->committed(rows);
  if (failing_) recover();
  emit batchWritten(rows, static_cast<double>(clock.nsecsElapsed()) / 1e6);
  return true;
}

ReportWriterWorker::WrittenAround ReportWriterWorker::writeAroundRefusedRows() {
  // Halves a refused batch until the refused rows stand alone: k refused rows among n cost
  // about 2k·log₂(n) transactions. A failure that is not a refusal (the disk, the server)
  // stops the search: what is not written yet goes back to inFlight_ for the retry.
  WrittenAround result;
  std::vector<ReportBatch> pending;
  pending.push_back(std::move(inFlight_));
  inFlight_.clear();
  while (!pending.empty()) {
    ReportBatch batch = std::move(pending.back());
    pending.pop_back();
    if (!result.error.isEmpty()) {
      inFlight_.append(std::move(batch));
      continue;
    }
    const QString error = writeMarked(batch);
    if (error.isEmpty()) {
      result.written += batch.rowCount();
    } else if (!inserter_->lastErrorRefusedValues()) {
      result.error = error;
      inFlight_.append(std::move(batch));
    } else if (batch.rowCount() == 1) {
      ++result.refused;
      if (result.firstRefusal.isEmpty()) result.firstRefusal = error;
    } else {
      ReportBatch back = batch.takeBack(batch.rowCount() / 2);
      pending.push_back(std::move(back));  // the front half first: rows keep their order
      pending.push_back(std::move(batch));
    }
  }
  if (!result.error.isEmpty() && result.written > 0) queue_->committed(result.written);  // those are on disk
  if (!result.error.isEmpty()) result.written = 0;
  return result;
}

void ReportWriterWorker::recover() {
  retryDelayMs_ = options_.retryMinMs;
  failing_ = false;
  emit recovered();
}

QString ReportWriterWorker::writeMarked(ReportBatch &batch) {
  const BatchInserter::CommitMark mark{writerName_, ++lastMark_};
  const QString error = inserter_->write(batch, &mark);
  if (!error.isEmpty() && inserter_->lastErrorAtCommit()) {
    unconfirmed_ = Unconfirmed{mark.batch, std::move(batch)};
    batch.clear();
  }
  return error;
}

QString ReportWriterWorker::resolveUnconfirmed() {
  QString error;
  const qint64 committed = inserter_->committedBatch(writerName_, &error);
  if (!error.isEmpty()) return error;
  const std::size_t rows = unconfirmed_->rows.rowCount();
  if (committed >= unconfirmed_->mark) {  // marks only grow: the lost reply was a commit
    queue_->committed(rows, true);
    emit batchWritten(rows, 0.0);
  } else {  // rolled back: its rows go first, in the order they came
    ReportBatch again = std::move(unconfirmed_->rows);
    again.append(std::move(inFlight_));
    inFlight_ = std::move(again);
  }
  unconfirmed_.reset();
  return {};
}

quint64 ReportWriterWorker::close() {
  flushTimer_.stop();
  attempt();
  inFlight_.clear();
  unconfirmed_.reset();  // still unknown: counted as lost with the rest, though it may be written
  inserter_.reset();
  connection_.reset();
  return queue_->abandon();  // counted as lost in the statistics, not only logged
}

}  // namespace cairn
