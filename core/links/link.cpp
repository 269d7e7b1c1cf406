#include "links/link.h"

#include "links/link_worker.h"

#include <QHostAddress>
#include <QThread>
#include <QUrl>

namespace cairn {

QString toString(LinkState state) {
  switch (state) {
    case LinkState::Closed: return QStringLiteral("closed");
    case LinkState::Connecting: return QStringLiteral("connecting");
    case LinkState::Up: return QStringLiteral("up");
    case LinkState::Lost: return QStringLiteral("lost");
  }
  return {};
}

QString toString(LinkKind kind) {
  switch (kind) {
    case LinkKind::Serial: return QStringLiteral("serial");
    case LinkKind::Udp: return QStringLiteral("udp");
    case LinkKind::TcpClient: return QStringLiteral("tcp");
    case LinkKind::Replay: return QStringLiteral("replay");
    case LinkKind::Usarsim: return QStringLiteral("usarsim");
  }
  return {};
}

namespace {
// "robots=1,2,5-7&from=10.0.0.7,10.0.0.8" into the settings' acceptance lists.
bool parseAcceptance(const QString &query, bool addresses, LinkSettings *s, QString *why) {
  for (const QString &item : query.split('&', Qt::SkipEmptyParts)) {
    const qsizetype eq = item.indexOf('=');
    const QString key = item.left(eq), value = eq < 0 ? QString() : item.mid(eq + 1);
    if (key == QLatin1String("robots")) {
      for (const QString &range : value.split(',', Qt::SkipEmptyParts)) {
        const QStringList ends = range.split('-');
        bool okA = false, okB = false;
        const uint a = ends.front().toUInt(&okA), b = ends.size() == 2 ? ends.back().toUInt(&okB) : a;
        if (!okA || (ends.size() == 2 && !okB) || ends.size() > 2 || a < 1 || b > 253 || a > b) {
          *why = QStringLiteral("'%1' is not a robot ID or range of IDs (1–253)").arg(range);
          return false;
        }
        for (uint id = a; id <= b; ++id) s->acceptedRobots.append(static_cast<uint8_t>(id));
      }
      if (s->acceptedRobots.isEmpty()) {
        *why = QStringLiteral("robots= names no robot");
        return false;
      }
    } else if (key == QLatin1String("from") && addresses) {
      for (const QString &address : value.split(',', Qt::SkipEmptyParts)) {
        if (QHostAddress(address).isNull()) {
          *why = QStringLiteral("'%1' is not an IP address").arg(address);
          return false;
        }
        s->acceptedAddresses.append(address);
      }
    } else {
      *why = QStringLiteral("unknown option '%1' (robots=…%2)").arg(key, addresses ? QStringLiteral(", from=…") : QString());
      return false;
    }
  }
  return true;
}

QString acceptanceQuery(const LinkSettings &s) {
  QStringList parts;
  if (!s.acceptedRobots.isEmpty()) {
    QStringList ids;
    for (uint8_t id : s.acceptedRobots) ids << QString::number(id);
    parts << QStringLiteral("robots=") + ids.join(',');
  }
  if (!s.acceptedAddresses.isEmpty()) parts << QStringLiteral("from=") + s.acceptedAddresses.join(',');
  return parts.isEmpty() ? QString() : QStringLiteral("?") + parts.join('&');
}
}  // namespace

std::optional<LinkSettings> LinkSettings::fromUri(const QString &uri, QString *error) {
  auto fail = [&](const QString &why) -> std::optional<LinkSettings> {
    if (error) *error = QStringLiteral("link '%1': %2").arg(uri, why);
    return std::nullopt;
  };
  auto port = [](const QString &text, bool *ok) {
    const uint v = text.toUInt(ok);
    *ok = *ok && v > 0 && v < 65536;
    return static_cast<quint16>(v);
  };
  LinkSettings s;
  s.name = uri;
  const qsizetype colon = uri.indexOf(':');
  if (colon < 0)
    return fail(
        QStringLiteral("expected serial:DEVICE[@BAUD], udp:LOCALPORT[>HOST:PORT], tcp:HOST:PORT or "
                       "replay:DBFILE[#SESSION][@SPEED]"));
  const QString scheme = uri.left(colon);
  QString rest = uri.mid(colon + 1);
  bool ok = true;
  if (scheme == "serial" || scheme == "udp" || scheme == "tcp") {
    if (const qsizetype question = rest.indexOf('?'); question >= 0) {
      QString why;
      if (!parseAcceptance(rest.mid(question + 1), scheme == "udp", &s, &why)) return fail(why);
      rest = rest.left(question);
    }
  }
  if (scheme == "serial") {
    s.kind = LinkKind::Serial;
    const qsizetype at = rest.lastIndexOf('@');
    s.serialPort = at < 0 ? rest : rest.left(at);
    if (at >= 0) {
      s.baudRate = rest.mid(at + 1).toInt(&ok);
      if (!ok || s.baudRate <= 0) return fail(QStringLiteral("'%1' is not a baud rate").arg(rest.mid(at + 1)));
    }
    if (s.serialPort.isEmpty()) return fail(QStringLiteral("no serial device given"));
  } else if (scheme == "udp") {
    s.kind = LinkKind::Udp;
    const qsizetype arrow = rest.indexOf('>');
    s.localPort = port(arrow < 0 ? rest : rest.left(arrow), &ok);
    if (!ok) return fail(QStringLiteral("'%1' is not a port").arg(arrow < 0 ? rest : rest.left(arrow)));
    if (arrow >= 0) {
      const QString peer = rest.mid(arrow + 1);
      const qsizetype c = peer.lastIndexOf(':');
      if (c < 0) return fail(QStringLiteral("peer must be HOST:PORT"));
      s.host = peer.left(c);
      s.port = port(peer.mid(c + 1), &ok);
      if (!ok) return fail(QStringLiteral("'%1' is not a port").arg(peer.mid(c + 1)));
    }
  } else if (scheme == "tcp") {
    s.kind = LinkKind::TcpClient;
    const qsizetype c = rest.lastIndexOf(':');
    if (c <= 0) return fail(QStringLiteral("expected tcp:HOST:PORT"));
    s.host = rest.left(c);
    s.port = port(rest.mid(c + 1), &ok);
    if (!ok) return fail(QStringLiteral("'%1' is not a port").arg(rest.mid(c + 1)));
  } else if (scheme == "replay") {
    s.kind = LinkKind::Replay;
    QString db = rest;
    // The speed is the part after the last '@' when it reads as one; a postgresql://
    // user@host has an '@' too, but what follows it is no speed.
    if (const qsizetype at = db.lastIndexOf('@'); at >= 0) {
      QString speed = db.mid(at + 1).toLower();
      if (speed == QLatin1String("max")) {
        s.replaySpeed = 0;
        db = db.left(at);
      } else {
        if (speed.endsWith('x')) speed.chop(1);
        bool isNumber = false;
        const double v = speed.toDouble(&isNumber);
        if (isNumber) {
          if (!(v > 0) || v > 1e6) return fail(QStringLiteral("replay speed '%1' must be above 0 (or max)").arg(db.mid(at + 1)));
          s.replaySpeed = v;
          db = db.left(at);
        } else if (!db.contains(QLatin1String("://"))) {
          return fail(QStringLiteral("'%1' is not a replay speed (1, 4x, 0.5, max)").arg(db.mid(at + 1)));
        }
      }
    }
    if (const qsizetype hash = db.lastIndexOf('#'); hash >= 0) {
      const qlonglong id = db.mid(hash + 1).toLongLong(&ok);
      if (!ok || id <= 0) return fail(QStringLiteral("'%1' is not a session number").arg(db.mid(hash + 1)));
      s.replaySession = id;
      db = db.left(hash);
    }
    if (db.isEmpty()) return fail(QStringLiteral("no database given (replay:DBFILE[#SESSION][@SPEED])"));
    s.replayDatabase = db;
  } else if (scheme == "usarsim") {
    s.kind = LinkKind::Usarsim;
    const qsizetype question = rest.indexOf('?');
    const QString address = question < 0 ? rest : rest.left(question);
    const qsizetype c = address.lastIndexOf(':');
    if (c <= 0) return fail(QStringLiteral("expected usarsim:HOST:PORT?robots=ID@X,Y,YAW[;…]"));
    s.host = address.left(c);
    s.port = port(address.mid(c + 1), &ok);
    if (!ok) return fail(QStringLiteral("'%1' is not a port").arg(address.mid(c + 1)));
    QString why;
    const auto usarsim = UsarsimSettings::fromQuery(question < 0 ? QString() : rest.mid(question + 1), &why);
    if (!usarsim) return fail(why);
    s.usarsim = *usarsim;
  } else {
    return fail(QStringLiteral("unknown link kind '%1'").arg(scheme));
  }
  return s;
}

QString LinkSettings::uri() const {
  switch (kind) {
    case LinkKind::Serial: return QStringLiteral("serial:%1@%2").arg(serialPort).arg(baudRate) + acceptanceQuery(*this);
    case LinkKind::Udp:
      return (port ? QStringLiteral("udp:%1>%2:%3").arg(localPort).arg(host).arg(port)
                   : QStringLiteral("udp:%1").arg(localPort)) +
             acceptanceQuery(*this);
    case LinkKind::TcpClient: return QStringLiteral("tcp:%1:%2").arg(host).arg(port) + acceptanceQuery(*this);
    case LinkKind::Usarsim: return QStringLiteral("usarsim:%1:%2?%3").arg(host).arg(port).arg(usarsim.query());
    case LinkKind::Replay: {
      QString u = QStringLiteral("replay:") + replayDatabase;
      if (replaySession > 0) u += QStringLiteral("#%1").arg(replaySession);
      return u + (replaySpeed > 0 ? QStringLiteral("@%1x").arg(replaySpeed) : QStringLiteral("@max"));
    }
  }
  return {};
}

Link::Link(LinkSettings settings, QObject *parent) : QObject(parent), settings_(std::move(settings)) {
  static const bool registered = [] {
    qRegisterMetaType<LinkState>();
    qRegisterMetaType<ReceivedPacket>();
    qRegisterMetaType<QList<ReceivedPacket>>();
    qRegisterMetaType<Rejection>();
    qRegisterMetaType<LinkStatistics>();
    qRegisterMetaType<ReplayProgress>();
    return true;
  }();
  Q_UNUSED(registered);
  if (settings_.name.isEmpty()) settings_.name = settings_.uri();
  thread_ = new QThread(this);
  thread_->setObjectName(QStringLiteral("link %1").arg(settings_.name));
  worker_ = LinkWorker::create(settings_);
  worker_->moveToThread(thread_);
  connect(thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(worker_, &LinkWorker::stateChanged, this, [this](LinkState s, const QString &reason) {
    state_ = s;
    stateReason_ = reason;
    emit stateChanged(s, reason);
  });
  connect(worker_, &LinkWorker::packetsReceived, this, [this](const QList<ReceivedPacket> &packets) {
    worker_->batchConsumed();  // lets a replay running as fast as possible send the next
    emit packetsReceived(packets);
  });
  connect(worker_, &LinkWorker::replayProgressed, this, [this](const ReplayProgress &p) {
    replay_ = p;
    emit replayProgressed(p);
  });
  connect(worker_, &LinkWorker::frameRejected, this, &Link::frameRejected);
  connect(worker_, &LinkWorker::statisticsUpdated, this, [this](const LinkStatistics &s) {
    stats_ = s;
    emit statisticsUpdated(s);
  });
  thread_->start();
}

Link::~Link() {
  QMetaObject::invokeMethod(worker_, &LinkWorker::stop, Qt::BlockingQueuedConnection);
  thread_->quit();
  thread_->wait();
}

void Link::start() { QMetaObject::invokeMethod(worker_, &LinkWorker::start, Qt::QueuedConnection); }
void Link::stop() { QMetaObject::invokeMethod(worker_, &LinkWorker::stop, Qt::QueuedConnection); }
void Link::drainNow() { QMetaObject::invokeMethod(worker_, &LinkWorker::drainNow, Qt::BlockingQueuedConnection); }

bool Link::send(const Packet &packet) {
  if (packet.payloadSize > frame::kMaxPayload) return false;
  const auto bytes = buildFrame(packet);
  sendRaw(QByteArray(reinterpret_cast<const char *>(bytes.data()), static_cast<qsizetype>(bytes.size())));
  return true;
}

void Link::setReplayPaused(bool paused) {
  QMetaObject::invokeMethod(
      worker_, [w = worker_, paused] { w->setReplayPaused(paused); }, Qt::QueuedConnection);
}

void Link::seekReplay(double positionS) {
  QMetaObject::invokeMethod(
      worker_, [w = worker_, positionS] { w->seekReplay(positionS); }, Qt::QueuedConnection);
}

void Link::setReplaySpeed(double speed) {
  QMetaObject::invokeMethod(
      worker_, [w = worker_, speed] { w->setReplaySpeed(speed); }, Qt::QueuedConnection);
}

void Link::sendRaw(const QByteArray &frameBytes) {
  QMetaObject::invokeMethod(
      worker_, [w = worker_, frameBytes] { w->write(frameBytes); }, Qt::QueuedConnection);
}

}  // namespace cairn
