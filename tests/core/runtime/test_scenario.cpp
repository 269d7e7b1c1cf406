// The scenario reader (core/runtime/scenario) on the fuzz target's seed corpus: the shipped
// scenarios, a minimal one and a broken one, each whole and cut short, through the
// properties of tests/fuzz/scenario_fuzz.cpp (a broken one aborts).
#include "fuzz/corpus_replay.h"
#include "fuzz/scenario_fuzz.h"
#include "runtime/scenario.h"

#include <QtTest>

class TestScenario : public QObject {
  Q_OBJECT
 private slots:
  void fuzzEntryTakesTheSeedCorpus() { QVERIFY(cairn::test::replayFuzzCorpus("scenario", cairnFuzzScenario, 512) >= 4); }

  void shippedScenariosLoad() {
    QString error;
    for (const char *name : {"thesis-office.json", "building-4.json"})
      QVERIFY2(
          cairn::runtime::loadScenario(QStringLiteral(CAIRN_SOURCE_DIR "/resources/scenarios/") + QLatin1String(name), &error),
          qPrintable(error));
  }

  // A robot's "vision": the simulator's vision heading options, each field optional (the
  // simulator's defaults otherwise), only with "vision" among its sensors.
  void visionOptions() {
    const QString maps = QStringLiteral(CAIRN_SOURCE_DIR "/resources/maps");
    const auto parse = [&](const QByteArray &robot, QString *error) {
      return cairn::runtime::parseScenario(
          "{\"world\": \"office_lines.xml\", \"robots\": [{\"id\": 1, \"start\": [1, 6, 0], " + robot + "}]}", maps,
          QStringLiteral("v.json"), error);
    };
    QString error;
    const auto s = parse(R"("sensors": ["imu", "vision"], "vision": {"rate_hz": 2, "latency_s": 0.35, "dropout": 0.2})", &error);
    QVERIFY2(s, qPrintable(error));
    const auto &v = s->robots[0].vision;
    QVERIFY(v);
    QCOMPARE(v->rateHz, 2.0);
    QCOMPARE(v->latency, 0.35);
    QCOMPARE(v->dropout, 0.2);
    QCOMPARE(v->sigmaDeg, cairn::sim::VisionHeadingOptions{}.sigmaDeg);
    QCOMPARE(v->boundDeg, cairn::sim::VisionHeadingOptions{}.boundDeg);
    QVERIFY(!parse(R"("sensors": ["vision"])", &error)->robots[0].vision);  // the simulator's defaults
    const QList<QPair<QByteArray, QString>> broken{
        {R"("vision": {"rate_hz": 2})", "robots[0].vision: needs \"vision\" in the robot's sensors"},
        {R"("sensors": ["vision"], "vision": {"rate": 2})", "robots[0].vision.rate: unknown field"},
        {R"("sensors": ["vision"], "vision": {"rate_hz": 0})", "robots[0].vision.rate_hz: needs a number above 0 to 50"},
        {R"("sensors": ["vision"], "vision": {"dropout": 1.5})", "robots[0].vision.dropout: needs a number from 0 to 1"},
        {R"("sensors": ["vision"], "vision": [5, 0.2])", "robots[0].vision: needs an object"},
    };
    for (const auto &[robot, expected] : broken) {
      QVERIFY2(!parse(robot, &error), robot.constData());
      QVERIFY2(error.contains(expected), qPrintable(error));
    }
  }
};

QTEST_GUILESS_MAIN(TestScenario)
#include "test_scenario.moc"
