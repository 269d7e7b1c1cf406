// `cairn sim --gamebots PORT --world FILE [--landmarks FILE] [--robots FILE]`: the built-in simulator served
// over TCP in USARSim's Gamebots protocol (core/gamebots/server.h), so Cairn's
// usarsim link — or any USARSim client — can spawn and drive robots without Unreal.
#include "cli/option_parser.h"
#include "cli/stop_signals.h"
#include "cli/subcommands.h"

#include "gamebots/server.h"

#include <QCoreApplication>
#include <QTextStream>
#include <QTimer>

#include <optional>

namespace cairn::cli {

namespace {

int fail(const QString &message, int code) {
  err() << "cairn sim: " << message << "\n";
  err().flush();
  return code;
}

const CommandSpec &simSpec() {
  static const CommandSpec spec{
      "sim",
      "--gamebots PORT --world FILE [--landmarks FILE] [--robots FILE] [--speed X] [--seed N] [--duration S]",
      "",
      {{"gamebots", "PORT", "serve the Gamebots (USARSim) protocol on this TCP port"},
       {"world", "FILE", "world: MAPINFO/LINEMAP .xml, map_server .yaml or a floor plan image"},
       {"landmarks", "FILE",
        "RFID tags in the world, one \"ID X Y\" a line (e.g. resources/maps/office_landmarks.txt);\n"
        "robots with an RFID sensor send SEN {Type RFIDTag} for those in reach"},
       {"robots", "FILE",
        "robot classes INIT may spawn (JSON, e.g. resources/sim/gamebots-robots.json);\n"
        "default: USARBot.P2AT with laser, odometry, encoders, sonar, touch, GPS, RFID"},
       {"speed", "X", "simulated seconds per wall second (default 1)"},
       {"seed", "N", "noise seed (default 1)"},
       {"duration", "S", "stop after S wall seconds (default: run until interrupted)"}},
      {}};
  return spec;
}

/// The server options from the parsed arguments; an exit code on bad usage.
std::optional<int> serverOptions(const OptionParser &parser, gamebots::ServerOptions &options, double &duration) {
  bool ok = true;
  if (const QString v = parser.value("gamebots"); parser.isSet("gamebots")) {
    const uint port = v.toUInt(&ok);
    if (!ok || port > 65535) return parser.usageError("--gamebots: '" + v + "' is not a TCP port (0-65535)");
    options.port = static_cast<quint16>(port);
  }
  if (const QString v = parser.value("speed"); parser.isSet("speed")) {
    options.speed = v.toDouble(&ok);
    if (!ok || !(options.speed > 0) || options.speed > 1000)
      return parser.usageError("--speed: '" + v + "' must be above 0 and at most 1000");
  }
  if (const QString v = parser.value("seed"); parser.isSet("seed")) {
    options.seed = v.toULongLong(&ok);
    if (!ok) return parser.usageError("--seed: '" + v + "' is not a whole number");
  }
  if (const QString v = parser.value("duration"); parser.isSet("duration")) {
    duration = v.toDouble(&ok);
    if (!ok || duration < 0) return parser.usageError("--duration: '" + v + "' is not a number of seconds");
  }
  return parser.require({"gamebots", "world"});
}

}  // namespace

int runSimCommand(const QStringList &args) {
  OptionParser parser(simSpec());
  if (const auto exit = parser.parse(args)) return *exit;
  gamebots::ServerOptions options;
  double duration = 0;
  if (const auto exit = serverOptions(parser, options, duration)) return *exit;
  const QString worldPath = parser.value("world"), robotsPath = parser.value("robots"), landmarksPath = parser.value("landmarks");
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
  quitOnStopSignals();
  if (duration > 0) QTimer::singleShot(static_cast<int>(duration * 1000), qApp, &QCoreApplication::quit);
  QCoreApplication::exec();
  return 0;
}

}  // namespace cairn::cli
