#pragma once
// One line of the packet log, formatted once when it arrives so redraws only copy text.

#include "links/link.h"
#include "team/coordinator.h"

#include <QByteArray>
#include <QString>

namespace cairn::widgets {

struct PacketLogEntry {
  enum class Kind { Report, DecodeFailure, Rejection, Command };

  Kind kind = Kind::Report;
  qint64 timeMs = 0;  ///< console clock, ms since the epoch
  int robot = -1;     ///< source ID (a command: its destination); -1 for a rejected frame (it belongs to a link)
  QString link;       ///< link name, set for rejections
  int type = -1;      ///< packet type byte; -1 for rejections
  QString name;       ///< layout name, or "rejected: <reason>"
  QString fields;     ///< "name=value unit, …", the decode error, or the rejection's place
  QString rawHex;     ///< the whole frame as hex bytes
  /// For exports with every value as a number: the payload and the layout that decodes it
  /// (shared, so it outlives a layout the wizard replaced meanwhile); null when undecodable.
  QByteArray payload;
  ProtocolLayoutPtr layout;
  const PacketLayout *packetLayout = nullptr;

  /// The key the per-type counts use: the name, or the type number when the layout has none.
  QString typeKey() const;
  QString directionText() const;

  static PacketLogEntry fromReport(const DecodedReport &report);
  static PacketLogEntry fromDecodeFailure(uint8_t robot, const ReceivedPacket &packet, const QString &error);
  static PacketLogEntry fromRejection(const QString &link, const Rejection &rejection, qint64 nowMs);
  /// A command the console sent, decoded by the robot's layout; `robot` is its destination.
  static PacketLogEntry fromCommand(uint8_t robot, const Packet &packet, const ProtocolLayoutPtr &layout, qint64 nowMs);

  bool isOutgoing() const { return kind == Kind::Command; }
};

/// "123.45 deg", "[1, 2, … 122 values] m": one field's value with its unit; long arrays are cut.
QString fieldValueText(const FieldValue &field);
/// "heading=123.45 deg, accepted=1"; long arrays are cut after a few values.
QString formatFields(const DecodedPayload &payload);
/// "2A 2A 00 0A …" of the frame the packet came in.
QString frameHex(const Packet &packet);

}  // namespace cairn::widgets
