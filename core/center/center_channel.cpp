#include "center/center_channel.h"

#include "protocol/packet_framer.h"

namespace cairn::center {

CenterChannel::CenterChannel(ChannelOptions options)
    : options_(std::move(options)),
      sealer_(options_.key, options_.ownId, options_.bootEpoch),
      opener_(options_.key, {options_.ownId, options_.peers, options_.session, options_.acceptPresession}) {}

std::vector<std::vector<uint8_t>> CenterChannel::pack(std::span<const CenterMessage> messages, uint8_t receiver, uint64_t peerSession,
                                                      std::string *error) {
  std::vector<std::vector<uint8_t>> bodies(1);
  const std::size_t room = options_.maxDatagramBytes - kTrailerBytes;
  for (const CenterMessage &m : messages) {
    const EncodeResult e = encodeMessage(m, options_.ownId, receiver);
    if (!e.ok()) {
      if (error) *error = e.error;
      return {};
    }
    const std::vector<uint8_t> frame = buildFrame(e.packet);
    if (!bodies.back().empty() && bodies.back().size() + frame.size() > room) bodies.emplace_back();
    bodies.back().insert(bodies.back().end(), frame.begin(), frame.end());
  }
  std::vector<std::vector<uint8_t>> out;
  for (const auto &body : bodies) {
    if (body.empty()) continue;
    out.push_back(sealer_.seal(body, receiver, peerSession));
  }
  counters_.messagesOut += messages.size();
  counters_.datagramsOut += out.size();
  return out;
}

ReceivedDatagram CenterChannel::unpack(std::span<const uint8_t> datagram) {
  ReceivedDatagram r;
  r.opened = opener_.open(datagram);
  if (!r.opened.accepted()) return r;
  // Reports reach the center, commands a coordinator; the framer drops the other direction.
  const bool atCenter = options_.ownId == kCenterId;
  PacketFramer framer({atCenter, !atCenter, true, options_.ownId});
  CallbackSink sink([&](const Packet &p, uint64_t) {
    if (p.src != r.opened.trailer.sender) {
      ++counters_.wrongAddress;
      r.lastError = "frame from " + std::to_string(p.src) + " in a datagram of " + std::to_string(r.opened.trailer.sender);
      return;
    }
    DecodeResult d = decodeMessage(p);
    if (!d.ok()) {
      ++counters_.undecodable;
      r.lastError = d.error;
      return;
    }
    if (r.opened.presession && !std::holds_alternative<Hello>(*d.message)) {
      ++counters_.presessionRefused;
      r.lastError = std::string(messageName(*d.message)) + " before a session (only Hello may come without one)";
      return;
    }
    ++counters_.messagesIn;
    r.messages.push_back(std::move(*d.message));
  });
  framer.feed(r.opened.frames, sink);
  framer.finish(sink);
  const FramerStats &s = framer.stats();
  const uint64_t wrongWay =
      s.rejectedCount(RejectReason::WrongDestination) + s.rejectedCount(RejectReason::UnexpectedKind);
  counters_.wrongAddress += wrongWay;
  counters_.framesRejected += s.rejectedFrames() - wrongWay + (s.garbageBytes > 0 ? 1 : 0);
  return r;
}

}  // namespace cairn::center
