// Settings across the fleet (issue 21) against three real `cairn-robot` processes on
// pseudo-terminals: one module read from every robot, a robot holding another value marked,
// one robot's settings pushed to all and each push confirmed by that robot's read-back, and
// a push that would switch communication off held for a second click.
#include "console/main_window.h"
#include "widgets/fleet_settings_widget.h"
#include "widgets/robot_list_widget.h"

#include "console_harness.h"
#include "support/screenshots.h"
#include "support/team_harness.h"

#include <QPushButton>
#include <QStandardPaths>
#include <QTest>

using namespace cairn;

namespace {
constexpr int kCompass = 6;
constexpr int kCommunication = 1;
}  // namespace

class TestFleetSettings : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void compareAndPushAcrossThreeRobots();
};

void TestFleetSettings::initTestCase() {
  QStandardPaths::setTestModeEnabled(true);
  if (const QString problem = testing::simulateWithRobotProgram(); !problem.isEmpty()) QSKIP(qPrintable(problem));
}

void TestFleetSettings::compareAndPushAcrossThreeRobots() {
  console::MainWindow window(testing::simulatedTeam(3));
  window.resize(1400, 900);
  QCOMPARE(testing::showAndStart(window), QString());
  QTRY_COMPARE_WITH_TIMEOUT(window.robotList()->rowCount(), 3, 10000);
  QVERIFY(window.showTab(QStringLiteral("fleet")));
  widgets::FleetSettingsWidget *fleet = window.fleetSettings();
  QTRY_COMPARE_WITH_TIMEOUT(fleet->checkedRobots(), (QList<int>{1, 2, 3}), 3000);
  QVERIFY(fleet->setCurrentModule(kCompass));

  auto *read = fleet->findChild<QPushButton *>(QStringLiteral("fleetRead"));
  auto *push = fleet->findChild<QPushButton *>(QStringLiteral("fleetPush"));
  read->click();
  for (int robot : {1, 2, 3}) QTRY_COMPARE_WITH_TIMEOUT(fleet->outcomeText(robot), QStringLiteral("read"), 5000);

  // Robot 2 is given another declination behind the table's back (as a robot configured
  // by hand in the field would hold one); the robots keep settings in EEPROM between runs,
  // so "another" is chosen from what robot 1 holds now.
  const double first = fleet->cellText(QStringLiteral("declination"), 1).toDouble();
  const double other = first > 0 ? first - 5.25 : first + 5.25;
  const FieldInputs odd{{"enable", {1}},          {"scan_interval", {5}},    {"auto_report", {1}},
                        {"report_interval", {50}}, {"field_threshold", {20}}, {"declination", {other}}};
  bool done = false;
  connect(window.coordinator(), &Coordinator::requestFinished, this, [&](const RequestResult &r) { done = done || r.robot == 2; });
  window.coordinator()->updateModuleSettings(2, kCompass, odd);
  QTRY_VERIFY_WITH_TIMEOUT(done, 5000);
  read->click();
  for (int robot : {1, 2, 3}) QTRY_COMPARE_WITH_TIMEOUT(fleet->outcomeText(robot), QStringLiteral("read"), 5000);
  QCOMPARE(fleet->cellText(QStringLiteral("declination"), 2).toDouble(), other);
  QVERIFY2(fleet->differingFields().contains(QStringLiteral("declination")), qPrintable(fleet->differingFields().join(',')));

  // Robot 1's settings to all three: each answers by its read-back.
  QVERIFY(fleet->copyFromRobot(1));
  const QString wanted = fleet->cellText(QStringLiteral("declination"), 1);
  testing::saveLook(window, QStringLiteral("fleet"));
  push->click();
  for (int robot : {1, 2, 3})
    QTRY_VERIFY2_WITH_TIMEOUT(fleet->outcomeText(robot).startsWith(QStringLiteral("taken")), qPrintable(fleet->outcomeText(robot)),
                              5000);
  QCOMPARE(fleet->cellText(QStringLiteral("declination"), 2), wanted);  // robot 2's read-back, not the push column
  QVERIFY2(fleet->differingFields().isEmpty(), qPrintable(fleet->differingFields().join(',')));
  QVERIFY2(fleet->statusText().contains(QStringLiteral("3 of 3")), qPrintable(fleet->statusText()));

  // Communication off on the whole team: one click only asks.
  QVERIFY(fleet->setCurrentModule(kCommunication));
  read->click();
  for (int robot : {1, 2, 3}) QTRY_COMPARE_WITH_TIMEOUT(fleet->outcomeText(robot), QStringLiteral("read"), 5000);
  QVERIFY(fleet->copyFromRobot(1));
  QVERIFY(fleet->setPushValue(QStringLiteral("enable"), 0));
  push->click();
  QVERIFY2(fleet->statusText().contains(QStringLiteral("communication off")), qPrintable(fleet->statusText()));
  QTest::qWait(300);
  for (int robot : {1, 2, 3}) QCOMPARE(fleet->outcomeText(robot), QStringLiteral("read"));  // nothing was pushed
}

QTEST_MAIN(TestFleetSettings)
#include "test_fleet_settings.moc"
