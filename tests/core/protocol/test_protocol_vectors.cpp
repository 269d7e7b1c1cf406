// The shared test vectors (tests/core/protocol/data/vectors.json): the console's framer and
// decoder must read exactly what the firmware tests build, byte for byte.
#include "protocol/layout_loader.h"
#include "protocol/packet_framer.h"
#include "protocol/payload_codec.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QtTest>

using namespace cairn;

namespace {
std::vector<uint8_t> fromHex(const QString &hex) {
  const QByteArray raw = QByteArray::fromHex(hex.toLatin1());
  return {raw.begin(), raw.end()};
}
}  // namespace

class TestProtocolVectors : public QObject {
  Q_OBJECT
  QJsonObject vectors_;
  ProtocolLayoutPtr layout_ = builtinRobotLayout();

 private slots:
  void initTestCase() {
    QFile f(QStringLiteral(CAIRN_TESTS_DIR "/core/protocol/data/vectors.json"));
    QVERIFY2(f.open(QIODevice::ReadOnly), "tests/core/protocol/data/vectors.json is missing");
    QJsonParseError err;
    const auto doc = QJsonDocument::fromJson(f.readAll(), &err);
    QVERIFY2(err.error == QJsonParseError::NoError, qPrintable(err.errorString()));
    vectors_ = doc.object();
    QVERIFY(vectors_.value("cases").toArray().size() > 40);
  }

  void everyValidVectorDecodesToItsMeaning() {
    for (const auto &value : vectors_.value("cases").toArray()) {
      const QJsonObject c = value.toObject();
      const QString name = c.value("name").toString();
      const auto bytes = fromHex(c.value("hex").toString());
      PacketFramer framer;
      std::vector<Packet> got;
      CallbackSink sink([&](const Packet &p, uint64_t) { got.push_back(p); });
      framer.feed(bytes, sink);
      framer.finish(sink);
      QVERIFY2(got.size() == 1, qPrintable(name));
      const Packet &p = got[0];
      QCOMPARE(QString::fromLatin1(toString(p.kind).data()), c.value("kind").toString());
      QCOMPARE(int(p.dst), c.value("dst").toInt());
      QCOMPARE(int(p.src), c.value("src").toInt());
      QCOMPARE(int(p.type), c.value("type").toInt());
      QCOMPARE(buildFrame(p), bytes);

      const PacketLayout *layout = layout_->find(p.kind, p.type);
      QVERIFY2(layout, qPrintable(name + ": no layout"));
      QCOMPARE(QString::fromStdString(layout->name), c.value("packet").toString());
      const auto decoded = decodePayload(*layout, p.payload());
      QVERIFY2(decoded.ok(), qPrintable(name + ": " + QString::fromStdString(decoded.error)));
      const QJsonObject fields = c.value("fields").toObject();
      QCOMPARE(std::size_t(fields.size()), decoded.fields.size());
      FieldInputs inputs;
      for (auto it = fields.begin(); it != fields.end(); ++it) {
        const FieldValue *v = decoded.find(it.key().toStdString());
        QVERIFY2(v, qPrintable(name + ": no field " + it.key()));
        std::vector<double> expected;
        if (it.value().isArray())
          for (const auto &e : it.value().toArray()) expected.push_back(e.toDouble());
        else
          expected.push_back(it.value().toDouble());
        QVERIFY2(v->values.size() == expected.size(), qPrintable(name + "." + it.key()));
        for (std::size_t i = 0; i < expected.size(); ++i)
          QVERIFY2(
              std::abs(v->values[i] - expected[i]) <= 1e-6 * std::max(1.0, std::abs(expected[i])),
              qPrintable(QStringLiteral("%1.%2[%3]: %4 != %5").arg(name, it.key()).arg(i).arg(v->values[i]).arg(expected[i])));
        inputs[it.key().toStdString()] = expected;
      }
      // and the console's encoder builds the same payload from the meaning
      const auto enc = encodePayload(*layout, inputs);
      QVERIFY2(enc.ok(), qPrintable(name + ": " + QString::fromStdString(enc.error)));
      QVERIFY2(enc.bytes == std::vector<uint8_t>(p.payload().begin(), p.payload().end()), qPrintable(name));
    }
  }

  void everyInvalidVectorIsRejectedForItsReason() {
    const auto invalid = vectors_.value("invalid").toArray();
    QVERIFY(invalid.size() >= 4);
    for (const auto &value : invalid) {
      const QJsonObject c = value.toObject();
      const QString name = c.value("name").toString();
      FramerOptions o;
      o.filterDestination = true;
      o.ownId = static_cast<uint8_t>(c.value("receiver").toInt(frame::kConsoleId));
      PacketFramer framer(o);
      std::vector<Rejection> rejections;
      std::size_t packets = 0;
      CallbackSink sink([&](const Packet &, uint64_t) { ++packets; }, [&](const Rejection &r) { rejections.push_back(r); });
      framer.feed(fromHex(c.value("hex").toString()), sink);
      framer.finish(sink);
      QVERIFY2(packets == 0, qPrintable(name));
      QVERIFY2(!rejections.empty(), qPrintable(name));
      QCOMPARE(QString::fromLatin1(toString(rejections.front().reason).data()), c.value("reason").toString());
    }
  }
};

QTEST_APPLESS_MAIN(TestProtocolVectors)
#include "test_protocol_vectors.moc"
