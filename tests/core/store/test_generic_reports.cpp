// Reports no built-in sensor table knows (sensor_tables.h): a made-up anemometer module
// (tests/core/store/data/anemometer-robot.json) decoded by its layout and recorded through the
// real SessionRecorder and ReportWriter lands in generic_reports with its decoded fields,
// next to its raw packet, and exports as CSV (what `cairn export DB --table
// generic_reports` writes). Run on SQLite and, with the store_postgres fixture, PostgreSQL.
#include "core/store/test_database.h"
#include "support/report_builder.h"

#include "protocol/layout_loader.h"
#include "recording/session_recorder.h"
#include "store/csv_exporter.h"
#include "store/report_writer.h"
#include "store/schema.h"
#include "store/sensor_tables.h"

#include <QBuffer>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSqlQuery>
#include <QtTest>

using namespace cairn;
using cairn::test::countRows;

namespace {

DecodedReport decodedReport(const ProtocolLayoutPtr &layout, const char *packet, const FieldInputs &values, qint64 atMs) {
  return testing::makeReport(layout, 7, packet, values, atMs);
}

}  // namespace

class TestGenericReports : public test::DatabaseTest {
  Q_OBJECT

 private slots:
  void theDescriptionsCoverEveryReportTable() {
    QCOMPARE(Schema::reportTables(), sensor_tables::reportTableNames());
    QVERIFY(Schema::tables().contains(QStringLiteral("generic_reports")));
    QVERIFY(!Schema::reportTables().contains(QStringLiteral("generic_reports")));
    QVERIFY(sensor_tables::tableOfPacket("AnemometerData") == nullptr);
    QCOMPARE(QString::fromLatin1(sensor_tables::tableOfPacket("CompassData")->name), QStringLiteral("compass"));
  }

  void aReportNoTableKnowsIsRecordedWithItsFieldsAndExports() {
    const LayoutLoadResult loaded = loadLayoutFile(QStringLiteral(CAIRN_TESTS_DIR "/core/store/data/anemometer-robot.json"));
    QVERIFY2(loaded.ok(), qPrintable(loaded.error));
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    ReportWriter writer(db_->settings());
    QCOMPARE(writer.start(), QString());
    SessionRecorder recorder(db_->settings(), &writer);
    QCOMPARE(recorder.begin(QStringLiteral("windy")), QString());

    const DecodedReport wind = decodedReport(loaded.layout, "AnemometerData",
                                             {{"speed", {3.25}}, {"direction", {-1.5}}, {"gust", {4.5, 5.25, 6}}}, 1700000001250);
    QVERIFY(wind.packetLayout);
    QVERIFY2(wind.values.ok(), wind.values.error.c_str());
    const DecodedReport odo = decodedReport(loaded.layout, "DeadReckoningData", {{"v", {0.25}}, {"w", {-0.125}}}, 1700000001500);
    QVERIFY(odo.packetLayout);
    recorder.recordPackets(QStringLiteral("udp:5600"),
                           {ReceivedPacket{wind.packet, wind.receivedAtMs}, ReceivedPacket{odo.packet, odo.receivedAtMs}});
    recorder.recordReport(wind);
    recorder.recordReport(odo);
    QVERIFY(writer.flush());
    QCOMPARE(recorder.statistics().unmappedReports, 1u);
    QCOMPARE(recorder.statistics().mappedReports, 1u);
    QVERIFY(writer.statistics().failedAttempts == 0);

    QCOMPARE(countRows(c, QStringLiteral("raw_packets")), 2);
    QCOMPARE(countRows(c, QStringLiteral("generic_reports")), 1);
    QCOMPARE(countRows(c, QStringLiteral("odometry")), 1);
    QCOMPARE(countRows(c, QStringLiteral("encoders")), 0);  // no tick counts in this layout

    {
      QSqlQuery q(c.database());
      QVERIFY(q.exec(
          QStringLiteral("SELECT g.session_id, r.network_id, g.sensor_id, g.time_s, g.packet_name, g.packet_type, g.fields_json "
                         "FROM generic_reports g JOIN robots r ON r.id = g.robot_id")));
      QVERIFY(q.next());
      QCOMPARE(q.value(0).toLongLong(), recorder.sessionId());
      QCOMPARE(q.value(1).toInt(), 7);
      QVERIFY(q.value(2).isNull());
      QCOMPARE(q.value(3).toDouble(), 1700000001.25);
      QCOMPARE(q.value(4).toString(), QStringLiteral("AnemometerData"));
      QCOMPARE(q.value(5).toInt(), int(wind.packet.type));
      const QJsonObject fields = QJsonDocument::fromJson(q.value(6).toString().toUtf8()).object();
      QCOMPARE(fields.value(QStringLiteral("speed")).toDouble(), 3.25);
      QCOMPARE(fields.value(QStringLiteral("direction")).toDouble(), -1.5);
      QCOMPARE(fields.value(QStringLiteral("count")).toDouble(), 3.0);
      const QJsonArray gust = fields.value(QStringLiteral("gust")).toArray();
      QCOMPARE(gust.size(), qsizetype{3});
      QCOMPARE(gust.at(1).toDouble(), 5.25);
      QVERIFY(!q.next());
    }

    QBuffer csv;
    QVERIFY(csv.open(QIODevice::WriteOnly));
    qint64 rows = 0;
    QCOMPARE(CsvExporter::exportTable(c, QStringLiteral("generic_reports"), csv, &rows), QString());
    QCOMPARE(rows, qint64{1});
    const QList<QByteArray> lines = csv.data().split('\n');
    QCOMPARE(lines.value(0), QByteArray("id,session_id,robot_id,sensor_id,time_s,packet_name,packet_type,fields_json"));
    QVERIFY2(lines.value(1).contains(",1700000001.25,AnemometerData,"), lines.value(1).constData());
    QVERIFY2(lines.value(1).contains("\"\"gust\"\":[4.5,5.25,6]"), lines.value(1).constData());
    recorder.end();
  }
};

QTEST_GUILESS_MAIN(TestGenericReports)
#include "test_generic_reports.moc"
