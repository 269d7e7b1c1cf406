#include "store/replay_reader.h"

#include "store/schema.h"

#include "protocol/layout_loader.h"

#include <QSqlError>
#include <QSqlQuery>
#include <QStringList>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace cairn {

namespace {

StoreSettings readOnly(StoreSettings s) {
  s.readOnly = true;
  return s;
}

QString opened(StoreConnection &c) {
  if (QString error = c.open(); !error.isEmpty()) return error;
  SchemaState state;
  if (QString error = Schema::inspect(c, &state); !error.isEmpty()) return error;
  if (state.version == 0) return QStringLiteral("%1 is not a Cairn database: it holds no tables").arg(c.settings().describe());
  return {};
}

double number(const QVariant &v, bool *ok) {
  if (v.isNull()) {
    *ok = false;
    return 0;
  }
  return v.toDouble(ok);
}

// MAX(time_s) is text when SQLite holds a damaged row with a text time (text sorts after
// numbers): walk down from the top to the newest time that is a number.
double newestNumericTime(StoreConnection &c, qint64 sessionId, bool *ok) {
  QSqlQuery q(c.database());
  q.setForwardOnly(true);
  q.prepare(QStringLiteral("SELECT time_s FROM raw_packets WHERE session_id = ? AND direction = 'in' ORDER BY time_s DESC"));
  q.addBindValue(sessionId);
  *ok = false;
  if (!q.exec()) return 0;
  while (q.next()) {
    const double t = number(q.value(0), ok);
    if (*ok) return t;
  }
  return 0;
}

}  // namespace

ReplayReader::ReplayReader(StoreSettings settings) : settings_(readOnly(std::move(settings))) {}

ReplayReader::~ReplayReader() { close(); }

QString ReplayReader::listSessions(const StoreSettings &settings, std::vector<RecordedSession> *sessions) {
  sessions->clear();
  StoreConnection c(readOnly(settings));
  if (QString error = opened(c); !error.isEmpty()) return error;
  const QString error = [&]() -> QString {
    QSqlQuery q(c.database());
    q.setForwardOnly(true);
    // The span counts plausible times only: one row at ±1e300 must not make the session
    // (and the replay's progress) 1e300 s long. The comparisons also leave out text times.
    const QString plausible = QStringLiteral("CASE WHEN r.time_s > %1 AND r.time_s < %2 THEN r.time_s END")
                                  .arg(-kMaxPlausibleReplayTimeS, 0, 'g', 17)
                                  .arg(kMaxPlausibleReplayTimeS, 0, 'g', 17);
    if (!q.exec(QStringLiteral("SELECT s.id, s.name, s.source, s.started_at_s, COUNT(r.id), MIN(%1), MAX(%1) "
                               "FROM sessions s JOIN raw_packets r ON r.session_id = s.id AND r.direction = 'in' "
                               "GROUP BY s.id, s.name, s.source, s.started_at_s ORDER BY s.id")
                    .arg(plausible)))
      return QStringLiteral("%1: cannot list the recorded sessions: %2").arg(settings.describe(), q.lastError().text());
    while (q.next()) {
      RecordedSession s;
      s.id = q.value(0).toLongLong();
      s.name = q.value(1).toString();
      s.source = q.value(2).toString();
      s.startedAtS = q.value(3).toDouble();
      s.packets = q.value(4).toLongLong();
      bool ok = false;
      s.firstS = number(q.value(5), &ok);
      if (!ok) s.firstS = s.startedAtS;
      s.lastS = number(q.value(6), &ok);
      if (!ok) s.lastS = std::numeric_limits<double>::quiet_NaN();  // found below
      sessions->push_back(s);
    }
    return {};
  }();
  if (!error.isEmpty()) return error;
  for (RecordedSession &s : *sessions) {
    if (!std::isnan(s.lastS)) continue;
    bool ok = false;
    s.lastS = newestNumericTime(c, s.id, &ok);
    if (!ok) s.lastS = s.firstS;
  }
  return {};
}

namespace {

/// One read-only query about a session (0: the newest with raw packets; none: nothing is
/// read). `sql` takes the session ID `binds` times; `row` takes each result and may fail.
/// Errors name the database, the session and what was being read.
QString querySession(const StoreSettings &settings, qint64 sessionId, const QString &what, const QString &sql, int binds,
                     const std::function<QString(const QSqlQuery &)> &row) {
  if (sessionId == 0) {
    std::vector<RecordedSession> sessions;
    if (QString error = ReplayReader::listSessions(settings, &sessions); !error.isEmpty()) return error;
    if (sessions.empty()) return {};
    sessionId = sessions.back().id;
  }
  StoreConnection c(readOnly(settings));
  if (QString error = opened(c); !error.isEmpty()) return error;
  QSqlQuery q(c.database());
  q.setForwardOnly(true);
  q.prepare(sql);
  for (int i = 0; i < binds; ++i) q.addBindValue(sessionId);
  if (!q.exec())
    return QStringLiteral("%1: cannot read the %2 of session %3: %4")
        .arg(settings.describe(), what)
        .arg(sessionId)
        .arg(q.lastError().text());
  while (q.next())
    if (QString error = row(q); !error.isEmpty()) return error;
  return {};
}

}  // namespace

QString ReplayReader::robotSubjects(const StoreSettings &settings, qint64 sessionId, QHash<int, int> *subjects) {
  subjects->clear();
  return querySession(settings, sessionId, QStringLiteral("robot barcodes"),
                      QStringLiteral("SELECT DISTINCT b.subject, r.network_id FROM barcodes b JOIN robots r ON r.id = b.robot_id "
                                     "WHERE b.session_id = ? AND r.network_id IS NOT NULL"),
                      1, [subjects](const QSqlQuery &q) {
                        subjects->insert(q.value(0).toInt(), q.value(1).toInt());
                        return QString();
                      });
}

QString ReplayReader::startPoses(const StoreSettings &settings, qint64 sessionId, QHash<int, std::array<double, 3>> *poses) {
  poses->clear();
  return querySession(
      settings, sessionId, QStringLiteral("reference poses"),
      QStringLiteral("SELECT r.network_id, p.x, p.y, p.theta FROM reference_poses p JOIN robots r ON r.id = p.robot_id "
                     "WHERE p.session_id = ? AND r.network_id IS NOT NULL AND p.time_s = (SELECT MIN(q.time_s) FROM "
                     "reference_poses q WHERE q.session_id = p.session_id AND q.robot_id = p.robot_id)"),
      1, [poses](const QSqlQuery &q) {
        poses->insert(q.value(0).toInt(), {q.value(1).toDouble(), q.value(2).toDouble(), q.value(3).toDouble()});
        return QString();
      });
}

QString ReplayReader::robotLayouts(const StoreSettings &settings, qint64 sessionId, QHash<int, ProtocolLayoutPtr> *layouts) {
  layouts->clear();
  // The session's robots are the ones with report rows in it (each table's session index).
  QStringList inSession;
  for (const QString &table : Schema::reportTables())
    inSession << QStringLiteral("SELECT robot_id FROM %1 WHERE session_id = ?").arg(table);
  return querySession(settings, sessionId, QStringLiteral("layouts"),
                      QStringLiteral("SELECT r.network_id, l.layout_json FROM robots r JOIN protocol_layouts l ON l.id = "
                                     "r.layout_id WHERE r.network_id IS NOT NULL AND r.id IN (%1)")
                          .arg(inSession.join(QStringLiteral(" UNION "))),
                      int(inSession.size()), [layouts](const QSqlQuery &q) {
                        const int id = q.value(0).toInt();
                        const LayoutLoadResult parsed =
                            parseLayout(q.value(1).toString().toUtf8(), QStringLiteral("stored layout of robot %1").arg(id));
                        if (!parsed.ok()) return parsed.error;
                        layouts->insert(id, parsed.layout);
                        return QString();
                      });
}

QString ReplayReader::open(qint64 sessionId) {
  close();
  std::vector<RecordedSession> sessions;
  if (QString error = listSessions(settings_, &sessions); !error.isEmpty()) return error;
  if (sessionId == 0) {
    if (sessions.empty())
      return QStringLiteral("%1 holds no recorded session with raw packets to replay").arg(settings_.describe());
    session_ = sessions.back();
  } else {
    auto it = std::find_if(sessions.begin(), sessions.end(), [&](const RecordedSession &s) { return s.id == sessionId; });
    if (it == sessions.end()) {
      StoreConnection c(settings_);
      bool exists = false;
      if (opened(c).isEmpty()) {
        QSqlQuery q(c.database());
        q.prepare(QStringLiteral("SELECT 1 FROM sessions WHERE id = ?"));
        q.addBindValue(sessionId);
        exists = q.exec() && q.next();
      }
      QStringList ids;
      for (const RecordedSession &s : sessions) ids << QString::number(s.id);
      return QStringLiteral("%1: session %2 %3; sessions with raw packets: %4")
          .arg(settings_.describe())
          .arg(sessionId)
          .arg(exists ? QStringLiteral("has no raw packets to replay") : QStringLiteral("does not exist"),
               ids.isEmpty() ? QStringLiteral("none") : ids.join(QStringLiteral(", ")));
    }
    session_ = *it;
  }
  connection_ = std::make_unique<StoreConnection>(settings_);
  if (QString error = opened(*connection_); !error.isEmpty()) {
    connection_.reset();
    return error;
  }
  seek(session_.firstS);
  return {};
}

void ReplayReader::close() {
  connection_.reset();
  fromStart_ = true;
}

void ReplayReader::seek(double timeS) {
  fromStart_ = true;
  seekS_ = timeS;
  cursorTime_ = QVariant();
  cursorId_ = 0;
}

QString ReplayReader::next(int maxRows, std::vector<RecordedFrame> *rows) {
  rows->clear();
  if (!connection_) return QStringLiteral("the replay database is not open");
  QSqlQuery q(connection_->database());
  q.setForwardOnly(true);
  const QString select =
      QStringLiteral("SELECT id, time_s, frame FROM raw_packets WHERE session_id = ? AND direction = 'in' AND ");
  if (fromStart_) {
    q.prepare(select + QStringLiteral("time_s >= ? ORDER BY time_s, id LIMIT ?"));
    q.addBindValue(session_.id);
    // From the session's start: also the rows before its first plausible time (-1e300),
    // so they are read and counted as damaged rather than silently left out.
    q.addBindValue(seekS_ <= session_.firstS ? -std::numeric_limits<double>::max() / 2 : seekS_);
  } else {
    q.prepare(select + QStringLiteral("(time_s > ? OR (time_s = ? AND id > ?)) ORDER BY time_s, id LIMIT ?"));
    q.addBindValue(session_.id);
    q.addBindValue(cursorTime_);
    q.addBindValue(cursorTime_);
    q.addBindValue(cursorId_);
  }
  q.addBindValue(maxRows);
  if (!q.exec())
    return QStringLiteral("%1: cannot read the raw packets of session %2: %3")
        .arg(settings_.describe())
        .arg(session_.id)
        .arg(q.lastError().text());
  rows->reserve(static_cast<std::size_t>(maxRows));
  while (q.next()) {
    RecordedFrame f;
    f.id = q.value(0).toLongLong();
    const QVariant time = q.value(1);
    f.timeS = number(time, &f.timeOk);
    if (f.timeOk && !(std::abs(f.timeS) < kMaxPlausibleReplayTimeS)) f.timeOk = false;  // ±1e300, inf
    f.frame = q.value(2).toByteArray();
    cursorTime_ = time;
    cursorId_ = f.id;
    fromStart_ = false;
    rows->push_back(std::move(f));
  }
  return {};
}

}  // namespace cairn
