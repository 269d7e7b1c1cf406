#include "session_recorder.h"

#include "store/schema.h"

#include "protocol/range_bearing_report.h"

#include <QDateTime>
#include <QSqlError>
#include <QSqlQuery>

#include <cmath>

namespace cairn {

namespace {

std::vector<float> floats(const DecodedPayload &d, std::string_view field) {
  std::vector<float> out;
  if (const FieldValue *f = d.find(field))
    for (double v : f->values) out.push_back(static_cast<float>(v));
  return out;
}

double field(const DecodedPayload &d, std::string_view name) {
  const FieldValue *f = d.find(name);
  return f && !f->values.empty() ? f->values.front() : kNotMeasured;
}


}  // namespace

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

void SessionRecorder::end() {
  if (!connection_ || !sessionId_) return;
  Catalog(*connection_).endSession(sessionId_, QDateTime::currentMSecsSinceEpoch() / 1000.0);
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
  {
    QSqlQuery q(connection_->database());
    q.prepare(QStringLiteral("SELECT robot_id FROM team_robots WHERE network_id = ?"));
    q.addBindValue(int(networkId));
    if (!q.exec()) {
      emit recordingError(QStringLiteral("cannot look robot %1 up in team_robots: %2").arg(networkId).arg(q.lastError().text()));
    } else if (q.next()) {
      robots_.insert(networkId, q.value(0).toLongLong());
      return q.value(0).toLongLong();
    }
  }
  RobotRecord record;
  record.name = QStringLiteral("robot %1").arg(networkId);
  record.networkId = networkId;
  const IdResult robot = Catalog(*connection_).ensureRobot(record);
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
  const IdResult sensor = Catalog(*connection_).ensureSensor(robot, sensorType, sensorType);
  if (!sensor.ok()) {
    emit recordingError(sensor.error);
    return 0;
  }
  sensors_.insert(key, sensor.id);
  return sensor.id;
}

void SessionRecorder::submit(ReportBatch batch) {
  const std::size_t rows = batch.rowCount();
  if (!rows) return;
  if (!writer_->submit(std::move(batch))) stats_.refusedRows += rows;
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
  const DecodedPayload &d = report.values;
  const double t = report.receivedAtMs / 1000.0;
  auto stamp = [&](const char *sensorType) {
    return ReportStamp{sessionId_, robotId(report.robot), sensorId(report.robot, QLatin1String(sensorType)), t};
  };
  ReportBatch batch;
  if (name == "DeadReckoningData") {
    OdometryRow o;
    o.stamp = stamp("odometry");
    o.x = field(d, "x");
    o.y = field(d, "y");
    o.theta = field(d, "theta");
    o.v = field(d, "v");
    o.w = field(d, "w");
    o.deviceTimeS = field(d, "time");
    batch.odometry.push_back(o);
    if (d.find("left_ticks") && d.find("right_ticks")) {
      EncoderRow e;
      e.stamp = stamp("encoders");
      e.leftTicks = static_cast<qint64>(field(d, "left_ticks"));
      e.rightTicks = static_cast<qint64>(field(d, "right_ticks"));
      batch.encoders.push_back(e);
    }
  } else if (name == "CompassData") {
    CompassRow c;
    c.stamp = stamp("compass");
    c.headingDeg = field(d, "heading");
    c.mx = field(d, "mx");
    c.my = field(d, "my");
    c.mz = field(d, "mz");
    c.field = field(d, "field");
    c.accepted = field(d, "accepted") != 0;
    batch.compass.push_back(c);
  } else if (name == "ImuData") {
    ImuRow i;
    i.stamp = stamp("imu");
    i.deviceTimeS = field(d, "time");
    i.ax = field(d, "ax");
    i.ay = field(d, "ay");
    i.az = field(d, "az");
    i.gx = field(d, "gx");
    i.gy = field(d, "gy");
    i.gz = field(d, "gz");
    batch.imu.push_back(i);
  } else if (name == "GpsData") {
    GpsRow g;
    g.stamp = stamp("gps");
    g.latitudeDeg = field(d, "lat");
    g.longitudeDeg = field(d, "lon");
    g.altitudeM = field(d, "alt");
    g.fix = static_cast<int>(field(d, "fix"));
    g.satellites = static_cast<int>(field(d, "satellites"));
    batch.gps.push_back(g);
  } else if (name == "BatteryData") {
    BatteryRow b;
    b.stamp = stamp("battery");
    b.voltage = field(d, "voltage");
    b.current = field(d, "current");
    b.chargePercent = field(d, "charge");
    batch.battery.push_back(b);
  } else if (name == "UltrasonicData") {
    UltrasonicRow u;
    u.stamp = stamp("ultrasonic");
    u.echoUs = floats(d, "echo");
    u.speedOfSound = options_.speedOfSound;
    for (float echo : u.echoUs)  // round trip: half the echo time at the speed of sound; 0 means no echo
      u.ranges.push_back(echo > 0 ? static_cast<float>(echo * 1e-6 * options_.speedOfSound / 2) : std::nanf(""));
    batch.ultrasonic.push_back(std::move(u));
  } else if (name == "InfraredData") {
    InfraredRow r;
    r.stamp = stamp("infrared");
    r.ranges = floats(d, "range");
    batch.infrared.push_back(std::move(r));
  } else if (name == kRangeBearingPacket) {  // a dataset robot's camera or a robot's landmark reader
    // One row per sighting: mrclam-robot sends one a packet, cairn-robot a counted list.
    for (const RangeBearingReading &s : rangeBearingReadings(d)) {
      RangeBearingRow r;
      r.stamp = stamp("range_bearing");
      r.barcode = s.barcode;
      r.subject = s.subject;
      r.rangeM = s.range;
      r.bearingRad = s.bearing;
      batch.rangeBearing.push_back(r);
    }
    if (batch.rangeBearing.empty()) {  // nothing in view: no row, but the report was understood
      ++stats_.mappedReports;
      return;
    }
  } else if (name == "BumpersData") {
    BumperRow b;
    b.stamp = stamp("bumpers");
    b.sensorCount = static_cast<int>(field(d, "count"));
    b.pressedMask = static_cast<qint64>(field(d, "pressed"));
    batch.bumpers.push_back(b);
  } else {
    ++stats_.unmappedReports;  // laser fragments arrive whole through recordLaserScan
    return;
  }
  ++stats_.mappedReports;
  submit(std::move(batch));
}

void SessionRecorder::recordLaserScan(const LaserScan &scan) {
  if (!sessionId_ || fromReplay(scan.robot)) return;
  LaserScanRow row;
  row.stamp = {sessionId_, robotId(scan.robot), sensorId(scan.robot, QStringLiteral("laser")), scan.receivedAt};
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
  PointCloudRow row;
  row.stamp = {sessionId_, robotId(cloud.robot), sensorId(cloud.robot, QStringLiteral("depth_camera")), cloud.receivedAt};
  row.xyz = cloud.xyz;
  ReportBatch batch;
  batch.pointClouds.push_back(std::move(row));
  ++stats_.pointClouds;
  submit(std::move(batch));
}

}  // namespace cairn
