#include "center/message_socket.h"

#include <QDateTime>
#include <QNetworkDatagram>
#include <QUdpSocket>

#include <utility>

namespace cairn::center {

namespace {

/// Collects the frames of one opened datagram.
struct FrameCollector : FrameSink {
  std::vector<Packet> packets;
  uint64_t rejected = 0;
  void onPacket(const Packet &packet, uint64_t) override { packets.push_back(packet); }
  void onRejection(const Rejection &) override { ++rejected; }
};

constexpr std::size_t kFramesPerDatagram = kMaxDatagramBytes - kTrailerBytes;

}  // namespace

uint32_t currentBootEpoch() { return static_cast<uint32_t>(std::max<qint64>(1, QDateTime::currentSecsSinceEpoch())); }

MessageSocket::MessageSocket(const DeploymentKey &key, uint8_t ownId, uint32_t bootEpoch,
                             DatagramOpener::Options openerOptions, QObject *parent)
    : QObject(parent),
      sealer_(key, ownId, bootEpoch),
      opener_(key, [&] {
        openerOptions.ownId = ownId;
        return openerOptions;
      }()),
      socket_(new QUdpSocket(this)),
      ownId_(ownId) {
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
  if (!to.valid()) return QStringLiteral("no address to send %1 to").arg(QString::fromLatin1(messageName(message).data()));
  const EncodeResult encoded = encodeMessage(message, ownId_, receiver);
  if (!encoded.ok()) return QString::fromStdString(encoded.error);
  std::vector<uint8_t> frame = buildFrame(encoded.packet);
  Outgoing *out = nullptr;
  for (Outgoing &o : queued_)
    if (o.receiver == receiver && o.to == to && o.peerSession == peerSession) out = &o;
  if (!out) {
    queued_.push_back({receiver, to, peerSession, {}});
    out = &queued_.back();
  }
  if (out->frames.size() + frame.size() > kFramesPerDatagram) sendDatagram(*out);
  out->frames.insert(out->frames.end(), frame.begin(), frame.end());
  ++counters_.messagesSent;
  return {};
}

void MessageSocket::flush() {
  for (Outgoing &o : queued_)
    if (!o.frames.empty()) sendDatagram(o);
  queued_.clear();
}

void MessageSocket::sendDatagram(Outgoing &out) {
  const std::vector<uint8_t> sealed = sealer_.seal(out.frames, out.receiver, out.peerSession);
  out.frames.clear();
  const qint64 written =
      socket_->writeDatagram(reinterpret_cast<const char *>(sealed.data()), qint64(sealed.size()), out.to.address, out.to.port);
  if (written != qint64(sealed.size())) {
    ++counters_.sendErrors;
    counters_.lastError = socket_->errorString().toStdString();
    return;
  }
  ++counters_.datagramsSent;
  counters_.bytesSent += sealed.size();
}

void MessageSocket::readPending() {
  while (socket_->hasPendingDatagrams()) {
    const QNetworkDatagram datagram = socket_->receiveDatagram();
    const QByteArray bytes = datagram.data();
    ++counters_.datagramsReceived;
    counters_.bytesReceived += std::size_t(bytes.size());
    const OpenedDatagram opened =
        opener_.open({reinterpret_cast<const uint8_t *>(bytes.constData()), std::size_t(bytes.size())});
    if (!opened.accepted()) continue;  // counted by the opener, by reason
    // A fresh framer per datagram: framing restarts at every datagram boundary.
    PacketFramer framer;
    FrameCollector frames;
    framer.feed(opened.frames, frames);
    framer.finish(frames);
    counters_.framesRejected += frames.rejected;
    std::size_t datagramBytes = std::size_t(bytes.size());
    for (const Packet &packet : frames.packets) {
      DecodeResult decoded = decodeMessage(packet);
      if (!decoded.ok()) {
        ++counters_.decodeErrors;
        counters_.lastError = decoded.error;
        continue;
      }
      ++counters_.messagesReceived;
      if (handler_)
        handler_({std::move(*decoded.message), opened.trailer, opened.presession,
                  {datagram.senderAddress(), quint16(datagram.senderPort())}, std::exchange(datagramBytes, 0)});
    }
  }
}

}  // namespace cairn::center
