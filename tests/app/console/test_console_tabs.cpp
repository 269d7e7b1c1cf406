// The console's tabs against a real `cairn-robot`: the sensor tab fills from the robot's
// reports, a tour sent in autonomous mode is followed (the navigation data advances),
// a tour longer than one packet arrives whole. With CAIRN_TEST_SCREENSHOTS=DIR it saves a
// picture of every main view there (docs/screenshot-<view>.png come from these).
#include "console/main_window.h"
#include "console/teleop_controller.h"
#include "widgets/command_composer_widget.h"
#include "widgets/coordinator_settings_dialog.h"
#include "widgets/module_settings_widget.h"
#include "widgets/packet_detail_widget.h"
#include "widgets/packet_log_widget.h"
#include "widgets/robot_list_widget.h"
#include "widgets/sensor_data_widget.h"
#include "widgets/waypoint_list_widget.h"

#include "console_harness.h"
#include "support/screenshots.h"
#include "support/team_harness.h"

#include <QSignalSpy>
#include <QStandardPaths>
#include <QTableView>
#include <QTabWidget>
#include <QTest>
#include <QTreeWidget>

#include <numbers>

using namespace cairn;

namespace {
using testing::saveLook;

struct Navigation {
  int mode = -1, phase = -1, index = -1, count = -1;
  double distance = 0;
  int reports = 0;
};
}  // namespace

class TestConsoleTabs : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void tabsAgainstARealRobot();
};

void TestConsoleTabs::initTestCase() {
  QStandardPaths::setTestModeEnabled(true);
  if (const QString problem = testing::simulateWithRobotProgram(); !problem.isEmpty()) QSKIP(qPrintable(problem));
}

void TestConsoleTabs::tabsAgainstARealRobot() {
  console::MainWindow window(testing::simulatedTeam(3));
  window.resize(1400, 900);
  QCOMPARE(testing::showAndStart(window), QString());
  QTRY_COMPARE_WITH_TIMEOUT(window.robotList()->rowCount(), 3, 10000);
  // The window selects the first robot it hears from; which one that is depends on timing.
  window.robotList()->selectRobot(1);
  QTRY_COMPARE_WITH_TIMEOUT(window.robotList()->selectedRobot(), 1, 3000);

  // Sensor tab: every data report of robot 1 by its layout, ultrasonic ranges, plots.
  widgets::SensorDataWidget *sensors = window.sensorData();
  window.tabs()->setCurrentWidget(sensors);
  QCOMPARE(sensors->robot(), 1);
  QTRY_VERIFY_WITH_TIMEOUT(!sensors->valueText(QStringLiteral("DeadReckoningData.x")).isEmpty(), 5000);
  QTRY_VERIFY_WITH_TIMEOUT(!sensors->valueText(QStringLiteral("UltrasonicData.range[0]")).isEmpty(), 5000);
  const QString range = sensors->valueText(QStringLiteral("UltrasonicData.range[0]"));
  bool number = false;
  const double metres = range.toDouble(&number);
  QVERIFY2(range == QStringLiteral("no echo") || (number && metres > 0.1 && metres < 6), qPrintable(range));
  QTRY_VERIFY_WITH_TIMEOUT(!sensors->valueText(QStringLiteral("LaserData.range")).isEmpty(), 5000);
  QTRY_VERIFY_WITH_TIMEOUT(!sensors->valueText(QStringLiteral("ImuData.az")).isEmpty(), 5000);
  sensors->setPlotted(QStringLiteral("ImuData.az"), true);
  QTRY_VERIFY_WITH_TIMEOUT(sensors->plot()->series().size() == 3 && sensors->plot()->series().last().points.size() > 5, 3000);
  sensors->setPlotted(QStringLiteral("ImuData.az"), false);
  sensors->tree()->expandAll();

  // Waypoints: autonomous mode, then a tour; the navigation data advances through it.
  Navigation nav;
  connect(window.coordinator(), &Coordinator::reportReceived, this, [&nav](const DecodedReport &r) {
    if (r.robot != 1 || !r.packetLayout || r.packetLayout->name != "WaypointNavigationData") return;
    nav.mode = int(r.values.value("mode"));
    nav.phase = int(r.values.value("phase"));
    nav.index = int(r.values.value("index"));
    nav.count = int(r.values.value("count"));
    nav.distance = r.values.value("distance");
    ++nav.reports;
  });
  widgets::WaypointListWidget *waypoints = window.waypoints();
  window.tabs()->setCurrentWidget(waypoints);
  QCOMPARE(waypoints->robot(), 1);

  // A tour of 30 needs two packets (25 + 5 appended); the robot holds all 30.
  QList<widgets::Waypoint> longTour;
  for (int i = 0; i < 30; ++i) longTour.append({0.02 * i, 0, 0});
  waypoints->setWaypoints(longTour);
  QTest::mouseClick(waypoints->findChild<QWidget *>(QStringLiteral("waypointSend")), Qt::LeftButton);
  QTRY_VERIFY_WITH_TIMEOUT(waypoints->statusText().contains(QStringLiteral("holds the tour of 30")), 3000);
  QTRY_COMPARE_WITH_TIMEOUT(nav.count, 30, 3000);

  // Autonomous mode, then a square-ish tour of 3: the robot goes through it.
  QTest::mouseClick(waypoints->findChild<QWidget *>(QStringLiteral("mode2")), Qt::LeftButton);
  QTRY_VERIFY_WITH_TIMEOUT(waypoints->statusText().contains(QStringLiteral("took the mode")), 3000);
  QTRY_COMPARE_WITH_TIMEOUT(nav.mode, 2, 3000);
  waypoints->setWaypoints({{0.4, 0, 0}, {0.4, 0.3, std::numbers::pi / 2}, {0.1, 0.3, std::numbers::pi}});
  QTest::mouseClick(waypoints->findChild<QWidget *>(QStringLiteral("waypointSend")), Qt::LeftButton);
  QTRY_VERIFY_WITH_TIMEOUT(waypoints->statusText().contains(QStringLiteral("holds the tour of 3")), 3000);
  QTRY_VERIFY_WITH_TIMEOUT(nav.count == 3 && nav.phase > 0, 3000);
  QTRY_VERIFY_WITH_TIMEOUT(nav.index >= 1, 20000);  // the first waypoint reached
  QTRY_VERIFY_WITH_TIMEOUT(waypoints->navigationText().contains(QStringLiteral("of 3")), 2000);
  saveLook(window, QStringLiteral("waypoints"));
  QTRY_VERIFY_WITH_TIMEOUT(nav.index >= 2, 20000);

  // Back to manual: the tour is still running, so the first click only asks; the teleop
  // panel and the other views.
  // (The robot may have finished its last waypoint meanwhile: then one click is enough.)
  QTest::mouseClick(waypoints->findChild<QWidget *>(QStringLiteral("mode0")), Qt::LeftButton);
  if (waypoints->statusText().contains(QStringLiteral("cancels the tour"))) {
    QTest::qWait(300);
    QCOMPARE(nav.mode, 2);
    QTest::mouseClick(waypoints->findChild<QWidget *>(QStringLiteral("mode0")), Qt::LeftButton);
  }
  QTRY_COMPARE_WITH_TIMEOUT(nav.mode, 0, 3000);

  window.tabs()->setCurrentWidget(sensors);
  window.teleop()->setControlledRobot(1);
  window.teleop()->setKeyboardInput(0, 0, false);
  window.teleop()->setKeyboardInput(0.6, 0.5, true);  // drive in a curve so the plot has something to show
  QTest::qWait(2500);
  window.teleop()->setKeyboardInput(0, 0, false);
  QTest::qWait(600);
  saveLook(window, QStringLiteral("sensors"));

  window.moduleSettings()->setCurrentModule(2);  // dead reckoning
  window.tabs()->setCurrentWidget(window.moduleSettings());
  QTest::qWait(600);
  saveLook(window, QStringLiteral("settings"));
  // Packet debugger: commands appear beside the reports; the composer sends any command.
  QVERIFY(window.showTab(QStringLiteral("packets")));
  widgets::PacketLogWidget *log = window.packetLog();
  QTRY_VERIFY_WITH_TIMEOUT(log->packetTree()->count(QStringLiteral("Robot 1"), QStringLiteral("out Waypoints")) == 3, 2000);
  QVERIFY(log->packetTree()->count(QStringLiteral("Robot 1"), QStringLiteral("out Mode")) >= 2);
  QVERIFY(log->packetTree()->count(QStringLiteral("Robot 1"), QStringLiteral("in DeadReckoningData")) > 10);
  widgets::CommandComposerWidget *composer = window.commandComposer();
  QVERIFY(composer->selectRobot(2));
  QVERIFY(composer->selectCommand(QStringLiteral("GetModuleData")));
  QVERIFY(composer->setFieldText(QStringLiteral("module"), QStringLiteral("6")));  // compass
  QSignalSpy sent(window.coordinator(), &Coordinator::commandSent);
  QTest::mouseClick(composer->findChild<QWidget *>(QStringLiteral("composerSend")), Qt::LeftButton);
  QVERIFY2(composer->resultText().contains(QStringLiteral("sent to robot 2")), qPrintable(composer->resultText()));
  auto sentOf = [&sent](uint8_t type) {
    int n = 0;
    for (const auto &args : sent) n += args.at(1).value<Packet>().type == type;
    return n;
  };
  QCOMPARE(sentOf(packet_type::kGetModuleData), 1);
  QCOMPARE(sent.first().at(0).value<uint8_t>(), uint8_t(2));
  log->setDirectionFilter(widgets::PacketLogFilter::Direction::Out);
  QTest::qWait(1200);
  log->view()->selectRow(log->model()->rowCount() - 1);  // the newest command, decoded beside its bytes
  QVERIFY2(log->detailText().contains(QStringLiteral(" out ")) && log->detailText().contains(QStringLiteral("raw: 23 23")),
           qPrintable(log->detailText()));
  // Its field beside its byte: the module number is the payload's first byte, frame byte 6.
  QVERIFY2(log->detail()->selectField(QStringLiteral("module")), qPrintable(log->detailText()));
  QCOMPARE(log->detail()->highlightedBytes(), (QList<QPair<int, int>>{{6, 7}}));
  QVERIFY2(log->detailText().contains(QStringLiteral("module = 6")), qPrintable(log->detailText()));
  // Both directions, one type opened in the tree, for the picture.
  log->setDirectionFilter(widgets::PacketLogFilter::Direction::Any);
  QTreeWidget *tree = log->packetTree()->tree();
  for (int g = 0; g < tree->topLevelItemCount(); ++g)
    for (int c = 0; c < tree->topLevelItem(g)->childCount(); ++c)
      if (tree->topLevelItem(g)->child(c)->text(0) == QStringLiteral("in DeadReckoningData") && g == 0)
        tree->topLevelItem(g)->child(c)->setExpanded(true);
  QTest::qWait(1100);
  // The newest dead-reckoning report, its x picked and its four bytes highlighted beside it.
  for (int row = log->model()->rowCount() - 1; row >= 0; --row)
    if (log->model()->data(log->model()->index(row, widgets::PacketLogModel::NameColumn)).toString() ==
        QStringLiteral("DeadReckoningData")) {
      log->view()->selectRow(row);
      break;
    }
  QVERIFY2(log->detail()->selectField(QStringLiteral("x")), qPrintable(log->detailText()));
  QCOMPARE(log->detail()->highlightedBytes().size(), qsizetype(1));
  QCOMPARE(log->detail()->highlightedBytes().front().second - log->detail()->highlightedBytes().front().first, 4);
  saveLook(window, QStringLiteral("packets"));
  log->setDirectionFilter(widgets::PacketLogFilter::Direction::Any);
  // A value that does not parse is shown, nothing is sent.
  QVERIFY(composer->selectCommand(QStringLiteral("Waypoints")));
  QVERIFY(composer->setFieldText(QStringLiteral("waypoint.x"), QStringLiteral("0.5, x")));
  QTest::mouseClick(composer->findChild<QWidget *>(QStringLiteral("composerSend")), Qt::LeftButton);
  QVERIFY2(composer->resultText().contains(QStringLiteral("not a number")), qPrintable(composer->resultText()));
  QCOMPARE(sentOf(0x55), 0);
  QVERIFY(window.showTab(QStringLiteral("links")));
  saveLook(window, QStringLiteral("links"));

  widgets::CoordinatorSettingsDialog dialog(window.coordinatorSettings(), &window);
  dialog.show();
  saveLook(dialog, QStringLiteral("coordinator-settings"));
  dialog.close();
  window.close();
}

QTEST_MAIN(TestConsoleTabs)
#include "test_console_tabs.moc"
