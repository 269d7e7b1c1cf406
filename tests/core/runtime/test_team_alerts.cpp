// Team alerts: a robot on a tour that stands still, two that block each other, one stuck
// beside a robot that does not move (on a tour or not), a correction that stays large, a
// link that hears nothing — and none for a robot that drives, one without a tour, a robot
// that is passing by, a correction that is brief or small, or a busy link.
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
    drive(alerts, 1, 0, 10, 0, 0.3);       // drives
    drive(alerts, 1, 11, 40, 3.0, 0.0);    // then stands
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
    for (double t = 0; t <= 30; t += 0.5)
      alerts.robotPose(3, t, Eigen::Vector3d(2 + 0.02 * std::sin(t), 0.01 * std::cos(t), 0), true);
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

  // A robot on its tour stuck in a corridor behind a robot parked there by hand (no tour):
  // blocked by it, said so — not "no progress".
  void aStuckRobotBesideAParkedOneIsBlocked() {
    TeamAlerts alerts;
    drive(alerts, 2, 0, 30, 5.0, 0.0, 6.0);
    for (double t = 0; t <= 30; t += 1) alerts.robotPose(3, t, Eigen::Vector3d(5.6, 6.0, 0), false);
    const auto now = alerts.evaluate(30);
    QCOMPARE(now.size(), std::size_t(1));
    QCOMPARE(now[0].kind, TeamAlert::Kind::Blocking);
    QCOMPARE(now[0].robots, (std::vector<int>{2, 3}));
    QCOMPARE(now[0].text, std::string("robot 2 is stuck 0.60 m from robot 3, which is not moving: neither has moved for 15 s"));
  }

  // The other robot counts only once it has stood for the whole window: one that stopped
  // beside a stuck robot a moment ago, or drives past it, does not block it.
  void aRobotThatJustStoppedOrPassesDoesNotBlock() {
    TeamAlerts alerts;
    drive(alerts, 1, 0, 30, 5.0, 0.0, 6.0);  // stuck on its tour
    for (double t = 0; t <= 30; t += 1) alerts.robotPose(4, t, Eigen::Vector3d(t < 25 ? t * 0.2 : 5.4, 6.0, 0), false);
    drive(alerts, 5, 20, 30, 4.5, 0.1, 6.3);  // on a tour, passing by slowly
    const auto now = alerts.evaluate(30);
    QCOMPARE(now.size(), std::size_t(1));
    QCOMPARE(now[0].kind, TeamAlert::Kind::NoProgress);
    QCOMPARE(now[0].robots, std::vector<int>{1});
    // Robot 4 stays: once it has stood for 15 s it blocks robot 1.
    drive(alerts, 1, 31, 40, 5.0, 0.0, 6.0);
    for (double t = 31; t <= 40; t += 1) alerts.robotPose(4, t, Eigen::Vector3d(5.4, 6.0, 0), false);
    drive(alerts, 5, 31, 40, 5.5, 0.3, 6.3);
    const auto later = alerts.evaluate(40);
    QCOMPARE(later.size(), std::size_t(1));
    QCOMPARE(later[0].kind, TeamAlert::Kind::Blocking);
    QCOMPARE(later[0].robots, (std::vector<int>{1, 4}));
  }

  // A stuck robot on a tour next to a standing robot that is stuck on its own tour too: the
  // pair is told once, as before.
  void aStuckPairIsToldOnceEvenBesideAParkedRobot() {
    TeamAlerts alerts;
    drive(alerts, 1, 0, 30, 5.0, 0.0, 6.0);
    drive(alerts, 2, 0, 30, 5.7, 0.0, 6.0);
    for (double t = 0; t <= 30; t += 1) alerts.robotPose(3, t, Eigen::Vector3d(20, 20, 0), false);  // parked far away
    const auto now = alerts.evaluate(30);
    QCOMPARE(now.size(), std::size_t(1));
    QCOMPARE(now[0].robots, (std::vector<int>{1, 2}));
    QVERIFY2(QString::fromStdString(now[0].text).contains("block each other"), now[0].text.c_str());
  }

  // SLAM moving a robot 2.5 m from its odometry for 20 s is told, in plain words; a jump it
  // takes back within seconds, or the drift a tour accumulates, is not.
  void aCorrectionThatStaysLargeIsReported() {
    TeamAlerts alerts;
    for (double t = 0; t <= 60; t += 1) alerts.robotCorrection(1, t, Eigen::Vector3d(0.01 * t, -0.005 * t, 0.002 * t));
    for (double t = 0; t <= 5; t += 1) alerts.robotCorrection(2, t, Eigen::Vector3d(3.0, 0, 0));   // a jump …
    for (double t = 6; t <= 60; t += 1) alerts.robotCorrection(2, t, Eigen::Vector3d(0.2, 0, 0));  // … taken back
    for (double t = 30; t <= 60; t += 1) alerts.robotCorrection(3, t, Eigen::Vector3d(2.4, -1.0, -0.0715));
    QVERIFY(alerts.evaluate(49).empty());  // robot 3's for 19 s only
    const auto now = alerts.evaluate(60);
    QCOMPARE(now.size(), std::size_t(1));
    QCOMPARE(now[0].kind, TeamAlert::Kind::LargeCorrection);
    QCOMPARE(now[0].robots, std::vector<int>{3});
    QCOMPARE(now[0].text, std::string("the map has moved robot 3 by 2.60 m, -4.1° from its odometry for 30 s: a wheel may "
                                      "slip, or SLAM may have placed it wrongly; check it against the map"));
    // A large turn alone counts too; back under both thresholds clears it.
    for (double t = 61; t <= 90; t += 1) alerts.robotCorrection(3, t, Eigen::Vector3d(0.1, 0, 0.9));
    QCOMPARE(alerts.evaluate(90).size(), std::size_t(1));
    alerts.robotCorrection(3, 91, Eigen::Vector3d(0.1, 0, 0.1));
    QVERIFY(alerts.evaluate(120).empty());
  }

  void aLinkThatHearsNothingIsReported() {
    TeamAlerts alerts;
    alerts.linkFrames("udp:5600", 0, 0, true);
    alerts.linkFrames("serial:/dev/ttyUSB0", 0, 0, true);
    for (double t = 1; t <= 10; t += 1) {
      alerts.linkFrames("udp:5600", t, 0, true);                                                   // nothing ever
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
