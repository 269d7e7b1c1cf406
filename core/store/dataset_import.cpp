#include "store/dataset_import.h"

#include "protocol/layout_loader.h"
#include "protocol/packet.h"

#include <QMutex>
#include <QSqlError>
#include <QSqlQuery>

#include <cmath>
#include <limits>
#include <numbers>

namespace cairn {

namespace {

constexpr std::size_t kRowsPerInsert = 20000;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace

QString TimeOrder::check(double timeS) {
  if (!std::isfinite(timeS)) return QStringLiteral("time %1 is not a finite number").arg(timeS);
  if (std::abs(timeS) >= kMaxPlausibleTimeS)
    return QStringLiteral("time %1 s is not a plausible time (beyond %2 s)").arg(timeS).arg(kMaxPlausibleTimeS);
  if (ordered_ && any_) {
    if (timeS < last_ - kOutOfOrderToleranceS)
      return QStringLiteral("time %1 is %2 s before the previous line's %3 (out of order)")
          .arg(timeS, 0, 'f', 3)
          .arg(last_ - timeS, 0, 'f', 3)
          .arg(last_, 0, 'f', 3);
    if (timeS > last_ + kMaxGapS)
      return QStringLiteral("time %1 is %2 s after the previous line's %3 (more than a day: one of the two is wrong)")
          .arg(timeS, 0, 'f', 3)
          .arg(timeS - last_, 0, 'f', 3)
          .arg(last_, 0, 'f', 3);
  }
  if (!any_ || timeS > last_) last_ = timeS;
  any_ = true;
  return {};
}

ProtocolLayoutPtr datasetLayout(const QString &name) {
  // Loaded once each; the shipped files are checked by test_dataset_replay.
  static QMutex mutex;
  static QHash<QString, ProtocolLayoutPtr> cache;
  const QMutexLocker lock(&mutex);
  if (auto it = cache.find(name); it != cache.end()) return *it;
  const LayoutLoadResult result = loadLayoutFile(QStringLiteral(":/cairn/protocol/%1.json").arg(name));
  if (!result.ok()) {
    qWarning("dataset layout %s: %s", qPrintable(name), qPrintable(result.error));
    return nullptr;
  }
  cache.insert(name, result.layout);
  return result.layout;
}

DatasetImport::DatasetImport(StoreConnection &connection, ImportSummary *summary, QString link)
    : connection_(connection),
      summary_(summary),
      link_(std::move(link)),
      catalog_(connection),
      inserter_(connection),
      first_(std::numeric_limits<double>::infinity()),
      last_(-std::numeric_limits<double>::infinity()) {}

ImportSummary DatasetImport::run(StoreConnection &connection, const QString &link,
                                 const std::function<QString(DatasetImport &)> &body) {
  ImportSummary summary;
  QSqlDatabase db = connection.database();
  if (!db.transaction()) {
    summary.error = QStringLiteral("cannot begin the import transaction: %1").arg(db.lastError().text());
    return summary;
  }
  {
    DatasetImport import(connection, &summary, link);
    summary.error = body(import);
    if (summary.error.isEmpty()) summary.error = import.finish();
    import.inserter_.reset();  // its statements go before the commit or rollback
  }
  if (summary.error.isEmpty() && !db.commit()) summary.error = QStringLiteral("commit failed: %1").arg(db.lastError().text());
  if (!summary.error.isEmpty()) {
    db.rollback();
    summary.rows.clear();
    summary.skipped.clear();
    summary.warnings.clear();
    summary.sessionName.clear();
    summary.sessionId = 0;
  }
  return summary;
}

QString DatasetImport::beginSession(const QString &name, const QString &source, const QString &notes) {
  // A second import of the same dataset gets a name of its own, so the two can be told apart.
  QString unique = name;
  for (int n = 2;; ++n) {
    QSqlQuery q(connection_.database());
    q.prepare(QStringLiteral("SELECT 1 FROM sessions WHERE name = ?"));
    q.addBindValue(unique);
    if (!q.exec()) return QStringLiteral("cannot read the sessions: %1").arg(q.lastError().text());
    if (!q.next()) break;
    unique = QStringLiteral("%1 (%2)").arg(name).arg(n);
  }
  if (unique != name)
    summary_->warnings << QStringLiteral("the database already has a session named '%1'; this import is '%2'").arg(name, unique);
  summary_->sessionName = unique;
  const IdResult session = catalog_.createSession(unique, source, 0, notes);
  if (!session.ok()) return session.error;
  sessionId_ = session.id;
  summary_->sessionId = session.id;
  return {};
}

QString DatasetImport::addRobot(const RobotRecord &record, const ProtocolLayoutPtr &layout,
                                const QList<QPair<QString, QString>> &sensors, DatasetRobot *robot) {
  if (!layout) return QStringLiteral("robot '%1': its protocol layout is not available").arg(record.name);
  const IdResult row = catalog_.ensureRobot(record);
  if (!row.ok()) return row.error;
  *robot = DatasetRobot{};
  robot->id = row.id;
  robot->networkId = record.networkId;
  robot->layout = layout;
  for (const auto &[type, name] : sensors) {
    const IdResult sensor = catalog_.ensureSensor(row.id, type, name);
    if (!sensor.ok()) return sensor.error;
    robot->sensors.insert(type, sensor.id);
  }
  const QString layoutName = QString::fromStdString(layout->name);
  if (!layoutIds_.contains(layoutName)) {
    const IdResult stored = catalog_.storeLayout(*layout, 0);
    if (!stored.ok()) return stored.error;
    layoutIds_.insert(layoutName, stored.id);
  }
  return catalog_.setRobotLayout(row.id, layoutIds_.value(layoutName));
}

void DatasetImport::span(double timeS) {
  first_ = std::min(first_, timeS);
  last_ = std::max(last_, timeS);
}

QString DatasetImport::logPacket(const DatasetRobot &robot, const PacketLayout &layout, const FieldInputs &values, double timeS) {
  const EncodedPayload payload = encodePayload(layout, values);
  if (!payload.ok())
    return QStringLiteral("%1 of robot %2 cannot be encoded: %3")
        .arg(QString::fromStdString(layout.name))
        .arg(robot.networkId)
        .arg(QString::fromStdString(payload.error));
  const std::vector<uint8_t> frame =
      buildFrame(PacketKind::Report, frame::kConsoleId, static_cast<uint8_t>(robot.networkId), layout.type, payload.bytes);
  RawPacketRow row;
  row.sessionId = sessionId_;
  row.link = link_;
  row.timeS = timeS;
  row.outgoing = false;
  row.robotNetworkId = robot.networkId;
  row.packetType = layout.type;
  row.frame = QByteArray(reinterpret_cast<const char *>(frame.data()), static_cast<qsizetype>(frame.size()));
  batch_.rawPackets.push_back(std::move(row));
  ++summary_->rows[QStringLiteral("raw_packets")];
  return {};
}

QString DatasetImport::logReport(const DatasetRobot &robot, std::string_view packet, const FieldInputs &values, double timeS) {
  const PacketLayout *layout = robot.layout->findByName(packet);
  if (!layout || layout->kind != PacketKind::Report)
    return QStringLiteral("layout '%1' has no report %2")
        .arg(QString::fromStdString(robot.layout->name), QString::fromUtf8(packet.data(), static_cast<qsizetype>(packet.size())));
  return logPacket(robot, *layout, values, timeS);
}

QString DatasetImport::logLaserScan(DatasetRobot &robot, double timeS, double angleMinRad, double angleStepRad,
                                    const std::vector<float> &ranges) {
  const ModuleLayout *laser = robot.layout->moduleByName("laser");
  const PacketLayout *layout =
      laser ? robot.layout->find(PacketKind::Report, static_cast<uint8_t>(packet_type::kModuleDataBase + laser->id)) : nullptr;
  const FieldSpec *range = layout ? layout->field("range") : nullptr;
  if (!layout || !range || !range->isRepeated())
    return QStringLiteral("layout '%1' has no laser data report with ranges").arg(QString::fromStdString(robot.layout->name));
  // Ranges per fragment: what the payload holds after the fragment header.
  std::size_t header = 0;
  for (const FieldSpec &f : layout->fields)
    if (!f.isRepeated()) header += f.elementSize();
  const std::size_t perFragment = (frame::kMaxPayload - header) / range->elementSize();
  const double reach = rawRange(range->type).second * range->scale;
  const std::size_t fragments = (ranges.size() + perFragment - 1) / perFragment;
  if (fragments == 0 || fragments > 255)
    return QStringLiteral("a scan of %1 ranges does not fit the laser packets").arg(ranges.size());
  const double scanId = robot.nextScanId++;
  for (std::size_t f = 0; f < fragments; ++f) {
    std::vector<double> part;
    for (std::size_t i = f * perFragment; i < std::min(ranges.size(), (f + 1) * perFragment); ++i) {
      const double r = ranges[i];
      part.push_back(std::isfinite(r) && r > 0 && r <= reach ? r : 0.0);  // 0 = no return
    }
    const FieldInputs values{{"scan_id", {scanId}},
                             {"fragment", {double(f)}},
                             {"fragment_count", {double(fragments)}},
                             {"first_index", {double(f * perFragment)}},
                             {"angle_min", {angleMinRad * kDegPerRad}},
                             {"angle_step", {angleStepRad * kDegPerRad}},
                             {"range", std::move(part)}};
    if (QString error = logPacket(robot, *layout, values, timeS); !error.isEmpty()) return error;
  }
  return {};
}

QString DatasetImport::flushIfFull() {
  if (batch_.rowCount() < kRowsPerInsert) return {};
  const QString error = inserter_.insert(batch_);
  batch_.clear();
  return error;
}

QString DatasetImport::finish() {
  if (QString error = inserter_.insert(batch_); !error.isEmpty()) return error;
  batch_.clear();
  if (sessionId_ && std::isfinite(first_)) return catalog_.setSessionSpan(sessionId_, first_, last_);
  return {};
}

}  // namespace cairn
