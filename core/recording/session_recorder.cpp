#include "recording/session_recorder.h"

#include "store/schema.h"
#include "store/sensor_tables.h"

#include <QDateTime>
#include <QSqlError>
#include <QSqlQuery>

#include <cmath>

namespace cairn {

SessionRecorder::SessionRecorder(StoreSettings settings, ReportWriter *writer, SessionRecorderOptions options, QObject *parent)
    : QObject(parent), settings_(std::move(settings)), writer_(writer), options_(options) {}

SessionRecorder::~SessionRecorder() = default;

QString SessionRecorder::begin(const QString &sessionName, const QString &source) {
  connection_ = std::make_unique<StoreConnection>(settings_);
  if (QString error = Schema::openAndMigrate(*connection_); !error.isEmpty()) {
    connection_.reset();
    return error;
  }
  const IdResult session = Catalog(*connection_).createSession(sessionName, source, QDateTime::currentMSecsSinceEpoch() / 1000.0);
  if (!session.ok()) return session.error;
  sessionId_ = session.id;
  robots_.clear();
  sensors_.clear();
  return {};
}

QString SessionRecorder::withCatalog(const std::function<QString(StoreConnection &)> &call) {
  if (!connection_) return QStringLiteral("the recorder has no database connection");
  QString error = call(*connection_);
  if (error.isEmpty()) return {};
  const qint64 now = QDateTime::currentMSecsSinceEpoch();
  if (now - lastReopenMs_ < 1000) return error;
  lastReopenMs_ = now;
  auto reopened = std::make_unique<StoreConnection>(settings_);
  if (const QString openError = reopened->open(); !openError.isEmpty()) return error;
  connection_ = std::move(reopened);
  return call(*connection_);
}

QString SessionRecorder::end() {
  if (!connection_ || !sessionId_) return {};
  const double endedAt = QDateTime::currentMSecsSinceEpoch() / 1000.0;
  lastReopenMs_ = 0;  // the last call of the session may reopen at once
  const QString error = withCatalog([&](StoreConnection &c) { return Catalog(c).endSession(sessionId_, endedAt); });
  if (!error.isEmpty())
    emit recordingError(QStringLiteral("the end of session %1 was not recorded: %2").arg(sessionId_).arg(error));
  return error;
}

void SessionRecorder::attachCoordinator(Coordinator *coordinator) {
  coordinator_ = coordinator;
  connect(coordinator, &Coordinator::reportReceived, this, &SessionRecorder::recordReport);
  connect(coordinator, &Coordinator::laserScanReceived, this, &SessionRecorder::recordLaserScan);
  connect(coordinator, &Coordinator::depthCloudReceived, this, &SessionRecorder::recordDepthCloud);
}

void SessionRecorder::attachLink(Link *link) {
  // A replay is a recording already: recording it again would store a copy as a new live
  // session. Its robots' reports are skipped too (fromReplay), unless asked for.
  if (link->settings().kind == LinkKind::Replay && !options_.recordReplays) {
    replayLinks_.insert(link->settings().name);
    return;
  }
  connect(link, &Link::packetsReceived, this,
          [this, link](const QList<ReceivedPacket> &packets) { recordPackets(link->settings().name, packets); });
}

qint64 SessionRecorder::robotId(uint8_t networkId) {
  if (auto it = robots_.find(networkId); it != robots_.end()) return *it;
  if (!connection_) return 0;
  // A robot of the team (the wizard's team_robots row) is recorded under its own row, with
  // its name and class; a robot only heard gets a plain "robot N".
  qint64 teamRobot = 0;
  if (const QString error = withCatalog([&](StoreConnection &c) {
        QSqlQuery q(c.database());
        q.prepare(QStringLiteral("SELECT robot_id FROM team_robots WHERE network_id = ?"));
        q.addBindValue(int(networkId));
        if (!q.exec()) return q.lastError().text();
        if (q.next()) teamRobot = q.value(0).toLongLong();
        return QString();
      });
      !error.isEmpty()) {
    emit recordingError(QStringLiteral("cannot look robot %1 up in team_robots: %2").arg(networkId).arg(error));
    return 0;  // the database is not there: no robot row of the wrong kind either
  }
  if (teamRobot) {
    robots_.insert(networkId, teamRobot);
    return teamRobot;
  }
  RobotRecord record;
  record.name = QStringLiteral("robot %1").arg(networkId);
  record.networkId = networkId;
  IdResult robot;
  withCatalog([&](StoreConnection &c) {
    robot = Catalog(c).ensureRobot(record);
    return robot.error;
  });
  if (!robot.ok()) {
    emit recordingError(robot.error);
    return 0;
  }
  robots_.insert(networkId, robot.id);
  return robot.id;
}

qint64 SessionRecorder::sensorId(uint8_t networkId, const QString &sensorType) {
  const QString key = QStringLiteral("%1/%2").arg(networkId).arg(sensorType);
  if (auto it = sensors_.find(key); it != sensors_.end()) return *it;
  const qint64 robot = robotId(networkId);
  if (!robot) return 0;
  IdResult sensor;
  withCatalog([&](StoreConnection &c) {
    sensor = Catalog(c).ensureSensor(robot, sensorType, sensorType);
    return sensor.error;
  });
  if (!sensor.ok()) {
    emit recordingError(sensor.error);
    return 0;
  }
  sensors_.insert(key, sensor.id);
  return sensor.id;
}

bool SessionRecorder::submit(ReportBatch batch) {
  const std::size_t rows = batch.rowCount();
  if (!rows) return true;
  if (writer_->submit(std::move(batch))) return true;
  stats_.refusedRows += rows;
  return false;
}

void SessionRecorder::recordPackets(const QString &linkName, const QList<ReceivedPacket> &packets) {
  if (!sessionId_ || !options_.recordRawPackets) return;
  ReportBatch batch;
  batch.rawPackets.reserve(static_cast<std::size_t>(packets.size()));
  for (const ReceivedPacket &rp : packets) {
    const std::vector<uint8_t> frame = buildFrame(rp.packet);
    RawPacketRow row;
    row.sessionId = sessionId_;
    row.link = linkName;
    row.timeS = rp.receivedAtMs / 1000.0;
    row.outgoing = rp.packet.kind == PacketKind::Command;
    row.robotNetworkId = row.outgoing ? rp.packet.dst : rp.packet.src;
    row.packetType = rp.packet.type;
    row.frame = QByteArray(reinterpret_cast<const char *>(frame.data()), static_cast<qsizetype>(frame.size()));
    batch.rawPackets.push_back(std::move(row));
  }
  stats_.rawPackets += static_cast<quint64>(packets.size());
  submit(std::move(batch));
}

bool SessionRecorder::fromReplay(uint8_t networkId) const {
  if (replayLinks_.isEmpty() || !coordinator_) return false;
  const std::optional<RobotInfo> robot = coordinator_->robot(networkId);
  return robot && replayLinks_.contains(robot->linkName);
}

void SessionRecorder::recordReport(const DecodedReport &report) {
  if (!sessionId_ || !report.packetLayout || fromReplay(report.robot)) return;
  const std::string &name = report.packetLayout->name;
  // The tables' descriptions say which report fills which table and how (sensor_tables.h).
  std::vector<SensorRow> rows = sensor_tables::rowsFromReport(name, report.values, ReportContext{options_.speedOfSound});
  if (rows.empty()) {
    const SensorTable *table = sensor_tables::tableOfPacket(name);
    // Laser and depth fragments arrive whole through recordLaserScan and recordDepthCloud.
    if (table && table->fill == TableFill::Assembled) return;
    if (table && table->rowsOf) {  // understood, but nothing in it (no landmark in view): no row
      ++stats_.mappedReports;
      return;
    }
    // No table takes it (or a table's fields are missing): kept with its decoded fields.
    rows.push_back(sensor_tables::genericRow(name, report.packet.type, report.values));
    ++stats_.unmappedReports;
  } else {
    ++stats_.mappedReports;
  }
  const double t = report.receivedAtMs / 1000.0;
  const qint64 robot = robotId(report.robot);
  if (!robot) {
    stats_.unrecordedRows += rows.size();
    return;
  }
  for (SensorRow &row : rows) {
    const qint64 sensor = row.table->sensorType ? sensorId(report.robot, QLatin1String(row.table->sensorType)) : 0;
    row.stamp = ReportStamp{sessionId_, robot, sensor, t};
  }
  ReportBatch batch;
  batch.sensorRows = std::move(rows);
  submit(std::move(batch));
}

void SessionRecorder::recordLaserScan(const LaserScan &scan) {
  if (!sessionId_ || fromReplay(scan.robot)) return;
  const qint64 robot = robotId(scan.robot);
  if (!robot) {
    ++stats_.unrecordedRows;
    return;
  }
  LaserScanRow row;
  row.stamp = {sessionId_, robot, sensorId(scan.robot, QStringLiteral("laser")), scan.receivedAt};
  row.angleMin = scan.angleMin;
  row.angleStep = scan.angleStep;
  row.complete = scan.complete;
  row.ranges.reserve(scan.ranges.size());
  for (double r : scan.ranges) row.ranges.push_back(static_cast<float>(r));
  ReportBatch batch;
  batch.laserScans.push_back(std::move(row));
  ++stats_.laserScans;
  submit(std::move(batch));
}

void SessionRecorder::recordDepthCloud(const DepthCloud &cloud) {
  if (!sessionId_ || fromReplay(cloud.robot)) return;
  const qint64 robot = robotId(cloud.robot);
  if (!robot) {
    ++stats_.unrecordedRows;
    return;
  }
  PointCloudRow row;
  row.stamp = {sessionId_, robot, sensorId(cloud.robot, QStringLiteral("depth_camera")), cloud.receivedAt};
  row.xyz = cloud.xyz;
  ReportBatch batch;
  batch.pointClouds.push_back(std::move(row));
  ++stats_.pointClouds;
  submit(std::move(batch));
}

void SessionRecorder::recordEstimatedPoses(const std::vector<EstimatedPose> &poses, const QString &source) {
  if (!sessionId_) return;
  ReportBatch batch;
  for (const EstimatedPose &p : poses) {
    if (!recordsRobot(p.robot)) continue;
    const qint64 robot = robotId(static_cast<uint8_t>(p.robot));
    if (!robot) {
      ++stats_.unrecordedRows;
      continue;
    }
    batch.estimatedPoses.push_back({{sessionId_, robot, 0, p.timeS}, p.x, p.y, p.theta, p.covariance, source});
  }
  stats_.estimatedPoses += batch.estimatedPoses.size();
  submit(std::move(batch));
}

void SessionRecorder::recordPoseFusion(const std::vector<PoseFusionEstimate> &estimates) {
  if (!sessionId_) return;
  const SensorTable *table = sensor_tables::find(QStringLiteral("pose_fusion"));
  ReportBatch batch;
  for (const PoseFusionEstimate &e : estimates) {
    if (!recordsRobot(e.pose.robot)) continue;
    const qint64 robot = robotId(static_cast<uint8_t>(e.pose.robot));
    if (!robot || e.errors.size() != table->columns.size()) {
      ++stats_.unrecordedRows;
      continue;
    }
    const ReportStamp stamp{sessionId_, robot, 0, e.pose.timeS};
    batch.estimatedPoses.push_back({stamp, e.pose.x, e.pose.y, e.pose.theta, e.pose.covariance, QStringLiteral("pose_fusion")});
    QVariantList values;
    for (const double v : e.errors) values << (std::isfinite(v) ? QVariant(v) : QVariant());
    batch.sensorRows.push_back({table, stamp, values});
  }
  stats_.estimatedPoses += batch.estimatedPoses.size();
  submit(std::move(batch));
}

void SessionRecorder::recordMapSnapshots(std::vector<MapSnapshotRow> rows) {
  if (!sessionId_) return;
  for (MapSnapshotRow &r : rows) r.sessionId = sessionId_;
  stats_.mapSnapshots += rows.size();
  ReportBatch batch;
  batch.mapSnapshots = std::move(rows);
  submit(std::move(batch));
}

bool SessionRecorder::recordOperatorAction(const OperatorAction &action) {
  if (!recordsRobot(action.robot)) return false;
  const qint64 robot = robotId(static_cast<uint8_t>(action.robot));
  if (!robot) {
    ++stats_.unrecordedRows;
    return false;
  }
  ReportBatch batch;
  batch.operatorActions.push_back(
      {sessionId_, robot, action.timeS, action.operatorName, action.command, action.hazard, action.outcome});
  if (!submit(std::move(batch))) return false;
  ++stats_.operatorActions;
  return true;
}

}  // namespace cairn
