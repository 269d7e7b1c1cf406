#include "center/fault_relay.h"

#include <QTimer>
#include <QUdpSocket>

namespace cairn::center {

/// One client of the relay: its own socket towards the target, so replies find their way back.
struct FaultRelay::Client {
  QHostAddress address;
  quint16 port = 0;
  QUdpSocket socket;
};

FaultRelay::FaultRelay(FaultRelayOptions options, QObject *parent)
    : QObject(parent), options_(std::move(options)), rng_(options_.seed) {
  holdTimer_ = new QTimer(this);
  holdTimer_->setSingleShot(true);
  connect(holdTimer_, &QTimer::timeout, this, [this] {
    releaseHeld(heldToTarget_, toTarget_);
    releaseHeld(heldToClients_, toClients_);
  });
}

FaultRelay::~FaultRelay() = default;

bool FaultRelay::start(QString *error) {
  listen_ = new QUdpSocket(this);
  if (!listen_->bind(options_.listenAddress, options_.listenPort)) {
    if (error)
      *error = QStringLiteral("cannot listen on %1:%2: %3")
                   .arg(options_.listenAddress.toString())
                   .arg(options_.listenPort)
                   .arg(listen_->errorString());
    return false;
  }
  connect(listen_, &QUdpSocket::readyRead, this, &FaultRelay::onClientDatagrams);
  return true;
}

quint16 FaultRelay::port() const { return listen_ ? listen_->localPort() : 0; }

bool FaultRelay::draw(double rate) { return rate > 0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < rate; }

void FaultRelay::onClientDatagrams() {
  while (listen_->hasPendingDatagrams()) {
    QHostAddress from;
    quint16 fromPort = 0;
    QByteArray bytes(static_cast<qsizetype>(listen_->pendingDatagramSize()), Qt::Uninitialized);
    const qint64 n = listen_->readDatagram(bytes.data(), bytes.size(), &from, &fromPort);
    if (n < 0) continue;
    bytes.resize(n);
    auto &slot = clients_[{from.toString(), fromPort}];
    if (!slot) {
      slot = std::make_unique<Client>();
      slot->address = from;
      slot->port = fromPort;
      // Bound at once so the target's replies reach it even before it has written.
      const bool v6 = options_.target.protocol() == QAbstractSocket::IPv6Protocol;
      slot->socket.bind(QHostAddress(v6 ? QHostAddress::AnyIPv6 : QHostAddress::AnyIPv4), 0);
      Client *client = slot.get();
      connect(&client->socket, &QUdpSocket::readyRead, this, [this, client] { onTargetDatagrams(client); });
    }
    relay(&slot->socket, std::move(bytes), options_.target, options_.targetPort, toTarget_, heldToTarget_);
    emit datagramRelayed();
  }
}

void FaultRelay::onTargetDatagrams(Client *client) {
  while (client->socket.hasPendingDatagrams()) {
    QByteArray bytes(static_cast<qsizetype>(client->socket.pendingDatagramSize()), Qt::Uninitialized);
    const qint64 n = client->socket.readDatagram(bytes.data(), bytes.size());
    if (n < 0) continue;
    bytes.resize(n);
    relay(listen_, std::move(bytes), client->address, client->port, toClients_, heldToClients_);
    emit datagramRelayed();
  }
}

void FaultRelay::relay(QUdpSocket *socket, QByteArray bytes, const QHostAddress &to, quint16 port, FaultCounters &counters,
                       QList<Held> &held) {
  ++counters.received;
  if (draw(options_.rates.loss)) {
    ++counters.lost;
    return;
  }
  // Each fault is drawn on its own, so each count is binomial over the datagrams kept.
  if (draw(options_.rates.corrupt) && !bytes.isEmpty()) {
    const auto at = std::uniform_int_distribution<qsizetype>(0, bytes.size() - 1)(rng_);
    bytes[at] = static_cast<char>(bytes[at] ^ std::uniform_int_distribution<int>(1, 255)(rng_));
    ++counters.corrupted;
  }
  Held datagram{socket, std::move(bytes), to, port, 1};
  if (draw(options_.rates.duplicate)) {
    datagram.copies = 2;
    ++counters.duplicated;
  }
  if (draw(options_.rates.reorder)) {
    ++counters.reordered;
    held.push_back(std::move(datagram));
    if (!holdTimer_->isActive()) holdTimer_->start(options_.holdMs);
    return;
  }
  write(datagram, counters);
  releaseHeld(held, counters);  // what was held back goes out behind this one
}

void FaultRelay::write(const Held &datagram, FaultCounters &counters) {
  for (int i = 0; i < datagram.copies; ++i) {
    if (datagram.socket->writeDatagram(datagram.bytes, datagram.to, datagram.port) == datagram.bytes.size())
      ++counters.sent;
    else
      ++counters.writeFailed;  // e.g. the target's port closed (ICMP unreachable): not a fault of the relay's making
  }
}

void FaultRelay::releaseHeld(QList<Held> &held, FaultCounters &counters) {
  for (const Held &h : held) write(h, counters);
  held.clear();
}

}  // namespace cairn::center
