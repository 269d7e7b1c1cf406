#pragma once
// Builds reports the way the coordinator hands them out, for feeding widgets in tests.

#include "protocol/payload_codec.h"
#include "team/coordinator.h"

#include <QTest>

namespace cairn::testing {

/// A report packet from `robot` to the console: `packetName` of `layout` encoded from
/// `inputs` (fails the run if the layout has no such packet or the inputs do not encode).
inline Packet reportPacket(const ProtocolLayoutPtr &layout, uint8_t robot, const char *packetName, const FieldInputs &inputs) {
  const PacketLayout *packetLayout = layout->findByName(packetName);
  if (!packetLayout) qFatal("no packet %s in the layout", packetName);
  const EncodedPayload encoded = encodePayload(*packetLayout, inputs);
  if (!encoded.ok()) qFatal("cannot encode %s: %s", packetName, encoded.error.c_str());
  Packet packet;
  packet.kind = PacketKind::Report;
  packet.dst = frame::kConsoleId;
  packet.src = robot;
  packet.type = packetLayout->type;
  packet.setPayload(encoded.bytes);
  return packet;
}

/// reportPacket() decoded again, as the coordinator hands a report out.
inline DecodedReport makeReport(const ProtocolLayoutPtr &layout, uint8_t robot, const char *packetName, const FieldInputs &inputs,
                                qint64 receivedAtMs) {
  DecodedReport report;
  report.packet = reportPacket(layout, robot, packetName, inputs);
  report.packetLayout = layout->findByName(packetName);
  report.robot = robot;
  report.receivedAtMs = receivedAtMs;
  report.layout = layout;
  report.values = decodePayload(*report.packetLayout, report.packet.payload());
  return report;
}

inline FieldInputs compassData(double heading) {
  return {{"heading", {heading}}, {"mx", {20.5}}, {"my", {-3.1}}, {"mz", {40.0}}, {"field", {45.2}}, {"accepted", {1}}};
}

inline FieldInputs bootUp(int bootCount) {
  return {{"firmware_version", {0x0102}},
          {"robot_class", {0}},
          {"module_mask", {0x7FFE}},
          {"tick_ms", {20}},
          {"boot_count", {double(bootCount)}}};
}

}  // namespace cairn::testing
