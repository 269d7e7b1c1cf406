#pragma once
// The frame of SPEC §2: header(2) dst size src type payload checksum.
// Plain C++ so the firmware tests, the fuzzer and the benchmarks use it without Qt.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace cairn {

/// Direction of a frame, told apart by its header bytes.
enum class PacketKind : uint8_t {
  Report = 0x2A,   ///< agent → coordinator, header 2A 2A
  Command = 0x23,  ///< coordinator → agent, header 23 23
};

namespace frame {
constexpr uint8_t kBroadcastId = 0;
constexpr uint8_t kConsoleId = 254;  ///< default ID of the coordinator
constexpr std::size_t kHeaderBytes = 2;
constexpr std::size_t kOverheadBytes = 7;  ///< header(2), dst, size, src, type, checksum
constexpr std::size_t kMaxPayload = 253;
constexpr std::size_t kMaxFrame = kMaxPayload + kOverheadBytes;
constexpr uint8_t kMinSizeField = 2;  ///< src + type with an empty payload
// Byte positions inside a whole frame.
constexpr std::size_t kDstOffset = 2;
constexpr std::size_t kSizeOffset = 3;
constexpr std::size_t kSrcOffset = 4;
constexpr std::size_t kTypeOffset = 5;
}  // namespace frame

std::string_view toString(PacketKind kind);

/// One accepted frame. The payload is stored inline: framing allocates nothing.
struct Packet {
  PacketKind kind = PacketKind::Report;
  uint8_t dst = 0;
  uint8_t src = 0;
  uint8_t type = 0;
  uint8_t payloadSize = 0;
  std::array<uint8_t, frame::kMaxPayload> payloadBytes{};

  std::span<const uint8_t> payload() const { return {payloadBytes.data(), payloadSize}; }
  /// Returns false (and copies nothing) when the payload does not fit one frame.
  bool setPayload(std::span<const uint8_t> bytes);
};

/// Sum modulo 256 of dst … last payload byte: covers the size byte too (SPEC §2 decision).
uint8_t frameChecksum(std::span<const uint8_t> fromDstToPayloadEnd);

/// Appends the whole frame of `packet` to `out`.
void appendFrame(std::vector<uint8_t> &out, const Packet &packet);
std::vector<uint8_t> buildFrame(const Packet &packet);
/// Convenience builder; returns an empty vector when the payload is over 253 bytes.
std::vector<uint8_t> buildFrame(PacketKind kind, uint8_t dst, uint8_t src, uint8_t type, std::span<const uint8_t> payload);

}  // namespace cairn

// Declared next to the type so any include order works for queued signals and QVariant.
// Guarded: without Qt (firmware tests, fuzzers built on their own) the header stays plain C++.
#ifdef QT_CORE_LIB
#include <QMetaType>
Q_DECLARE_METATYPE(cairn::Packet)
#endif
