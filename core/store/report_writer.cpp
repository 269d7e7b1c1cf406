#include "store/report_writer.h"

#include <QDeadlineTimer>
#include <QLoggingCategory>
#include <QThread>

namespace cairn {

Q_LOGGING_CATEGORY(lcStore, "cairn.store")

ReportWriter::ReportWriter(StoreSettings settings, ReportWriterOptions options, QObject *parent)
    : QObject(parent), settings_(std::move(settings)), options_(options), queue_(options.capacityRows) {
  thread_ = new QThread(this);
  thread_->setObjectName(QStringLiteral("report writer %1").arg(settings_.describe()));
  worker_ = new ReportWriterWorker(settings_, options_, &queue_);
  worker_->moveToThread(thread_);
  connect(thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(worker_, &ReportWriterWorker::writeFailed, this, &ReportWriter::writeFailed);
  connect(worker_, &ReportWriterWorker::recovered, this, &ReportWriter::recovered);
  connect(worker_, &ReportWriterWorker::batchWritten, this, [this](quint64 rows, double ms) {
    earlyFlushRequested_ = false;
    emit batchWritten(rows, ms);
  });
  thread_->start();
}

ReportWriter::~ReportWriter() { stop(); }

WriterStatistics ReportWriter::stop() {
  if (stopped_.exchange(true)) return queue_.statistics();
  quint64 left = 0;
  QMetaObject::invokeMethod(worker_, &ReportWriterWorker::close, Qt::BlockingQueuedConnection, &left);
  thread_->quit();
  thread_->wait();
  if (left) qCWarning(lcStore) << "report writer stopped with" << left << "rows not written to" << settings_.describe();
  return queue_.statistics();
}

QString ReportWriter::start() {
  QString error;
  QMetaObject::invokeMethod(worker_, &ReportWriterWorker::open, Qt::BlockingQueuedConnection, &error);
  return error;
}

bool ReportWriter::submit(ReportBatch batch) {
  std::size_t queued = 0;
  const std::size_t rows = batch.rowCount();
  if (stopped_) {  // nobody would write them: refused, and counted as such
    queue_.refuse(rows);
    return false;
  }
  if (!queue_.push(std::move(batch), &queued)) {
    if (!overloadReported_.exchange(true)) {
      const auto s = queue_.statistics();
      emit overloaded(s.rejectedRows, QStringLiteral("the database writer is %1 rows behind (its limit); %2 rows were refused "
                                                     "— the disk or server is too slow or failing")
                                          .arg(s.queuedRows + s.inFlightRows)
                                          .arg(s.rejectedRows));
    }
    return false;
  }
  overloadReported_ = false;
  if (queued >= options_.earlyFlushRows && rows && !earlyFlushRequested_.exchange(true))
    QMetaObject::invokeMethod(worker_, &ReportWriterWorker::writePending, Qt::QueuedConnection);
  return true;
}

bool ReportWriter::flush(int timeoutMs) {
  if (stopped_) return queue_.idle();
  QDeadlineTimer deadline(timeoutMs);
  for (;;) {
    bool idle = false;
    QMetaObject::invokeMethod(worker_, &ReportWriterWorker::writeNow, Qt::BlockingQueuedConnection, &idle);
    if (idle) return true;
    if (deadline.hasExpired()) return false;
    QThread::msleep(static_cast<unsigned long>(std::min<qint64>(50, std::max<qint64>(1, deadline.remainingTime()))));
  }
}

}  // namespace cairn
