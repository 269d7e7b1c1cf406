#pragma once
// Builds reports the way the coordinator hands them out, for feeding widgets in tests.

#include "protocol/payload_codec.h"
#include "team/coordinator.h"

#include <QTest>

namespace cairn::testing {

inline DecodedReport makeReport(const ProtocolLayoutPtr &layout, uint8_t robot, const char *packetName,
                                const FieldInputs &inputs, qint64 receivedAtMs) {
  DecodedReport report;
  report.packetLayout = layout->findByName(packetName);
  if (!report.packetLayout) qFatal("no packet %s in the layout", packetName);
  const EncodedPayload encoded = encodePayload(*report.packetLayout, inputs);
  if (!encoded.ok()) qFatal("cannot encode %s: %s", packetName, encoded.error.c_str());
  report.robot = robot;
  report.receivedAtMs = receivedAtMs;
  report.layout = layout;
  report.packet.kind = PacketKind::Report;
  report.packet.dst = frame::kConsoleId;
  report.packet.src = robot;
  report.packet.type = report.packetLayout->type;
  report.packet.setPayload(encoded.bytes);
  report.values = decodePayload(*report.packetLayout, report.packet.payload());
  return report;
}

inline FieldInputs compassData(double heading) {
  return {{"heading", {heading}}, {"mx", {20.5}}, {"my", {-3.1}}, {"mz", {40.0}}, {"field", {45.2}}, {"accepted", {1}}};
}

inline FieldInputs bootUp(int bootCount) {
  return {{"firmware_version", {0x0102}}, {"robot_class", {0}}, {"module_mask", {0x7FFE}}, {"tick_ms", {20}},
          {"boot_count", {double(bootCount)}}};
}

}  // namespace cairn::testing
