// End to end over a real pseudo-terminal: the console core (Link + Coordinator) against
// the firmware host build `cairn-robot`, as a serial radio would connect them.
#include "protocol/layout_loader.h"
#include "support/team_harness.h"
#include "team/coordinator.h"

#include <QElapsedTimer>
#include <QSignalSpy>
#include <QtTest>

using namespace cairn;

namespace {
constexpr uint8_t kRobot = 7;
constexpr int kTimeoutMs = 10000;
}  // namespace

class TestRobotEndToEnd : public QObject {
  Q_OBJECT
  testing::TeamHarness team_{kRobot, {"--seed", "1"}};
  Link *link_ = nullptr;
  Coordinator *coordinator_ = nullptr;
  ProtocolLayoutPtr layout_ = builtinRobotLayout();
  uint8_t compass_ = 0;
  uint8_t deadReckoning_ = 0;

  void startRobot() { QCOMPARE(team_.robot().start(), QString()); }

  QHash<quint64, RequestResult> results_;  ///< every finished request, collected from the start

  RequestResult await(quint64 id) {
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < kTimeoutMs && !results_.contains(id)) QTest::qWait(10);
    return results_.value(
        id, RequestResult{id, 0, 0, false, QStringLiteral("test timed out waiting for request %1").arg(id), {}, {}});
  }

  // Counts a report type over a window of real time.
  int countReports(const char *packetName, int ms) {
    int n = 0;
    auto c = connect(coordinator_, &Coordinator::reportReceived, this, [&](const DecodedReport &r) {
      if (r.robot == kRobot && r.packetLayout->name == packetName) ++n;
    });
    QTest::qWait(ms);
    disconnect(c);
    return n;
  }

  bool waitLinkState(LinkState wanted, int ms) {
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < ms) {
      if (link_->state() == wanted) return true;
      QTest::qWait(20);
    }
    return link_->state() == wanted;
  }

 private slots:
  void initTestCase() {
    compass_ = layout_->moduleByName("compass")->id;
    deadReckoning_ = layout_->moduleByName("dead_reckoning")->id;
    // The robot starts here; the link (50–200 ms reconnects) only when the first test starts it.
    QCOMPARE(team_.start(), QString());
    link_ = team_.link();
    coordinator_ = team_.coordinator();
    connect(coordinator_, &Coordinator::requestFinished, this, [this](const RequestResult &r) { results_[r.id] = r; });
  }

  void discoversTheRobotByItsBootUpReport() {
    QSignalSpy discovered(coordinator_, &Coordinator::robotDiscovered);
    team_.startLink();  // opens the pty as soon as the robot has made it
    QVERIFY(discovered.wait(kTimeoutMs) || discovered.count() > 0);
    QCOMPARE(discovered.at(0).at(0).value<uint8_t>(), kRobot);
    QTRY_VERIFY_WITH_TIMEOUT(coordinator_->robot(kRobot)->bootCount >= 0, kTimeoutMs);
    const auto info = *coordinator_->robot(kRobot);
    QVERIFY(info.firmwareVersion > 0);
    QVERIFY(info.moduleMask & (1u << compass_));
    QVERIFY(link_->state() == LinkState::Up);
  }

  void readsEveryModulesSettings() {
    const auto info = *coordinator_->robot(kRobot);
    QList<quint64> ids;
    for (const auto &m : layout_->modules())
      if (info.moduleMask & (1u << m.id)) ids << coordinator_->requestModuleSettings(kRobot, m.id);
    QVERIFY(ids.size() >= 10);
    for (quint64 id : ids) {
      const auto r = await(id);
      QVERIFY2(r.ok, qPrintable(r.message));
      QVERIFY(r.settings.find("enable"));
      QVERIFY(r.settings.find("report_interval"));
    }
  }

  void changingTheCompassIntervalChangesTheReportRate() {
    auto current = await(coordinator_->requestModuleSettings(kRobot, compass_));
    QVERIFY2(current.ok, qPrintable(current.message));
    const double defaultInterval = current.settings.value("report_interval");
    QCOMPARE(defaultInterval, 50.0);  // 1 Hz at the 20 ms tick
    const int before = countReports("CompassData", 3000);

    FieldInputs settings = toInputs(current.settings);
    settings["report_interval"] = {10};
    settings["auto_report"] = {1};
    auto updated = await(coordinator_->updateModuleSettings(kRobot, compass_, settings));
    QVERIFY2(updated.ok, qPrintable(updated.message + " " + updated.mismatches.join("; ")));
    QCOMPARE(updated.settings.value("report_interval"), 10.0);
    const int after = countReports("CompassData", 3000);
    qInfo("compass reports in 3 s: %d at interval 50, %d at interval 10", before, after);
    QVERIFY2(before >= 2 && before <= 4, qPrintable(QString::number(before)));
    QVERIFY2(after >= 12 && after <= 18, qPrintable(QString::number(after)));
  }

  void outOfRangeSettingsAreRefused() {
    auto current = await(coordinator_->requestModuleSettings(kRobot, compass_));
    FieldInputs settings = toInputs(current.settings);
    settings["field_threshold"] = {250};  // layout max is 100 %
    auto updated = await(coordinator_->updateModuleSettings(kRobot, compass_, settings));
    QVERIFY(!updated.ok);
    QVERIFY2(updated.message.contains("out_of_range"), qPrintable(updated.message));
    QCOMPARE(updated.settings.value("report_interval"), 10.0);  // nothing applied
  }

  void settingsSurviveARestart() {
    QSignalSpy rebooted(coordinator_, &Coordinator::robotRebooted);
    const int bootsBefore = coordinator_->robot(kRobot)->bootCount;
    QVERIFY(team_.robot().stop(5000));
    QVERIFY2(waitLinkState(LinkState::Lost, kTimeoutMs) || link_->state() == LinkState::Connecting,
             qPrintable(toString(link_->state())));
    startRobot();
    QVERIFY(waitLinkState(LinkState::Up, kTimeoutMs));
    QTRY_VERIFY_WITH_TIMEOUT(rebooted.count() > 0, kTimeoutMs);
    QCOMPARE(coordinator_->robot(kRobot)->bootCount, bootsBefore + 1);
    auto r = await(coordinator_->requestModuleSettings(kRobot, compass_));
    QVERIFY2(r.ok, qPrintable(r.message));
    QCOMPARE(r.settings.value("report_interval"), 10.0);
  }

  void defaultsAreRestored() {
    auto r = await(coordinator_->restoreModuleDefaults(kRobot, compass_));
    QVERIFY2(r.ok, qPrintable(r.message));
    QCOMPARE(r.settings.value("report_interval"), 50.0);
  }

  void velocitiesMoveTheOdometry() {
    double x0 = NAN, x1 = NAN;
    auto c = connect(coordinator_, &Coordinator::reportReceived, this, [&](const DecodedReport &r) {
      if (r.robot != kRobot || r.packetLayout->name != "DeadReckoningData") return;
      if (std::isnan(x0)) x0 = r.values.value("x");
      x1 = r.values.value("x");
    });
    QTRY_VERIFY_WITH_TIMEOUT(!std::isnan(x0), kTimeoutMs);
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < 2000) {  // 0.2 m/s straight ahead for 2 s, resent like a joystick
      QCOMPARE(coordinator_->sendVelocity(kRobot, 0.2, 0.0), QString());
      QTest::qWait(100);
    }
    QTest::qWait(300);
    disconnect(c);
    qInfo("odometry x moved from %.3f to %.3f m", x0, x1);
    QVERIFY2(x1 - x0 > 0.2 && x1 - x0 < 0.6, qPrintable(QString::number(x1 - x0)));
  }

  void survivesTheRobotBeingKilled() {
    QSignalSpy states(link_, &Link::stateChanged);
    QSignalSpy rebooted(coordinator_, &Coordinator::robotRebooted);
    team_.robot().process().kill();
    QVERIFY(team_.robot().process().waitForFinished(5000));
    QVERIFY(waitLinkState(LinkState::Lost, kTimeoutMs) || link_->state() == LinkState::Connecting);
    QTest::qWait(500);  // the link keeps retrying, nothing crashes
    startRobot();
    QVERIFY(waitLinkState(LinkState::Up, kTimeoutMs));
    QTRY_VERIFY_WITH_TIMEOUT(rebooted.count() > 0, kTimeoutMs);
    bool sawLost = false;
    for (const auto &s : states) sawLost = sawLost || s.at(0).value<LinkState>() == LinkState::Lost;
    QVERIFY(sawLost);
    auto r = await(coordinator_->requestModuleSettings(kRobot, deadReckoning_));
    QVERIFY2(r.ok, qPrintable(r.message));
  }

  void cleanupTestCase() { team_.stop(3000); }
};

QTEST_GUILESS_MAIN(TestRobotEndToEnd)
#include "test_robot_end_to_end.moc"
