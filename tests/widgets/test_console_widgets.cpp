// The console's new widgets without robots: plot scaling and zoom, the sensor tab's
// values and ranges from echo times, the waypoint list, the teleop panel's keys and the
// coordinator settings' storage.
#include "protocol/layout_loader.h"
#include "widgets/command_composer_widget.h"
#include "widgets/coordinator_settings.h"
#include "widgets/packet_log_widget.h"
#include "widgets/coordinator_settings_dialog.h"
#include "widgets/sensor_data_widget.h"
#include "widgets/teleop_widget.h"
#include "widgets/time_plot_widget.h"
#include "widgets/waypoint_list_widget.h"

#include <QApplication>
#include <QDateTime>
#include <QDoubleSpinBox>
#include <QCheckBox>
#include <QFile>
#include <QTableView>
#include <QJsonDocument>
#include <QJsonObject>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QWheelEvent>

#include <cmath>
#include <numbers>

using namespace cairn;
using namespace cairn::widgets;

namespace {
DecodedReport report(const ProtocolLayoutPtr &layout, const char *name, const FieldInputs &in, uint8_t robot, qint64 atMs) {
  DecodedReport r;
  r.robot = robot;
  r.receivedAtMs = atMs;
  r.layout = layout;
  r.packetLayout = layout->findByName(name);
  const EncodedPayload bytes = encodePayload(*r.packetLayout, in);
  if (!bytes.ok()) qFatal("%s: %s", name, bytes.error.c_str());
  r.packet.kind = PacketKind::Report;
  r.packet.src = robot;
  r.packet.type = r.packetLayout->type;
  r.packet.setPayload(bytes.bytes);
  r.values = decodePayload(*r.packetLayout, bytes.bytes);
  return r;
}

FieldInputs odometry(double x, double v) {
  return {{"time", {1}}, {"x", {x}},   {"y", {0}},          {"theta", {0}},
          {"v", {v}},    {"w", {0.1}}, {"left_ticks", {0}}, {"right_ticks", {0}}};
}
}  // namespace

class TestConsoleWidgets : public QObject {
  Q_OBJECT
 private slots:
  void niceSteps();
  void plotFitsAndZooms();
  void sensorTabShowsValuesRangesAndPlots();
  void plotsGiveEachUnitItsPaneUnwrapAnglesAndKeepColours();
  void waypointListEditsAndReorders();
  void eachRobotKeepsItsOwnTourDraft();
  void progressIsNumberedAlongTheWholeTour();
  void manualDuringATourAsksOnce();
  void teleopPanelKeys();
  void coordinatorSettingsRoundTrip();
  void packetDebuggerShowsBothDirectionsAndExports();
  void composerBuildsInputsFromTheLayout();
  void composerAsksBeforeSwitchingCommunicationOff();

 private:
  /// A WaypointNavigationData report's values.
  DecodedPayload navigation(int mode, int phase, int index, int count) const;
  ProtocolLayoutPtr layout_ = builtinRobotLayout();
};

void TestConsoleWidgets::niceSteps() {
  QCOMPARE(TimePlotWidget::niceStep(10, 5), 2.0);
  QVERIFY(std::abs(TimePlotWidget::niceStep(1, 4) - 0.2) < 1e-12);
  QCOMPARE(TimePlotWidget::niceStep(30, 6), 5.0);
  QCOMPARE(TimePlotWidget::niceStep(0, 5), 1.0);
}

void TestConsoleWidgets::plotFitsAndZooms() {
  TimePlotWidget plot;
  plot.resize(400, 200);
  plot.setTimeSpan(10);
  PlotSeries s;
  s.name = QStringLiteral("a");
  for (int i = 0; i <= 100; ++i)
    s.points.emplace_back(-20 + i * 0.2, i < 50 ? 100.0 : double(i - 50));  // the old half is off screen
  plot.setSeries({s});
  auto [lo, hi] = plot.valueRange();
  QVERIFY2(lo < 0 && lo > -5 && hi > 50 && hi < 56, qPrintable(QStringLiteral("%1 %2").arg(lo).arg(hi)));
  plot.setValueZoom(2);
  const auto [lo2, hi2] = plot.valueRange();
  QVERIFY(std::abs((hi2 - lo2) * 2 - (hi - lo)) < 1e-9);
  QSignalSpy span(&plot, &TimePlotWidget::timeSpanChanged);
  QWheelEvent wheel(QPointF(100, 100), plot.mapToGlobal(QPointF(100, 100)), QPoint(), QPoint(0, 120), Qt::NoButton,
                    Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(&plot, &wheel);
  QCOMPARE(span.count(), 1);
  QCOMPARE(plot.timeSpan(), 8.0);
  plot.resetZoom();
  QCOMPARE(plot.timeSpan(), 10.0);
  QCOMPARE(plot.valueZoom(), 1.0);
  QVERIFY(!plot.grab().isNull());
}

void TestConsoleWidgets::sensorTabShowsValuesRangesAndPlots() {
  SensorDataWidget tab;
  tab.resize(1000, 500);
  tab.show();
  tab.setRobot(3, layout_);
  const qint64 now = QDateTime::currentMSecsSinceEpoch();
  for (int i = 0; i < 20; ++i)
    tab.addReport(report(layout_, "DeadReckoningData", odometry(0.01 * i, 0.2), 3, now - 2000 + i * 100));
  tab.addReport(report(layout_, "DeadReckoningData", odometry(9, 9), 4, now));  // another robot: not shown
  // 5831 µs there and back at 343 m/s is 1.000 m; 0 means no echo.
  tab.addReport(report(layout_, "UltrasonicData", {{"count", {2}}, {"echo", {5831, 0}}}, 3, now));
  tab.refresh(now);
  QCOMPARE(tab.valueText(QStringLiteral("DeadReckoningData.x")), QStringLiteral("0.1900"));
  QCOMPARE(tab.valueText(QStringLiteral("UltrasonicData.echo[0]")), QStringLiteral("5831"));
  QCOMPARE(tab.valueText(QStringLiteral("UltrasonicData.range[0]")), QStringLiteral("1.000"));
  QCOMPARE(tab.valueText(QStringLiteral("UltrasonicData.range[1]")), QStringLiteral("no echo"));
  QCOMPARE(tab.historySize(QStringLiteral("DeadReckoningData.x")), std::size_t(20));
  tab.setSpeedOfSound(330);
  tab.refresh(now);
  QCOMPARE(tab.valueText(QStringLiteral("UltrasonicData.range[0]")), QStringLiteral("0.962"));

  // v and w are plotted by default; a range can be ticked too and is converted.
  QCOMPARE(tab.plot()->series().size(), qsizetype(2));
  QCOMPARE(tab.plot()->series().first().points.size(), std::size_t(20));
  tab.setPlotted(QStringLiteral("UltrasonicData.range[0]"), true);
  tab.refresh(now);
  const auto series = tab.plot()->series();
  QCOMPARE(series.size(), qsizetype(3));
  QCOMPARE(series.last().name, QStringLiteral("UltrasonicData.range[0]"));
  QVERIFY(std::abs(series.last().points.back().y() - 5831e-6 * 330 / 2) < 1e-9);

  // Paused: new reports are kept but the plot stands still.
  tab.setPaused(true);
  tab.addReport(report(layout_, "DeadReckoningData", odometry(0.5, 0.3), 3, now + 100));
  tab.refresh(now + 100);
  QCOMPARE(tab.plot()->series().first().points.size(), std::size_t(20));
  QCOMPARE(tab.valueText(QStringLiteral("DeadReckoningData.x")), QStringLiteral("0.5000"));
  tab.setPaused(false);
  tab.refresh(now + 100);
  QCOMPARE(tab.plot()->series().first().points.size(), std::size_t(21));
}

void TestConsoleWidgets::plotsGiveEachUnitItsPaneUnwrapAnglesAndKeepColours() {
  SensorDataWidget tab;
  tab.resize(1000, 500);
  tab.show();
  tab.setRobot(3, layout_);
  const qint64 now = QDateTime::currentMSecsSinceEpoch();
  // A compass heading turning through north: 350, 355, 0, 5, 10 degrees.
  const double headings[] = {350, 355, 0, 5, 10};
  for (int i = 0; i < 5; ++i) {
    FieldInputs compass{{"heading", {headings[i]}}, {"mx", {1}},    {"my", {0}},
                        {"mz", {0}},                {"field", {45}}, {"accepted", {1}}};
    tab.addReport(report(layout_, "CompassData", compass, 3, now - 500 + i * 100));
    tab.addReport(report(layout_, "DeadReckoningData", odometry(0.01 * i, 0.2), 3, now - 500 + i * 100));
  }
  tab.setPlotted(QStringLiteral("CompassData.heading"), true);
  tab.refresh(now);
  TimePlotWidget *plot = tab.plot();
  // v (m/s), w (rad/s) and heading (deg): three units, three panes, none flattening another.
  QCOMPARE(plot->paneUnits().size(), qsizetype(3));
  QVERIFY(plot->paneUnits().contains(QStringLiteral("deg")));
  const auto [lo, hi] = plot->valueRange(QStringLiteral("deg"));
  QVERIFY2(hi - lo < 40, qPrintable(QStringLiteral("%1 … %2").arg(lo).arg(hi)));  // 350 … 370, not 0 … 355
  PlotSeries heading;
  for (const PlotSeries &s : plot->series())
    if (s.name.startsWith(QStringLiteral("CompassData.heading"))) heading = s;
  QCOMPARE(heading.points.size(), std::size_t(5));
  QCOMPARE(heading.points.back().y(), 370.0);
  QVERIFY(heading.name.contains(QStringLiteral("unwrapped")));
  // Colours stay with their series when another is added or removed.
  QHash<QString, QColor> before;
  for (const PlotSeries &s : plot->series()) before.insert(s.name, s.color);
  tab.setPlotted(QStringLiteral("DeadReckoningData.x"), true);
  tab.refresh(now);
  for (const PlotSeries &s : plot->series())
    if (before.contains(s.name)) QCOMPARE(s.color, before.value(s.name));
  tab.setPlotted(QStringLiteral("DeadReckoningData.v"), false);
  tab.refresh(now);
  for (const PlotSeries &s : plot->series())
    if (before.contains(s.name)) QCOMPARE(s.color, before.value(s.name));
  QVERIFY(!plot->grab().isNull());
}

void TestConsoleWidgets::waypointListEditsAndReorders() {
  WaypointListWidget list;
  list.setRobot(2);
  QSignalSpy send(&list, &WaypointListWidget::sendRequested);
  QSignalSpy mode(&list, &WaypointListWidget::modeRequested);
  list.setWaypoints({{1, 0, 0}, {1, 1, std::numbers::pi / 2}, {0, 1, std::numbers::pi}});
  QCOMPARE(list.waypoints().size(), qsizetype(3));
  list.setCurrentRow(2);
  list.moveCurrent(-1);
  QCOMPARE(list.waypoints()[1].x, 0.0);
  QCOMPARE(list.currentRow(), 1);
  list.removeCurrent();
  QCOMPARE(list.waypoints().size(), qsizetype(2));
  QVERIFY(std::abs(list.waypoints()[1].theta - std::numbers::pi / 2) < 1e-3);
  // Add puts a waypoint 0.5 m beyond the selected one, along its heading.
  list.setCurrentRow(1);
  QTest::mouseClick(list.findChild<QWidget *>(QStringLiteral("waypointAdd")), Qt::LeftButton);
  QCOMPARE(list.waypoints().size(), qsizetype(3));
  QVERIFY(std::abs(list.waypoints()[2].y - 1.5) < 1e-9);
  QTest::mouseClick(list.findChild<QWidget *>(QStringLiteral("waypointSend")), Qt::LeftButton);
  QCOMPARE(send.count(), 1);
  QCOMPARE(send.first().first().value<QList<Waypoint>>().size(), qsizetype(3));
  QTest::mouseClick(list.findChild<QWidget *>(QStringLiteral("mode2")), Qt::LeftButton);
  QCOMPARE(mode.count(), 1);
  QCOMPARE(mode.first().first().toInt(), 2);

  DecodedPayload nav =
      decodePayload(*layout_->findByName("WaypointNavigationData"),
                    encodePayload(*layout_->findByName("WaypointNavigationData"),
                                  {{"mode", {2}}, {"phase", {2}}, {"index", {1}}, {"count", {3}}, {"distance", {0.75}}})
                        .bytes);
  list.showNavigation(nav, QDateTime::currentMSecsSinceEpoch());
  QCOMPARE(list.navigationText(), QStringLiteral("autonomous, drive, 2 of 3, 0.750 m"));
  QCOMPARE(list.reportedMode(), 2);
  list.clear();
  QVERIFY(list.waypoints().isEmpty());
}

DecodedPayload TestConsoleWidgets::navigation(int mode, int phase, int index, int count) const {
  const PacketLayout &p = *layout_->findByName("WaypointNavigationData");
  return decodePayload(p, encodePayload(p, {{"mode", {double(mode)}},
                                            {"phase", {double(phase)}},
                                            {"index", {double(index)}},
                                            {"count", {double(count)}},
                                            {"distance", {0.5}}})
                              .bytes);
}

void TestConsoleWidgets::eachRobotKeepsItsOwnTourDraft() {
  WaypointListWidget list;
  QSignalSpy send(&list, &WaypointListWidget::sendRequested);
  QSignalSpy drafts(&list, &WaypointListWidget::draftChanged);
  list.setRobot(2);
  list.setWaypoints({{1, 0, 0}, {2, 0, 0}});
  list.showStatus(QStringLiteral("robot 2 took the mode"), true);
  list.setRobot(1);  // robot 1 shows its own (empty) draft, not robot 2's
  QVERIFY(list.waypoints().isEmpty());
  QVERIFY2(!list.statusText().contains(QStringLiteral("robot 2")), qPrintable(list.statusText()));
  QCOMPARE(drafts.last().at(0).toInt(), 1);
  QTest::mouseClick(list.findChild<QWidget *>(QStringLiteral("waypointSend")), Qt::LeftButton);
  QCOMPARE(send.count(), 1);
  QVERIFY(send.first().first().value<QList<Waypoint>>().isEmpty());  // robot 1 is sent nothing of robot 2's
  list.addWaypoint({5, 5, 0});
  list.showRobotStatus(2, QStringLiteral("robot 2 holds the tour of 2 waypoints"), true);  // arrives for robot 2
  QVERIFY(!list.statusText().contains(QStringLiteral("robot 2")));
  list.setRobot(2);
  QCOMPARE(list.waypoints().size(), qsizetype(2));
  QCOMPARE(list.waypoints()[1].x, 2.0);
  QCOMPARE(list.statusText(), QStringLiteral("robot 2 holds the tour of 2 waypoints"));
  QCOMPARE(list.draftOf(1).size(), qsizetype(1));
  QCOMPARE(list.draftOf(1).first().x, 5.0);
}

void TestConsoleWidgets::progressIsNumberedAlongTheWholeTour() {
  WaypointListWidget list;
  list.setRobot(3);
  list.setWaypoints({{1, 0, 0}, {2, 0, 0}});
  // After a correction the robot holds only the rest (1 waypoint) of the tour of 2.
  list.showNavigation(navigation(2, 2, 0, 1), QDateTime::currentMSecsSinceEpoch(), 1, 2);
  QCOMPARE(list.navigationText(), QStringLiteral("autonomous, drive, 2 of 2, 0.500 m"));
  list.showNavigation(navigation(2, 0, 1, 1), QDateTime::currentMSecsSinceEpoch(), 1, 2);
  QVERIFY2(list.navigationText().contains(QStringLiteral("tour done (2 waypoints)")), qPrintable(list.navigationText()));
}

void TestConsoleWidgets::manualDuringATourAsksOnce() {
  WaypointListWidget list;
  list.setRobot(3);
  QSignalSpy mode(&list, &WaypointListWidget::modeRequested);
  auto *manual = list.findChild<QPushButton *>(QStringLiteral("mode0"));
  list.showNavigation(navigation(1, 2, 0, 2), QDateTime::currentMSecsSinceEpoch());  // driving waypoint 1 of 2
  manual->click();
  QCOMPARE(mode.count(), 0);
  QVERIFY2(list.statusText().contains(QStringLiteral("cancels the tour")), qPrintable(list.statusText()));
  QVERIFY(list.findChild<QPushButton *>(QStringLiteral("mode1"))->isChecked());  // still shows the robot's mode
  manual->click();
  QCOMPARE(mode.count(), 1);
  QCOMPARE(mode.first().first().toInt(), 0);
  // No tour running: Manual is one click.
  list.showNavigation(navigation(1, 0, 2, 2), QDateTime::currentMSecsSinceEpoch());
  manual->click();
  QCOMPARE(mode.count(), 2);
}

void TestConsoleWidgets::teleopPanelKeys() {
  TeleopWidget panel;
  panel.show();
  QSignalSpy keys(&panel, &TeleopWidget::keyboardInputChanged);
  QSignalSpy stop(&panel, &TeleopWidget::stopRequested);
  QTest::keyPress(&panel, Qt::Key_W);
  QCOMPARE(keys.count(), 1);
  QCOMPARE(keys.last().at(0).toDouble(), 1.0);
  QCOMPARE(keys.last().at(2).toBool(), true);
  QTest::keyPress(&panel, Qt::Key_Right);
  QCOMPARE(keys.last().at(1).toDouble(), -1.0);
  QTest::keyRelease(&panel, Qt::Key_W);
  QTest::keyRelease(&panel, Qt::Key_Right);
  QCOMPARE(keys.last().at(0).toDouble(), 0.0);
  QCOMPARE(keys.last().at(2).toBool(), false);
  QTest::keyClick(&panel, Qt::Key_Space);
  QCOMPARE(stop.count(), 1);
  TeleopStatus s;
  s.robot = 4;
  s.driving = true;
  s.message = QStringLiteral("hello");
  panel.showStatus(s);
  QCOMPARE(panel.robotText(), QStringLiteral("Driving: robot 4"));
  QCOMPARE(panel.messageText(), QStringLiteral("hello"));
}

void TestConsoleWidgets::coordinatorSettingsRoundTrip() {
  QTemporaryDir dir;
  CoordinatorSettings c;
  c.maxLinearVelocity = 0.8;
  c.speedOfSound = 331.5;
  c.viewUpdateHz = 30;
  c.deadmanButton = QStringLiteral("rightshoulder");
  {
    QSettings s(dir.filePath(QStringLiteral("c.ini")), QSettings::IniFormat);
    c.save(s);
  }
  QSettings s(dir.filePath(QStringLiteral("c.ini")), QSettings::IniFormat);
  QCOMPARE(CoordinatorSettings::load(s), c);
  CoordinatorSettings bad;
  bad.viewUpdateHz = 1000;
  bad.linearAxis = QStringLiteral("nonsense");
  QCOMPARE(bad.sanitized().viewUpdateHz, 60);
  QCOMPARE(bad.sanitized().linearAxis, QStringLiteral("lefty"));
  CoordinatorSettingsDialog dialog(c);
  QCOMPARE(dialog.settings(), c);
  dialog.findChild<QDoubleSpinBox *>(QStringLiteral("speedOfSound"))->setValue(340);
  QCOMPARE(dialog.settings().speedOfSound, 340.0);
}

void TestConsoleWidgets::packetDebuggerShowsBothDirectionsAndExports() {
  PacketLogWidget log;
  const qint64 t = 1'700'000'000'000;
  for (int i = 0; i < 4; ++i) log.addReport(report(layout_, "DeadReckoningData", odometry(0.1 * i, 0.2), 1, t + i * 100));
  Packet velocity;
  velocity.kind = PacketKind::Command;
  velocity.dst = 1;
  velocity.src = frame::kConsoleId;
  velocity.type = 0x53;
  const auto bytes = encodePayload(*layout_->findByName("Velocity"), {{"v", {0.25}}, {"w", {-0.5}}});
  velocity.setPayload(bytes.bytes);
  log.addCommand(1, velocity, layout_, t + 50);
  log.addRejection(QStringLiteral("sim robot 1"), Rejection{RejectReason::BadChecksum, 10, 9}, t + 60);
  log.refresh(t + 500);
  PacketTreeWidget *tree = log.packetTree();
  QCOMPARE(tree->groupNames(), (QStringList{QStringLiteral("Robot 1"), QStringLiteral("Rejected on sim robot 1")}));
  QCOMPARE(tree->count(QStringLiteral("Robot 1"), QStringLiteral("in DeadReckoningData")), quint64(4));
  QCOMPARE(tree->count(QStringLiteral("Robot 1"), QStringLiteral("out Velocity")), quint64(1));
  QCOMPARE(tree->count(QStringLiteral("Rejected on sim robot 1"), QStringLiteral("bad_checksum")), quint64(1));
  log.refresh(t + 2500);
  QVERIFY(tree->rate(QStringLiteral("Robot 1"), QStringLiteral("in DeadReckoningData")) >= 0);

  log.setDirectionFilter(PacketLogFilter::Direction::Out);
  QCOMPARE(log.model()->rowCount(), 1);
  QCOMPARE(log.model()->entryAt(0)->directionText(), QStringLiteral("out"));
  QCOMPARE(log.model()->entryAt(0)->fields, QStringLiteral("v=0.250 m/s, w=-0.500 rad/s"));
  QVERIFY(log.model()->entryAt(0)->rawHex.startsWith(QStringLiteral("23 23 01")));
  log.setDirectionFilter(PacketLogFilter::Direction::Rejected);
  QCOMPARE(log.model()->rowCount(), 1);
  log.setDirectionFilter(PacketLogFilter::Direction::Any);
  log.setSearchText(QStringLiteral("x=0.3000"));
  QCOMPARE(log.model()->rowCount(), 1);
  log.setSearchText(QString());
  QCOMPARE(log.model()->rowCount(), 6);

  QTemporaryDir dir;
  QString error;
  QVERIFY2(log.exportRows({0, 1, 4}, dir.filePath(QStringLiteral("a.csv")), &error), qPrintable(error));
  QFile csv(dir.filePath(QStringLiteral("a.csv")));
  QVERIFY(csv.open(QIODevice::ReadOnly));
  const QStringList lines = QString::fromUtf8(csv.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
  QCOMPARE(lines.size(), 4);
  QVERIFY(lines[0].startsWith(QStringLiteral("time,robot")));
  QVERIFY2(lines[3].contains(QStringLiteral(",out,83,\"Velocity\"")), qPrintable(lines[3]));
  QVERIFY(log.exportRows({5}, dir.filePath(QStringLiteral("a.jsonl")), &error));
  QFile json(dir.filePath(QStringLiteral("a.jsonl")));
  QVERIFY(json.open(QIODevice::ReadOnly));
  const QByteArray line = json.readAll().trimmed();
  QVERIFY2(line.contains("\"direction\":\"rejected\"") && line.contains("\"link\":\"sim robot 1\""), line.constData());
  // Decoded packets come out with their fields as numbers and their units, not as one string.
  QVERIFY(log.exportRows({0, 4}, dir.filePath(QStringLiteral("b.jsonl")), &error));
  QFile structured(dir.filePath(QStringLiteral("b.jsonl")));
  QVERIFY(structured.open(QIODevice::ReadOnly));
  const QList<QByteArray> rows = structured.readAll().trimmed().split('\n');
  QCOMPARE(rows.size(), qsizetype(2));
  const QJsonObject odometryRow = QJsonDocument::fromJson(rows[0]).object();
  QVERIFY(odometryRow.value(QStringLiteral("fields")).isObject());
  QCOMPARE(odometryRow.value(QStringLiteral("fields")).toObject().value(QStringLiteral("v")).toDouble(), 0.2);
  QCOMPARE(odometryRow.value(QStringLiteral("units")).toObject().value(QStringLiteral("x")).toString(), QStringLiteral("m"));
  const QJsonObject velocityRow = QJsonDocument::fromJson(rows[1]).object();
  QCOMPARE(velocityRow.value(QStringLiteral("name")).toString(), QStringLiteral("Velocity"));
  QCOMPARE(velocityRow.value(QStringLiteral("fields")).toObject().value(QStringLiteral("w")).toDouble(), -0.5);
  QVERIFY(!log.exportRows({0}, dir.filePath(QStringLiteral("no/such/dir/x.csv")), &error));
  QVERIFY(error.contains(QStringLiteral("cannot write")));

  // Following the newest row stops when the operator picks one, so it is not scrolled away.
  log.resize(900, 500);
  log.show();
  auto *follow = log.findChild<QCheckBox *>(QStringLiteral("packetFollow"));
  auto *table = log.findChild<QTableView *>();
  QVERIFY(follow && table && follow->isChecked());
  QTest::mouseClick(table->viewport(), Qt::LeftButton, Qt::NoModifier, table->visualRect(log.model()->index(0, 0)).center());
  QVERIFY(!follow->isChecked());
  for (int i = 0; i < 60; ++i) log.addReport(report(layout_, "DeadReckoningData", odometry(0.01 * i, 0.2), 1, t + 1000 + i));
  log.refresh(t + 2000);
  QVERIFY(table->rowAt(table->viewport()->height() / 2) < 30);  // still near the top: not followed
  follow->setChecked(true);
  log.refresh(t + 2100);
  QVERIFY(table->rowAt(5) > 30);  // back at the newest
}

void TestConsoleWidgets::composerBuildsInputsFromTheLayout() {
  CommandComposerWidget composer;
  composer.setRobots({{4, layout_}});
  QCOMPARE(composer.robot(), 4);
  QCOMPARE(composer.commandName(), QString());  // nothing chosen yet: nothing to send
  QVERIFY(!composer.findChild<QPushButton *>(QStringLiteral("composerSend"))->isEnabled());
  QVERIFY(composer.selectCommand(QStringLiteral("Velocity")));
  QVERIFY(composer.setFieldText(QStringLiteral("v"), QStringLiteral("0.25")));
  QString error;
  auto in = composer.inputs(&error);
  QVERIFY2(in.has_value(), qPrintable(error));
  QCOMPARE(in->at("v").front(), 0.25);
  QCOMPARE(in->at("w").front(), 0.0);
  QVERIFY(composer.selectCommand(QStringLiteral("Mode")));
  QVERIFY(composer.setFieldText(QStringLiteral("mode"), QStringLiteral("autonomous")));
  QCOMPARE(composer.inputs(&error)->at("mode").front(), 2.0);
  // Groups: one comma-separated line per child; the count follows from them.
  QVERIFY(composer.selectCommand(QStringLiteral("Waypoints")));
  QVERIFY(!composer.setFieldText(QStringLiteral("count"), QStringLiteral("2")));
  QVERIFY(composer.setFieldText(QStringLiteral("waypoint.x"), QStringLiteral("1, 2")));
  QVERIFY(composer.setFieldText(QStringLiteral("waypoint.y"), QStringLiteral("0.5, -0.5")));
  QVERIFY(composer.setFieldText(QStringLiteral("waypoint.theta"), QStringLiteral("0, 1.57")));
  in = composer.inputs(&error);
  QVERIFY2(in.has_value(), qPrintable(error));
  QCOMPARE(in->at("waypoint.y").size(), std::size_t(2));
  QVERIFY(composer.setFieldText(QStringLiteral("waypoint.y"), QStringLiteral("0.5")));
  QVERIFY(!composer.inputs(&error).has_value());
  QVERIFY2(error.contains(QStringLiteral("waypoint.y")), qPrintable(error));
  QSignalSpy send(&composer, &CommandComposerWidget::sendRequested);
  QVERIFY(composer.selectCommand(QStringLiteral("GetModuleData")));
  QVERIFY(composer.setFieldText(QStringLiteral("module"), QStringLiteral("2")));
  QTest::mouseClick(composer.findChild<QWidget *>(QStringLiteral("composerSend")), Qt::LeftButton);
  QCOMPARE(send.count(), 1);
  QCOMPARE(send.first().at(1).toString(), QStringLiteral("GetModuleData"));
  QCOMPARE(send.first().at(2).value<FieldInputs>().at("module").front(), 2.0);
  QCOMPARE(send.first().at(3).toString(), QString());  // routine: no hazard confirmed
}

void TestConsoleWidgets::composerAsksBeforeSwitchingCommunicationOff() {
  CommandComposerWidget composer;
  composer.setRobots({{4, layout_}});
  QSignalSpy chosen(&composer, &CommandComposerWidget::commandChosen);
  QVERIFY(composer.selectCommand(QStringLiteral("UpdateCommunicationSettings")));
  QCOMPARE(chosen.count(), 1);  // the window fills the form with the robot's values on this
  composer.fillFrom({{"enable", {1}}, {"tick_ms", {20}}, {"report_interval", {5}}, {"scan_interval", {1}}, {"robot_id", {4}}});
  QString error;
  QCOMPARE(composer.inputs(&error)->at("tick_ms").front(), 20.0);
  auto *sendButton = composer.findChild<QPushButton *>(QStringLiteral("composerSend"));
  QSignalSpy send(&composer, &CommandComposerWidget::sendRequested);
  QVERIFY(composer.setFieldText(QStringLiteral("enable"), QStringLiteral("0")));
  sendButton->click();
  QCOMPARE(send.count(), 0);  // one click does not switch a robot's communication off
  QVERIFY2(composer.resultText().contains(QStringLiteral("communication off")), qPrintable(composer.resultText()));
  // A changed field is another command: the first click does not count for it.
  QVERIFY(composer.setFieldText(QStringLiteral("tick_ms"), QStringLiteral("25")));
  sendButton->click();
  QCOMPARE(send.count(), 0);
  sendButton->click();
  QCOMPARE(send.count(), 1);
  QVERIFY(send.first().at(3).toString().contains(QStringLiteral("communication off")));
  QCOMPARE(send.first().at(2).value<FieldInputs>().at("enable").front(), 0.0);
}

QTEST_MAIN(TestConsoleWidgets)
#include "test_console_widgets.moc"
