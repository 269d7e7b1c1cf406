// `cairn relay --listen PORT --to HOST:PORT [--loss P] [--duplicate P] [--reorder P]
// [--corrupt P] [--seed N] [--duration S]`: a UDP relay between coordinators and the center
// that injects faults (core/center/fault_relay.h); prints its counts as JSON when it stops.
#include "cli/option_parser.h"
#include "cli/stop_signals.h"
#include "cli/subcommands.h"

#include "center/fault_relay.h"

#include <QCoreApplication>
#include <QHostInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTimer>

#include <optional>

namespace cairn::cli {

namespace {


const CommandSpec &relaySpec() {
  static const CommandSpec spec{
      "relay",
      "--listen PORT --to HOST:PORT [--loss P] [--duplicate P] [--reorder P] [--corrupt P] [--seed N] [--duration S]",
      "Forwards every UDP datagram sent to PORT on to HOST:PORT and the replies back to their sender,\n"
      "losing, duplicating, reordering (holding back) and corrupting (one byte flipped) them at the\n"
      "given rates. Counts per direction are printed as JSON on exit (Ctrl-C or --duration).",
      {{"listen", "PORT", "UDP port to listen on (all interfaces)"},
       {"to", "HOST:PORT", "where datagrams go, e.g. the center's 127.0.0.1:47000"},
       {"loss", "P", "share of datagrams dropped (0-1, default 0)", "0"},
       {"duplicate", "P", "share of the kept ones sent twice (default 0)", "0"},
       {"reorder", "P", "share of the kept ones held back behind the next one (default 0)", "0"},
       {"corrupt", "P", "share of the kept ones with one byte flipped (default 0)", "0"},
       {"seed", "N", "fault seed (default 1)", "1"},
       {"duration", "S", "stop after S seconds (default: run until interrupted)"}},
      {}};
  return spec;
}

std::optional<int> relayOptions(const OptionParser &parser, center::FaultRelayOptions &o, double &duration) {
  if (auto missing = parser.require({"listen", "to"})) return missing;
  bool ok = false;
  const uint port = parser.value("listen").toUInt(&ok);
  if (!ok || port > 65535) return parser.usageError("--listen: '" + parser.value("listen") + "' is not a UDP port (0-65535)");
  o.listenAddress = QHostAddress::AnyIPv4;
  o.listenPort = static_cast<quint16>(port);
  const QString to = parser.value("to");
  const qsizetype colon = to.lastIndexOf(':');
  const uint targetPort = colon > 0 ? to.mid(colon + 1).toUInt(&ok) : 0;
  if (colon <= 0 || !ok || targetPort == 0 || targetPort > 65535)
    return parser.usageError("--to: '" + to + "' is not HOST:PORT");
  const QHostInfo host = QHostInfo::fromName(to.left(colon));
  if (host.addresses().isEmpty()) return parser.failure("--to: cannot resolve '" + to.left(colon) + "': " + host.errorString());
  o.target = host.addresses().front();
  o.targetPort = static_cast<quint16>(targetPort);
  for (auto [name, rate] : {std::pair{"loss", &o.rates.loss}, std::pair{"duplicate", &o.rates.duplicate},
                            std::pair{"reorder", &o.rates.reorder}, std::pair{"corrupt", &o.rates.corrupt}}) {
    *rate = parser.value(name).toDouble(&ok);
    if (!ok || *rate < 0 || *rate > 1)
      return parser.usageError(QStringLiteral("--%1: '%2' is not a share between 0 and 1").arg(name, parser.value(name)));
  }
  o.seed = parser.value("seed").toULongLong(&ok);
  if (!ok) return parser.usageError("--seed: '" + parser.value("seed") + "' is not a whole number");
  if (parser.isSet("duration")) {
    duration = parser.value("duration").toDouble(&ok);
    if (!ok || duration <= 0) return parser.usageError("--duration: '" + parser.value("duration") + "' is not a number of seconds");
  }
  return std::nullopt;
}

QJsonObject countsJson(const center::FaultCounters &c) {
  return {{"received", static_cast<qint64>(c.received)},   {"lost", static_cast<qint64>(c.lost)},
          {"duplicated", static_cast<qint64>(c.duplicated)}, {"reordered", static_cast<qint64>(c.reordered)},
          {"corrupted", static_cast<qint64>(c.corrupted)},   {"sent", static_cast<qint64>(c.sent)},
          {"write_failed", static_cast<qint64>(c.writeFailed)}};
}

}  // namespace

int runRelayCommand(const QStringList &args) {
  OptionParser parser(relaySpec());
  if (const auto exit = parser.parse(args)) return *exit;
  center::FaultRelayOptions options;
  double duration = 0;
  if (const auto exit = relayOptions(parser, options, duration)) return *exit;
  center::FaultRelay relay(options);
  QString error;
  if (!relay.start(&error)) return parser.failure(error);
  err() << "cairn relay: " << options.listenPort << " -> " << options.target.toString() << ":" << options.targetPort << "\n";
  err().flush();
  quitOnStopSignals();
  if (duration > 0) QTimer::singleShot(static_cast<int>(duration * 1000), qApp, &QCoreApplication::quit);
  QCoreApplication::exec();
  const QJsonObject report{{"to_target", countsJson(relay.toTarget())}, {"to_clients", countsJson(relay.toClients())}};
  out() << QJsonDocument(report).toJson(QJsonDocument::Compact) << "\n";
  out().flush();
  return kExitOk;
}

}  // namespace cairn::cli
