#pragma once
// A protocol layout as the robot wizard edits it: per packet type and direction a table
// of fields, every cell the text the operator typed. toJson() writes the layout file
// format (docs/protocol.md) with the cells as typed, so validate() is the layout
// parser's own check; its messages get the packet and field named in words.
// Group fields show as a row of type "group" followed by rows named "group.child".
// Plain data, no thread affinity.

#include "protocol/layout_loader.h"

#include <QByteArray>
#include <QJsonObject>
#include <QList>
#include <QString>

#include <optional>

namespace cairn {

struct LayoutFieldRow {
  QString name, type, scale, unit, min, max, count, enumText, description;
  bool operator==(const LayoutFieldRow &) const = default;
};

struct LayoutPacketEntry {
  enum class Source { Packet, ModuleSettings, ModuleData };
  Source source = Source::Packet;
  int index = 0;      ///< into the layout's modules (module entries) or packets
  QString name;       ///< packet name; for module entries "<Module>Settings" or "<Module>Data"
  QString direction;  ///< "report" or "command" (module settings: report, and the Update command)
  QString typeText;   ///< "0x53"; module settings "0x12 / 0x72"
  QString description;
  QList<LayoutFieldRow> fields;
  /// "report 0x32 DeadReckoningData", for lists and messages.
  QString title() const;
};

class LayoutTable {
 public:
  /// Reads a layout file's JSON. Fails (with the parser's message) when it does not parse.
  static std::optional<LayoutTable> fromJson(const QByteArray &json, QString *error = nullptr);

  QString name;
  int version = 1;
  QList<LayoutPacketEntry> packets;

  /// A plain packet appended with one u8 field; returns its entry index.
  int addPacket(const QString &name, const QString &direction, int type);
  /// The layout file, cells as typed (numbers where the text is one).
  QByteArray toJson() const;
  /// The layout, or the parser's message with the place said in words.
  LayoutLoadResult validate(const QString &sourceName = QStringLiteral("layout")) const;

 private:
  QJsonObject root_;  ///< what the table does not show (descriptions, module titles) survives
  QString inWords(const QString &message, const QByteArray &json) const;
};

}  // namespace cairn
