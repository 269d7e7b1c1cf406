// Sensor sets of the simulated robot (cairn-robot --sensors, firmware/host/sensor_set.h):
// the real firmware on a core/sim robot in the office world, in process. A robot without
// `depth` sends no depth report and has no depth module; one with `laser,depth` has only
// those sensors and sends complete clouds whose points lie on the world's walls and floor.
#include <QtTest>

#include <cmath>
#include <map>

#include "fake_robot.h"
#include "sensor_set.h"
#include "sim/world.h"
#include "world_robot.h"

using cairn::sim::World;

namespace {
int16_t i16(const std::vector<uint8_t> &p, std::size_t at) { return int16_t(p[at] | p[at + 1] << 8); }

struct Run {
  std::vector<uint8_t> sent;
  uint32_t mask = 0;
  std::vector<Report> reports;
};

// `seconds` of firmware time at pose (10, 6) facing east along the corridor.
Run run(const World &world, unsigned sensors, double seconds) {
  Run r;
  sim_config config;
  sim_config_defaults(&config);
  config.sensors = sensors;
  const double pose[3] = {10.0, 6.0, 0.0};
  char error[256] = "";
  cr_world_robot *robot = cr_world_robot_create_in(world, pose, &config, 3, nullptr, appendSent, &r.sent, error, sizeof error);
  if (!robot) qFatal("%s", error);
  r.mask = cr_world_robot_firmware(robot)->module_mask;
  const int ticks = int(seconds * 1000 / cr_world_robot_tick_ms(robot));
  for (int i = 0; i < ticks; ++i) cr_world_robot_step(robot);
  cr_world_robot_destroy(robot);
  r.reports = parseReports(r.sent);
  return r;
}
}  // namespace

class TestFwSensorSets : public QObject {
  Q_OBJECT
  World world_;

 private slots:
  void initTestCase() {
    auto loaded = World::load(CAIRN_SOURCE_DIR "/resources/maps/office.xml");
    QVERIFY2(loaded, loaded ? "" : loaded.error().c_str());
    world_ = std::move(loaded).value();
  }

  void namesAreParsedOrRefused() {
    unsigned mask = 0;
    char error[256];
    QCOMPARE(sim_sensor_set_parse("laser,depth", &mask, error, sizeof error), 0);
    QCOMPARE(mask, unsigned(SIM_SENSOR_LASER | SIM_SENSOR_DEPTH));
    QCOMPARE(sim_sensor_set_parse("lidar", &mask, error, sizeof error), -1);
    QVERIFY2(QByteArray(error).contains("unknown sensor \"lidar\" (known: laser, ultrasonic"), error);
    QCOMPARE(sim_sensor_set_parse("imu,imu", &mask, error, sizeof error), -1);
    QVERIFY2(QByteArray(error).contains("\"imu\" twice"), error);
    QCOMPARE(sim_sensor_set_parse("landmarks,laser", &mask, error, sizeof error), 0);
    QCOMPARE(mask, unsigned(SIM_SENSOR_LASER | SIM_SENSOR_LANDMARKS));
    QCOMPARE(sim_sensor_set_parse("laser,", &mask, error, sizeof error), -1);
    QVERIFY2(QByteArray(error).contains("empty entry"), error);
  }

  void theDefaultSetHasNoDepthCamera() {
    const Run r = run(world_, SIM_SENSORS_DEFAULT, 3.5);
    QVERIFY(!(r.mask & (1u << CR_MOD_DEPTH_CAMERA)));
    for (uint8_t m : {CR_MOD_LASER, CR_MOD_ULTRASONIC, CR_MOD_INFRARED, CR_MOD_BUMPERS, CR_MOD_COMPASS, CR_MOD_IMU, CR_MOD_GPS,
                      CR_MOD_BATTERY, CR_MOD_RANGE_BEARING})
      QVERIFY2(r.mask & (1u << m), qPrintable(QString("module %1").arg(m)));
    QCOMPARE(countReports(r.reports, CR_PT_MODULE_DATA_BASE + CR_MOD_DEPTH_CAMERA), 0);
    QVERIFY(countReports(r.reports, CR_PT_MODULE_DATA_BASE + CR_MOD_LASER) > 30);
  }

  void laserAndDepthSendCompleteClouds() {
    const Run r = run(world_, SIM_SENSOR_LASER | SIM_SENSOR_DEPTH, 3.5);
    QVERIFY(r.mask & (1u << CR_MOD_DEPTH_CAMERA));
    QVERIFY(r.mask & (1u << CR_MOD_LASER));
    for (uint8_t m : {CR_MOD_ULTRASONIC, CR_MOD_INFRARED, CR_MOD_BUMPERS, CR_MOD_COMPASS, CR_MOD_IMU, CR_MOD_GPS, CR_MOD_BATTERY,
                      CR_MOD_RANGE_BEARING})
      QVERIFY2(!(r.mask & (1u << m)), qPrintable(QString("module %1 should be absent").arg(m)));
    QCOMPARE(countReports(r.reports, CR_PT_MODULE_DATA_BASE + CR_MOD_RANGE_BEARING), 0);
    QCOMPARE(countReports(r.reports, CR_PT_MODULE_DATA_BASE + CR_MOD_COMPASS), 0);

    struct Cloud {
      int fragmentCount = 0;
      std::map<int, int> firstIndex, points;  // per fragment
      std::vector<std::array<double, 3>> xyz;
    };
    std::map<int, Cloud> clouds;
    for (const auto &rep : r.reports) {
      if (rep.type != CR_PT_MODULE_DATA_BASE + CR_MOD_DEPTH_CAMERA) continue;
      const auto &p = rep.payload;
      QVERIFY(p.size() >= CR_DEPTH_FRAGMENT_HEADER && (p.size() - CR_DEPTH_FRAGMENT_HEADER) % 6 == 0);
      // time u32, cloud_id u16, fragment u8, fragment_count u8, first_index u16, points
      Cloud &c = clouds[p[4] | p[5] << 8];
      c.fragmentCount = p[7];
      const int n = int(p.size() - CR_DEPTH_FRAGMENT_HEADER) / 6;
      QVERIFY(!c.points.count(p[6]));
      c.firstIndex[p[6]] = p[8] | p[9] << 8;
      c.points[p[6]] = n;
      const int at = int(CR_DEPTH_FRAGMENT_HEADER);
      for (int k = 0; k < n; ++k)
        c.xyz.push_back({i16(p, at + 6 * k) * 1e-3, i16(p, at + 2 + 6 * k) * 1e-3, i16(p, at + 4 + 6 * k) * 1e-3});
    }
    QCOMPARE(int(clouds.size()), 3);  // at 1, 2 and 3 s
    const double cameraHeight = 0.3;  // core/sim DepthCameraOptions::height_m
    for (const auto &[id, c] : clouds) {
      QCOMPARE(int(c.points.size()), c.fragmentCount);  // every fragment arrived
      int next = 0;
      for (const auto &[f, n] : c.points) {
        QCOMPARE(c.firstIndex.at(f), next);
        next += n;
      }
      QVERIFY2(next > 600, qPrintable(QString("cloud %1 has %2 points").arg(id).arg(next)));
      int wall = 0, floor = 0;
      for (const auto &q : c.xyz) {
        const double zRobot = q[2] + cameraHeight;
        if (std::abs(zRobot) < 0.03) {
          ++floor;
          continue;
        }
        // A wall point: the ray from the camera through it meets a wall at its distance.
        const double horizontal = std::hypot(q[0], q[1]);
        const double truth = world_.castRay(10.0, 6.0, std::atan2(q[1], q[0]), 10.0);
        QVERIFY2(truth > 0 && std::abs(truth - horizontal) < 0.1,
                 qPrintable(QString("point %1,%2,%3: wall at %4").arg(q[0]).arg(q[1]).arg(q[2]).arg(truth)));
        ++wall;
      }
      QVERIFY(wall > 100);
      QVERIFY(floor > 100);
    }
  }
};

QTEST_GUILESS_MAIN(TestFwSensorSets)
#include "test_fw_sensor_sets.moc"
