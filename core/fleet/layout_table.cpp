#include "fleet/layout_table.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QRegularExpression>

namespace cairn {

namespace {

QString numberText(const QJsonValue &v) {
  if (v.isDouble()) return QString::number(v.toDouble(), 'g', 12);
  if (v.isString()) return v.toString();
  return {};
}

// A cell as typed: a number when it reads as one, else the text, so the parser judges it.
QJsonValue cellValue(const QString &text) {
  const QString t = text.trimmed();
  bool ok = false;
  const double d = t.toDouble(&ok);
  if (ok) return d;
  return t;
}

QString enumText(const QJsonObject &e) {
  QStringList parts;
  for (auto it = e.begin(); it != e.end(); ++it) parts << QStringLiteral("%1=%2").arg(it.key(), it.value().toString());
  return parts.join(QStringLiteral("; "));
}

QJsonValue enumValue(const QString &text) {
  QJsonObject o;
  for (const QString &part : text.split(QRegularExpression(QStringLiteral("[;,]")), Qt::SkipEmptyParts)) {
    const qsizetype eq = part.indexOf(QLatin1Char('='));
    if (eq < 0) return text;  // not value=name: the parser says what it needs
    o[part.left(eq).trimmed()] = part.mid(eq + 1).trimmed();
  }
  return o;
}

void addRows(const QJsonArray &fields, const QString &prefix, QList<LayoutFieldRow> &rows) {
  for (const QJsonValue &value : fields) {
    const QJsonObject f = value.toObject();
    LayoutFieldRow row;
    row.name = prefix + f.value(QLatin1String("name")).toString();
    row.type = f.contains(QLatin1String("fields")) ? QStringLiteral("group") : f.value(QLatin1String("type")).toString();
    row.scale = numberText(f.value(QLatin1String("scale")));
    row.unit = f.value(QLatin1String("unit")).toString();
    row.min = numberText(f.value(QLatin1String("min")));
    row.max = numberText(f.value(QLatin1String("max")));
    row.count = numberText(f.value(QLatin1String("count")));
    row.enumText = enumText(f.value(QLatin1String("enum")).toObject());
    row.description = f.value(QLatin1String("description")).toString();
    rows.append(row);
    if (f.contains(QLatin1String("fields")))
      addRows(f.value(QLatin1String("fields")).toArray(), row.name + QLatin1Char('.'), rows);
  }
}

QJsonObject fieldObject(const LayoutFieldRow &row, const QString &name) {
  QJsonObject o;
  o[QLatin1String("name")] = name;
  if (row.type.trimmed() == QLatin1String("group"))
    o[QLatin1String("fields")] = QJsonArray();
  else
    o[QLatin1String("type")] = row.type.trimmed();
  if (!row.scale.trimmed().isEmpty()) o[QLatin1String("scale")] = cellValue(row.scale);
  if (!row.unit.trimmed().isEmpty()) o[QLatin1String("unit")] = row.unit.trimmed();
  if (!row.min.trimmed().isEmpty()) o[QLatin1String("min")] = cellValue(row.min);
  if (!row.max.trimmed().isEmpty()) o[QLatin1String("max")] = cellValue(row.max);
  if (!row.count.trimmed().isEmpty()) o[QLatin1String("count")] = cellValue(row.count);
  if (!row.enumText.trimmed().isEmpty()) o[QLatin1String("enum")] = enumValue(row.enumText);
  if (!row.description.trimmed().isEmpty()) o[QLatin1String("description")] = row.description.trimmed();
  return o;
}

// Rows back to the nested field list: "g.x" rows go into the group row "g" just before them.
QJsonArray fieldArray(const QList<LayoutFieldRow> &rows) {
  QJsonArray out;
  QString group;
  QJsonArray children;
  QJsonObject groupObject;
  auto closeGroup = [&] {
    if (group.isEmpty()) return;
    groupObject[QLatin1String("fields")] = children;
    out.append(groupObject);
    group.clear();
    children = {};
  };
  for (const LayoutFieldRow &row : rows) {
    const QString name = row.name.trimmed();
    if (!group.isEmpty() && name.startsWith(group + QLatin1Char('.'))) {
      children.append(fieldObject(row, name.mid(group.size() + 1)));
      continue;
    }
    closeGroup();
    if (row.type.trimmed() == QLatin1String("group")) {
      group = name;
      groupObject = fieldObject(row, name);
    } else {
      out.append(fieldObject(row, name));
    }
  }
  closeGroup();
  return out;
}

QString hexType(int type) {
  return QStringLiteral("0x%1").arg(type, 2, 16, QLatin1Char('0')).toUpper().replace(QLatin1String("0X"), QLatin1String("0x"));
}

}  // namespace

QString LayoutPacketEntry::title() const { return QStringLiteral("%1 %2 %3").arg(direction, typeText, name); }

std::optional<LayoutTable> LayoutTable::fromJson(const QByteArray &json, QString *error) {
  const LayoutLoadResult parsed = parseLayout(json);
  if (!parsed.ok()) {
    if (error) *error = parsed.error;
    return std::nullopt;
  }
  LayoutTable t;
  t.root_ = QJsonDocument::fromJson(json).object();
  t.name = t.root_.value(QLatin1String("layout")).toString();
  t.version = parsed.layout->version;
  const QJsonArray modules = t.root_.value(QLatin1String("modules")).toArray();
  for (qsizetype i = 0; i < modules.size(); ++i) {
    const QJsonObject m = modules[i].toObject();
    const ModuleLayout *ml = parsed.layout->moduleByName(m.value(QLatin1String("name")).toString().toStdString());
    const int id = ml ? ml->id : 0;
    const QString base = QString::fromStdString(camelCase(m.value(QLatin1String("name")).toString().toStdString()));
    const QString title = m.value(QLatin1String("title")).toString(m.value(QLatin1String("name")).toString());
    LayoutPacketEntry settings;
    settings.source = LayoutPacketEntry::Source::ModuleSettings;
    settings.index = int(i);
    settings.name = base + QStringLiteral("Settings");
    settings.direction = QStringLiteral("report+command");
    settings.typeText = QStringLiteral("%1/%2").arg(hexType(packet_type::kModuleSettingsBase + id),
                                                    hexType(packet_type::kUpdateSettingsBase + id));
    settings.description =
        QStringLiteral("%1 settings after the four general ones (also the Update%2Settings command)").arg(title, base);
    addRows(m.value(QLatin1String("settings")).toArray(), {}, settings.fields);
    LayoutPacketEntry data;
    data.source = LayoutPacketEntry::Source::ModuleData;
    data.index = int(i);
    data.name = base + QStringLiteral("Data");
    data.direction = QStringLiteral("report");
    data.typeText = hexType(packet_type::kModuleDataBase + id);
    data.description = QStringLiteral("%1 data").arg(title);
    addRows(m.value(QLatin1String("data")).toArray(), {}, data.fields);
    t.packets << settings << data;
  }
  const QJsonArray packets = t.root_.value(QLatin1String("packets")).toArray();
  for (qsizetype i = 0; i < packets.size(); ++i) {
    const QJsonObject p = packets[i].toObject();
    LayoutPacketEntry e;
    e.index = int(i);
    e.name = p.value(QLatin1String("name")).toString();
    e.direction = p.value(QLatin1String("direction")).toString();
    const QJsonValue type = p.value(QLatin1String("type"));
    e.typeText = type.isDouble() ? hexType(type.toInt()) : type.toString();
    e.description = p.value(QLatin1String("description")).toString();
    addRows(p.value(QLatin1String("fields")).toArray(), {}, e.fields);
    t.packets << e;
  }
  return t;
}

int LayoutTable::addPacket(const QString &packetName, const QString &direction, int type) {
  QJsonArray packets = root_.value(QLatin1String("packets")).toArray();
  LayoutPacketEntry e;
  e.index = int(packets.size());
  e.name = packetName;
  e.direction = direction;
  e.typeText = hexType(type);
  e.fields.append(LayoutFieldRow{QStringLiteral("value"), QStringLiteral("u8"), {}, {}, {}, {}, {}, {}, {}});
  packets.append(QJsonObject{});
  root_[QLatin1String("packets")] = packets;
  this->packets.append(e);
  return int(this->packets.size()) - 1;
}

QByteArray LayoutTable::toJson() const {
  QJsonObject root = root_;
  root[QLatin1String("layout")] = name;
  root[QLatin1String("version")] = version;
  QJsonArray modules = root.value(QLatin1String("modules")).toArray();
  QJsonArray packetArray = root.value(QLatin1String("packets")).toArray();
  QList<bool> keepPacket(packetArray.size(), false);
  for (const LayoutPacketEntry &e : packets) {
    if (e.source == LayoutPacketEntry::Source::Packet) {
      if (e.index < 0 || e.index >= packetArray.size()) continue;
      QJsonObject p = packetArray[e.index].toObject();
      p[QLatin1String("type")] = e.typeText.trimmed();
      p[QLatin1String("name")] = e.name.trimmed();
      p[QLatin1String("direction")] = e.direction.trimmed();
      p[QLatin1String("fields")] = fieldArray(e.fields);
      packetArray[e.index] = p;
      keepPacket[e.index] = true;
    } else {
      if (e.index < 0 || e.index >= modules.size()) continue;
      QJsonObject m = modules[e.index].toObject();
      m[e.source == LayoutPacketEntry::Source::ModuleSettings ? QLatin1String("settings") : QLatin1String("data")] =
          fieldArray(e.fields);
      modules[e.index] = m;
    }
  }
  // Packets removed from the table leave the file too.
  QJsonArray kept;
  for (qsizetype i = 0; i < packetArray.size(); ++i)
    if (keepPacket[i]) kept.append(packetArray[i]);
  root[QLatin1String("modules")] = modules;
  root[QLatin1String("packets")] = kept;
  return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

LayoutLoadResult LayoutTable::validate(const QString &sourceName) const {
  const QByteArray json = toJson();
  LayoutLoadResult result = parseLayout(json, sourceName);
  if (!result.ok()) result.error = inWords(result.error, json);
  return result;
}

// "layout: packets[3].fields[1].type: unknown type …" →
// "layout: packet 'Velocity' (command 0x53), field 2 'w', type: unknown type …".
QString LayoutTable::inWords(const QString &message, const QByteArray &json) const {
  const QJsonObject root = QJsonDocument::fromJson(json).object();
  static const QRegularExpression path(
      QStringLiteral(R"((modules|packets)\[(\d+)\](?:\.(settings|data|fields)\[(\d+)\](?:\.fields\[(\d+)\])?)?\.?(\w*))"));
  const QRegularExpressionMatch m = path.match(message);
  if (!m.hasMatch()) return message;
  const int i = m.captured(2).toInt();
  QString words;
  QJsonArray fields;
  if (m.captured(1) == QLatin1String("packets")) {
    const QJsonObject p = root.value(QLatin1String("packets")).toArray().at(i).toObject();
    words = QStringLiteral("packet '%1' (%2 %3)")
                .arg(p.value(QLatin1String("name")).toString(), p.value(QLatin1String("direction")).toString(),
                     numberText(p.value(QLatin1String("type"))));
    fields = p.value(QLatin1String("fields")).toArray();
  } else {
    const QJsonObject mod = root.value(QLatin1String("modules")).toArray().at(i).toObject();
    words = QStringLiteral("module '%1'")
                .arg(mod.value(QLatin1String("title")).toString(mod.value(QLatin1String("name")).toString()));
    if (!m.captured(3).isEmpty()) {
      words += QLatin1Char(' ') + m.captured(3);
      fields = mod.value(m.captured(3)).toArray();
    }
  }
  if (!m.captured(4).isEmpty()) {
    const int j = m.captured(4).toInt();
    const QJsonObject f = fields.at(j).toObject();
    words += QStringLiteral(", field %1 '%2'").arg(j + 1).arg(f.value(QLatin1String("name")).toString());
    if (!m.captured(5).isEmpty()) {
      const int k = m.captured(5).toInt();
      words += QStringLiteral(" member '%1'")
                   .arg(f.value(QLatin1String("fields")).toArray().at(k).toObject().value(QLatin1String("name")).toString());
    }
  }
  if (!m.captured(6).isEmpty()) words += QStringLiteral(", %1").arg(m.captured(6));
  QString out = message;
  out.replace(m.capturedStart(), m.capturedLength(), words);
  return out;
}

}  // namespace cairn
