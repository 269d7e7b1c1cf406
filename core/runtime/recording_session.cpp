#include "runtime/recording_session.h"

#include "store/report_writer.h"
#include "recording/session_recorder.h"
#include "team/coordinator.h"

#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QLoggingCategory>

namespace cairn::runtime {

Q_LOGGING_CATEGORY(lcRecording, "cairn.runtime.recording")

RecordingSession::RecordingSession(RecordingOptions options, QObject *parent) : QObject(parent), options_(std::move(options)) {}

RecordingSession::~RecordingSession() { end(); }

QString RecordingSession::open() {
  QString why;
  const QString uri = options_.databaseUri.isEmpty() ? StoreSettings::defaultSqlitePath() : options_.databaseUri;
  const auto settings = StoreSettings::fromUri(uri, &why);
  if (!settings) return why;
  store_ = *settings;
  if (store_.coordinator.isEmpty()) store_.coordinator = options_.coordinator;
  // The user's data folder may not exist yet on a fresh machine.
  if (store_.engine == StoreEngine::Sqlite) QDir().mkpath(QFileInfo(store_.sqlitePath).absolutePath());
  writer_ = std::make_unique<ReportWriter>(store_);
  connect(writer_.get(), &ReportWriter::writeFailed, this,
          [this](const QString &m) { emit problem(QStringLiteral("database: ") + m); });
  connect(writer_.get(), &ReportWriter::overloaded, this,
          [this](quint64, const QString &m) { emit problem(QStringLiteral("database: ") + m); });
  if (QString error = writer_->start(); !error.isEmpty()) {
    writer_.reset();
    return error;
  }
  return {};
}

QString RecordingSession::begin(Coordinator *coordinator) {
  if (recording_) return QStringLiteral("the session is already recording");
  if (QString error = open(); !error.isEmpty()) return QStringLiteral("not recording: %1").arg(error);
  recorder_ = std::make_unique<SessionRecorder>(store_, writer_.get());
  const QString name = options_.sessionName.isEmpty()
                           ? QStringLiteral("live %1").arg(QDateTime::currentDateTime().toString(Qt::ISODate))
                           : options_.sessionName;
  if (QString error = recorder_->begin(name, options_.sessionSource); !error.isEmpty()) {
    recorder_.reset();
    writer_.reset();
    return QStringLiteral("not recording: %1").arg(error);
  }
  recorder_->attachCoordinator(coordinator);
  connect(recorder_.get(), &SessionRecorder::recordingError, this,
          [this](const QString &m) { emit problem(QStringLiteral("recorder: ") + m); });
  recording_ = true;
  sessionId_ = recorder_->sessionId();
  return {};
}

void RecordingSession::attachLink(Link *link) {
  if (recorder_) recorder_->attachLink(link);
}

void RecordingSession::end() {
  quint64 unrecorded = 0;  // reports of a robot the catalog could not take (database away)
  if (recorder_) {
    recorder_->end();
    disconnect(recorder_.get(), nullptr, this, nullptr);
    unrecorded = recorder_->statistics().unrecordedRows;
  }
  if (writer_ && !writer_->flush(10000))
    qCWarning(lcRecording) << "the database writer could not write everything before the end";
  recorder_.reset();
  if (writer_) {
    const WriterStatistics w = writer_->stop();  // writes what is left and stops its thread
    final_ = {w.writtenRows, 0, w.rejectedRows, w.lostRows + unrecorded};
    if (final_.lost)
      emit problem(
          QStringLiteral("database: %1 rows could not be written to %2 and are lost").arg(final_.lost).arg(store_.describe()));
  }
  writer_.reset();
  recording_ = false;
}

RecordingCounters RecordingSession::counters() const {
  if (!writer_) return final_;
  const WriterStatistics w = writer_->statistics();
  const quint64 unrecorded = recorder_ ? recorder_->statistics().unrecordedRows : 0;
  return {w.writtenRows, w.queuedRows + w.inFlightRows, w.rejectedRows, w.lostRows + unrecorded};
}

}  // namespace cairn::runtime
