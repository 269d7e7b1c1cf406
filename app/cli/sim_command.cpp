// `cairn sim --gamebots PORT --world FILE [--landmarks FILE] [--robots FILE]`: the built-in simulator served
// over TCP in USARSim's Gamebots protocol (core/sim/gamebots_server.h), so Cairn's
// usarsim link — or any USARSim client — can spawn and drive robots without Unreal.
#include "cli/subcommands.h"

#include "sim/gamebots_server.h"

#include <QCoreApplication>
#include <QTextStream>
#include <QTimer>

#include <csignal>

namespace cairn::cli {

namespace {

QTextStream &err() {
  static QTextStream s(stderr);
  return s;
}

void printUsage() {
  err() << "usage: cairn sim --gamebots PORT --world FILE [--landmarks FILE] [--robots FILE] [--speed X] [--seed N]\n"
           "                 [--duration S]\n"
           "  --gamebots PORT  serve the Gamebots (USARSim) protocol on this TCP port\n"
           "  --world FILE     world: MAPINFO/LINEMAP .xml, map_server .yaml or a floor plan image\n"
           "  --landmarks FILE RFID tags in the world, one \"ID X Y\" a line (e.g. resources/maps/office_landmarks.txt);\n"
           "                   robots with an RFID sensor send SEN {Type RFIDTag} for those in reach\n"
           "  --robots FILE    robot classes INIT may spawn (JSON, e.g. resources/sim/gamebots-robots.json);\n"
           "                   default: USARBot.P2AT with laser, odometry, encoders, sonar, touch, GPS, RFID\n"
           "  --speed X        simulated seconds per wall second (default 1)\n"
           "  --seed N         noise seed (default 1)\n"
           "  --duration S     stop after S wall seconds (default: run until interrupted)\n";
  err().flush();
}

int fail(const QString &message, int code) {
  err() << "cairn sim: " << message << "\n";
  err().flush();
  return code;
}

// Only a flag in the handler (nothing else is async-signal-safe); a timer polls it.
volatile std::sig_atomic_t stopRequested = 0;
void requestStop(int) { stopRequested = 1; }

}  // namespace

int runSimCommand(const QStringList &args) {
  QString worldPath, robotsPath, landmarksPath;
  gamebots::ServerOptions options;
  bool havePort = false;
  double duration = 0;
  for (qsizetype i = 0; i < args.size(); ++i) {
    const QString &a = args[i];
    auto value = [&](QString *out) { return takeOptionValue(args, i, *out); };
    QString v;
    bool ok = true;
    if (a == "--help" || a == "-h") {
      printUsage();
      return 0;
    } else if (a == "--gamebots") {
      if (!value(&v)) return fail("--gamebots needs a port", 2);
      const uint port = v.toUInt(&ok);
      if (!ok || port > 65535) return fail("--gamebots: '" + v + "' is not a TCP port (0-65535)", 2);
      options.port = static_cast<quint16>(port);
      havePort = true;
    } else if (a == "--world") {
      if (!value(&worldPath)) return fail("--world needs a file", 2);
    } else if (a == "--landmarks") {
      if (!value(&landmarksPath)) return fail("--landmarks needs a file", 2);
    } else if (a == "--robots") {
      if (!value(&robotsPath)) return fail("--robots needs a file", 2);
    } else if (a == "--speed") {
      if (!value(&v)) return fail("--speed needs a number", 2);
      options.speed = v.toDouble(&ok);
      if (!ok || !(options.speed > 0) || options.speed > 1000) return fail("--speed: '" + v + "' must be above 0 and at most 1000", 2);
    } else if (a == "--seed") {
      if (!value(&v)) return fail("--seed needs a number", 2);
      options.seed = v.toULongLong(&ok);
      if (!ok) return fail("--seed: '" + v + "' is not a whole number", 2);
    } else if (a == "--duration") {
      if (!value(&v)) return fail("--duration needs seconds", 2);
      duration = v.toDouble(&ok);
      if (!ok || duration < 0) return fail("--duration: '" + v + "' is not a number of seconds", 2);
    } else {
      printUsage();
      return fail("unknown argument '" + a + "'", 2);
    }
  }
  if (!havePort) {
    printUsage();
    return fail("--gamebots PORT is required", 2);
  }
  if (worldPath.isEmpty()) {
    printUsage();
    return fail("--world FILE is required", 2);
  }
  auto world = sim::World::load(worldPath.toStdString());
  if (!world) return fail(QString::fromStdString(world.error()), 1);
  if (!landmarksPath.isEmpty()) {
    const auto tags = sim::World::loadLandmarks(landmarksPath.toStdString());
    if (!tags) return fail(QString::fromStdString(tags.error()), 1);
    for (const sim::Landmark &l : tags.value()) world.value().addLandmark(l);
  }
  std::vector<gamebots::RobotClass> classes = gamebots::defaultRobotClasses();
  if (!robotsPath.isEmpty()) {
    QString error;
    auto loaded = gamebots::loadRobotClasses(robotsPath, &error);
    if (!loaded) return fail(error, 1);
    classes = std::move(*loaded);
  }
  gamebots::Server server(std::move(world).value(), std::move(classes), options);
  QString error;
  if (!server.listen(&error)) return fail(error, 1);
  std::signal(SIGINT, requestStop);
  std::signal(SIGTERM, requestStop);
  QTimer stopPoll;
  QObject::connect(&stopPoll, &QTimer::timeout, qApp, [] {
    if (stopRequested) QCoreApplication::quit();
  });
  stopPoll.start(200);
  if (duration > 0) QTimer::singleShot(static_cast<int>(duration * 1000), qApp, &QCoreApplication::quit);
  QCoreApplication::exec();
  return 0;
}

}  // namespace cairn::cli
