#include "center/deployment_run.h"

#include "center/secure_datagram.h"
#include "eval/map_error.h"
#include "globalmap/map_transform.h"
#include "runtime/map_frame.h"
#include "runtime/map_snapshot_format.h"
#include "slam/angle.h"
#include "slam/pose_composition.h"

#include <QCoreApplication>
#include <QDir>
#include <QEventLoop>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QProcess>
#include <QSet>
#include <QTemporaryDir>
#include <QTimer>
#include <QUdpSocket>

#include <cmath>
#include <map>
#include <memory>
#include <utility>

namespace cairn::center {

namespace {

/// One part of the deployment: its command line, its process and its log.
struct Part {
  Part(QString name_, QStringList arguments_, QString logPath_)
      : name(std::move(name_)), arguments(std::move(arguments_)), logPath(std::move(logPath_)) {}
  QString name;  ///< "center", "relay", "coordinator 2"
  QStringList arguments;
  QString logPath;
  std::unique_ptr<QProcess> process;
  int starts = 0;
  bool mustFinish = true;  ///< the relay is stopped by us, the others end by themselves
};

QJsonObject readJson(const QString &path, QString *error) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) {
    *error = QStringLiteral("cannot read %1: %2").arg(path, f.errorString());
    return {};
  }
  QJsonParseError e;
  const QJsonDocument doc = QJsonDocument::fromJson(f.readAll(), &e);
  if (!doc.isObject()) *error = QStringLiteral("%1 is not a JSON report: %2").arg(path, e.errorString());
  return doc.object();
}

QString lastLines(const QString &path, int lines) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  const QStringList all = QString::fromUtf8(f.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
  return all.mid(std::max<qsizetype>(0, all.size() - lines)).join(QLatin1Char('\n'));
}

/// What an attacker on the building's network sends the center: sealed with a guessed key as
/// a member, and sealed with the key by a member the deployment does not list. Either way
/// the payload is a map of walls far outside any building, so one accepted shows in the map.
class Attacker {
 public:
  Attacker(const DeploymentKey &key, quint16 centerPort) : realKey_(key), port_(centerPort) {
    for (std::size_t i = 0; i < guessed_.bytes.size(); ++i) guessed_.bytes[i] = uint8_t(0xA5 ^ (31 * i));
  }
  void strike() {
    send(guessed_, 1, 1000 + sent_);    // a forged coordinator 1
    send(realKey_, 200, 1000 + sent_);  // a member not in the deployment
    ++sent_;
  }
  int sent() const { return sent_; }

 private:
  void send(const DeploymentKey &key, uint8_t id, uint32_t epoch) {
    DatagramSealer sealer(key, id, epoch);
    Hello hello;
    hello.coordinatorId = id;
    hello.bootEpoch = epoch;
    LocalMapFragment fragment;
    fragment.version = 1;
    slam::SlamSnapshot::Line wall;
    wall.id = 1;
    wall.params = Eigen::Vector2d(500.0, 0.0);
    wall.covariance = Eigen::Matrix2d::Identity() * 1e-4;
    wall.segment = {Eigen::Vector2d(500.0, -5.0), Eigen::Vector2d(500.0, 5.0)};
    fragment.lines.push_back(wall);
    std::vector<uint8_t> frames;
    for (const CenterMessage &m : {CenterMessage(hello), CenterMessage(fragment)}) {
      const EncodeResult e = encodeMessage(m, id, kCenterId);
      if (e.ok()) appendFrame(frames, e.packet);
    }
    const std::vector<uint8_t> datagram = sealer.seal(frames, kCenterId, 0);
    socket_.writeDatagram(reinterpret_cast<const char *>(datagram.data()), qint64(datagram.size()), QHostAddress::LocalHost,
                          port_);
  }

  DeploymentKey realKey_, guessed_;
  quint16 port_;
  QUdpSocket socket_;
  int sent_ = 0;
};

/// The true walls (world frame) as the map error takes them.
std::vector<eval::Wall> trueWalls(const QString &wallsPath, QString *error) {
  std::vector<eval::Wall> walls;
  for (const auto &[a, b] : runtime::wallsOfLineMapFile(wallsPath)) walls.push_back({a, b});
  if (walls.empty()) *error = QStringLiteral("cannot read the true walls %1").arg(wallsPath);
  return walls;
}

/// The center's global map (map_snapshot "features" JSON, in the global frame) moved into the
/// world by the global frame's true pose.
std::optional<slam::SlamSnapshot> globalMapInWorld(const QJsonObject &centerReport, const Eigen::Vector3d &globalFrame,
                                                   QString *error) {
  const QString features = QString::fromUtf8(QJsonDocument(centerReport.value("global_map").toArray()).toJson());
  auto map = runtime::map_snapshot::featuresOf(features, error);
  if (!map) return std::nullopt;
  return globalmap::transformSnapshot(*map, globalFrame);
}

}  // namespace

QString deploymentSummary(const QJsonObject &report) {
  QString text;
  const QJsonObject g = report.value("global_map").toObject();
  for (const QJsonValue v : report.value("coordinators").toArray()) {
    const QJsonObject c = v.toObject();
    text += QString("coordinator %1: %2%3, %4 B/s to the center%5\n")
                .arg(c.value("id").toInt())
                .arg(c.value("placement").toString())
                .arg(c.contains("transform_error_m") ? QString(", frame error %1 m %2°")
                                                           .arg(c.value("transform_error_m").toDouble(), 0, 'f', 3)
                                                           .arg(c.value("transform_error_deg").toDouble(), 0, 'f', 2)
                                                     : QString())
                .arg(c.value("bytes_per_second").toDouble(), 0, 'f', 0)
                .arg(c.value("reason").toString().isEmpty() ? QString() : " (" + c.value("reason").toString() + ")");
  }
  const QJsonObject d = report.value("center").toObject().value("datagrams").toObject();
  text += QString(
              "global map: %1 lines (%2 on true walls, %3 on none), line RMSE %4 m, angle RMSE %5°, %6 duplicate pairs; "
              "walls: %7 seen by a robot, %8 mapped, %9 missed\n")
              .arg(g.value("lines").toInt())
              .arg(g.value("matched_lines").toInt())
              .arg(g.value("spurious_lines").toInt())
              .arg(g.value("line_rmse").toDouble(), 0, 'f', 3)
              .arg(g.value("angle_rmse_deg").toDouble(), 0, 'f', 2)
              .arg(g.value("duplicates").toInt())
              .arg(g.value("walls_seen").toInt())
              .arg(g.value("walls_mapped").toInt())
              .arg(g.value("missed_walls").toInt());
  if (const QJsonObject a = report.value("attack").toObject(); a.value("forged_sent").toInt() > 0)
    text += QString("attack: %1 forged and %2 stranger datagrams sent; %3 of their walls in the global map\n")
                .arg(a.value("forged_sent").toInt())
                .arg(a.value("strangers_sent").toInt())
                .arg(a.value("far_lines_in_global_map").toInt());
  text +=
      QString(
          "center: %1 datagrams accepted; refused %2 bad tag, %3 replayed, %4 stale session, %5 unknown sender, %6 too short\n")
          .arg(d.value("accepted").toInt())
          .arg(d.value("bad_tag").toInt())
          .arg(d.value("replayed").toInt())
          .arg(d.value("stale_session").toInt())
          .arg(d.value("unknown_sender").toInt())
          .arg(d.value("too_short").toInt());
  const QJsonObject u = report.value("center").toObject().value("updates").toObject();
  text += QString(
              "center: %1 global-map updates (on a worker thread), CPU per update median %2 ms, p95 %3 ms, max %4 ms; "
              "its event loop held at most %5 ms\n")
              .arg(u.value("count").toInt())
              .arg(u.value("cpu_median_ms").toDouble(), 0, 'f', 3)
              .arg(u.value("cpu_p95_ms").toDouble(), 0, 'f', 3)
              .arg(u.value("cpu_max_ms").toDouble(), 0, 'f', 3)
              .arg(u.value("longest_tick_gap_ms").toDouble(), 0, 'f', 1);
  const QJsonObject grid = report.value("center").toObject().value("global_grid").toObject();
  text += QString("center: fused grid %1 × %2 cells of %3 m, %4 m² free, %5 m² occupied; %6 rebuilds, median %7 ms\n")
              .arg(grid.value("cols").toInt())
              .arg(grid.value("rows").toInt())
              .arg(grid.value("resolution").toDouble(), 0, 'f', 2)
              .arg(grid.value("free_cells").toDouble() * std::pow(grid.value("resolution").toDouble(), 2), 0, 'f', 0)
              .arg(grid.value("occupied_cells").toDouble() * std::pow(grid.value("resolution").toDouble(), 2), 0, 'f', 0)
              .arg(grid.value("rebuilds").toInt())
              .arg(grid.value("rebuild_median_ms").toDouble(), 0, 'f', 1);
  const QJsonObject e = report.value("center").toObject().value("explore").toObject();
  if (e.value("plans").toInt() > 0) {
    const QJsonArray area = e.value("free_m2").toArray();
    text += QString("explore: %1 plans, %2 tours sent, %3 m² free at the last plan (%4 s in); %5: %6\n")
                .arg(e.value("plans").toInt())
                .arg(e.value("tours_sent").toInt())
                .arg(area.isEmpty() ? 0.0 : area.last().toArray().at(1).toDouble(), 0, 'f', 0)
                .arg(area.isEmpty() ? 0.0 : area.last().toArray().at(0).toDouble(), 0, 'f', 0)
                .arg(e.value("done").toBool()     ? QStringLiteral("done")
                     : e.value("active").toBool() ? QStringLiteral("still exploring")
                                                  : QStringLiteral("stopped"))
                .arg(e.value("reason").toString());
  }
  return text;
}

DeploymentRunResult runDeployment(const DeploymentRunOptions &options) {
  DeploymentRunResult result;
  const Deployment &d = options.deployment;
  auto fail = [&result](const QString &why) {
    result.ok = false;
    result.error = why;
    return result;
  };
  const double duration = options.duration > 0 ? options.duration : d.duration;
  const QString executable = options.executable.isEmpty() ? QCoreApplication::applicationFilePath() : options.executable;
  QTemporaryDir temporary;
  QString work = options.workDirectory;
  if (work.isEmpty()) {
    if (!temporary.isValid()) return fail(QStringLiteral("cannot make a work folder: %1").arg(temporary.errorString()));
    work = temporary.path();
  } else if (!QDir().mkpath(work)) {
    return fail(QStringLiteral("cannot make the work folder %1").arg(work));
  }
  const QDir dir(work);

  QString keyPath = d.keyPath;
  if (keyPath.isEmpty()) {
    keyPath = dir.absoluteFilePath(QStringLiteral("deployment.key"));
    if (!QFileInfo::exists(keyPath))
      if (const QString why = generateKeyFile(keyPath); !why.isEmpty()) return fail(why);
  }

  // The coordinators talk to the center directly, or to the relay in front of it.
  const quint16 centerPort = options.centerPort ? options.centerPort : d.centerPort;
  const quint16 coordinatorsTo = options.relay.any() ? quint16(centerPort + 1) : centerPort;
  std::vector<Part> parts;
  auto logOf = [&dir](const QString &stem) { return dir.absoluteFilePath(stem + QStringLiteral(".log")); };
  const QString centerReport = dir.absoluteFilePath(QStringLiteral("center.json"));
  // The center outlives the coordinators by a few seconds, to take their last maps.
  const double centerSeconds = duration + 20.0;
  {
    Part center(QStringLiteral("center"),
                QStringList{QStringLiteral("center"), QStringLiteral("--deployment"), d.path, QStringLiteral("--key"), keyPath,
                            QStringLiteral("--duration"), QString::number(centerSeconds), QStringLiteral("--report"),
                            centerReport, QStringLiteral("--port"), QString::number(centerPort)},
                logOf(QStringLiteral("center")));
    if (options.exploreAt >= 0) center.arguments << QStringLiteral("--explore-at") << QString::number(options.exploreAt);
    center.arguments << QStringLiteral("--db")
                     << (options.databaseUri.isEmpty() ? dir.absoluteFilePath(QStringLiteral("center.db")) : options.databaseUri);
    parts.push_back(std::move(center));
  }
  if (options.relay.any()) {
    const RelayFaults &f = options.relay;
    parts.emplace_back(
        QStringLiteral("relay"),
        QStringList{QStringLiteral("relay"), QStringLiteral("--listen"), QString::number(coordinatorsTo), QStringLiteral("--to"),
                    QStringLiteral("127.0.0.1:%1").arg(centerPort), QStringLiteral("--loss"), QString::number(f.loss),
                    QStringLiteral("--duplicate"), QString::number(f.duplicate), QStringLiteral("--reorder"),
                    QString::number(f.reorder), QStringLiteral("--corrupt"), QString::number(f.corrupt),
                    QStringLiteral("--replay"), QString::number(f.replay), QStringLiteral("--seed"), QString::number(f.seed)},
        logOf(QStringLiteral("relay")));
    parts.back().mustFinish = false;
  }
  for (const auto &c : d.coordinators) {
    const QString stem = QStringLiteral("coordinator-%1").arg(c.id);
    Part part(
        QStringLiteral("coordinator %1").arg(c.id),
        QStringList{QStringLiteral("run"), QStringLiteral("--scenario"), c.scenarioPath, QStringLiteral("--duration"),
                    QString::number(duration), QStringLiteral("--report"), dir.absoluteFilePath(stem + QStringLiteral(".json")),
                    QStringLiteral("--center"), QStringLiteral("udp:127.0.0.1:%1").arg(coordinatorsTo),
                    QStringLiteral("--coordinator"), QString::number(c.id), QStringLiteral("--key"), keyPath,
                    QStringLiteral("--db"),
                    options.databaseUri.isEmpty() ? dir.absoluteFilePath(stem + QStringLiteral(".db")) : options.databaseUri,
                    QStringLiteral("--seed-offset"), QString::number(options.seedOffset)},
        logOf(stem));
    parts.push_back(std::move(part));
  }

  QEventLoop loop;
  QString failure;
  auto start = [&](Part &p) {
    p.process = std::make_unique<QProcess>();
    p.process->setProcessChannelMode(QProcess::MergedChannels);
    p.process->setStandardOutputFile(p.logPath, p.starts == 0 ? QIODevice::Truncate : QIODevice::Append);
    ++p.starts;
    p.process->start(executable, p.arguments);
    if (!p.process->waitForStarted(10000)) failure = QStringLiteral("%1 did not start: %2").arg(p.name, p.process->errorString());
  };
  auto running = [&parts] {
    int n = 0;
    for (const Part &p : parts)
      if (p.mustFinish && p.process && p.process->state() != QProcess::NotRunning) ++n;
    return n;
  };
  for (Part &p : parts) {
    start(p);
    if (!failure.isEmpty()) return fail(failure);
  }
  auto partNamed = [&parts](const QString &name) -> Part * {
    for (Part &p : parts)
      if (p.name == name) return &p;
    return nullptr;
  };
  // A killed part is started again with the same command line, as an operator restarts it.
  auto restartLater = [&](const QString &name, double at) {
    QTimer::singleShot(int(at * 1000), &loop, [&, name] {
      Part *p = partNamed(name);
      if (!p || !p->process) return;
      p->process->kill();
      p->process->waitForFinished(5000);
      QTimer::singleShot(2000, &loop, [&, name] {
        if (Part *again = partNamed(name)) start(*again);
      });
    });
  };
  if (options.restartCenterAt > 0) restartLater(QStringLiteral("center"), options.restartCenterAt);
  std::unique_ptr<Attacker> attacker;
  QTimer attacks;
  if (options.attack) {
    const KeyLoadResult key = loadKeyFile(keyPath);
    if (!key.ok()) return fail(key.error);
    attacker = std::make_unique<Attacker>(*key.key, centerPort);
    QObject::connect(&attacks, &QTimer::timeout, &loop, [&] { attacker->strike(); });
    attacks.start(1000);
  }
  if (options.restartCoordinator > 0)
    restartLater(QStringLiteral("coordinator %1").arg(options.restartCoordinator), options.restartCoordinatorAt);

  QTimer poll;
  poll.setInterval(200);
  QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
    if (running() == 0 || !failure.isEmpty()) loop.quit();
  });
  poll.start();
  // Generous: every part ends by itself; this only catches a hung one.
  QTimer::singleShot(int((centerSeconds + duration + 120.0) * 1000), &loop, [&] {
    failure = QStringLiteral("the deployment did not end within its time");
    loop.quit();
  });
  loop.exec();
  for (Part &p : parts)
    if (p.process && p.process->state() != QProcess::NotRunning) {
      p.process->terminate();
      if (!p.process->waitForFinished(5000)) p.process->kill();
      p.process->waitForFinished(2000);
    }
  if (!failure.isEmpty()) return fail(failure);
  for (const Part &p : parts)
    if (p.mustFinish && (p.process->exitStatus() != QProcess::NormalExit || p.process->exitCode() != 0))
      return fail(QStringLiteral("%1 failed (exit %2); the end of its log %3:\n%4")
                      .arg(p.name)
                      .arg(p.process->exitCode())
                      .arg(p.logPath, lastLines(p.logPath, 8)));

  // The figures.
  QString error;
  QJsonObject relayCounts;  // the relay prints its counts as its last line when stopped
  if (options.relay.any())
    relayCounts = QJsonDocument::fromJson(lastLines(dir.absoluteFilePath(QStringLiteral("relay.log")), 1).toUtf8()).object();
  const QJsonObject center = readJson(centerReport, &error);
  if (!error.isEmpty()) return fail(error);
  std::vector<eval::Wall> walls = trueWalls(d.wallsPath(), &error);
  if (!error.isEmpty()) return fail(error);
  std::vector<bool> seen(walls.size(), false);
  QJsonArray coordinatorReports;
  for (const auto &c : d.coordinators) {
    const QJsonObject r = readJson(dir.absoluteFilePath(QStringLiteral("coordinator-%1.json").arg(c.id)), &error);
    if (!error.isEmpty()) return fail(error);
    for (const QJsonValue w : r.value("map").toObject().value("seen_walls").toArray())
      if (w.toInt() >= 0 && std::size_t(w.toInt()) < seen.size()) seen[std::size_t(w.toInt())] = true;
    QJsonObject summary{{"id", c.id},
                        {"scenario", c.scenarioPath},
                        {"robots", r.value("robots")},
                        {"local_map", r.value("map").toObject().value("line_rmse")}};
    coordinatorReports.append(summary);
  }
  // The global frame: the deployment's world with known frames, else the reference coordinator's.
  const int reference = center.value("reference").toInt();
  Eigen::Vector3d globalFrame = Eigen::Vector3d::Zero();
  if (!d.framesKnown) {
    const DeploymentCoordinator *ref = d.coordinator(reference);
    if (!ref) return fail(QStringLiteral("the center names no reference coordinator in %1").arg(centerReport));
    globalFrame = ref->frame;
  }
  const auto global = globalMapInWorld(center, globalFrame, &error);
  if (!global) return fail(QStringLiteral("%1: global_map: %2").arg(centerReport, error));
  const eval::MapFigures figures = eval::evaluateMap(*global, walls, seen, {});
  // The attacker's walls lie 500 m out; no building of a deployment reaches that far.
  int farLines = 0;
  for (const auto &l : global->lines) farLines += l.segment.a.norm() > 400.0 || l.segment.b.norm() > 400.0;

  QJsonArray frames;
  for (const QJsonValue v : center.value("coordinators").toArray()) {
    QJsonObject o = v.toObject();
    const DeploymentCoordinator *c = d.coordinator(o.value("id").toInt());
    const QJsonArray t = o.value("transform").toArray();
    if (c && t.size() == 3) {
      const Eigen::Vector3d truth = slam::relativePose(globalFrame, c->frame);
      const Eigen::Vector3d found(t[0].toDouble(), t[1].toDouble(), t[2].toDouble());
      o.insert("transform_error_m", (found.head<2>() - truth.head<2>()).norm());
      o.insert("transform_error_deg", std::abs(slam::normaliseAngle(found.z() - truth.z())) * 180.0 / M_PI);
    }
    frames.append(o);
  }
  result.report = QJsonObject{
      {"deployment", d.name},
      {"frames", d.framesKnown ? "known" : "unknown"},
      {"duration", duration},
      {"relay", QJsonObject{{"loss", options.relay.loss},
                            {"duplicate", options.relay.duplicate},
                            {"reorder", options.relay.reorder},
                            {"corrupt", options.relay.corrupt},
                            {"replay", options.relay.replay},
                            {"counts", relayCounts}}},
      {"global_map",
       QJsonObject{{"lines", figures.lines},
                   {"matched_lines", figures.matchedLines},
                   {"spurious_lines", figures.spuriousLines},
                   {"line_rmse", figures.lineRmse},
                   {"angle_rmse_deg", figures.angleRmseDeg},
                   {"duplicates", figures.duplicates},
                   {"walls_seen", figures.wallsSeen},
                   {"walls_mapped", figures.wallsMapped},
                   {"missed_walls", figures.missedWalls},
                   {"seen_share_mapped", figures.wallsSeen > 0 ? double(figures.wallsMapped) / figures.wallsSeen : 0.0}}},
      {"center", center},
      {"coordinators", frames},
      {"coordinator_runs", coordinatorReports},
      {"attack", QJsonObject{{"forged_sent", attacker ? attacker->sent() : 0},
                             {"strangers_sent", attacker ? attacker->sent() : 0},
                             {"far_lines_in_global_map", farLines}}},
      {"work_directory", options.workDirectory.isEmpty() ? QJsonValue() : QJsonValue(work)}};
  result.ok = true;
  return result;
}

}  // namespace cairn::center
