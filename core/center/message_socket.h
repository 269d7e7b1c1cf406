#pragma once
// The one way the center and its coordinators put messages on the wire and take them off:
// messages → frames (center layout) → batched into datagrams → sealed (secure_datagram.h)
// → UDP; and back: opened, split into frames, decoded. Both sides use it, so the framing,
// batching and counting exist once. Lives on one thread (the caller's); no locking.

#include "center/center_messages.h"
#include "center/secure_datagram.h"
#include "protocol/packet_framer.h"

#include <QHostAddress>
#include <QObject>
#include <QString>

#include <functional>
#include <map>
#include <string>
#include <vector>

class QUdpSocket;

namespace cairn::center {

struct Peer {
  QHostAddress address;
  quint16 port = 0;
  bool valid() const { return port != 0 && !address.isNull(); }
  bool operator==(const Peer &o) const { return port == o.port && address.isEqual(o.address); }
};

/// One message taken off the wire, with what the datagram's authenticated trailer said.
struct ReceivedMessage {
  CenterMessage message;
  DatagramTrailer trailer;
  bool presession = false;  ///< from a datagram sealed before the sender knew our session
  Peer from;
  std::size_t datagramBytes = 0;  ///< the datagram's size with the first message taken from it, 0 with the others
};

struct SocketCounters {
  uint64_t datagramsSent = 0;
  uint64_t bytesSent = 0;
  uint64_t sendErrors = 0;        ///< the operating system refused a datagram (no route, buffer full)
  uint64_t datagramsReceived = 0;
  uint64_t bytesReceived = 0;     ///< every datagram, refused ones included
  uint64_t framesRejected = 0;    ///< inside authentic datagrams: bad checksum, bad size, garbage
  uint64_t decodeErrors = 0;      ///< frames whose payload is no message of the layout
  uint64_t messagesReceived = 0;
  uint64_t messagesSent = 0;
  std::string lastError;
};

class MessageSocket : public QObject {
  Q_OBJECT
 public:
  using Handler = std::function<void(const ReceivedMessage &)>;

  MessageSocket(const DeploymentKey &key, uint8_t ownId, uint32_t bootEpoch, DatagramOpener::Options openerOptions,
                QObject *parent = nullptr);
  ~MessageSocket() override;

  /// Listens on `port` (0: any free port). Empty on success, else why not.
  QString bind(quint16 port);
  quint16 localPort() const;
  void setHandler(Handler handler) { handler_ = std::move(handler); }

  /// Queues the message for `receiver` at `to`; it goes out with the next flush(), or at once
  /// when the datagram being filled for that peer would overflow. Empty on success.
  QString send(const CenterMessage &message, uint8_t receiver, const Peer &to, uint64_t peerSession);
  /// Seals and sends every queued datagram.
  void flush();

  DatagramOpener &opener() { return opener_; }
  const DatagramCounters &datagramCounters() const { return opener_.counters(); }
  const SocketCounters &counters() const { return counters_; }
  uint32_t bootEpoch() const { return sealer_.epoch(); }

 private:
  struct Outgoing {
    uint8_t receiver = 0;
    Peer to;
    uint64_t peerSession = 0;
    std::vector<uint8_t> frames;
  };
  void readPending();
  void sendDatagram(Outgoing &out);

  DatagramSealer sealer_;
  DatagramOpener opener_;
  QUdpSocket *socket_;
  uint8_t ownId_;
  Handler handler_;
  std::vector<Outgoing> queued_;
  SocketCounters counters_;
};

/// A boot epoch for this start of a sender: the wall clock's seconds, so a restarted process
/// (which takes more than a second to be started again) always has a newer one.
uint32_t currentBootEpoch();

}  // namespace cairn::center
