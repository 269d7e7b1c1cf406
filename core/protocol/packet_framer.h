#pragma once
// Streaming frame scanner of SPEC §2 for the console side.
// Not thread-safe: each link worker owns one framer on its own thread.

#include "protocol/packet.h"

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

namespace cairn {

enum class RejectReason : uint8_t {
  Garbage,  ///< bytes skipped while looking for a header
  BadSize,  ///< size field below 2 (no room for src and type)
  BadChecksum,
  WrongDestination,  ///< a valid frame for another device
  UnexpectedKind,    ///< a valid frame of a direction this receiver does not take
  Truncated,         ///< the stream ended inside a frame
  Count_
};
constexpr std::size_t kRejectReasonCount = static_cast<std::size_t>(RejectReason::Count_);
std::string_view toString(RejectReason reason);

struct Rejection {
  RejectReason reason = RejectReason::Garbage;
  uint64_t offset = 0;  ///< stream offset of the first rejected byte
  uint32_t length = 0;  ///< bytes covered (for a frame: the frame as its size field claims)
};

struct FramerOptions {
  bool acceptReports = true;
  bool acceptCommands = true;
  bool filterDestination = false;  ///< keep only frames for ownId or broadcast
  uint8_t ownId = frame::kConsoleId;
};

struct FramerStats {
  uint64_t bytes = 0;
  uint64_t packets = 0;
  uint64_t garbageBytes = 0;                            ///< skipped outside any rejected frame (a byte counts once)
  std::array<uint64_t, kRejectReasonCount> rejected{};  ///< events per reason
  uint64_t rejectedCount(RejectReason r) const { return rejected[static_cast<std::size_t>(r)]; }
  /// Frames rejected, not counting garbage runs.
  uint64_t rejectedFrames() const;
};

/// Receives what the framer finds. Called synchronously from feed()/finish().
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void onPacket(const Packet &packet, uint64_t offset) = 0;
  virtual void onRejection(const Rejection &) {}
};

class PacketFramer {
 public:
  explicit PacketFramer(FramerOptions options = {}) : options_(options) {}

  /// Feeds the next chunk of the stream, of any size.
  void feed(std::span<const uint8_t> bytes, FrameSink &sink);
  /// The stream ended: a frame still incomplete is rejected as truncated and the bytes
  /// after its header are scanned again, so no complete frame inside it is lost.
  void finish(FrameSink &sink);
  /// Drops buffered bytes (a link reconnected); statistics are kept.
  void reset();

  const FramerStats &stats() const { return stats_; }
  const FramerOptions &options() const { return options_; }
  void setOptions(const FramerOptions &options) { options_ = options; }
  std::size_t bufferedBytes() const { return pending_.size(); }

 private:
  std::size_t scan(const uint8_t *data, std::size_t n, uint64_t base, bool atEnd, FrameSink &sink);
  void reject(RejectReason reason, uint64_t offset, uint32_t length, FrameSink &sink);
  void closeGarbageRun(uint64_t end, FrameSink &sink);

  FramerOptions options_;
  FramerStats stats_;
  std::vector<uint8_t> pending_;  ///< unconsumed tail: at most one frame's worth
  uint64_t pendingOffset_ = 0;    ///< stream offset of pending_[0]
  uint64_t garbageStart_ = 0;
  uint64_t rejectedEnd_ = 0;  ///< stream offset where the last rejected frame's bytes end
  bool inGarbage_ = false;
  Packet scratch_;
};

/// Adapts two callables to a FrameSink, for tests and tools.
class CallbackSink final : public FrameSink {
 public:
  using PacketFn = std::function<void(const Packet &, uint64_t)>;
  using RejectFn = std::function<void(const Rejection &)>;
  explicit CallbackSink(PacketFn onPacket, RejectFn onReject = {})
      : onPacket_(std::move(onPacket)), onReject_(std::move(onReject)) {}
  void onPacket(const Packet &p, uint64_t offset) override {
    if (onPacket_) onPacket_(p, offset);
  }
  void onRejection(const Rejection &r) override {
    if (onReject_) onReject_(r);
  }

 private:
  PacketFn onPacket_;
  RejectFn onReject_;
};

}  // namespace cairn
