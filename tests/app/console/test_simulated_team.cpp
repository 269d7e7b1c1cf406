// The window with the built-in simulated team: real `cairn-robot` processes on
// pseudo-terminals. Skipped when the firmware's host build is not in the build tree.
#include "console/main_window.h"
#include "runtime/simulated_team.h"
#include "widgets/module_settings_widget.h"
#include "widgets/robot_list_widget.h"

#include "console_harness.h"
#include "support/team_harness.h"

#include <QDoubleSpinBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTest>

#include <csignal>

using namespace cairn;

namespace {
const QString kRobotProgram = testing::robotProgram();
constexpr int kCompass = 6;

// With CAIRN_TEST_SCREENSHOTS=DIR the test saves what the window looks like, for review.
void saveLook(QWidget &window, const QString &name) {
  const QString dir = qEnvironmentVariable("CAIRN_TEST_SCREENSHOTS");
  if (dir.isEmpty()) return;
  window.resize(1400, 900);
  QTest::qWait(300);
  window.grab().save(dir + QLatin1Char('/') + name);
}
}  // namespace

class TestSimulatedTeam : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void missingProgramIsReportedNotFatal();
  void teamComesUpAndTakesAnUpdate();
  void linkComesBackAfterARobotRestart();
};

void TestSimulatedTeam::initTestCase() {
  QStandardPaths::setTestModeEnabled(true);  // EEPROM files go to a test folder, not the user's
  if (const QString problem = testing::simulateWithRobotProgram(); !problem.isEmpty()) QSKIP(qPrintable(problem));
}

void TestSimulatedTeam::missingProgramIsReportedNotFatal() {
  qputenv("CAIRN_ROBOT_BIN", "/nonexistent/cairn-robot");
  console::ConsoleOptions options;
  console::MainWindow window(options);
  window.start();
  qputenv("CAIRN_ROBOT_BIN", kRobotProgram.toLocal8Bit());
  QVERIFY(window.simulationProblem().contains(QStringLiteral("CAIRN_ROBOT_BIN=/nonexistent/cairn-robot")));
  QVERIFY(window.links().isEmpty());
}

void TestSimulatedTeam::teamComesUpAndTakesAnUpdate() {
  console::ConsoleOptions options;
  options.simulatedRobots = 2;
  auto window = std::make_unique<console::MainWindow>(options);
  window->show();
  window->start();
  QVERIFY2(window->simulationProblem().isEmpty(), qPrintable(window->simulationProblem()));
  auto *team = window->findChild<runtime::SimulatedTeam *>();
  QVERIFY(team);
  QCOMPARE(team->robotIds(), (QList<int>{1, 2}));
  QTRY_COMPARE_WITH_TIMEOUT(window->robotList()->rowCount(), 2, 10000);
  // The window selects the first robot it hears from; which one that is depends on timing.
  window->robotList()->selectRobot(1);
  QTRY_COMPARE_WITH_TIMEOUT(window->robotList()->selectedRobot(), 1, 2000);

  // The form fills from the robot, an edit goes out and is read back.
  widgets::ModuleSettingsWidget *settings = window->moduleSettings();
  settings->setCurrentModule(kCompass);
  window->findChild<QTabWidget *>()->setCurrentWidget(settings);
  auto *update = settings->findChild<QPushButton *>(QStringLiteral("updateButton"));
  QTRY_VERIFY_WITH_TIMEOUT(update->isEnabled(), 5000);
  // The data box follows the periodic compass reports (drawn by the frame timer).
  QTRY_VERIFY_WITH_TIMEOUT(settings->lastDataTimeMs() > 0, 3000);
  const qint64 firstData = settings->lastDataTimeMs();
  QTRY_VERIFY_WITH_TIMEOUT(settings->lastDataTimeMs() > firstData, 3000);
  QDoubleSpinBox *declination = settings->editor(QStringLiteral("declination"))->spinBox();
  const double next = declination->value() > 10 ? 3.25 : 12.75;
  declination->setValue(next);
  QCOMPARE(settings->editedFields(), QStringList{QStringLiteral("declination")});
  saveLook(*window, QStringLiteral("settings-edited.png"));
  update->click();
  QTRY_VERIFY_WITH_TIMEOUT(settings->statusText().startsWith(QStringLiteral("Update:")), 5000);
  QVERIFY2(settings->statusText().contains(QStringLiteral("holds the new")), qPrintable(settings->statusText()));
  QVERIFY(settings->editedFields().isEmpty());
  QCOMPARE(declination->value(), next);

  // An out-of-range value is refused by the robot; the edit stays marked.
  RequestResult refused;
  QSignalSpy finished(window->coordinator(), &Coordinator::requestFinished);
  window->coordinator()->updateModuleSettings(1, kCompass,
                                              {{"enable", {1}},
                                               {"scan_interval", {5}},
                                               {"auto_report", {1}},
                                               {"report_interval", {50}},
                                               {"field_threshold", {250}},
                                               {"declination", {0}}});
  QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 5000);
  QVERIFY(!finished.first().first().value<RequestResult>().ok);
  QTest::qWait(100);
  saveLook(*window, QStringLiteral("settings-after-update.png"));

  // Closing the window ends the robots.
  window->close();
  QCOMPARE(team->runningCount(), 0);
  window.reset();
}

void TestSimulatedTeam::linkComesBackAfterARobotRestart() {
  testing::RobotProcess robot(7);
  QCOMPARE(robot.start(), QString());

  console::MainWindow window(testing::consoleOn(robot));
  window.start();
  QSignalSpy rebooted(window.coordinator(), &Coordinator::robotRebooted);
  QTRY_COMPARE_WITH_TIMEOUT(window.robotList()->rowCount(), 1, 10000);

  QVERIFY(robot.stop(3000));
  QTRY_VERIFY_WITH_TIMEOUT(window.links().first()->state() != LinkState::Up, 5000);
  QCOMPARE(robot.start(), QString());
  QTRY_VERIFY_WITH_TIMEOUT(window.links().first()->state() == LinkState::Up, 10000);
  QTRY_COMPARE_WITH_TIMEOUT(rebooted.count(), 1, 5000);
  robot.stop(3000);
}

QTEST_MAIN(TestSimulatedTeam)
#include "test_simulated_team.moc"
