#include "protocol/packet_framer.h"

#include <algorithm>
#include <cstring>
#include <numeric>

namespace cairn {

std::string_view toString(RejectReason reason) {
  switch (reason) {
    case RejectReason::Garbage: return "garbage";
    case RejectReason::BadSize: return "bad_size";
    case RejectReason::BadChecksum: return "bad_checksum";
    case RejectReason::WrongDestination: return "wrong_destination";
    case RejectReason::UnexpectedKind: return "unexpected_kind";
    case RejectReason::Truncated: return "truncated";
    case RejectReason::Count_: break;
  }
  return "unknown";
}

uint64_t FramerStats::rejectedFrames() const {
  return std::accumulate(rejected.begin(), rejected.end(), uint64_t{0}) - rejectedCount(RejectReason::Garbage);
}

namespace {
inline bool isHeaderByte(uint8_t b) {
  return b == static_cast<uint8_t>(PacketKind::Report) || b == static_cast<uint8_t>(PacketKind::Command);
}

// Position of the next byte that may start a header, or n.
inline std::size_t nextHeaderCandidate(const uint8_t *data, std::size_t pos, std::size_t n) {
  while (pos < n && !isHeaderByte(data[pos])) ++pos;
  return pos;
}
}  // namespace

void PacketFramer::reject(RejectReason reason, uint64_t offset, uint32_t length, FrameSink &sink) {
  ++stats_.rejected[static_cast<std::size_t>(reason)];
  // The bytes of a rejected frame are rescanned after its header, but they are counted
  // with the frame: the scan does not count them again as garbage.
  if (reason != RejectReason::Garbage) rejectedEnd_ = std::max(rejectedEnd_, offset + length);
  sink.onRejection(Rejection{reason, offset, length});
}

void PacketFramer::closeGarbageRun(uint64_t end, FrameSink &sink) {
  if (!inGarbage_) return;
  inGarbage_ = false;
  if (end > garbageStart_) {
    stats_.garbageBytes += end - garbageStart_;
    reject(RejectReason::Garbage, garbageStart_, static_cast<uint32_t>(end - garbageStart_), sink);
  }
}

std::size_t PacketFramer::scan(const uint8_t *data, std::size_t n, uint64_t base, bool atEnd, FrameSink &sink) {
  std::size_t pos = 0;
  auto skipAsGarbage = [&](std::size_t to) {
    if (to == pos) return;
    if (!inGarbage_) {
      inGarbage_ = true;
      garbageStart_ = std::max(base + pos, rejectedEnd_);  // a run inside a rejected frame counts from its end
    }
    pos = to;
  };
  while (pos < n) {
    const std::size_t candidate = nextHeaderCandidate(data, pos, n);
    skipAsGarbage(candidate);
    if (pos >= n) break;
    const uint8_t header = data[pos];
    if (pos + 1 >= n) {
      if (!atEnd) break;
      skipAsGarbage(pos + 1);
      break;
    }
    if (data[pos + 1] != header) {
      skipAsGarbage(pos + 1);
      continue;
    }
    if (pos + 4 > n) {  // need dst and size
      if (!atEnd) break;
      closeGarbageRun(base + pos, sink);
      reject(RejectReason::Truncated, base + pos, static_cast<uint32_t>(n - pos), sink);
      skipAsGarbage(pos + 1);
      continue;
    }
    const uint8_t size = data[pos + 3];
    if (size < frame::kMinSizeField) {
      closeGarbageRun(base + pos, sink);
      reject(RejectReason::BadSize, base + pos, 4, sink);
      skipAsGarbage(pos + 1);
      continue;
    }
    const std::size_t frameLength = std::size_t{size} + 5;
    if (pos + frameLength > n) {
      if (!atEnd) break;
      closeGarbageRun(base + pos, sink);
      reject(RejectReason::Truncated, base + pos, static_cast<uint32_t>(n - pos), sink);
      skipAsGarbage(pos + 1);
      continue;
    }
    const uint8_t *body = data + pos + 2;  // dst … last payload byte
    unsigned sum = 0;
    for (std::size_t i = 0; i < std::size_t{size} + 2; ++i) sum += body[i];
    if (static_cast<uint8_t>(sum) != data[pos + frameLength - 1]) {
      closeGarbageRun(base + pos, sink);
      reject(RejectReason::BadChecksum, base + pos, static_cast<uint32_t>(frameLength), sink);
      skipAsGarbage(pos + 1);  // a good frame may start inside the rejected one
      continue;
    }
    closeGarbageRun(base + pos, sink);
    const auto kind = static_cast<PacketKind>(header);
    const uint8_t dst = body[0];
    const bool kindAccepted = kind == PacketKind::Report ? options_.acceptReports : options_.acceptCommands;
    if (!kindAccepted) {
      reject(RejectReason::UnexpectedKind, base + pos, static_cast<uint32_t>(frameLength), sink);
    } else if (options_.filterDestination && dst != options_.ownId && dst != frame::kBroadcastId) {
      reject(RejectReason::WrongDestination, base + pos, static_cast<uint32_t>(frameLength), sink);
    } else {
      scratch_.kind = kind;
      scratch_.dst = dst;
      scratch_.src = body[2];
      scratch_.type = body[3];
      scratch_.payloadSize = static_cast<uint8_t>(size - frame::kMinSizeField);
      std::memcpy(scratch_.payloadBytes.data(), body + 4, scratch_.payloadSize);
      ++stats_.packets;
      sink.onPacket(scratch_, base + pos);
    }
    pos += frameLength;
  }
  return pos;
}

void PacketFramer::feed(std::span<const uint8_t> bytes, FrameSink &sink) {
  stats_.bytes += bytes.size();
  if (pending_.empty()) {
    // Common case: scan the caller's bytes in place and keep only the unfinished tail.
    const uint64_t base = pendingOffset_;
    const std::size_t used = scan(bytes.data(), bytes.size(), base, false, sink);
    pending_.assign(bytes.begin() + static_cast<std::ptrdiff_t>(used), bytes.end());
    pendingOffset_ = base + used;
    return;
  }
  pending_.insert(pending_.end(), bytes.begin(), bytes.end());
  const std::size_t used = scan(pending_.data(), pending_.size(), pendingOffset_, false, sink);
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(used));
  pendingOffset_ += used;
}

void PacketFramer::finish(FrameSink &sink) {
  const std::size_t used = scan(pending_.data(), pending_.size(), pendingOffset_, true, sink);
  pendingOffset_ += used;
  pending_.clear();
  closeGarbageRun(pendingOffset_, sink);
}

void PacketFramer::reset() {
  pendingOffset_ += pending_.size();
  pending_.clear();
  inGarbage_ = false;
}

}  // namespace cairn
