#include "protocol/layout_loader.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>

#include <cmath>
#include <set>

namespace cairn {

namespace {

struct ParseError {
  QString path;
  QString message;
};

QString typeName(const QJsonValue &v) {
  switch (v.type()) {
    case QJsonValue::Null: return "null";
    case QJsonValue::Bool: return "a boolean";
    case QJsonValue::Double: return "a number";
    case QJsonValue::String: return "a string";
    case QJsonValue::Array: return "an array";
    case QJsonValue::Object: return "an object";
    default: return "nothing";
  }
}

const QRegularExpression &identifier() {
  static const QRegularExpression re(QStringLiteral("^[A-Za-z_][A-Za-z0-9_]*$"));
  return re;
}

QString requireString(const QJsonObject &o, const char *key, const QString &path) {
  const QJsonValue v = o.value(QLatin1String(key));
  if (!v.isString() || v.toString().isEmpty())
    throw ParseError{path + "." + key, QStringLiteral("needs a non-empty string, found %1").arg(typeName(v))};
  return v.toString();
}

std::optional<double> optionalNumber(const QJsonObject &o, const char *key, const QString &path) {
  const QJsonValue v = o.value(QLatin1String(key));
  if (v.isUndefined()) return std::nullopt;
  if (!v.isDouble() || !std::isfinite(v.toDouble()))
    throw ParseError{path + "." + key, QStringLiteral("needs a number, found %1").arg(typeName(v))};
  return v.toDouble();
}

int integerIn(const QJsonValue &v, int lo, int hi, const QString &path) {
  // Packet types may be written as numbers or as "0x3E" strings.
  bool ok = v.isDouble();
  double d = v.toDouble();
  if (v.isString()) {
    const QString s = v.toString();
    const int value = s.startsWith("0x", Qt::CaseInsensitive) ? s.mid(2).toInt(&ok, 16) : s.toInt(&ok, 10);
    d = value;
  }
  if (!ok || d != std::floor(d) || d < lo || d > hi)
    throw ParseError{path, QStringLiteral("needs a whole number in %1…%2").arg(lo).arg(hi)};
  return static_cast<int>(d);
}

FieldSpec parseField(const QJsonValue &value, const QString &path, const std::vector<FieldSpec> &before, bool lastInList,
                     bool insideGroup) {
  if (!value.isObject()) throw ParseError{path, QStringLiteral("a field must be an object, found %1").arg(typeName(value))};
  const QJsonObject o = value.toObject();
  FieldSpec f;
  const QString name = requireString(o, "name", path);
  if (!identifier().match(name).hasMatch())
    throw ParseError{path + ".name", QStringLiteral("'%1' is not a valid field name (letters, digits, _)").arg(name)};
  f.name = name.toStdString();
  for (const auto &other : before)
    if (other.name == f.name) throw ParseError{path + ".name", QStringLiteral("field '%1' appears twice").arg(name)};
  f.unit = o.value("unit").toString().toStdString();
  f.description = o.value("description").toString().toStdString();
  f.min = optionalNumber(o, "min", path);
  f.max = optionalNumber(o, "max", path);
  if (f.min && f.max && *f.min > *f.max) throw ParseError{path, QStringLiteral("min is above max")};

  if (o.contains("fields")) {
    if (insideGroup) throw ParseError{path, QStringLiteral("groups cannot be nested")};
    const QJsonValue children = o.value("fields");
    if (!children.isArray() || children.toArray().isEmpty())
      throw ParseError{path + ".fields", QStringLiteral("a group needs a non-empty array of fields")};
    const QJsonArray arr = children.toArray();
    for (qsizetype i = 0; i < arr.size(); ++i)
      f.children.push_back(parseField(arr[i], QStringLiteral("%1.fields[%2]").arg(path).arg(i), f.children, false, true));
  } else {
    const QString type = requireString(o, "type", path);
    const auto t = fieldTypeFromString(type.toStdString());
    if (!t) throw ParseError{path + ".type", QStringLiteral("unknown type '%1' (use u8 i8 u16 i16 u32 i32 f32)").arg(type)};
    f.type = *t;
    f.scale = optionalNumber(o, "scale", path).value_or(1.0);
    if (f.scale == 0.0) throw ParseError{path + ".scale", QStringLiteral("scale must not be zero")};
  }

  if (o.contains("count")) {
    const QJsonValue c = o.value("count");
    if (c.isDouble()) {
      f.count = FieldCount::Fixed;
      f.fixedCount = integerIn(c, 1, 253, path + ".count");
    } else if (c.toString() == "rest") {
      if (!lastInList || insideGroup)
        throw ParseError{path + ".count", QStringLiteral("\"rest\" is allowed on the last field only")};
      f.count = FieldCount::Rest;
    } else if (c.isString()) {
      if (insideGroup) throw ParseError{path + ".count", QStringLiteral("fields inside a group may only have a fixed count")};
      f.count = FieldCount::ByField;
      f.countField = c.toString().toStdString();
      bool found = false;
      for (const auto &other : before)
        if (other.name == f.countField && !other.isGroup() && !other.isRepeated() && isInteger(other.type)) found = true;
      if (!found)
        throw ParseError{path + ".count", QStringLiteral("'%1' must name an earlier single integer field").arg(c.toString())};
    } else {
      throw ParseError{path + ".count", QStringLiteral("needs a number, \"rest\" or a field name, found %1").arg(typeName(c))};
    }
  }

  if (o.contains("enum")) {
    const QJsonValue e = o.value("enum");
    if (!e.isObject()) throw ParseError{path + ".enum", QStringLiteral("needs an object of value: name")};
    const QJsonObject eo = e.toObject();
    for (auto it = eo.begin(); it != eo.end(); ++it) {
      bool ok = false;
      const qlonglong raw = it.key().toLongLong(&ok);
      if (!ok || !it.value().isString())
        throw ParseError{path + ".enum." + it.key(), QStringLiteral("keys must be integers and values names")};
      f.enumNames.emplace_back(raw, it.value().toString().toStdString());
    }
  }
  return f;
}

std::vector<FieldSpec> parseFieldList(const QJsonValue &value, const QString &path) {
  if (value.isUndefined()) return {};
  if (!value.isArray()) throw ParseError{path, QStringLiteral("needs an array of fields, found %1").arg(typeName(value))};
  const QJsonArray arr = value.toArray();
  std::vector<FieldSpec> fields;
  for (qsizetype i = 0; i < arr.size(); ++i)
    fields.push_back(parseField(arr[i], QStringLiteral("%1[%2]").arg(path).arg(i), fields, i + 1 == arr.size(), false));
  std::size_t fixedBytes = 0;
  for (const auto &f : fields)
    if (f.count == FieldCount::One || f.count == FieldCount::Fixed)
      fixedBytes += f.elementSize() * static_cast<std::size_t>(f.count == FieldCount::Fixed ? f.fixedCount : 1);
  if (fixedBytes > frame::kMaxPayload)
    throw ParseError{path, QStringLiteral("the fields take %1 bytes, more than the 253 of one payload").arg(fixedBytes)};
  return fields;
}

QString lineColumn(const QByteArray &json, int offset) {
  int line = 1, column = 1;
  for (int i = 0; i < offset && i < json.size(); ++i) {
    if (json[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return QStringLiteral("line %1, column %2").arg(line).arg(column);
}

std::shared_ptr<ProtocolLayout> buildLayout(const QJsonObject &root) {
  auto layout = std::make_shared<ProtocolLayout>();
  layout->name = requireString(root, "layout", QStringLiteral("")).toStdString();
  layout->version = root.contains("version") ? integerIn(root.value("version"), 0, 1 << 30, ".version") : 1;
  layout->description = root.value("description").toString().toStdString();

  const QJsonValue modules = root.value("modules");
  if (!modules.isUndefined() && !modules.isArray()) throw ParseError{".modules", QStringLiteral("needs an array")};
  const QJsonArray marr = modules.toArray();
  for (qsizetype i = 0; i < marr.size(); ++i) {
    const QString path = QStringLiteral(".modules[%1]").arg(i);
    if (!marr[i].isObject()) throw ParseError{path, QStringLiteral("a module must be an object")};
    const QJsonObject m = marr[i].toObject();
    ModuleLayout module;
    module.id = static_cast<uint8_t>(integerIn(m.value("id"), 1, packet_type::kMaxModuleId, path + ".id"));
    module.name = requireString(m, "name", path).toStdString();
    if (!identifier().match(QString::fromStdString(module.name)).hasMatch())
      throw ParseError{path + ".name", QStringLiteral("not a valid module name")};
    module.title = m.value("title").toString(QString::fromStdString(module.name)).toStdString();
    module.settings = parseFieldList(m.value("settings"), path + ".settings");
    for (const auto &g : generalModuleSettings())
      for (const auto &f : module.settings)
        if (f.name == g.name)
          throw ParseError{path + ".settings",
                           QStringLiteral("'%1' is a general setting, listed automatically").arg(QString::fromStdString(f.name))};
    module.data = parseFieldList(m.value("data"), path + ".data");
    if (auto err = layout->addModule(std::move(module)); !err.empty()) throw ParseError{path, QString::fromStdString(err)};
  }

  const QJsonValue packets = root.value("packets");
  if (!packets.isUndefined() && !packets.isArray()) throw ParseError{".packets", QStringLiteral("needs an array")};
  const QJsonArray parr = packets.toArray();
  for (qsizetype i = 0; i < parr.size(); ++i) {
    const QString path = QStringLiteral(".packets[%1]").arg(i);
    if (!parr[i].isObject()) throw ParseError{path, QStringLiteral("a packet must be an object")};
    const QJsonObject p = parr[i].toObject();
    PacketLayout packet;
    packet.type = static_cast<uint8_t>(integerIn(p.value("type"), 0, 255, path + ".type"));
    packet.name = requireString(p, "name", path).toStdString();
    const QString direction = requireString(p, "direction", path);
    if (direction == "report")
      packet.kind = PacketKind::Report;
    else if (direction == "command")
      packet.kind = PacketKind::Command;
    else
      throw ParseError{path + ".direction", QStringLiteral("'%1' is neither \"report\" nor \"command\"").arg(direction)};
    packet.description = p.value("description").toString().toStdString();
    packet.fields = parseFieldList(p.value("fields"), path + ".fields");
    if (auto err = layout->addPacket(std::move(packet)); !err.empty()) throw ParseError{path, QString::fromStdString(err)};
  }
  if (layout->packets().empty()) throw ParseError{"", QStringLiteral("the layout describes no packets")};
  return layout;
}

QJsonArray fieldsToJson(const std::vector<FieldSpec> &fields) {
  QJsonArray arr;
  for (const auto &f : fields) {
    QJsonObject o;
    o["name"] = QString::fromStdString(f.name);
    if (f.isGroup()) {
      o["fields"] = fieldsToJson(f.children);
    } else {
      o["type"] = QString::fromLatin1(toString(f.type).data(), static_cast<qsizetype>(toString(f.type).size()));
      if (f.scale != 1.0) o["scale"] = f.scale;
    }
    if (!f.unit.empty()) o["unit"] = QString::fromStdString(f.unit);
    if (f.min) o["min"] = *f.min;
    if (f.max) o["max"] = *f.max;
    switch (f.count) {
      case FieldCount::One: break;
      case FieldCount::Fixed: o["count"] = f.fixedCount; break;
      case FieldCount::ByField: o["count"] = QString::fromStdString(f.countField); break;
      case FieldCount::Rest: o["count"] = "rest"; break;
    }
    if (!f.enumNames.empty()) {
      QJsonObject e;
      for (const auto &[raw, label] : f.enumNames) e[QString::number(raw)] = QString::fromStdString(label);
      o["enum"] = e;
    }
    if (!f.description.empty()) o["description"] = QString::fromStdString(f.description);
    arr.append(o);
  }
  return arr;
}

}  // namespace

LayoutLoadResult parseLayout(const QByteArray &json, const QString &sourceName) {
  QJsonParseError parseError;
  const QJsonDocument doc = QJsonDocument::fromJson(json, &parseError);
  if (parseError.error != QJsonParseError::NoError)
    return {nullptr, QStringLiteral("%1: %2: %3").arg(sourceName, lineColumn(json, parseError.offset), parseError.errorString())};
  if (!doc.isObject()) return {nullptr, sourceName + QStringLiteral(": the top level must be a JSON object")};
  try {
    return {buildLayout(doc.object()), {}};
  } catch (const ParseError &e) {
    const QString where = e.path.isEmpty() ? QString() : e.path.mid(e.path.startsWith('.') ? 1 : 0) + ": ";
    return {nullptr, QStringLiteral("%1: %2%3").arg(sourceName, where, e.message)};
  }
}

LayoutLoadResult loadLayoutFile(const QString &path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return {nullptr, QStringLiteral("%1: cannot open: %2").arg(path, file.errorString())};
  return parseLayout(file.readAll(), path);
}

namespace {
ProtocolLayoutPtr loadShipped(const char *resource) {
  auto result = loadLayoutFile(QString::fromLatin1(resource));
  // The shipped files are checked by the tests; failing here is a build defect.
  Q_ASSERT_X(result.ok(), "builtinRobotLayout", qPrintable(result.error));
  return result.layout;
}
}  // namespace

ProtocolLayoutPtr builtinRobotLayout() {
  static const ProtocolLayoutPtr layout = loadShipped(":/cairn/protocol/cairn-robot.json");
  return layout;
}

ProtocolLayoutPtr builtinRobotLayoutForFirmware(int firmwareVersion) {
  static const ProtocolLayoutPtr v1 = loadShipped(":/cairn/protocol/cairn-robot-v1.json");
  return firmwareVersion >= 0 && firmwareVersion < kTimedFirmwareVersion ? v1 : builtinRobotLayout();
}

bool isBuiltinRobotLayout(const ProtocolLayoutPtr &layout) {
  return layout && (layout == builtinRobotLayout() || layout == builtinRobotLayoutForFirmware(0));
}

QByteArray layoutToJson(const ProtocolLayout &layout) {
  QJsonObject root;
  root["layout"] = QString::fromStdString(layout.name);
  root["version"] = layout.version;
  if (!layout.description.empty()) root["description"] = QString::fromStdString(layout.description);
  QJsonArray modules;
  for (const auto &m : layout.modules()) {
    QJsonObject o;
    o["id"] = m.id;
    o["name"] = QString::fromStdString(m.name);
    o["title"] = QString::fromStdString(m.title);
    o["settings"] = fieldsToJson(m.settings);
    o["data"] = fieldsToJson(m.data);
    modules.append(o);
  }
  root["modules"] = modules;
  QJsonArray packets;
  for (const auto &p : layout.packets()) {
    if (p.role != ModuleRole::None) continue;
    QJsonObject o;
    o["type"] = p.type;
    o["name"] = QString::fromStdString(p.name);
    o["direction"] = p.kind == PacketKind::Report ? "report" : "command";
    if (!p.description.empty()) o["description"] = QString::fromStdString(p.description);
    o["fields"] = fieldsToJson(p.fields);
    packets.append(o);
  }
  root["packets"] = packets;
  return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

}  // namespace cairn
