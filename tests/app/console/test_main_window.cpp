// Smoke test of the whole window without the simulated team: a real serial Link on a
// pseudo-terminal, a robot that boots and reports, and a settings round trip; a confirmed
// hazardous command recorded in the session's SQLite file with who sent it.
#include "support/fake_robot_pty.h"
#include "support/report_builder.h"

#include "console/console_options.h"
#include "console/main_window.h"
#include "protocol/layout_loader.h"
#include "protocol/packet_framer.h"
#include "widgets/module_settings_widget.h"
#include "widgets/packet_log_widget.h"
#include "widgets/robot_list_widget.h"
#include "widgets/link_status_widget.h"
#include "widgets/command_composer_widget.h"
#include "store/store_connection.h"

#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QPushButton>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QTest>

using namespace cairn;
using cairn::widgets::PacketLogModel;
using cairn::widgets::RobotListWidget;

namespace {
constexpr uint8_t kRobot = 5;

std::vector<uint8_t> reportFrame(const ProtocolLayout &layout, const char *name, const FieldInputs &inputs) {
  const PacketLayout *pl = layout.findByName(name);
  const EncodedPayload payload = encodePayload(*pl, inputs);
  if (!payload.ok()) qFatal("%s: %s", name, payload.error.c_str());
  return buildFrame(PacketKind::Report, frame::kConsoleId, kRobot, pl->type, payload.bytes);
}

// Reads commands the console sent until one of `type` with that first payload byte arrives or the time is up.
std::optional<Packet> awaitCommand(testing::FakeRobotPty &pty, uint8_t type, uint8_t firstByte, int timeoutMs) {
  PacketFramer framer(FramerOptions{false, true, false, kRobot});
  std::optional<Packet> found;
  CallbackSink sink([&](const Packet &p, uint64_t) {
    if (!found && p.type == type && p.payloadSize > 0 && p.payload()[0] == firstByte) found = p;
  });
  QElapsedTimer clock;
  clock.start();
  while (!found && clock.elapsed() < timeoutMs) {
    const QByteArray bytes = pty.readAvailable();
    framer.feed({reinterpret_cast<const uint8_t *>(bytes.constData()), static_cast<std::size_t>(bytes.size())}, sink);
    if (!found) QTest::qWait(10);
  }
  return found;
}
}  // namespace

class TestMainWindow : public QObject {
  Q_OBJECT
 private slots:
  void optionsParse();
  void robotOnAPtyAppearsInTheWindow();
  void aConfirmedCommandIsRecordedWithItsOperator();

 private:
  ProtocolLayoutPtr layout_ = builtinRobotLayout();
};

void TestMainWindow::optionsParse() {
  using console::parseConsoleOptions;
  auto parsed = parseConsoleOptions({QStringLiteral("--no-sim"), QStringLiteral("--link"), QStringLiteral("udp:5600"),
                                     QStringLiteral("--link=tcp:localhost:7000")});
  QVERIFY(parsed.ok());
  QVERIFY(!parsed.options.simulate);
  QCOMPARE(parsed.options.linkUris, (QStringList{QStringLiteral("udp:5600"), QStringLiteral("tcp:localhost:7000")}));
  parsed = parseConsoleOptions({QStringLiteral("--sim-robots"), QStringLiteral("5")});
  QVERIFY(parsed.ok());
  QVERIFY(parsed.options.simulate);
  QCOMPARE(parsed.options.simulatedRobots, 5);
  QVERIFY(!parseConsoleOptions({QStringLiteral("--link"), QStringLiteral("bogus")}).ok());
  QVERIFY(!parseConsoleOptions({QStringLiteral("--sim-robots"), QStringLiteral("x")}).ok());
  QVERIFY(!parseConsoleOptions({QStringLiteral("--frobnicate")}).ok());
  QVERIFY(parseConsoleOptions({QStringLiteral("--help")}).helpRequested);
  // Qt's own options are left to QApplication.
  parsed = parseConsoleOptions(
      {QStringLiteral("-platform"), QStringLiteral("offscreen"), QStringLiteral("-reverse"), QStringLiteral("--no-sim")});
  QVERIFY2(parsed.ok(), qPrintable(parsed.error));
  QVERIFY(!parsed.options.simulate);
  QVERIFY(console::consoleOptionsHelp().contains(QStringLiteral("--sim-robots")));
  // --explore-at presses the center window's Explore: only with --center DEPLOYMENT.
  parsed = parseConsoleOptions(
      {QStringLiteral("--center"), QStringLiteral("building-3"), QStringLiteral("--explore-at"), QStringLiteral("12.5")});
  QVERIFY2(parsed.ok(), qPrintable(parsed.error));
  QCOMPARE(parsed.options.exploreAt, 12.5);
  QVERIFY(!parseConsoleOptions({QStringLiteral("--explore-at"), QStringLiteral("5")}).ok());
  QVERIFY(!parseConsoleOptions(
               {QStringLiteral("--center"), QStringLiteral("building-3"), QStringLiteral("--explore-at"), QStringLiteral("-1")})
               .ok());
}

void TestMainWindow::robotOnAPtyAppearsInTheWindow() {
  testing::FakeRobotPty pty;
  QVERIFY2(pty.isOpen(), qPrintable(pty.error()));

  console::ConsoleOptions options;
  options.simulate = false;
  options.linkUris = {QStringLiteral("serial:%1@57600").arg(pty.slavePath())};
  console::MainWindow window(options);
  window.resize(1200, 800);
  window.show();
  window.start();
  QVERIFY(window.simulationProblem().isEmpty());
  QCOMPARE(window.links().size(), 1);
  QTRY_VERIFY_WITH_TIMEOUT(window.links().first()->state() == LinkState::Up, 5000);

  QVERIFY(pty.write(reportFrame(*layout_, "BootUp", testing::bootUp(4))));
  QVERIFY(pty.write(reportFrame(*layout_, "CompassData", testing::compassData(123.45))));

  RobotListWidget *robots = window.robotList();
  QTRY_COMPARE_WITH_TIMEOUT(robots->rowCount(), 1, 5000);
  QCOMPARE(robots->cellText(0, RobotListWidget::IdColumn), QStringLiteral("5"));
  QCOMPARE(robots->cellText(0, RobotListWidget::FirmwareColumn), QStringLiteral("1.2"));
  QCOMPARE(robots->cellText(0, RobotListWidget::LinkStateColumn), QStringLiteral("up"));
  QTRY_COMPARE_WITH_TIMEOUT(robots->cellText(0, RobotListWidget::PacketsColumn), QStringLiteral("2"), 2000);

  // The log holds both directions; the reports alone are the incoming ones.
  window.packetLog()->setDirectionFilter(widgets::PacketLogFilter::Direction::In);
  PacketLogModel *log = window.packetLog()->model();
  QTRY_COMPARE_WITH_TIMEOUT(log->rowCount(), 2, 2000);
  QCOMPARE(log->entryAt(0)->name, QStringLiteral("BootUp"));
  QCOMPARE(log->entryAt(1)->name, QStringLiteral("CompassData"));
  QVERIFY(log->entryAt(1)->fields.startsWith(QStringLiteral("heading=123.45 deg")));
  QCOMPARE(log->entryAt(1)->robot, int(kRobot));

  // The window selects the first robot and reads the shown module's settings from it.
  QTRY_COMPARE_WITH_TIMEOUT(robots->selectedRobot(), int(kRobot), 2000);
  widgets::ModuleSettingsWidget *settings = window.moduleSettings();
  QCOMPARE(settings->robot(), int(kRobot));
  settings->setCurrentModule(6);  // compass
  const auto get = awaitCommand(pty, packet_type::kGetModuleSettings, 6, 3000);
  QVERIFY(get.has_value());
  QCOMPARE(get->dst, kRobot);
  QVERIFY(pty.write(reportFrame(*layout_, "CompassSettings",
                                {{"enable", {1}},
                                 {"scan_interval", {5}},
                                 {"auto_report", {1}},
                                 {"report_interval", {50}},
                                 {"field_threshold", {20}},
                                 {"declination", {-2.5}}})));
  QTRY_COMPARE_WITH_TIMEOUT(settings->editor(QStringLiteral("declination"))->spinBox()->value(), -2.5, 3000);
  QVERIFY(settings->statusText().contains(QStringLiteral("read from robot 5")));
  // The commands the console sent are in the log too.
  window.packetLog()->setDirectionFilter(widgets::PacketLogFilter::Direction::Out);
  QTRY_VERIFY_WITH_TIMEOUT(log->rowCount() >= 1, 2000);
  bool getSettings = false;
  for (int row = 0; row < log->rowCount(); ++row)
    getSettings = getSettings ||
                  (log->entryAt(row)->name == QStringLiteral("GetModuleSettings") && log->entryAt(row)->robot == int(kRobot));
  QVERIFY(getSettings);

  // Links tab and status bar follow on the frame timer.
  QTRY_COMPARE_WITH_TIMEOUT(window.linkStatus()->rowCount(), 1, 2000);
  QCOMPARE(window.linkStatus()->cellText(0, widgets::LinkStatusWidget::StateColumn), QStringLiteral("up"));
  QVERIFY2(window.summaryText().contains(QStringLiteral("1/1 links up")), qPrintable(window.summaryText()));

  // The team at a glance: name (from the team database or the wizard), class (boot-up),
  // link quality, mode and battery (the newest reports), age of the last report.
  QCOMPARE(robots->cellText(0, RobotListWidget::NameColumn), QStringLiteral("—"));
  QCOMPARE(robots->cellText(0, RobotListWidget::ModeColumn), QStringLiteral("—"));
  QCOMPARE(robots->cellText(0, RobotListWidget::BatteryColumn), QStringLiteral("—"));
  window.coordinator()->setRobotName(kRobot, QStringLiteral("scout"));
  QVERIFY(pty.write(reportFrame(*layout_, "BatteryData", {{"voltage", {12.34}}, {"current", {-0.8}}, {"charge", {76}}})));
  QVERIFY(pty.write(reportFrame(*layout_, "WaypointNavigationData",
                                {{"mode", {2}}, {"phase", {2}}, {"index", {1}}, {"count", {3}}, {"distance", {1.5}}})));
  QTRY_COMPARE_WITH_TIMEOUT(robots->cellText(0, RobotListWidget::PacketsColumn), QStringLiteral("5"), 2000);
  QTRY_COMPARE_WITH_TIMEOUT(robots->cellText(0, RobotListWidget::NameColumn), QStringLiteral("scout"), 2000);
  QCOMPARE(robots->cellText(0, RobotListWidget::ClassColumn), QStringLiteral("ground"));
  QTRY_COMPARE_WITH_TIMEOUT(robots->cellText(0, RobotListWidget::ModeColumn), QStringLiteral("autonomous"), 2000);
  QCOMPARE(robots->cellText(0, RobotListWidget::BatteryColumn), QStringLiteral("76 % · 12.3 V"));
  // The link's counts reach the window with its periodic statistics.
  QTRY_VERIFY2_WITH_TIMEOUT(robots->cellText(0, RobotListWidget::QualityColumn).startsWith(QStringLiteral("100% · ")),
                            qPrintable(robots->cellText(0, RobotListWidget::QualityColumn)), 4000);
  QVERIFY2(robots->cellText(0, RobotListWidget::AgeColumn).endsWith(QStringLiteral(" s")),
           qPrintable(robots->cellText(0, RobotListWidget::AgeColumn)));
  // A damaged frame on the link lowers its quality once the window moves on (2 s).
  std::vector<uint8_t> damaged = reportFrame(*layout_, "CompassData", testing::compassData(10.0));
  damaged[damaged.size() / 2] ^= 0xFF;  // the checksum fails
  QVERIFY(pty.write(damaged));
  QVERIFY(pty.write(reportFrame(*layout_, "CompassData", testing::compassData(11.0))));
  QTRY_VERIFY2_WITH_TIMEOUT(!robots->cellText(0, RobotListWidget::QualityColumn).startsWith(QStringLiteral("100%")) &&
                                robots->cellText(0, RobotListWidget::QualityColumn).contains(QStringLiteral("% · ")),
                            qPrintable(robots->cellText(0, RobotListWidget::QualityColumn)), 5000);
  // A lost link carries nothing: its quality is not the last share it had (issue 20).
  pty.closeMaster();
  QTRY_VERIFY2_WITH_TIMEOUT(robots->cellText(0, RobotListWidget::QualityColumn).startsWith(QStringLiteral("none (link ")),
                            qPrintable(robots->cellText(0, RobotListWidget::QualityColumn)), 5000);
}

// The composer's comms-off command and a Default, each confirmed by the second click, land in
// the session's operator_actions (through the runtime's recorder and writer) with the
// operator and "sent".
void TestMainWindow::aConfirmedCommandIsRecordedWithItsOperator() {
  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  const QString db = dir.filePath(QStringLiteral("console.db"));
  testing::FakeRobotPty pty;
  QVERIFY2(pty.isOpen(), qPrintable(pty.error()));
  {
    console::ConsoleOptions options;
    options.simulate = false;
    options.record = true;
    options.databaseUri = db;
    options.linkUris = {QStringLiteral("serial:%1@57600").arg(pty.slavePath())};
    console::MainWindow window(options);
    window.show();
    window.start();
    QTRY_VERIFY_WITH_TIMEOUT(window.links().first()->state() == LinkState::Up, 5000);
    QVERIFY(pty.write(reportFrame(*layout_, "BootUp", testing::bootUp(4))));
    widgets::CommandComposerWidget *composer = window.commandComposer();
    QTRY_VERIFY_WITH_TIMEOUT(composer->selectRobot(kRobot), 5000);
    QVERIFY(composer->selectCommand(QStringLiteral("UpdateCommunicationSettings")));
    composer->fillFrom({{"enable", {1}}, {"tick_ms", {20}}, {"report_interval", {5}}, {"scan_interval", {1}}, {"robot_id", {5}}});
    QVERIFY(composer->setFieldText(QStringLiteral("enable"), QStringLiteral("0")));
    auto *send = composer->findChild<QPushButton *>(QStringLiteral("composerSend"));
    send->click();
    QVERIFY2(composer->resultText().contains(QStringLiteral("communication off")), qPrintable(composer->resultText()));
    send->click();
    QVERIFY2(composer->resultText().contains(QStringLiteral("sent to robot 5")), qPrintable(composer->resultText()));
    // Default in Module Settings, confirmed the same way, is recorded too.
    QTRY_COMPARE_WITH_TIMEOUT(window.moduleSettings()->robot(), int(kRobot), 2000);
    window.moduleSettings()->setCurrentModule(6);  // compass
    auto *defaults = window.moduleSettings()->findChild<QPushButton *>(QStringLiteral("defaultButton"));
    defaults->click();
    defaults->click();
    window.close();  // ends the session: the writer writes what it holds
  }
  StoreConnection c(StoreSettings::sqliteFile(db));
  QCOMPARE(c.open(), QString());
  QSqlQuery q(c.database());
  QVERIFY(
      q.exec(QStringLiteral("SELECT r.network_id, a.operator, a.command, a.hazard, a.outcome, a.session_id "
                            "FROM operator_actions a JOIN robots r ON r.id = a.robot_id")));
  QVERIFY2(q.next(), "no row in operator_actions");
  QCOMPARE(q.value(0).toInt(), int(kRobot));
  QCOMPARE(q.value(1).toString(), qEnvironmentVariable("USER", QStringLiteral("operator")));
  QCOMPARE(q.value(2).toString(), QStringLiteral("UpdateCommunicationSettings"));
  QVERIFY2(q.value(3).toString().contains(QStringLiteral("communication off")), qPrintable(q.value(3).toString()));
  QCOMPARE(q.value(4).toString(), QStringLiteral("sent"));
  QVERIFY(q.value(5).toLongLong() > 0);
  QVERIFY2(q.next(), "no row for Default");
  QCOMPARE(q.value(2).toString(), QStringLiteral("DefaultModuleSettings"));
  QVERIFY2(!q.value(3).toString().isEmpty(), "Default without its hazard");
  QVERIFY(!q.next());
}

QTEST_MAIN(TestMainWindow)
#include "test_main_window.moc"
