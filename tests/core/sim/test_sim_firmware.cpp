// The real firmware driving a core/sim robot in the office world (in process, through
// cr_world_robot): a waypoint tour through doors into three rooms reaches every
// waypoint within tolerance without touching a wall, and a robot driven at a wall by
// velocity commands stops at it with its bumper pressed. A waypoint inside a wall: the
// robot stops at the wall (bumper contact, with an Error report) or short of it (obstacle
// avoidance in autonomous mode), and stays stopped.
#include <QtTest>

#include <cmath>

#include "fake_robot.h"
#include "sim/robot.h"
#include "sim/world.h"
#include "world_robot.h"

using cairn::sim::World;

namespace {
std::vector<uint8_t> le(int64_t v, int bytes) {
  std::vector<uint8_t> out;
  for (int i = 0; i < bytes; ++i) out.push_back(uint8_t(uint64_t(v) >> (8 * i)));
  return out;
}

struct Goal {
  double x, y, theta;
};

std::vector<uint8_t> waypoints(const std::vector<Goal> &goals) {
  std::vector<uint8_t> p{0, uint8_t(goals.size())};
  for (const auto &g : goals)
    for (auto part : {le(std::lround(g.x * 1000), 4), le(std::lround(g.y * 1000), 4), le(std::lround(g.theta * 1000), 2)})
      p.insert(p.end(), part.begin(), part.end());
  return p;
}

size_t discard(void *, const uint8_t *, size_t n) { return n; }
size_t capture(void *context, const uint8_t *bytes, size_t n) {
  auto *out = static_cast<std::vector<uint8_t> *>(context);
  out->insert(out->end(), bytes, bytes + n);
  return n;
}

struct OfficeRobot {
  World world;
  cr_world_robot *robot = nullptr;
  std::vector<uint8_t> sent;  ///< every byte the firmware wrote
  explicit OfficeRobot(const double pose[3], bool keepOutput = false) {
    auto loaded = World::load(CAIRN_SOURCE_DIR "/resources/maps/office.xml");
    if (!loaded) qFatal("%s", loaded.error().c_str());
    world = std::move(loaded).value();
    sim_config config;
    sim_config_defaults(&config);
    config.left_wheel_error = 0.0001;  // a UMBmark-calibrated robot: 0.02 % between the wheels drifts 0.6 mrad/m
    config.right_wheel_error = -0.0001;
    config.wheel_base_error = 0.0005;
    char error[256];
    // Little random slip: the firmware navigates on odometry alone, and the test judges
    // the controller and the physics, not how far pure dead reckoning drifts.
    robot = cr_world_robot_create_in(world, pose, &config, 5, nullptr, keepOutput ? capture : discard,
                                     keepOutput ? &sent : nullptr, error, sizeof error, 0.0002);
    if (!robot) qFatal("%s", error);
  }
  ~OfficeRobot() { cr_world_robot_destroy(robot); }
  OfficeRobot(const OfficeRobot &) = delete;
  OfficeRobot &operator=(const OfficeRobot &) = delete;
  void send(uint8_t type, const std::vector<uint8_t> &payload) {
    auto f = commandFrame(5, type, payload);
    cr_world_robot_receive(robot, f.data(), f.size());
  }
  const cr_waypoint_navigation &nav() { return cr_world_robot_firmware(robot)->waypoint_navigation; }
  const cairn::sim::Robot &body() const { return cr_world_robot_body(robot); }
};
}  // namespace

class TestSimFirmware : public QObject {
  Q_OBJECT
 private slots:
  void waypointTourThroughTheOffice() {
    const double start[3] = {3.0, 6.0, 0.0};
    OfficeRobot s(start);
    // World frame; the firmware's odometry starts at (0, 0, 0) at the start pose.
    const std::vector<Goal> tour = {
        {7.45, 6.0, M_PI / 2},   {7.45, 8.5, -M_PI / 2},   // north through a door, into a room
        {7.45, 6.0, 0.0},        {11.95, 6.0, -M_PI / 2},  // back, along the corridor
        {11.95, 3.6, M_PI / 2},  {11.95, 6.0, 0.0},        // into the lab and out
        {16.95, 6.0, -M_PI / 2}, {16.95, 3.8, M_PI / 2},   // the south-east room
    };
    std::vector<Goal> odometryGoals;
    for (const auto &g : tour) odometryGoals.push_back({g.x - start[0], g.y - start[1], g.theta});
    s.send(CR_PT_WAYPOINTS, waypoints(odometryGoals));
    s.send(CR_PT_MODE, {CR_MODE_SEMI_AUTONOMOUS});
    std::size_t reached = 0;
    double elapsed = 0, worst = 0;
    bool touched = false;
    while (elapsed < 300 && reached < tour.size()) {
      cr_world_robot_step(s.robot);
      elapsed += cr_world_robot_tick_ms(s.robot) * 1e-3;
      const bool contact = s.body().state().blocked || s.body().bumpers().front || s.body().bumpers().rear;
      if (contact && !touched)
        qInfo("first wall contact at %.1f s at (%.3f, %.3f, %.3f)", elapsed, s.body().pose().x, s.body().pose().y,
              s.body().pose().theta);
      touched = touched || contact;
      // Judge each waypoint when the firmware moves on from it (after its final turn).
      while (reached < s.nav().index && reached < tour.size()) {
        const auto &p = s.body().pose();
        const double miss = std::hypot(p.x - tour[reached].x, p.y - tour[reached].y);
        worst = std::max(worst, miss);
        const auto &dr = cr_world_robot_firmware(s.robot)->dead_reckoning;
        qInfo("waypoint %zu at %.1f s: body (%.3f, %.3f, %.3f) odometry (%.3f, %.3f, %.3f) miss %.3f", reached, elapsed, p.x, p.y,
              p.theta, dr.x + start[0], dr.y + start[1], double(dr.theta), miss);
        QVERIFY2(miss < 0.3, qPrintable(QString("waypoint %1 (%2, %3): the robot is at (%4, %5)")
                                            .arg(reached)
                                            .arg(tour[reached].x)
                                            .arg(tour[reached].y)
                                            .arg(p.x)
                                            .arg(p.y)));
        ++reached;
      }
    }
    QVERIFY2(reached == tour.size(), qPrintable(QString("stuck at waypoint %1 after %2 s").arg(reached).arg(elapsed)));
    QVERIFY2(!touched, "the robot touched a wall on the tour");
    qInfo("tour of %zu waypoints in %.1f s, worst miss %.3f m, %.1f m driven", tour.size(), elapsed, worst,
          s.body().state().distance);
  }

  void velocityCommandsIntoAWallStopAtIt() {
    const double start[3] = {10.0, 6.0, M_PI / 2};  // facing the corridor's north wall
    OfficeRobot s(start);
    const double face = s.world.castRay(10.0, 6.0, M_PI / 2, 5.0);
    QVERIFY(face > 0.8 && face < 1.0);
    bool pressed = false;
    for (int i = 0; i < 16; ++i) {
      s.send(CR_PT_VELOCITY, {0x2C, 0x01, 0x00, 0x00});  // 0.3 m/s, refreshed every 0.5 s
      for (int k = 0; k < 25; ++k) {
        cr_world_robot_step(s.robot);
        QVERIFY(s.body().pose().y <= 6.0 + face - 0.2 + 1e-9);  // never into the wall
      }
      pressed = pressed || (cr_world_robot_firmware(s.robot)->bumpers.pressed & 1u);
    }
    QVERIFY2(s.body().pose().y > 6.0 + face - 0.2 - 0.03, qPrintable(QString::number(s.body().pose().y)));
    QVERIFY(s.body().bumpers().front);
    QVERIFY(pressed);
  }

  void waypointInsideAWallStopsAtTheWall_data() {
    QTest::addColumn<int>("mode");
    QTest::newRow("semi-autonomous: the bumper stops it") << int(CR_MODE_SEMI_AUTONOMOUS);
    QTest::newRow("autonomous: obstacle avoidance stops it short") << int(CR_MODE_AUTONOMOUS);
  }

  void waypointInsideAWallStopsAtTheWall() {
    QFETCH(int, mode);
    const double start[3] = {10.0, 6.0, M_PI / 2};  // in the corridor, facing its north wall
    OfficeRobot s(start, true);
    const double face = s.world.castRay(10.0, 6.0, M_PI / 2, 5.0);
    QVERIFY(face > 0.8 && face < 1.0);
    // 5 cm behind the wall's face: inside the wall.
    const double goalY = 6.0 + face + 0.05;
    QVERIFY(s.world.castRay(10.0, goalY, -M_PI / 2, 0.2) < 0.1);  // the goal lies in solid wall
    // Odometry frame: origin and x axis at the start pose, so straight ahead is +x.
    s.send(CR_PT_WAYPOINTS, waypoints({{goalY - start[1], 0.0, 0.0}}));
    s.send(CR_PT_MODE, {uint8_t(mode)});
    double elapsed = 0, maxY = 0;
    while (elapsed < 20) {
      cr_world_robot_step(s.robot);
      elapsed += cr_world_robot_tick_ms(s.robot) * 1e-3;
      maxY = std::max(maxY, s.body().pose().y);
    }
    qInfo("after %.0f s: body at y %.3f (wall face at %.3f), waypoint %d of %d, bumpers %d", elapsed, s.body().pose().y,
          6.0 + face, int(s.nav().index), int(s.nav().count), int(cr_world_robot_firmware(s.robot)->bumpers.pressed));
    // Never through: the body (0.2 m radius) ends at or before the wall, not at the waypoint.
    QVERIFY2(maxY <= 6.0 + face - 0.2 + 1e-9, qPrintable(QString::number(maxY)));
    QVERIFY2(std::abs(s.body().state().v) < 1e-3, qPrintable(QString("still moving at %1 m/s").arg(s.body().state().v)));
    QVERIFY(s.nav().index < s.nav().count);  // the waypoint was not reached, and not skipped
    if (mode == CR_MODE_SEMI_AUTONOMOUS) {
      // The clear message: an Error report from the bumpers module, code bumper_contact.
      bool reported = false;
      for (std::size_t i = 0; i + 7 < s.sent.size(); ++i)
        if (s.sent[i] == 0x2A && s.sent[i + 1] == 0x2A && s.sent[i + 4] == 5 && s.sent[i + 5] == CR_PT_ERROR &&
            s.sent[i + 6] == CR_MOD_BUMPERS && s.sent[i + 7] == CR_ERR_BUMPER_CONTACT)
          reported = true;
      QVERIFY2(reported, "no bumper-contact Error report");
      QVERIFY(maxY > 6.0 + face - 0.2 - 0.03);  // at the wall
    }
    const double yAtStop = s.body().pose().y;
    for (int i = 0; i < 500; ++i) cr_world_robot_step(s.robot);  // it stays stopped
    QVERIFY(std::abs(s.body().pose().y - yAtStop) < 0.01);
  }
};

QTEST_GUILESS_MAIN(TestSimFirmware)
#include "test_sim_firmware.moc"
