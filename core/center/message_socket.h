#pragma once
// The UDP socket of one end of the center link: messages queued per peer and sent as few
// sealed datagrams as fit (center_channel.h packs and unpacks; this only adds the socket,
// the peers and the queue). Both the center and a coordinator use it. Lives on one thread
// (the caller's); no locking.

#include "center/center_channel.h"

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
  uint64_t sendErrors = 0;  ///< the operating system refused a datagram (no route, buffer full)
  uint64_t datagramsReceived = 0;
  uint64_t bytesReceived = 0;  ///< every datagram, refused ones included
  std::string lastError;
};

class MessageSocket : public QObject {
  Q_OBJECT
 public:
  using Handler = std::function<void(const ReceivedMessage &)>;

  /// `channel.maxDatagramBytes` bounds what is sent; the rest as CenterChannel takes it.
  explicit MessageSocket(ChannelOptions channel, QObject *parent = nullptr);
  ~MessageSocket() override;

  /// Listens on `port` (0: any free port). Empty on success, else why not.
  QString bind(quint16 port);
  quint16 localPort() const;
  void setHandler(Handler handler) { handler_ = std::move(handler); }

  /// Queues the message for `receiver` at `to`; it goes out with the next flush(). Empty on
  /// success.
  QString send(const CenterMessage &message, uint8_t receiver, const Peer &to, uint64_t peerSession);
  /// Seals and sends every queued datagram.
  void flush();

  const DatagramCounters &datagramCounters() const { return channel_.datagramCounters(); }
  const ChannelCounters &channelCounters() const { return channel_.counters(); }
  const SocketCounters &counters() const { return counters_; }
  uint32_t bootEpoch() const { return bootEpoch_; }

 private:
  struct Outgoing {
    uint8_t receiver = 0;
    Peer to;
    uint64_t peerSession = 0;
    std::vector<CenterMessage> messages;
  };
  void readPending();

  CenterChannel channel_;
  uint32_t bootEpoch_;
  QUdpSocket *socket_;
  Handler handler_;
  std::vector<Outgoing> queued_;
  SocketCounters counters_;
};

/// A boot epoch for this start of a sender: the wall clock's seconds, so a restarted process
/// (which takes more than a second to be started again) always has a newer one.
uint32_t currentBootEpoch();

}  // namespace cairn::center
