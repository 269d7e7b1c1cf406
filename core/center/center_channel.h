#pragma once
// Messages ↔ authenticated datagrams for one end of the center link (the center, or one
// coordinator): packs messages into frames and sealed datagrams, and opens datagrams into
// messages, refusing and counting what is not authentic, fresh, well framed and decodable.
// Plain C++ (no sockets): the owner reads and writes the UDP socket. Not thread-safe.

#include "center/center_messages.h"
#include "center/secure_datagram.h"

#include <cstdint>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace cairn::center {

struct ChannelOptions {
  DeploymentKey key;
  uint8_t ownId = 0;                 ///< kCenterId, or the coordinator's ID
  uint32_t bootEpoch = 1;            ///< this end's (nextBootEpoch())
  std::set<uint8_t> peers;           ///< who may send here: the coordinators, or {kCenterId}
  uint64_t session = 0;              ///< this end's session: the center's nonce, a coordinator's boot epoch
  bool acceptPresession = false;     ///< true at the center: hellos come before a session
  std::size_t maxDatagramBytes = kMaxDatagramBytes;
};

struct ChannelCounters {
  uint64_t messagesOut = 0, datagramsOut = 0;
  uint64_t messagesIn = 0;
  uint64_t framesRejected = 0;     ///< inside authentic datagrams: bad checksum, garbage, truncated frames
  uint64_t undecodable = 0;        ///< well-framed but not a valid center message (decodeMessage's error)
  uint64_t wrongAddress = 0;       ///< a frame whose source is not the datagram's sender, or not for this end
  uint64_t presessionRefused = 0;  ///< a message other than Hello in a datagram without a session
};

struct ReceivedDatagram {
  OpenedDatagram opened;               ///< verdict and trailer (frames point into the caller's buffer)
  std::vector<CenterMessage> messages;  ///< empty unless accepted
  std::string lastError;               ///< why the last frame or message in it was dropped
};

class CenterChannel {
 public:
  explicit CenterChannel(ChannelOptions options);

  /// Encodes, frames and seals messages for `receiver`, as few datagrams as fit
  /// maxDatagramBytes. Fails (empty, with the reason) if a message cannot be encoded.
  std::vector<std::vector<uint8_t>> pack(std::span<const CenterMessage> messages, uint8_t receiver, uint64_t peerSession,
                                         std::string *error = nullptr);
  ReceivedDatagram unpack(std::span<const uint8_t> datagram);

  void setSession(uint64_t session) { opener_.setSession(session); }
  const DatagramCounters &datagramCounters() const { return opener_.counters(); }
  const ChannelCounters &counters() const { return counters_; }
  uint8_t ownId() const { return options_.ownId; }

 private:
  ChannelOptions options_;
  DatagramSealer sealer_;
  DatagramOpener opener_;
  ChannelCounters counters_;
};

}  // namespace cairn::center
