#include "widgets/packet_log_entry.h"

#include <QStringList>

namespace cairn::widgets {

namespace {
// A laser fragment holds 122 ranges; the log shows the first few, the count says the rest.
constexpr std::size_t kShownArrayValues = 8;

QString valueText(const FieldSpec *spec, double value) {
  if (!spec) return QString::number(value);
  QString text = QString::fromStdString(formatValue(*spec, value));
  if (!spec->enumNames.empty()) {
    const std::string name = spec->enumName(static_cast<int64_t>(value));
    if (!name.empty()) text += QStringLiteral(" (%1)").arg(QString::fromStdString(name));
  }
  return text;
}
}  // namespace

QString fieldValueText(const FieldValue &field) {
  QString text;
  if (field.repeated) {
    QStringList values;
    for (std::size_t i = 0; i < field.values.size() && i < kShownArrayValues; ++i)
      values << valueText(field.spec, field.values[i]);
    if (field.values.size() > kShownArrayValues) values << QStringLiteral("… %1 values").arg(field.values.size());
    text = QLatin1Char('[') + values.join(QStringLiteral(", ")) + QLatin1Char(']');
  } else {
    text = valueText(field.spec, field.value());
  }
  if (field.spec && !field.spec->unit.empty()) text += QLatin1Char(' ') + QString::fromStdString(field.spec->unit);
  return text;
}

QString formatFields(const DecodedPayload &payload) {
  QStringList parts;
  parts.reserve(static_cast<qsizetype>(payload.fields.size()));
  for (const FieldValue &field : payload.fields)
    parts << QString::fromStdString(field.name) + QLatin1Char('=') + fieldValueText(field);
  return parts.join(QStringLiteral(", "));
}

QString frameHex(const Packet &packet) {
  const std::vector<uint8_t> bytes = buildFrame(packet);
  return QByteArray(reinterpret_cast<const char *>(bytes.data()), static_cast<qsizetype>(bytes.size())).toHex(' ').toUpper();
}

QString PacketLogEntry::typeKey() const {
  if (!name.isEmpty()) return name;
  return QStringLiteral("type 0x%1").arg(type, 2, 16, QLatin1Char('0'));
}

QString PacketLogEntry::directionText() const {
  switch (kind) {
    case Kind::Report: return QStringLiteral("in");
    case Kind::DecodeFailure: return QStringLiteral("in ✗");
    case Kind::Rejection: return QStringLiteral("rejected");
    case Kind::Command: return QStringLiteral("out");
  }
  return {};
}

PacketLogEntry PacketLogEntry::fromReport(const DecodedReport &report) {
  PacketLogEntry e;
  e.kind = Kind::Report;
  e.timeMs = report.receivedAtMs;
  e.robot = report.robot;
  e.type = report.packet.type;
  e.name = report.packetLayout ? QString::fromStdString(report.packetLayout->name) : QString();
  e.fields = formatFields(report.values);
  e.rawHex = frameHex(report.packet);
  if (report.packetLayout && report.values.ok()) {
    e.layout = report.layout;
    e.packetLayout = report.packetLayout;
    e.payload =
        QByteArray(reinterpret_cast<const char *>(report.packet.payload().data()), qsizetype(report.packet.payload().size()));
  }
  return e;
}

PacketLogEntry PacketLogEntry::fromDecodeFailure(uint8_t robot, const ReceivedPacket &packet, const QString &error) {
  PacketLogEntry e;
  e.kind = Kind::DecodeFailure;
  e.timeMs = packet.receivedAtMs;
  e.robot = robot;
  e.type = packet.packet.type;
  e.fields = error;
  e.rawHex = frameHex(packet.packet);
  return e;
}

PacketLogEntry PacketLogEntry::fromRejection(const QString &link, const Rejection &rejection, qint64 nowMs) {
  PacketLogEntry e;
  e.kind = Kind::Rejection;
  e.timeMs = nowMs;
  e.link = link;
  e.name =
      QStringLiteral("rejected: %1")
          .arg(QString::fromUtf8(toString(rejection.reason).data(), static_cast<qsizetype>(toString(rejection.reason).size())));
  e.fields = QStringLiteral("%1: %2 bytes at offset %3").arg(link).arg(rejection.length).arg(rejection.offset);
  return e;
}

PacketLogEntry PacketLogEntry::fromCommand(uint8_t robot, const Packet &packet, const ProtocolLayoutPtr &layout, qint64 nowMs) {
  PacketLogEntry e;
  e.kind = Kind::Command;
  e.timeMs = nowMs;
  e.robot = robot;
  e.type = packet.type;
  if (const PacketLayout *pl = layout ? layout->find(PacketKind::Command, packet.type) : nullptr) {
    e.name = QString::fromStdString(pl->name);
    const DecodedPayload values = decodePayload(*pl, packet.payload());
    e.fields = values.ok() ? formatFields(values) : QString::fromStdString(values.error);
    if (values.ok()) {
      e.layout = layout;
      e.packetLayout = pl;
      e.payload = QByteArray(reinterpret_cast<const char *>(packet.payload().data()), qsizetype(packet.payload().size()));
    }
  } else {
    e.fields = QStringLiteral("command type 0x%1 is not in the layout").arg(packet.type, 2, 16, QLatin1Char('0'));
  }
  e.rawHex = frameHex(packet);
  return e;
}

}  // namespace cairn::widgets
