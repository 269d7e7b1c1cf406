#include "links/udp_link_worker.h"

#include <QNetworkDatagram>
#include <QUdpSocket>

namespace cairn {

void UdpLinkWorker::openTransport() {
  closeTransport();
  socket_ = new QUdpSocket(this);
  if (!socket_->bind(QHostAddress::Any, settings_.localPort)) {
    failed(QStringLiteral("cannot listen on UDP port %1: %2").arg(settings_.localPort).arg(socket_->errorString()));
    return;
  }
  endpoints_.clear();
  if (settings_.port) {
    QHostAddress peer(settings_.host);
    endpoints_.append(Endpoint{peer.isNull() ? QHostAddress(QHostAddress::LocalHost) : peer, settings_.port});
  }
  connect(socket_, &QUdpSocket::readyRead, this, [this] {
    while (socket_ && socket_->hasPendingDatagrams()) {
      const QNetworkDatagram d = socket_->receiveDatagram();
      const QByteArray data = d.data();
      const Endpoint from{d.senderAddress(), static_cast<quint16>(d.senderPort())};
      if (!accepts(from.address)) {
        refuseDatagram();
        continue;
      }
      for (uint8_t src : deliver(data.constData(), data.size(), Boundary::Datagram)) robotEndpoints_[src] = from;
      if (!endpoints_.contains(from)) endpoints_.append(from);
    }
  });
  setUp();
}

bool UdpLinkWorker::accepts(const QHostAddress &sender) const {
  if (settings_.acceptedAddresses.isEmpty()) return true;
  // An IPv4 sender may come as an IPv4-mapped IPv6 address on a dual-stack socket.
  bool mapped = false;
  const QHostAddress v4(sender.toIPv4Address(&mapped));
  for (const QString &a : settings_.acceptedAddresses)
    if (QHostAddress(a).isEqual(sender) || (mapped && QHostAddress(a).isEqual(v4))) return true;
  return false;
}

void UdpLinkWorker::closeTransport() {
  if (!socket_) return;
  socket_->disconnect(this);
  socket_->close();
  socket_->deleteLater();
  socket_ = nullptr;
}

qint64 UdpLinkWorker::writeTransport(const QByteArray &bytes) {
  if (!socket_ || bytes.size() <= static_cast<qsizetype>(frame::kDstOffset)) return -1;
  const auto dst = static_cast<uint8_t>(bytes[frame::kDstOffset]);
  if (dst != frame::kBroadcastId && robotEndpoints_.contains(dst)) {
    const Endpoint &e = robotEndpoints_[dst];
    return socket_->writeDatagram(bytes, e.address, e.port);
  }
  qint64 written = -1;
  for (const auto &e : endpoints_) written = std::max(written, socket_->writeDatagram(bytes, e.address, e.port));
  return written;
}

}  // namespace cairn
