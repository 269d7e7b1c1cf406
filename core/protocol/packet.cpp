#include "protocol/packet.h"

#include <algorithm>
#include <numeric>

namespace cairn {

std::string_view toString(PacketKind kind) { return kind == PacketKind::Report ? "report" : "command"; }

bool Packet::setPayload(std::span<const uint8_t> bytes) {
  if (bytes.size() > frame::kMaxPayload) return false;
  std::copy(bytes.begin(), bytes.end(), payloadBytes.begin());
  payloadSize = static_cast<uint8_t>(bytes.size());
  return true;
}

uint8_t frameChecksum(std::span<const uint8_t> bytes) {
  unsigned sum = std::accumulate(bytes.begin(), bytes.end(), 0u);
  return static_cast<uint8_t>(sum & 0xFFu);
}

void appendFrame(std::vector<uint8_t> &out, const Packet &packet) {
  const auto header = static_cast<uint8_t>(packet.kind);
  const std::size_t start = out.size();
  out.push_back(header);
  out.push_back(header);
  out.push_back(packet.dst);
  out.push_back(static_cast<uint8_t>(packet.payloadSize + frame::kMinSizeField));
  out.push_back(packet.src);
  out.push_back(packet.type);
  out.insert(out.end(), packet.payloadBytes.begin(), packet.payloadBytes.begin() + packet.payloadSize);
  out.push_back(frameChecksum(std::span<const uint8_t>(out).subspan(start + frame::kHeaderBytes)));
}

std::vector<uint8_t> buildFrame(const Packet &packet) {
  std::vector<uint8_t> out;
  out.reserve(packet.payloadSize + frame::kOverheadBytes);
  appendFrame(out, packet);
  return out;
}

std::vector<uint8_t> buildFrame(PacketKind kind, uint8_t dst, uint8_t src, uint8_t type, std::span<const uint8_t> payload) {
  Packet p;
  p.kind = kind;
  p.dst = dst;
  p.src = src;
  p.type = type;
  if (!p.setPayload(payload)) return {};
  return buildFrame(p);
}

}  // namespace cairn
