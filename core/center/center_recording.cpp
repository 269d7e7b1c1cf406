#include "center/center_recording.h"

#include "protocol/layout_loader.h"
#include "recording/session_recorder.h"
#include "runtime/map_snapshot_format.h"
#include "runtime/recording_session.h"
#include "team/coordinator.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

namespace cairn::center {

namespace {

QString statusText(const CenterCommand &c) {
  if (!c.status) return QStringLiteral("unanswered");
  switch (*c.status) {
    case CommandStatus::Accepted: return QStringLiteral("accepted");
    case CommandStatus::Done: return QStringLiteral("done");
    case CommandStatus::UnknownRobot: return QStringLiteral("unknown_robot");
    case CommandStatus::Rejected: return QStringLiteral("rejected");
    case CommandStatus::Failed: return QStringLiteral("failed");
  }
  return QStringLiteral("unanswered");
}

int robotOf(const CenterMessage &m) {
  if (const auto *w = std::get_if<Waypoints>(&m)) return w->robot;
  if (const auto *s = std::get_if<Stop>(&m)) return s->robot;
  return 0;
}

MapSnapshotRow jsonRow(const char *kind, int count, const QJsonArray &array, double time) {
  MapSnapshotRow row;
  row.kind = QString::fromLatin1(kind);
  row.featureCount = count;
  row.featuresJson = QString::fromUtf8(QJsonDocument(array).toJson(QJsonDocument::Compact));
  row.timeS = time;
  return row;
}

}  // namespace

CenterRecording::CenterRecording() = default;
CenterRecording::~CenterRecording() { end(); }

QString CenterRecording::begin(const QString &databaseUri, const QString &sessionName) {
  coordinator_ = std::make_unique<Coordinator>(builtinRobotLayout());
  runtime::RecordingOptions options;
  options.databaseUri = databaseUri;
  options.sessionName = sessionName;
  options.sessionSource = QStringLiteral("center");
  session_ = std::make_unique<runtime::RecordingSession>(options);
  return session_->begin(coordinator_.get());
}

bool CenterRecording::recording() const { return session_ && session_->recording(); }
qint64 CenterRecording::sessionId() const { return session_ ? session_->sessionId() : 0; }

void CenterRecording::record(const ControlCenter &center, double time) {
  if (!recording()) return;
  const globalmap::GlobalMap &g = center.globalMap();
  std::vector<MapSnapshotRow> rows;
  MapSnapshotRow features = runtime::map_snapshot::featuresRow(g.fused());
  features.timeS = time;
  rows.push_back(std::move(features));

  QJsonArray placements;
  int placed = 0;
  for (const auto &[id, c] : center.coordinators()) {
    const globalmap::Placement p = g.placement(id);
    placed += p.placed();
    QJsonArray covariance;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) covariance.append(p.covariance(i, j));
    placements.append(QJsonObject{{"coordinator", id},
                                  {"placement", QString::fromLatin1(globalmap::placementName(p.kind))},
                                  {"pose", QJsonArray{p.pose.x(), p.pose.y(), p.pose.z()}},
                                  {"covariance", covariance},
                                  {"reason", QString::fromStdString(p.reason)},
                                  {"map_version", int(c.receiver.version())}});
  }
  rows.push_back(jsonRow(kPlacementsKind, placed, placements, time));

  QJsonArray missions;
  for (const auto &[id, c] : center.commands())
    missions.append(QJsonObject{{"command", qint64(id)},
                                {"coordinator", c.coordinator},
                                {"message", [&] {
                                   const std::string_view name = messageName(c.message);
                                   return QString::fromLatin1(name.data(), qsizetype(name.size()));
                                 }()},
                                {"robot", robotOf(c.message)},
                                {"tries", c.tries},
                                {"status", statusText(c)}});
  rows.push_back(jsonRow(kMissionsKind, int(missions.size()), missions, time));
  session_->recorder()->recordMapSnapshots(std::move(rows));
  ++snapshots_;
}

void CenterRecording::end() {
  if (session_) session_->end();
}

}  // namespace cairn::center
