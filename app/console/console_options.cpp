#include "console/console_options.h"

#include "links/link.h"
#include "store/store_settings.h"

namespace cairn::console {

QString consoleOptionsHelp() {
  return QStringLiteral(
             "\nwindow options:\n"
             "  --no-sim              do not start the built-in simulated team\n"
             "  --scenario FILE|NAME  the simulated team's scenario (default thesis-office: two robots\n"
             "                        driving their tours in the office world; see resources/scenarios)\n"
             "  --sim-robots N        instead of a scenario, N plain robots in cairn-robot's room, ids 1..N\n"
             "                        (at most %1)\n"
             "  --db URI              record the session into this database: FILE, sqlite:FILE or\n"
             "                        postgresql://USER[:PASSWORD]@HOST[:PORT]/DATABASE (default: cairn.db\n"
             "                        in the application data folder)\n"
             "  --no-db               do not record\n"
             "  --localize-against LINES.xml\n"
             "                        localization mode: the line map (SPEC §6 XML) is fixed, scans\n"
             "                        correct the robots' poses only\n"
             "  --link URI            also open this link; repeatable. URI is serial:/dev/ttyUSB0@57600,\n"
             "                        udp:LOCALPORT, udp:LOCALPORT>HOST:PORT, tcp:HOST:PORT or\n"
             "                        replay:DBFILE[#SESSION][@SPEED] (a recorded session; SPEED 4x, max)\n"
             "  --center FILE|NAME    open the control-center window for this deployment instead\n"
             "                        (resources/deployments, e.g. building-3 or building-3-unknown): the global\n"
             "                        map, every coordinator and its robots, map fusion per pair, tours and stops\n"
             "  --center udp:HOST:PORT --coordinator N\n"
             "                        report to a control center as coordinator N: the robots' poses and the\n"
             "                        local map go to it, its tours and stops are carried out (needs --key)\n"
             "  --key FILE            with --center: the deployment's shared secret (default: its center.key)\n"
             "  --port PORT           with --center: the UDP port to listen on (default: the deployment's)\n"
             "  --explore-at S        with --center: press Explore S seconds in (every robot explores the fused grid)\n"
             "  --screenshot FILE     save a PNG of the window just before --quit-after ends it\n"
             "  --quit-after SECONDS  close the window after SECONDS (for demos and documentation)\n"
             "  --tab NAME            show this tab first: sensors, waypoints, settings, fleet, packets,\n"
             "                        links, fusion, map, 3d or editor\n"
             "  --motion wheels|fused|calibrated\n"
             "                        SLAM's motion input: the robots' wheel dead reckoning (default), the\n"
             "                        pose-fusion filter over wheels, gyro, compass and vision for robots\n"
             "                        with an IMU, or its calibrated odometry (sensor errors taken out, no\n"
             "                        heading jumps). The Pose Fusion tab shows the filter either way\n"
             "  --view-session ID[@FRACTION]\n"
             "                        the 3D tab shows recorded session ID of the --db database (its estimated\n"
             "                        trajectories, scans and map) up to FRACTION of its length (0-1, default 1)\n"
             "\nThe simulated robots are `cairn-robot` programs found next to `cairn` or at\n"
             "$CAIRN_ROBOT_BIN; their EEPROM files live in the application data folder under sim/.\n")
      .arg(kMaxSimulatedRobots);
}

namespace {
// QApplication's own options: single dash. They are parsed before the QApplication exists
// (so --help and mistakes need no display) and left for Qt to take.
bool isQtOption(const QString &arg) {
  return arg.startsWith(QLatin1Char('-')) && !arg.startsWith(QLatin1String("--")) && arg != QLatin1String("-h");
}
bool qtOptionTakesValue(const QString &arg) {
  static const QStringList withValue{QStringLiteral("-platform"),        QStringLiteral("-platformpluginpath"),
                                     QStringLiteral("-platformtheme"),   QStringLiteral("-plugin"),
                                     QStringLiteral("-qmljsdebugger"),   QStringLiteral("-style"),
                                     QStringLiteral("-stylesheet"),      QStringLiteral("-session"),
                                     QStringLiteral("-display"),         QStringLiteral("-geometry"),
                                     QStringLiteral("-title"),           QStringLiteral("-name"),
                                     QStringLiteral("-qwindowgeometry"), QStringLiteral("-qwindowtitle"),
                                     QStringLiteral("-qwindowicon")};
  return withValue.contains(arg);
}
}  // namespace

ConsoleOptionsParse parseConsoleOptions(const QStringList &arguments) {
  ConsoleOptionsParse result;
  ConsoleOptions &o = result.options;
  o.record = true;
  bool plainRobots = false;  // --sim-robots: no scenario
  auto valueOf = [&](qsizetype &i, const QString &option) -> std::optional<QString> {
    if (i + 1 >= arguments.size()) {
      result.error = QStringLiteral("%1 needs a value").arg(option);
      return std::nullopt;
    }
    return arguments[++i];
  };
  for (qsizetype i = 0; i < arguments.size() && result.ok(); ++i) {
    QString arg = arguments[i];
    QString inlineValue;
    bool hasInline = false;
    if (arg.startsWith(QLatin1String("--")) && arg.contains(QLatin1Char('='))) {  // --link=URI
      inlineValue = arg.mid(arg.indexOf(QLatin1Char('=')) + 1);
      arg = arg.left(arg.indexOf(QLatin1Char('=')));
      hasInline = true;
    }
    auto value = [&]() -> std::optional<QString> { return hasInline ? std::optional<QString>(inlineValue) : valueOf(i, arg); };
    if (isQtOption(arg)) {
      if (qtOptionTakesValue(arg) && !arg.contains(QLatin1Char('='))) ++i;
    } else if (arg == QLatin1String("--help") || arg == QLatin1String("-h")) {
      result.helpRequested = true;
    } else if (arg == QLatin1String("--no-sim")) {
      o.simulate = false;
    } else if (arg == QLatin1String("--sim-robots")) {
      const auto v = value();
      if (!v) break;
      bool ok = false;
      const int n = v->toInt(&ok);
      if (!ok || n < 0 || n > kMaxSimulatedRobots)
        result.error = QStringLiteral("--sim-robots: '%1' is not a number from 0 to %2").arg(*v).arg(kMaxSimulatedRobots);
      o.simulatedRobots = n;
      plainRobots = true;
    } else if (arg == QLatin1String("--scenario")) {
      const auto v = value();
      if (!v) break;
      if (v->isEmpty()) result.error = QStringLiteral("--scenario needs a file or the name of a shipped scenario");
      o.scenario = *v;
    } else if (arg == QLatin1String("--db")) {
      const auto v = value();
      if (!v) break;
      QString why;
      if (!StoreSettings::fromUri(*v, &why)) result.error = QStringLiteral("--db: ") + why;
      o.databaseUri = *v;
      o.record = true;
    } else if (arg == QLatin1String("--localize-against")) {
      const auto v = value();
      if (!v) break;
      if (v->isEmpty()) result.error = QStringLiteral("--localize-against needs a line-map XML file");
      o.localizeAgainst = *v;
    } else if (arg == QLatin1String("--no-db")) {
      o.record = false;
    } else if (arg == QLatin1String("--link")) {
      const auto v = value();
      if (!v) break;
      QString why;
      if (!LinkSettings::fromUri(*v, &why)) result.error = why;
      o.linkUris << *v;
    } else if (arg == QLatin1String("--center")) {
      const auto v = value();
      if (!v) break;
      if (v->isEmpty()) result.error = QStringLiteral("--center needs a deployment file or the name of a shipped one");
      // udp:HOST:PORT: this console reports to a center; anything else names a deployment.
      (v->startsWith(QLatin1String("udp:")) ? o.reportTo : o.centerDeployment) = *v;
    } else if (arg == QLatin1String("--coordinator")) {
      const auto v = value();
      if (!v) break;
      bool ok = false;
      o.coordinatorId = v->toInt(&ok);
      if (!ok || o.coordinatorId < 1 || o.coordinatorId > 249)
        result.error = QStringLiteral("--coordinator: '%1' is not a coordinator ID 1-249").arg(*v);
    } else if (arg == QLatin1String("--key")) {
      const auto v = value();
      if (!v) break;
      if (v->isEmpty()) result.error = QStringLiteral("--key needs a key file");
      o.centerKey = *v;
    } else if (arg == QLatin1String("--port")) {
      const auto v = value();
      if (!v) break;
      bool ok = false;
      const uint port = v->toUInt(&ok);
      if (!ok || port == 0 || port > 65535) result.error = QStringLiteral("--port: '%1' is not a UDP port").arg(*v);
      o.centerPort = quint16(port);
    } else if (arg == QLatin1String("--explore-at")) {
      const auto v = value();
      if (!v) break;
      bool ok = false;
      o.exploreAt = v->toDouble(&ok);
      if (!ok || o.exploreAt < 0)
        result.error = QStringLiteral("--explore-at: '%1' is not a number of seconds, 0 or more").arg(*v);
    } else if (arg == QLatin1String("--screenshot")) {
      const auto v = value();
      if (!v) break;
      o.screenshotPath = *v;
    } else if (arg == QLatin1String("--quit-after")) {
      const auto v = value();
      if (!v) break;
      bool ok = false;
      o.quitAfterSeconds = v->toDouble(&ok);
      if (!ok || o.quitAfterSeconds <= 0)
        result.error = QStringLiteral("--quit-after: '%1' is not a positive number of seconds").arg(*v);
    } else if (arg == QLatin1String("--tab")) {
      const auto v = value();
      if (!v) break;
      if (!QStringList{QStringLiteral("sensors"), QStringLiteral("waypoints"), QStringLiteral("packets"),
                       QStringLiteral("settings"), QStringLiteral("fleet"), QStringLiteral("links"), QStringLiteral("fusion"),
                       QStringLiteral("map"), QStringLiteral("3d"), QStringLiteral("editor")}
               .contains(*v))
        result.error =
            QStringLiteral("--tab: '%1' is not sensors, waypoints, settings, fleet, packets, links, fusion, map, 3d or editor")
                .arg(*v);
      o.initialTab = *v;
    } else if (arg == QLatin1String("--motion")) {
      const auto v = value();
      if (!v) break;
      if (const auto source = runtime::motionSourceFromName(v->toUtf8().constData()))
        o.motion = *source;
      else
        result.error = QStringLiteral("--motion: '%1' is not wheels, fused or calibrated").arg(*v);
    } else if (arg == QLatin1String("--view-session")) {
      const auto v = value();
      if (!v) break;
      const QStringList parts = v->split(QLatin1Char('@'));
      bool idOk = false, atOk = true;
      o.viewSession = parts[0].toLongLong(&idOk);
      if (parts.size() == 2) o.viewSessionAt = parts[1].toDouble(&atOk);
      if (!idOk || o.viewSession < 1 || parts.size() > 2 || !atOk || !(o.viewSessionAt >= 0 && o.viewSessionAt <= 1))
        result.error = QStringLiteral("--view-session: '%1' is not a session ID with an optional @FRACTION from 0 to 1").arg(*v);
    } else {
      result.error = QStringLiteral("unknown option '%1'").arg(arguments[i]);
    }
  }
  if (result.ok() && !o.screenshotPath.isEmpty() && o.quitAfterSeconds <= 0) o.quitAfterSeconds = 5;
  if (result.ok() && plainRobots && !o.scenario.isEmpty())
    result.error = QStringLiteral("give either --scenario or --sim-robots, not both");
  if (result.ok() && !o.record && !o.databaseUri.isEmpty())
    result.error = QStringLiteral("give either --db or --no-db, not both");
  if (result.ok() && !o.reportTo.isEmpty() && (o.coordinatorId == 0 || o.centerKey.isEmpty()))
    result.error = QStringLiteral("--center udp:HOST:PORT needs --coordinator N and --key FILE");
  if (result.ok() && o.reportTo.isEmpty() && o.coordinatorId != 0)
    result.error = QStringLiteral("--coordinator belongs to --center udp:HOST:PORT");
  if (result.ok() && o.viewSession > 0 && o.databaseUri.isEmpty())
    result.error = QStringLiteral("--view-session needs --db: the database that holds the session");
  if (result.ok() && !o.isCenter() && o.reportTo.isEmpty() && (!o.centerKey.isEmpty() || o.centerPort != 0))
    result.error = QStringLiteral("--key and --port belong to --center");
  if (result.ok() && !o.isCenter() && o.exploreAt >= 0)
    result.error = QStringLiteral("--explore-at belongs to --center DEPLOYMENT");
  if (!plainRobots && o.scenario.isEmpty()) o.scenario = QString::fromLatin1(kDefaultScenario);
  if (o.simulatedRobots == 0) o.simulate = false;
  return result;
}

}  // namespace cairn::console
