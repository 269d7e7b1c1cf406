#include "center/message_socket.h"

#include <QDateTime>
#include <QNetworkDatagram>
#include <QUdpSocket>

#include <utility>

namespace cairn::center {

uint32_t currentBootEpoch() { return static_cast<uint32_t>(std::max<qint64>(1, QDateTime::currentSecsSinceEpoch())); }

MessageSocket::MessageSocket(ChannelOptions channel, QObject *parent)
    : QObject(parent), channel_(channel), bootEpoch_(channel.bootEpoch), socket_(new QUdpSocket(this)) {
  connect(socket_, &QUdpSocket::readyRead, this, &MessageSocket::readPending);
}

MessageSocket::~MessageSocket() { flush(); }

QString MessageSocket::bind(quint16 port) {
  if (!socket_->bind(QHostAddress::Any, port))
    return QStringLiteral("cannot listen on UDP port %1: %2").arg(port).arg(socket_->errorString());
  return {};
}

quint16 MessageSocket::localPort() const { return socket_->localPort(); }

QString MessageSocket::send(const CenterMessage &message, uint8_t receiver, const Peer &to, uint64_t peerSession) {
  if (!to.valid()) {
    const std::string_view name = messageName(message);
    return QStringLiteral("no address to send %1 to").arg(QString::fromLatin1(name.data(), qsizetype(name.size())));
  }
  for (Outgoing &o : queued_)
    if (o.receiver == receiver && o.to == to && o.peerSession == peerSession) {
      o.messages.push_back(message);
      return {};
    }
  queued_.push_back({receiver, to, peerSession, {message}});
  return {};
}

void MessageSocket::flush() {
  std::vector<Outgoing> queued;
  queued.swap(queued_);
  for (const Outgoing &o : queued) {
    std::string error;
    const auto datagrams = channel_.pack(o.messages, o.receiver, o.peerSession, &error);
    if (!error.empty()) counters_.lastError = error;
    for (const auto &d : datagrams) {
      const qint64 written =
          socket_->writeDatagram(reinterpret_cast<const char *>(d.data()), qint64(d.size()), o.to.address, o.to.port);
      if (written != qint64(d.size())) {
        ++counters_.sendErrors;
        counters_.lastError = socket_->errorString().toStdString();
        continue;
      }
      ++counters_.datagramsSent;
      counters_.bytesSent += d.size();
    }
  }
}

void MessageSocket::readPending() {
  while (socket_->hasPendingDatagrams()) {
    const QNetworkDatagram datagram = socket_->receiveDatagram();
    const QByteArray bytes = datagram.data();
    ++counters_.datagramsReceived;
    counters_.bytesReceived += std::size_t(bytes.size());
    ReceivedDatagram r = channel_.unpack({reinterpret_cast<const uint8_t *>(bytes.constData()), std::size_t(bytes.size())});
    if (!r.lastError.empty()) counters_.lastError = r.lastError;
    std::size_t datagramBytes = std::size_t(bytes.size());
    for (CenterMessage &m : r.messages)
      if (handler_)
        handler_({std::move(m),
                  r.opened.trailer,
                  r.opened.presession,
                  {datagram.senderAddress(), quint16(datagram.senderPort())},
                  std::exchange(datagramBytes, 0)});
  }
}

}  // namespace cairn::center
