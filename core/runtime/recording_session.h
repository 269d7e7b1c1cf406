#pragma once
// The recording of one live session: the team database opened on the report writer's
// thread, a session begun, the coordinator's stream and every attached link's raw packets
// recorded into it, and on end() the session closed and the writer flushed. A failure to
// open or begin leaves the session not recording and says why; the team runs on.

#include "store/store_settings.h"

#include <QObject>
#include <QString>

#include <memory>

namespace cairn {
class Coordinator;
class Link;
class ReportWriter;
class SessionRecorder;
}  // namespace cairn

namespace cairn::runtime {

struct RecordingOptions {
  QString databaseUri;  ///< StoreSettings::fromUri syntax; empty: the default SQLite file
  QString sessionName;  ///< empty: "live <date time>"
  QString sessionSource = QStringLiteral("live");
  QString coordinator;  ///< who writes (sessions.coordinator), unless the URI names one; empty: untagged
};

/// Rows the writer handled; a plain copy.
struct RecordingCounters {
  quint64 written = 0;
  quint64 queued = 0;   ///< waiting or in flight
  quint64 refused = 0;  ///< by a full writer queue
  quint64 lost = 0;     ///< accepted, but could not be written before the writer stopped (disk full, server gone), or
                        ///< of a robot the catalog could not take (SessionRecorderStatistics::unrecordedRows)
};

class RecordingSession : public QObject {
  Q_OBJECT
 public:
  explicit RecordingSession(RecordingOptions options, QObject *parent = nullptr);
  ~RecordingSession() override;  ///< end()

  /// Opens the database, begins the session and records the coordinator's stream. Returns
  /// what failed ("not recording: …"), empty when recording.
  QString begin(Coordinator *coordinator);
  /// Records this link's raw packets too.
  void attachLink(Link *link);
  /// Ends the session and writes what is queued (waits up to 10 s); safe to call twice.
  /// Rows that could not be written count as lost in counters() and are a problem().
  void end();

  bool recording() const { return recording_; }
  qint64 sessionId() const { return sessionId_; }
  const StoreSettings &store() const { return store_; }
  /// Live while recording, the final figures after end().
  RecordingCounters counters() const;
  SessionRecorder *recorder() const { return recorder_.get(); }
  ReportWriter *writer() const { return writer_.get(); }

 signals:
  /// A database or recorder failure a person may need to act on.
  void problem(const QString &message);

 private:
  QString open();

  RecordingOptions options_;
  StoreSettings store_;
  std::unique_ptr<ReportWriter> writer_;
  std::unique_ptr<SessionRecorder> recorder_;
  qint64 sessionId_ = 0;
  bool recording_ = false;
  RecordingCounters final_;  ///< the writer's, kept after end()
};

}  // namespace cairn::runtime
