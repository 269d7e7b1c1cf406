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
};

QTEST_GUILESS_MAIN(TestScenario)
#include "test_scenario.moc"
