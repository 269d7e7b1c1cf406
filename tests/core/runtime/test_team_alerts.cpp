// Team alerts: a robot on a tour that stands still, two that block each other, a link that
// hears nothing — and none for a robot that drives, one without a tour, or a busy link.
#include "runtime/team_alerts.h"

#include <QtTest>

using namespace cairn::runtime;

class TestTeamAlerts : public QObject {
  Q_OBJECT

  /// Feeds `robot` at 1 Hz from t0 to t1 moving at `speed` m/s along x from `x0`.
  static void drive(TeamAlerts &alerts, int robot, double t0, double t1, double x0, double speed, double y = 0.0) {
    for (double t = t0; t <= t1 + 1e-9; t += 1.0) alerts.robotPose(robot, t, Eigen::Vector3d(x0 + speed * (t - t0), y, 0), true);
  }

 private slots:
  void aRobotThatStandsOnItsTourIsReported() {
    TeamAlerts alerts;
    drive(alerts, 1, 0, 10, 0, 0.3);    // drives
    drive(alerts, 1, 11, 40, 3.0, 0.0);  // then stands
    QVERIFY(alerts.evaluate(12).empty());  // standing for 9 s only
    const auto now = alerts.evaluate(40);
    QCOMPARE(now.size(), std::size_t(1));
    QCOMPARE(now[0].kind, TeamAlert::Kind::NoProgress);
    QCOMPARE(now[0].robots, std::vector<int>{1});
    QVERIFY2(QString::fromStdString(now[0].text).contains("no progress"), now[0].text.c_str());
    // Moving again clears it.
    drive(alerts, 1, 41, 45, 3.0, 0.3);
    QVERIFY(alerts.evaluate(45).empty());
  }

  void standingStillWithoutATourIsNoAlert() {
    TeamAlerts alerts;
    for (double t = 0; t <= 60; t += 1) alerts.robotPose(2, t, Eigen::Vector3d(1, 1, 0), false);
    QVERIFY(alerts.evaluate(60).empty());
  }

  void jitterBelowTheThresholdStillCountsAsStuck() {
    TeamAlerts alerts;
    for (double t = 0; t <= 30; t += 0.5) alerts.robotPose(3, t, Eigen::Vector3d(2 + 0.02 * std::sin(t), 0.01 * std::cos(t), 0), true);
    QCOMPARE(alerts.evaluate(30).size(), std::size_t(1));
  }

  void twoStuckRobotsNoseToNoseBlockEachOther() {
    TeamAlerts alerts;
    drive(alerts, 1, 0, 30, 5.0, 0.0, 6.0);
    drive(alerts, 2, 0, 30, 5.6, 0.0, 6.0);
    drive(alerts, 3, 0, 30, 12.0, 0.0, 6.0);  // stuck too, but far away: alone
    const auto now = alerts.evaluate(30);
    QCOMPARE(now.size(), std::size_t(2));
    QCOMPARE(now[0].kind, TeamAlert::Kind::Blocking);
    QCOMPARE(now[0].robots, (std::vector<int>{1, 2}));
    QVERIFY2(QString::fromStdString(now[0].text).contains("block each other"), now[0].text.c_str());
    QCOMPARE(now[1].kind, TeamAlert::Kind::NoProgress);
    QCOMPARE(now[1].robots, std::vector<int>{3});
  }

  void aLinkThatHearsNothingIsReported() {
    TeamAlerts alerts;
    alerts.linkFrames("udp:5600", 0, 0, true);
    alerts.linkFrames("serial:/dev/ttyUSB0", 0, 0, true);
    for (double t = 1; t <= 10; t += 1) {
      alerts.linkFrames("udp:5600", t, 0, true);                                  // nothing ever
      alerts.linkFrames("serial:/dev/ttyUSB0", t, static_cast<unsigned long long>(t * 10), true);  // busy
    }
    const auto now = alerts.evaluate(10);
    QCOMPARE(now.size(), std::size_t(1));
    QCOMPARE(now[0].kind, TeamAlert::Kind::SilentLink);
    QCOMPARE(now[0].link, std::string("udp:5600"));
    // A closed link is its state's business, not an alert.
    alerts.linkFrames("udp:5600", 11, 0, false);
    QVERIFY(alerts.evaluate(12).empty());
  }

  void nonFinitePosesAreIgnored() {
    TeamAlerts alerts;
    drive(alerts, 1, 0, 20, 0, 0.3);
    alerts.robotPose(1, 21, Eigen::Vector3d(std::nan(""), 0, 0), true);
    QVERIFY(alerts.evaluate(21).empty());
  }
};

QTEST_GUILESS_MAIN(TestTeamAlerts)
#include "test_team_alerts.moc"
