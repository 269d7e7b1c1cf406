// Motion: dead reckoning against the SPEC §7 formulas, velocity commands moving the
// simulated robot, the waypoint controller of SPEC §9 reaching its goals, and the
// obstacle avoidance of autonomous mode.
#include <QtTest>

#include <cmath>

#include "fake_robot.h"
#include "sim/robot.h"
#include "sim/world.h"
#include "world_robot.h"

namespace {
std::vector<uint8_t> le(int64_t v, int bytes) {
  std::vector<uint8_t> out;
  for (int i = 0; i < bytes; ++i) out.push_back(uint8_t(uint64_t(v) >> (8 * i)));
  return out;
}

std::vector<uint8_t> velocity(double v, double w) {
  auto p = le(std::lround(v * 1000), 2);
  auto q = le(std::lround(w * 1000), 2);
  p.insert(p.end(), q.begin(), q.end());
  return p;
}

struct Goal {
  double x, y, theta;
};

std::vector<uint8_t> waypoints(uint8_t append, const std::vector<Goal> &goals) {
  std::vector<uint8_t> p{append, uint8_t(goals.size())};
  for (const auto &g : goals) {
    for (auto part : {le(std::lround(g.x * 1000), 4), le(std::lround(g.y * 1000), 4), le(std::lround(g.theta * 1000), 2)})
      p.insert(p.end(), part.begin(), part.end());
  }
  return p;
}

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

size_t discard(void *, const uint8_t *, size_t n) { return n; }

// A simulated robot in cairn-robot's room (resources/maps/room.xml) at its centre,
// memory EEPROM.
struct Sim {
  cairn::sim::World world = cairn::sim::World::load(CAIRN_SOURCE_DIR "/resources/maps/room.xml").value();
  sim_config config;
  cr_world_robot *robot = nullptr;
  Sim() {
    sim_config_defaults(&config);
    const double pose[3] = {0.0, 0.0, 0.0};
    robot = cr_world_robot_create_in(world, pose, &config, 5, nullptr, discard, nullptr, nullptr, 0);
  }
  ~Sim() { cr_world_robot_destroy(robot); }
  Sim(const Sim &) = delete;
  Sim &operator=(const Sim &) = delete;
  void send(uint8_t type, const std::vector<uint8_t> &payload) {
    auto f = commandFrame(5, type, payload);
    cr_world_robot_receive(robot, f.data(), f.size());
  }
  void run(double seconds) {
    const int steps = int(std::lround(seconds * 1000.0 / cr_world_robot_tick_ms(robot)));
    for (int i = 0; i < steps; ++i) cr_world_robot_step(robot);
  }
  const cr_robot &firmware() const { return *cr_world_robot_firmware(robot); }
  const cairn::sim::RobotState &body() const { return cr_world_robot_body(robot).state(); }
  const cr_dead_reckoning &odometry() const { return firmware().dead_reckoning; }
  const cr_waypoint_navigation &nav() const { return firmware().waypoint_navigation; }
};
}  // namespace

class TestFwMotion : public QObject {
  Q_OBJECT

  // Feeds per-tick encoder increments and checks the pose against the formulas.
  static void checkOdometry(double cl, double cr, double eb) {
    FakeRobot r;
    if (cl != 1.0 || cr != 1.0 || eb != 1.0) {
      auto s = r.command(CR_PT_GET_MODULE_SETTINGS, {CR_MOD_DEAD_RECKONING});
      auto payload = findReport(s, CR_PT_MODULE_SETTINGS_BASE + CR_MOD_DEAD_RECKONING)->payload;
      const float f[3] = {float(cl), float(cr), float(eb)};
      std::memcpy(&payload[18], f, 12);
      QCOMPARE(ackStatus(r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_DEAD_RECKONING, payload),
                         CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_DEAD_RECKONING),
               0);
    }
    const double D = 0.1, n = 30, Ce = 500, b = 0.35;
    const double cm = M_PI * D / (n * Ce);  // c_m = pi D / (n C_e)
    double x = 0, y = 0, theta = 0;
    for (int k = 0; k < 300; ++k) {
      const int NL = 300 + (k % 7), NR = 420 - (k % 5);  // a curve with uneven counts
      r.hw.encoderLeft += NL;
      r.hw.encoderRight += NR;
      r.tick();
      const double dUL = cl * cm * NL, dUR = cr * cm * NR;
      const double ds = (dUR + dUL) / 2, dtheta = (dUR - dUL) / (eb * b);
      x += ds * std::cos(theta + dtheta / 2);
      y += ds * std::sin(theta + dtheta / 2);
      theta = wrap(theta + dtheta);
    }
    const auto &dr = r.robot->dead_reckoning;
    QVERIFY2(std::fabs(dr.x - x) < 2e-4, qPrintable(QString("x %1 vs %2").arg(dr.x).arg(x)));
    QVERIFY2(std::fabs(dr.y - y) < 2e-4, qPrintable(QString("y %1 vs %2").arg(dr.y).arg(y)));
    QVERIFY2(std::fabs(wrap(dr.theta - theta)) < 2e-4, qPrintable(QString("theta %1 vs %2").arg(dr.theta).arg(theta)));
    // The data report carries the same pose in 0.1 mm and 0.1 mrad.
    auto reports = r.command(CR_PT_GET_MODULE_DATA, {CR_MOD_DEAD_RECKONING});
    const auto &p = findReport(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_DEAD_RECKONING)->payload;
    QCOMPARE(int(p.size()), 26);
    int32_t rx, ry, lt;
    int16_t rth;
    std::memcpy(&rx, &p[4], 4);
    std::memcpy(&ry, &p[8], 4);
    std::memcpy(&rth, &p[12], 2);
    std::memcpy(&lt, &p[18], 4);
    QVERIFY(std::abs(rx - std::lround(x * 1e4)) <= 2);
    QVERIFY(std::abs(ry - std::lround(y * 1e4)) <= 2);
    QVERIFY(std::abs(rth - std::lround(theta * 1e4)) <= 2);
    QCOMPARE(lt, r.hw.encoderLeft);
  }

 private slots:
  void odometryFollowsTheFormulas() { checkOdometry(1.0, 1.0, 1.0); }
  void odometryAppliesUmbmarkFactors() { checkOdometry(1.01, 0.985, 1.03); }

  void encoderWrapAroundIsHarmless() {
    FakeRobot r;
    r.hw.encoderLeft = r.hw.encoderRight = INT32_MAX - 100;
    r.restart();  // counters near the top at start-up
    r.tick();
    const double before = r.robot->dead_reckoning.x;
    r.hw.encoderLeft = r.hw.encoderRight = int32_t(uint32_t(INT32_MAX) + 400u);  // wraps
    r.tick();
    const double step = r.robot->dead_reckoning.x - before;
    QVERIFY(std::fabs(step - 500 * M_PI * 0.1 / 15000.0) < 1e-6);
  }

  void velocityCommandMovesTheRobot() {
    Sim s;
    for (int i = 0; i < 6; ++i) {  // 3 s at 0.3 m/s, the command refreshed twice a second
      s.send(CR_PT_VELOCITY, velocity(0.3, 0.0));
      s.run(0.5);
    }
    const auto &dr = s.odometry();
    QVERIFY2(dr.x > 0.75 && dr.x < 0.92, qPrintable(QString::number(dr.x)));
    QVERIFY(std::fabs(dr.y) < 0.02);
    QVERIFY(std::fabs(dr.theta) < 0.03);
    QVERIFY2(std::fabs(dr.v - 0.3) < 0.02, qPrintable(QString::number(dr.v)));  // steady speed
    QVERIFY(std::fabs(s.body().pose.x - dr.x) < 0.02);                          // the truth agrees, up to the wheel error
    // No new command: the robot stops within about a second and a half.
    s.run(1.5);
    QVERIFY(std::fabs(s.odometry().v) < 0.01);
    const double stopped = s.odometry().x;
    s.run(1.0);
    QVERIFY(std::fabs(s.odometry().x - stopped) < 0.002);

    // Turning on the spot at 1 rad/s: commands at 0, 0.5, 1 and 1.5 s, the last one
    // holding for its second, so 2.5 s of turning less the motors' lag.
    const double start = s.odometry().theta;
    for (int i = 0; i < 4; ++i) {
      s.send(CR_PT_VELOCITY, velocity(0.0, 1.0));
      s.run(0.5);
    }
    s.run(1.5);
    const double turned = wrap(s.odometry().theta - start);
    QVERIFY2(turned > 2.2 && turned < 2.6, qPrintable(QString::number(turned)));
    QVERIFY(std::fabs(s.odometry().x - stopped) < 0.01);
  }

  void waypointNavigationReachesItsGoals() {
    Sim s;
    const std::vector<Goal> goals = {{1.0, 0.5, M_PI / 2}, {-1.5, -1.0, 0.0}, {0.0, 0.0, -M_PI / 2}};
    s.send(CR_PT_WAYPOINTS, waypoints(0, goals));
    s.send(CR_PT_MODE, {CR_MODE_SEMI_AUTONOMOUS});
    bool seen[4] = {false, false, false, false};
    double elapsed = 0;
    while (elapsed < 90 && s.nav().index < goals.size()) {
      s.run(0.1);
      elapsed += 0.1;
      seen[s.nav().phase] = true;
    }
    QVERIFY2(s.nav().index == goals.size(),
             qPrintable(QString("stuck at waypoint %1 after %2 s").arg(s.nav().index).arg(elapsed)));
    QVERIFY(seen[CR_NAV_TURN_TO_GOAL] && seen[CR_NAV_DRIVE] && seen[CR_NAV_TURN_TO_HEADING]);
    QCOMPARE(int(s.nav().phase), int(CR_NAV_IDLE));
    const auto &dr = s.odometry();
    const Goal &last = goals.back();
    QVERIFY2(std::hypot(dr.x - last.x, dr.y - last.y) < 0.05, qPrintable(QString("%1 %2").arg(dr.x).arg(dr.y)));
    QVERIFY(std::fabs(wrap(dr.theta - last.theta)) < 0.06);
    // The body is near too; the difference is the odometry drift.
    QVERIFY(std::hypot(s.body().pose.x - last.x, s.body().pose.y - last.y) < 0.25);
    // Done: the robot stands still.
    s.run(1.0);
    QVERIFY(std::fabs(s.odometry().v) < 0.005);
  }

  void joystickOverridesSemiAutonomousNavigation() {
    Sim s;
    s.send(CR_PT_WAYPOINTS, waypoints(0, {{2.0, 0.0, 0.0}}));
    s.send(CR_PT_MODE, {CR_MODE_SEMI_AUTONOMOUS});
    s.run(1.0);
    s.send(CR_PT_VELOCITY, velocity(0.0, 0.0));  // hold still
    s.run(0.5);
    const double held = s.odometry().x;
    s.send(CR_PT_VELOCITY, velocity(0.0, 0.0));
    s.run(0.5);
    QVERIFY(std::fabs(s.odometry().x - held) < 0.02);
    s.run(15.0);  // the override expired: navigation finishes the job
    QCOMPARE(int(s.nav().index), 1);
    QVERIFY(std::fabs(s.odometry().x - 2.0) < 0.05);
  }

  void manualModeIgnoresWaypoints() {
    Sim s;
    s.send(CR_PT_WAYPOINTS, waypoints(0, {{1.0, 0.0, 0.0}}));
    s.run(3.0);
    QVERIFY(std::fabs(s.odometry().x) < 0.001);
    QCOMPARE(int(s.nav().phase), int(CR_NAV_IDLE));
  }

  void autonomousModeStopsBeforeAWall() {
    Sim s;
    s.send(CR_PT_WAYPOINTS, waypoints(0, {{6.0, 0.0, 0.0}}));  // beyond the wall at x = 4
    s.send(CR_PT_MODE, {CR_MODE_AUTONOMOUS});
    s.run(25.0);
    const auto &oa = s.firmware().obstacle_avoidance;
    QCOMPARE(int(oa.action), int(CR_AVOID_STOP));
    QVERIFY2(s.body().pose.x < 4.0 - s.config.radius - 0.05, qPrintable(QString::number(s.body().pose.x)));
    QVERIFY(s.body().pose.x > 3.0);
    QVERIFY(!s.body().blocked);
    QVERIFY(std::fabs(s.odometry().v) < 0.01);
  }
};

QTEST_APPLESS_MAIN(TestFwMotion)
#include "test_fw_motion.moc"
