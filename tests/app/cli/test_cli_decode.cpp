// `cairn decode` and `cairn --help` as a user runs them: bytes on stdin, JSON lines out.
#include "protocol/layout_loader.h"
#include "protocol/payload_codec.h"

#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryFile>
#include <QtTest>

using namespace cairn;

namespace {
struct Run {
  int exitCode = -1;
  QList<QJsonObject> lines;
  QString stdErr;
  QString stdOut;
};

Run runCairn(const QStringList &args, const QByteArray &input = {}) {
  QProcess p;
  p.start(QStringLiteral(CAIRN_BIN_DIR "/cairn"), args);
  p.waitForStarted();
  p.write(input);
  p.closeWriteChannel();
  p.waitForFinished(30000);
  Run r;
  r.exitCode = p.exitCode();
  r.stdOut = QString::fromUtf8(p.readAllStandardOutput());
  r.stdErr = QString::fromUtf8(p.readAllStandardError());
  for (const auto &line : r.stdOut.split('\n', Qt::SkipEmptyParts)) r.lines << QJsonDocument::fromJson(line.toUtf8()).object();
  return r;
}

QByteArray frameBytes(PacketKind kind, uint8_t dst, uint8_t src, const char *name, const FieldInputs &values) {
  const auto *pl = builtinRobotLayout()->findByName(name);
  const auto bytes = buildFrame(kind, dst, src, pl->type, encodePayload(*pl, values).bytes);
  return QByteArray(reinterpret_cast<const char *>(bytes.data()), qsizetype(bytes.size()));
}
}  // namespace

class TestCliDecode : public QObject {
  Q_OBJECT
  QByteArray stream_;

 private slots:
  void initTestCase() {
    stream_ = QByteArray("\x01\x02\x03", 3);
    stream_ += frameBytes(PacketKind::Report, 0, 3, "CompassData",
                          {{"heading", {123.45}}, {"mx", {1}}, {"my", {-2}}, {"mz", {3}}, {"field", {48.5}}, {"accepted", {1}}});
    QByteArray broken =
        frameBytes(PacketKind::Report, 0, 3, "BatteryData", {{"voltage", {12.5}}, {"current", {-0.25}}, {"charge", {80}}});
    broken[broken.size() - 1] = char(broken[broken.size() - 1] + 1);
    stream_ += broken;
    stream_ += frameBytes(PacketKind::Command, 5, 254, "Velocity", {{"v", {0.25}}, {"w", {-0.5}}});
  }

  void printsAcceptedAndRejectedFramesThenASummary() {
    const Run r = runCairn({"decode"}, stream_);
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(r.lines.size(), 4);
    const QJsonObject compass = r.lines[0];
    QCOMPARE(compass["ok"].toBool(), true);
    QCOMPARE(compass["kind"].toString(), QString("report"));
    QCOMPARE(compass["src"].toInt(), 3);
    QCOMPARE(compass["offset"].toInt(), 3);
    QCOMPARE(compass["name"].toString(), QString("CompassData"));
    QCOMPARE(compass["fields"].toObject()["heading"].toDouble(), 123.45);
    QCOMPARE(compass["fields"].toObject()["my"].toDouble(), -0.2 * 10);
    QVERIFY(compass["payload"].toString().startsWith("3930"));  // 12345 little-endian
    QCOMPARE(r.lines[1]["ok"].toBool(), false);
    QCOMPARE(r.lines[1]["reason"].toString(), QString("bad_checksum"));
    QCOMPARE(r.lines[2]["kind"].toString(), QString("command"));
    QCOMPARE(r.lines[2]["fields"].toObject()["w"].toDouble(), -0.5);
    const QJsonObject summary = r.lines[3]["summary"].toObject();
    QCOMPARE(summary["packets"].toInt(), 2);
    QCOMPARE(summary["rejected"].toObject()["bad_checksum"].toInt(), 1);
  }

  // Issue 20: a frame cut off at the end of the input was counted as truncated and again
  // as garbage.
  void aFrameCutOffAtTheEndIsCountedOnceAsTruncated() {
    QByteArray cut = frameBytes(
        PacketKind::Report, 254, 9, "BootUp",
        {{"firmware_version", {1}}, {"robot_class", {0}}, {"module_mask", {2}}, {"tick_ms", {20}}, {"boot_count", {1}}});
    cut.chop(4);
    const Run r = runCairn({"decode", "--show-garbage"}, cut);
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(r.lines.size(), 2);
    QCOMPARE(r.lines[0]["reason"].toString(), QString("truncated"));
    QCOMPARE(r.lines[0]["length"].toInt(), int(cut.size()));
    const QJsonObject summary = r.lines[1]["summary"].toObject();
    QCOMPARE(summary["rejected"].toObject()["truncated"].toInt(), 1);
    QCOMPARE(summary["rejected"].toObject()["garbage"].toInt(), 0);
    QCOMPARE(summary["garbage_bytes"].toInt(), 0);
  }

  void idFiltersLikeARobotWould() {
    const Run r = runCairn({"decode", "--id", "5"}, stream_);
    QCOMPARE(r.exitCode, 0);
    int accepted = 0, wrongDst = 0;
    for (const auto &l : r.lines) {
      accepted += l["ok"].toBool();
      wrongDst += l["reason"].toString() == "wrong_destination";
    }
    QCOMPARE(accepted, 2);  // the broadcast compass report and the velocity command for 5
    QCOMPARE(wrongDst, 0);
    const Run r9 = runCairn({"decode", "--id", "9"}, stream_);
    int accepted9 = 0, wrongDst9 = 0;
    for (const auto &l : r9.lines) {
      accepted9 += l["ok"].toBool();
      wrongDst9 += l["reason"].toString() == "wrong_destination";
    }
    QCOMPARE(accepted9, 1);  // only the broadcast compass report
    QCOMPARE(wrongDst9, 1);  // the command for robot 5
  }

  void badArgumentsAndFilesGiveClearMessages() {
    Run r = runCairn({"decode", "--id", "0"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.stdErr.contains("--id needs a device ID"), qPrintable(r.stdErr));
    r = runCairn({"decode", "--frobnicate"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.stdErr.contains("unknown or incomplete argument '--frobnicate'"));
    QTemporaryFile layout;
    QVERIFY(layout.open());
    layout.write(
        "{\"layout\": \"x\", \"packets\": [ {\"type\": 1, \"name\": \"A\", \"direction\": \"report\", \"fields\": [{\"name\": "
        "\"v\", \"type\": \"u9\"}]}]}");
    layout.close();
    r = runCairn({"decode", "--layout", layout.fileName()});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.stdErr.contains("packets[0].fields[0].type: unknown type 'u9'"), qPrintable(r.stdErr));
    r = runCairn({"frobnicate"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.stdErr.contains("unknown subcommand"));
  }

  void helpListsEverySubcommand() {
    const Run r = runCairn({"--help"});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.stdOut.contains("decode"));
    QVERIFY(r.stdOut.contains("usage: cairn"));
  }

  void aCustomLayoutDecodesWithoutCode() {
    QTemporaryFile layout;
    QVERIFY(layout.open());
    layout.write(R"({"layout": "weather-rover", "packets": [
      {"type": 200, "name": "Weather", "direction": "report", "fields": [
        {"name": "temperature", "type": "i16", "scale": 0.01, "unit": "degC"},
        {"name": "humidity", "type": "u8", "unit": "%"}]}]})");
    layout.close();
    const QByteArray bytes("\x2a\x2a\x00\x05\x0b\xc8\x2e\xfb\x37", 9);  // -12.34 degC, 55 %
    QByteArray withChecksum = bytes;
    unsigned sum = 0;
    for (int i = 2; i < bytes.size(); ++i) sum += uint8_t(bytes[i]);
    withChecksum.append(char(sum & 0xFF));
    const Run r = runCairn({"decode", "--layout", layout.fileName()}, withChecksum);
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(r.lines[0]["name"].toString(), QString("Weather"));
    QCOMPARE(r.lines[0]["fields"].toObject()["temperature"].toDouble(), -12.34);
    QCOMPARE(r.lines[0]["fields"].toObject()["humidity"].toInt(), 55);
  }
};

QTEST_GUILESS_MAIN(TestCliDecode)
#include "test_cli_decode.moc"
