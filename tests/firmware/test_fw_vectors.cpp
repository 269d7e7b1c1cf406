// The shared test vectors (tests/core/protocol/data/vectors.json), seen from the firmware:
// each case is built from its field values with the firmware's encoder and compared
// byte for byte, each frame is parsed by the firmware's receiver, every command is
// accepted by a robot, and the firmware's layout tables agree with the layout file.
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSet>
#include <QtTest>

#include <cmath>

#include "fake_robot.h"

namespace {
QJsonObject loadJson(const QString &path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) qFatal("cannot open %s", qPrintable(path));
  return QJsonDocument::fromJson(f.readAll()).object();
}

double scaleOf(const cr_field &f) { return std::pow(10.0, f.scale_exp10); }

void writeScalar(const cr_field &f, uint8_t *member, double value) {
  if (f.type == CR_T_F32) {
    const float v = float(value);
    std::memcpy(member, &v, 4);
    return;
  }
  const int64_t raw = std::llround(value / scaleOf(f));
  std::memcpy(member, &raw, cr_type_size(f.type));  // little-endian host
}

double readScalar(const cr_field &f, const uint8_t *member) {
  switch (f.type) {
    case CR_T_U8: return member[0] * scaleOf(f);
    case CR_T_I8: return int8_t(member[0]) * scaleOf(f);
    case CR_T_U16: {
      uint16_t v;
      std::memcpy(&v, member, 2);
      return v * scaleOf(f);
    }
    case CR_T_I16: {
      int16_t v;
      std::memcpy(&v, member, 2);
      return v * scaleOf(f);
    }
    case CR_T_U32: {
      uint32_t v;
      std::memcpy(&v, member, 4);
      return v * scaleOf(f);
    }
    case CR_T_I32: {
      int32_t v;
      std::memcpy(&v, member, 4);
      return v * scaleOf(f);
    }
    case CR_T_F32: {
      float v;
      std::memcpy(&v, member, 4);
      return v;
    }
    default: return NAN;
  }
}

// Fills a packet struct from the vector's field values (names as the layout file expands them).
void fill(const cr_layout *layout, uint8_t *base, const QJsonObject &values, QSet<QString> &used) {
  for (int i = 0; i < layout->count; ++i) {
    const cr_field &f = layout->fields[i];
    const QString name = QString::fromLatin1(f.name);
    if (f.type == CR_T_GROUP) {
      for (int c = 0; c < f.group_count; ++c) {
        const cr_field &sub = f.group[c];
        const QString key = name + "." + QString::fromLatin1(sub.name);
        const QJsonArray a = values.value(key).toArray();
        used.insert(key);
        for (int k = 0; k < a.size(); ++k) writeScalar(sub, base + f.offset + k * f.stride + sub.offset, a[k].toDouble());
        if (f.count_mode == CR_COUNT_REST) {  // the depth camera's points: the length member is a u16
          const uint16_t n = uint16_t(a.size());
          std::memcpy(base + f.count_offset, &n, 2);
        }
      }
    } else if (f.count_mode != CR_COUNT_ONE) {
      const QJsonArray a = values.value(name).toArray();
      used.insert(name);
      for (int k = 0; k < a.size(); ++k) writeScalar(f, base + f.offset + k * f.stride, a[k].toDouble());
      if (f.count_mode == CR_COUNT_REST) {
        const uint16_t n = uint16_t(a.size());
        std::memcpy(base + f.count_offset, &n, 2);
      }
    } else {
      used.insert(name);
      writeScalar(f, base + f.offset, values.value(name).toDouble());
    }
  }
}

bool near(double a, double b) { return std::fabs(a - b) <= 1e-6 * std::max(1.0, std::fabs(b)); }

// Compares a decoded struct with the vector's values; returns a complaint or "".
QString compare(const cr_layout *layout, const uint8_t *base, const QJsonObject &values) {
  for (int i = 0; i < layout->count; ++i) {
    const cr_field &f = layout->fields[i];
    const QString name = QString::fromLatin1(f.name);
    if (f.type == CR_T_GROUP) {
      for (int c = 0; c < f.group_count; ++c) {
        const QString key = name + "." + QString::fromLatin1(f.group[c].name);
        const QJsonArray a = values.value(key).toArray();
        if (f.count_mode == CR_COUNT_REST && (base[f.count_offset] | base[f.count_offset + 1] << 8) != a.size())
          return key + " (length)";
        for (int k = 0; k < a.size(); ++k)
          if (!near(readScalar(f.group[c], base + f.offset + k * f.stride + f.group[c].offset), a[k].toDouble())) return key;
      }
    } else if (f.count_mode != CR_COUNT_ONE) {
      const QJsonArray a = values.value(name).toArray();
      const int n =
          f.count_mode == CR_COUNT_FIELD ? base[f.count_offset] : (base[f.count_offset] | base[f.count_offset + 1] << 8);
      if (n != a.size()) return name + " (length)";
      for (int k = 0; k < a.size(); ++k)
        if (!near(readScalar(f, base + f.offset + k * f.stride), a[k].toDouble())) return name;
    } else if (!near(readScalar(f, base + f.offset), values.value(name).toDouble())) {
      return name;
    }
  }
  return {};
}

QString camelCase(const QString &snake) {
  QString out;
  for (const QString &part : snake.split('_')) out += part.left(1).toUpper() + part.mid(1);
  return out;
}

QString typeName(uint8_t t) {
  static const char *names[] = {"u8", "i8", "u16", "i16", "u32", "i32", "f32", "group"};
  return names[t];
}

// Checks one firmware field list against the layout file's list; returns a complaint or "".
QString sameFields(const cr_field *fields, int count, const QJsonArray &json, const QString &where) {
  if (count != json.size()) return where + QString(": %1 fields, the file has %2").arg(count).arg(json.size());
  for (int i = 0; i < count; ++i) {
    const cr_field &f = fields[i];
    const QJsonObject j = json[i].toObject();
    const QString at = where + "." + j.value("name").toString();
    if (QString::fromLatin1(f.name) != j.value("name").toString()) return at + ": name " + f.name;
    if (j.contains("fields")) {
      if (f.type != CR_T_GROUP) return at + ": not a group";
      QString inner = sameFields(f.group, f.group_count, j.value("fields").toArray(), at);
      if (!inner.isEmpty()) return inner;
      continue;
    }
    if (typeName(f.type) != j.value("type").toString()) return at + ": type " + typeName(f.type);
    if (f.member_size != cr_type_size(f.type)) return at + ": struct member of the wrong size";
    const double scale = j.value("scale").toDouble(1.0);
    if (std::fabs(scaleOf(f) - scale) > 1e-12 * scale) return at + ": scale";
    const QString countRule = j.value("count").toString();
    if ((countRule == "rest") != (f.count_mode == CR_COUNT_REST)) return at + ": count rule";
    if ((!countRule.isEmpty() && countRule != "rest") != (f.count_mode == CR_COUNT_FIELD)) return at + ": count rule";
    const bool fileRange = j.contains("min") || j.contains("max");
    // The firmware may check more than the file says only where the file's description
    // fixes the values (append: "0 replaces, 1 appends").
    const bool documentedRange = at == "Waypoints.append";
    if (fileRange != bool(f.has_range) && !(f.has_range && (j.contains("enum") || documentedRange)))
      return at + ": range present?";
    if (fileRange && f.type == CR_T_F32) {
      if (float(j.value("min").toDouble()) != f.f_min || float(j.value("max").toDouble()) != f.f_max) return at + ": f32 range";
    } else if (fileRange) {
      const int64_t lo = std::llround(std::ceil(j.value("min").toDouble() / scale - 1e-9));
      const int64_t hi = std::llround(std::floor(j.value("max").toDouble() / scale + 1e-9));
      if (lo != f.raw_min || hi != f.raw_max)
        return at + QString(": raw range %1..%2, file %3..%4").arg(f.raw_min).arg(f.raw_max).arg(lo).arg(hi);
    } else if (f.has_range && documentedRange) {
      if (f.raw_min != 0 || f.raw_max != 1) return at + ": range";
    } else if (f.has_range && j.contains("enum")) {
      const QStringList keys = j.value("enum").toObject().keys();
      for (int64_t v = f.raw_min; v <= f.raw_max; ++v)
        if (!keys.contains(QString::number(v))) return at + ": range outside the enum";
    }
  }
  return {};
}
}  // namespace

class TestFwVectors : public QObject {
  Q_OBJECT
  QJsonObject vectors_;
  QJsonObject layoutFile_;

 private slots:
  void initTestCase() {
    vectors_ = loadJson(QStringLiteral(CAIRN_TESTS_DIR "/core/protocol/data/vectors.json"));
    layoutFile_ = loadJson(QStringLiteral(CAIRN_SOURCE_DIR "/resources/protocol/cairn-robot.json"));
    QVERIFY(vectors_.value("cases").toArray().size() > 40);
    QVERIFY(vectors_.value("invalid").toArray().size() >= 4);
  }

  void firmwareTablesMatchTheLayoutFile() {
    const QJsonArray modules = layoutFile_.value("modules").toArray();
    QCOMPARE(modules.size(), int(CR_MODULE_COUNT));
    for (const auto &mv : modules) {
      const QJsonObject m = mv.toObject();
      const cr_module_info *info = cr_module_find(uint8_t(m.value("id").toInt()));
      QVERIFY(info);
      QCOMPARE(QString::fromLatin1(info->name), m.value("name").toString());
      QCOMPARE(QString::fromLatin1(info->settings_layout->name), m.value("name").toString());
      QString err = sameFields(info->settings_layout->fields, info->settings_layout->count, m.value("settings").toArray(),
                               m.value("name").toString() + ".settings");
      QVERIFY2(err.isEmpty(), qPrintable(err));
      err = sameFields(info->data_layout->fields, info->data_layout->count, m.value("data").toArray(),
                       m.value("name").toString() + ".data");
      QVERIFY2(err.isEmpty(), qPrintable(err));
    }
    for (const auto &pv : layoutFile_.value("packets").toArray()) {
      const QJsonObject p = pv.toObject();
      const cr_layout *parts[2];
      const uint8_t header = p.value("direction").toString() == "report" ? CR_HEADER_REPORT : CR_HEADER_COMMAND;
      QCOMPARE(int(cr_packet_layout(header, uint8_t(p.value("type").toInt()), parts)), 1);
      QCOMPARE(QString::fromLatin1(parts[0]->name), p.value("name").toString());
      const QString err = sameFields(parts[0]->fields, parts[0]->count, p.value("fields").toArray(), p.value("name").toString());
      QVERIFY2(err.isEmpty(), qPrintable(err));
    }
  }

  void everyCaseIsBuiltByTheFirmwareEncoder() {
    for (const auto &value : vectors_.value("cases").toArray()) {
      const QJsonObject c = value.toObject();
      const QString name = c.value("name").toString();
      const bool report = c.value("kind").toString() == "report";
      const uint8_t type = uint8_t(c.value("type").toInt());
      const cr_layout *parts[2];
      const int count = cr_packet_layout(report ? CR_HEADER_REPORT : CR_HEADER_COMMAND, type, parts);
      QVERIFY2(count > 0, qPrintable(name + ": the firmware has no layout"));
      // The packet's name, expanded as the layout file's loader does.
      QString expected = QString::fromLatin1(parts[count - 1]->name);
      if (count == 2)
        expected = (report ? "" : "Update") + camelCase(expected) + "Settings";
      else if (report && type > CR_PT_MODULE_DATA_BASE && type <= CR_PT_MODULE_DATA_BASE + CR_MODULE_COUNT)
        expected = camelCase(expected) + "Data";
      QCOMPARE(expected, c.value("packet").toString());

      const QJsonObject fields = c.value("fields").toObject();
      std::vector<uint8_t> payload(CR_MAX_PAYLOAD);
      cr_writer w;
      cr_writer_init(&w, payload.data(), CR_MAX_PAYLOAD);
      QSet<QString> used;
      for (int i = 0; i < count; ++i) {
        alignas(8) uint8_t storage[4096] = {};
        fill(parts[i], storage, fields, used);
        cr_layout_encode(parts[i], storage, &w);
      }
      QVERIFY2(!w.overflow, qPrintable(name));
      const QStringList keys = fields.keys();
      QCOMPARE(used, QSet<QString>(keys.begin(), keys.end()));
      std::vector<uint8_t> frame(CR_MAX_FRAME);
      frame.resize(cr_frame_build(frame.data(), report ? CR_HEADER_REPORT : CR_HEADER_COMMAND, uint8_t(c.value("dst").toInt()),
                                  uint8_t(c.value("src").toInt()), type, payload.data(), w.length));
      const QByteArray hex = QByteArray(reinterpret_cast<const char *>(frame.data()), qsizetype(frame.size())).toHex();
      QVERIFY2(hex == c.value("hex").toString().toLatin1(),
               qPrintable(name + "\n  firmware " + hex + "\n  vector   " + c.value("hex").toString()));
    }
  }

  void everyCaseIsParsedByTheFirmwareReceiver() {
    for (const auto &value : vectors_.value("cases").toArray()) {
      const QJsonObject c = value.toObject();
      const QString name = c.value("name").toString();
      const bool report = c.value("kind").toString() == "report";
      const QByteArray bytes = QByteArray::fromHex(c.value("hex").toString().toLatin1());
      cr_framer framer;
      cr_framer_init(&framer, report ? CR_HEADER_REPORT : CR_HEADER_COMMAND, uint8_t(c.value("dst").toInt()));
      std::vector<Report> got;
      cr_framer_feed(
          &framer, reinterpret_cast<const uint8_t *>(bytes.constData()), size_t(bytes.size()),
          [](void *ctx, const cr_packet *p) {
            static_cast<std::vector<Report> *>(ctx)->push_back(
                Report{p->dst, p->src, p->type, std::vector<uint8_t>(p->payload, p->payload + p->payload_length)});
          },
          &got);
      QVERIFY2(got.size() == 1, qPrintable(name));
      QCOMPARE(int(got[0].src), c.value("src").toInt());
      QCOMPARE(int(got[0].type), c.value("type").toInt());
      const cr_layout *parts[2];
      const int count = cr_packet_layout(report ? CR_HEADER_REPORT : CR_HEADER_COMMAND, got[0].type, parts);
      cr_reader r;
      cr_reader_init(&r, got[0].payload.data(), uint16_t(got[0].payload.size()));
      for (int i = 0; i < count; ++i) {
        alignas(8) uint8_t storage[4096] = {};
        QVERIFY2(cr_layout_decode(parts[i], &r, storage) == CR_DECODE_OK, qPrintable(name));
        const QString wrong = compare(parts[i], storage, c.value("fields").toObject());
        QVERIFY2(wrong.isEmpty(), qPrintable(name + ": " + wrong));
      }
      QCOMPARE(int(cr_reader_remaining(&r)), 0);
    }
  }

  void everyCommandCaseIsAcceptedByARobot() {
    for (const auto &value : vectors_.value("cases").toArray()) {
      const QJsonObject c = value.toObject();
      if (c.value("kind").toString() != "command") continue;
      FakeRobot robot(5);
      robot.hw.sent.clear();
      const QByteArray bytes = QByteArray::fromHex(c.value("hex").toString().toLatin1());
      cr_robot_receive(robot.robot, reinterpret_cast<const uint8_t *>(bytes.constData()), size_t(bytes.size()));
      robot.tick();
      QCOMPARE(robot.robot->rx_packets, uint32_t(1));
      QVERIFY2(ackStatus(robot.reports(), uint8_t(c.value("type").toInt())) == CR_ACK_OK, qPrintable(c.value("name").toString()));
    }
  }

  void everyInvalidFrameIsRejectedForItsReason() {
    for (const auto &value : vectors_.value("invalid").toArray()) {
      const QJsonObject c = value.toObject();
      const QString name = c.value("name").toString();
      const QByteArray bytes = QByteArray::fromHex(c.value("hex").toString().toLatin1());
      const uint8_t header = uint8_t(bytes[0]);
      cr_framer framer;
      cr_framer_init(&framer, header, uint8_t(c.value("receiver").toInt(254)));
      int packets = 0;
      cr_framer_feed(
          &framer, reinterpret_cast<const uint8_t *>(bytes.constData()), size_t(bytes.size()),
          [](void *ctx, const cr_packet *) { ++*static_cast<int *>(ctx); }, &packets);
      QVERIFY2(packets == 0, qPrintable(name));
      const QString reason = c.value("reason").toString();
      const cr_framer_stats &s = framer.stats;
      const uint32_t counted = reason == "bad_checksum"        ? s.bad_checksum
                               : reason == "bad_size"          ? s.bad_size
                               : reason == "wrong_destination" ? s.wrong_destination
                                                               : 0;
      QVERIFY2(counted == 1, qPrintable(name + ": not counted as " + reason));
    }
  }
};

QTEST_APPLESS_MAIN(TestFwVectors)
#include "test_fw_vectors.moc"
