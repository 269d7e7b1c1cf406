// `cairn center --deployment FILE`: the control center without a window, for a server
// machine: takes the deployment's coordinators in over UDP, fuses their local maps into the
// global map, and at the end (--duration, SIGINT or SIGTERM) writes its figures.
#include "cli/option_parser.h"
#include "cli/stop_signals.h"
#include "cli/subcommands.h"

#include "center/center_recording.h"
#include "center/control_center.h"
#include "center/deployment.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QFile>
#include <QJsonDocument>
#include <QSaveFile>
#include <QTimer>

namespace cairn::cli {

namespace {

const CommandSpec &centerSpec() {
  static const CommandSpec spec{
      "center",
      "--deployment FILE|NAME [--key FILE] [--port PORT] [--duration S] [--report FILE.json] [--db URI]\n"
      "                 [--map-interval S] [--explore-at S]",
      "",
      {{"deployment", "FILE|NAME",
        "the deployment (resources/deployments/*.json, or the name of a shipped one:\n"
        "building-3, building-3-unknown): its coordinators, their scenarios, known or unknown frames"},
       {"key", "FILE",
        "the deployment's shared secret (64 hex digits, mode 0600; `cairn key FILE` makes one);\n"
        "default: the deployment's center.key"},
       {"port", "PORT", "UDP port to listen on (default: the deployment's center.port)"},
       {"duration", "S", "stop after S seconds (default: run until interrupted)"},
       {"db", "URI",
        "the central database (FILE, sqlite:FILE or postgresql://…): the center's session with the\n"
        "global map, the coordinators' placements and the missions in map_snapshots (default: none)"},
       {"map-interval", "S", "record the global map every S seconds (default 10; 0: only at the end)"},
       {"explore-at", "S",
        "S seconds in, explore the fused grid with every robot of every placed coordinator (as the\n"
        "window's Explore button): tours to frontiers until none reachable is left"},
       {"report", "FILE",
        "JSON at the end: every coordinator (joined, restarts, map version, placement, transform,\n"
        "reason), every pair of maps tried, the global map, datagrams refused by reason, update CPU time"}},
      {}};
  return spec;
}

bool writeJson(const QString &path, const QJsonObject &o, QString *error) {
  QSaveFile f(path);
  if (!f.open(QIODevice::WriteOnly) || f.write(QJsonDocument(o).toJson()) < 0 || !f.commit()) {
    *error = QStringLiteral("cannot write %1: %2").arg(path, f.errorString());
    return false;
  }
  return true;
}

}  // namespace

int runCenterCommand(const QStringList &args) {
  OptionParser parser(centerSpec());
  if (const auto exit = parser.parse(args)) return *exit;
  if (const auto exit = parser.require({"deployment"})) return *exit;
  QString error;
  const auto deployment = center::loadDeployment(center::resolveDeploymentPath(parser.value("deployment")), &error);
  if (!deployment) return parser.failure(error);
  const QString keyPath = parser.isSet("key") ? parser.value("key") : deployment->keyPath;
  if (keyPath.isEmpty()) return parser.usageError("--key: the deployment names no key file, so one is needed");
  const center::KeyLoadResult key = center::loadKeyFile(keyPath);
  if (!key.ok()) return parser.failure(key.error);
  center::ControlCenterOptions options;
  options.deployment = *deployment;
  options.key = *key.key;
  if (parser.isSet("port")) {
    bool ok = false;
    const uint port = parser.value("port").toUInt(&ok);
    if (!ok || port == 0 || port > 65535) return parser.usageError("--port: '" + parser.value("port") + "' is not a UDP port");
    options.port = quint16(port);
  }
  double duration = 0;
  if (parser.isSet("duration")) {
    bool ok = false;
    duration = parser.value("duration").toDouble(&ok);
    if (!ok || !(duration > 0)) return parser.usageError("--duration needs a positive number of seconds");
  }
  double mapInterval = 10.0;
  if (parser.isSet("map-interval")) {
    bool ok = false;
    mapInterval = parser.value("map-interval").toDouble(&ok);
    if (!ok || mapInterval < 0) return parser.usageError("--map-interval needs a number of seconds, 0 or more");
  }
  double exploreAt = -1.0;
  if (parser.isSet("explore-at")) {
    bool ok = false;
    exploreAt = parser.value("explore-at").toDouble(&ok);
    if (!ok || exploreAt < 0) return parser.usageError("--explore-at needs a number of seconds, 0 or more");
  }
  const QString reportPath = parser.value("report");

  center::ControlCenter center(options);
  if (QString why = center.start(); !why.isEmpty()) return parser.failure(why);
  err() << "cairn center: " << deployment->name << ": " << deployment->coordinators.size() << " coordinators, frames "
        << (deployment->framesKnown ? "known" : "unknown") << ", UDP port " << center.port() << "\n";
  err().flush();
  center::CenterRecording recording;
  QTimer recordTimer;
  auto epochNow = [] { return QDateTime::currentMSecsSinceEpoch() / 1000.0; };
  if (parser.isSet("db")) {
    if (QString why = recording.begin(parser.value("db"), "center " + deployment->name); !why.isEmpty())
      return parser.failure(why);
    if (mapInterval > 0) {
      QObject::connect(&recordTimer, &QTimer::timeout, [&] { recording.record(center, epochNow()); });
      recordTimer.start(int(mapInterval * 1000));
    }
  }
  if (exploreAt >= 0)
    QTimer::singleShot(int(exploreAt * 1000), &center, [&center] {
      if (const QString why = center.startExplore({}, std::nullopt); !why.isEmpty())
        err() << "cairn center: explore: " << why << "\n";
    });
  quitOnStopSignals();
  if (duration > 0) QTimer::singleShot(int(duration * 1000), qApp, &QCoreApplication::quit);
  QCoreApplication::exec();
  center.updateGlobalMap();
  recording.record(center, epochNow());
  recording.end();

  const QJsonObject report = center.report();
  for (const auto &[id, c] : center.coordinators()) {
    const auto p = center.globalMap().placement(id);
    out() << QString("coordinator %1: %2, map version %3 (%4 lines), %5%6\n")
                 .arg(id)
                 .arg(c.joined ? QStringLiteral("joined") : QStringLiteral("never joined"))
                 .arg(c.receiver.version())
                 .arg(c.receiver.map().lines.size())
                 .arg(QString::fromLatin1(globalmap::placementName(p.kind)))
                 .arg(p.reason.empty() ? QString() : QStringLiteral(": ") + QString::fromStdString(p.reason));
  }
  const auto &d = center.datagramCounters();
  out() << QString(
               "global map: %1 lines; datagrams %2 accepted, refused: %3 bad tag, %4 replayed, %5 stale session, %6 unknown "
               "sender, %7 too short\n")
               .arg(center.globalMap().fused().lines.size())
               .arg(d.accepted)
               .arg(d.badTag)
               .arg(d.replayed)
               .arg(d.staleSession)
               .arg(d.unknownSender)
               .arg(d.tooShort);
  out().flush();
  if (!reportPath.isEmpty() && !writeJson(reportPath, report, &error)) return parser.failure(error);
  return 0;
}

int runKeyCommand(const QStringList &args) {
  static const CommandSpec spec{"key", "FILE", "", {}, {{"FILE", "where to write the new key (never overwritten)"}}};
  OptionParser parser(spec);
  if (const auto exit = parser.parse(args)) return *exit;
  if (parser.positionals().size() != 1) return parser.usageError("needs one FILE");
  if (const QString error = center::generateKeyFile(parser.positionals().front()); !error.isEmpty()) return parser.failure(error);
  out() << "cairn key: a new deployment key in " << parser.positionals().front()
        << " (mode 0600); copy it to the center and every coordinator\n";
  out().flush();
  return 0;
}

}  // namespace cairn::cli
