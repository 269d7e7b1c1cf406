// Every command against every module, range rejection, acknowledgement rules, report
// intervals, report-queue overflow and the error reports of the firmware.
#include <QtTest>

#include <map>

#include <cmath>

#include "fake_robot.h"

namespace {
std::vector<uint8_t> u8(uint8_t v) { return {v}; }

std::vector<uint8_t> velocityPayload(int16_t v_mm_s, int16_t w_mrad_s) {
  return {uint8_t(v_mm_s & 0xFF), uint8_t(uint16_t(v_mm_s) >> 8), uint8_t(w_mrad_s & 0xFF), uint8_t(uint16_t(w_mrad_s) >> 8)};
}

void putLe(std::vector<uint8_t> &out, uint32_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(uint8_t(v >> (8 * i)));
}

std::vector<uint8_t> waypointsPayload(uint8_t append, int count, int start = 0) {
  std::vector<uint8_t> p{append, uint8_t(count)};
  for (int i = 0; i < count; ++i) {
    putLe(p, uint32_t(int32_t(100 * (start + i))), 4);
    putLe(p, uint32_t(int32_t(-50 * (start + i))), 4);
    putLe(p, uint32_t(int16_t(10 * i)), 2);
  }
  return p;
}

// Byte offset of a scalar field of a settings layout on the wire (general part first).
int wireOffset(const cr_layout *specific, int index) {
  int offset = 4;
  for (int i = 0; i < index; ++i) offset += cr_type_size(specific->fields[i].type);
  return offset;
}

void writeRaw(std::vector<uint8_t> &payload, int offset, uint8_t type, int64_t raw) {
  for (int i = 0; i < cr_type_size(type); ++i) payload[size_t(offset + i)] = uint8_t(uint64_t(raw) >> (8 * i));
}
}  // namespace

class TestFwCommands : public QObject {
  Q_OBJECT

  static std::vector<uint8_t> settingsOf(FakeRobot &r, uint8_t m) {
    auto reports = r.command(CR_PT_GET_MODULE_SETTINGS, u8(m));
    const Report *s = findReport(reports, uint8_t(CR_PT_MODULE_SETTINGS_BASE + m));
    return s ? s->payload : std::vector<uint8_t>{};
  }

 private slots:
  void bootUpReportDescribesTheRobot() {
    FakeRobot r(7);
    const auto reports = r.reports();
    QVERIFY(!reports.empty());
    const Report &boot = reports.front();
    QCOMPARE(int(boot.type), int(CR_PT_BOOT_UP));
    QCOMPARE(int(boot.src), 7);
    QCOMPARE(int(boot.dst), 0);
    QCOMPARE(boot.payload, (std::vector<uint8_t>{0x03, 0x01, 0, 0xFE, 0xFF, 0x03, 0x00, 20, 1, 0}));  // 1.3, modules 1–17
  }

  void getModuleSettingsForEveryModule() {
    FakeRobot r;
    for (uint8_t m = 1; m <= CR_MODULE_COUNT; ++m) {
      auto reports = r.command(CR_PT_GET_MODULE_SETTINGS, u8(m));
      const Report *s = findReport(reports, uint8_t(CR_PT_MODULE_SETTINGS_BASE + m));
      QVERIFY2(s, qPrintable(QString("module %1").arg(m)));
      const cr_module_info *info = cr_module_find(m);
      int size = 4;
      for (int i = 0; i < info->settings_layout->count; ++i) size += cr_type_size(info->settings_layout->fields[i].type);
      QCOMPARE(int(s->payload.size()), size);
      QCOMPARE(s->payload[0], info->default_general->enable);
      QCOMPARE(s->payload[1], info->default_general->scan_interval);
      QCOMPARE(s->payload[2], info->default_general->auto_report);
      QCOMPARE(s->payload[3], info->default_general->report_interval);
      QCOMPARE(ackStatus(reports, CR_PT_GET_MODULE_SETTINGS), int(CR_ACK_OK));
    }
    // The specific defaults of the brief: 20 ms tick, auto-ACK on, broadcast destinations.
    const auto comm = settingsOf(r, CR_MOD_COMMUNICATION);
    QCOMPARE(comm, (std::vector<uint8_t>{1, 1, 0, 50, 5, 0, 0, 1, 20}));
    const auto compass = settingsOf(r, CR_MOD_COMPASS);
    QCOMPARE(int(compass[2]), 1);
    QCOMPARE(int(compass[3]), 50);
    QCOMPARE(int(settingsOf(r, CR_MOD_DEAD_RECKONING)[3]), 5);
    QCOMPARE(int(settingsOf(r, CR_MOD_LASER)[3]), 10);
  }

  void getAllModulesAtOnce() {
    FakeRobot r;
    auto reports = r.command(CR_PT_GET_MODULE_SETTINGS, u8(CR_MOD_ALL));
    for (uint8_t m = 1; m <= CR_MODULE_COUNT; ++m) QCOMPARE(countReports(reports, uint8_t(CR_PT_MODULE_SETTINGS_BASE + m)), 1);
  }

  void getModuleDataForEveryModule() {
    FakeRobot r;
    r.tick(60);  // let every sensor be polled
    for (uint8_t m = 1; m <= CR_MODULE_COUNT; ++m) {
      auto reports = r.command(CR_PT_GET_MODULE_DATA, u8(m));
      const uint8_t type = uint8_t(CR_PT_MODULE_DATA_BASE + m);
      QVERIFY2(findReport(reports, type), qPrintable(QString("module %1").arg(m)));
      QCOMPARE(ackStatus(reports, CR_PT_GET_MODULE_DATA), int(CR_ACK_OK));
      // Every data report decodes with its layout and leaves nothing over.
      for (const auto &rep : reports) {
        if (rep.type != type) continue;
        const cr_layout *parts[2];
        QCOMPARE(int(cr_packet_layout(CR_HEADER_REPORT, type, parts)), 1);
        std::vector<uint8_t> scratch(4096);
        cr_reader reader;
        cr_reader_init(&reader, rep.payload.data(), uint16_t(rep.payload.size()));
        QCOMPARE(int(cr_layout_decode(parts[0], &reader, scratch.data())), int(CR_DECODE_OK));
        QCOMPARE(int(cr_reader_remaining(&reader)), 0);
      }
    }
    // The laser's 361 ranges go as four fragments, shared evenly: 91 + 91 + 91 + 88, each
    // with the time the scan was taken.
    auto reports = r.command(CR_PT_GET_MODULE_DATA, u8(CR_MOD_LASER));
    std::vector<int> sizes;
    for (const auto &rep : reports)
      if (rep.type == CR_PT_MODULE_DATA_BASE + CR_MOD_LASER)
        sizes.push_back(int(rep.payload.size() - CR_LASER_FRAGMENT_HEADER) / 2);
    QCOMPARE(sizes, (std::vector<int>{91, 91, 91, 88}));
    const Report *first = findReport(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_LASER);
    const uint32_t taken =
        first->payload[0] | first->payload[1] << 8 | first->payload[2] << 16 | uint32_t(first->payload[3]) << 24;
    QCOMPARE(taken, r.robot->laser.scan_time_ms);
    QVERIFY(taken >= 1000 && taken <= r.hw.nowMs);
    QCOMPARE(int(int16_t(first->payload[10] | first->payload[11] << 8)), -9000);
    QCOMPARE(int(first->payload[12]), 50);
    // Compass data carry the HAL's heading.
    reports = r.command(CR_PT_GET_MODULE_DATA, u8(CR_MOD_COMPASS));
    const Report *c = findReport(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_COMPASS);
    QCOMPARE(int(c->payload[0] | c->payload[1] << 8), 9000);
    QCOMPARE(int(c->payload[10]), 1);  // accepted
  }

  // The range_bearing module: count, then barcode, subject, range, bearing as counted
  // arrays; each scan is reported once, a report without a fresh scan is empty.
  void rangeBearingReportsEachScanOnce() {
    FakeRobot r;
    r.tick(12);  // one scan (scan_interval 10) and its periodic report
    QVERIFY(r.hw.landmarkScans >= 1);
    QCOMPARE(int(r.hw.lastLandmarkRequest.max_range_mm), 8000);
    QCOMPARE(int(r.hw.lastLandmarkRequest.fov_cdeg), 36000);
    QCOMPARE(int(r.hw.lastLandmarkRequest.capacity), int(CR_MAX_LANDMARKS));
    const auto reports = r.reports();
    const Report *d = findReport(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_RANGE_BEARING);
    QVERIFY(d);
    // Taken at 1.2 s (the fake's clock starts at 1 s, the scan runs at tick 10).
    QCOMPARE(d->payload, (std::vector<uint8_t>{0xB0, 0x04, 0,    0,    2,    7,    0,    12,   0,    7,   0,
                                               0,    0,    0x29, 0x09, 0x2C, 0x03, 0x23, 0x06, 0x06, 0xFF}));
    // Asked again before the next scan: nothing new, count 0 (with the last scan's time).
    auto again = r.command(CR_PT_GET_MODULE_DATA, u8(CR_MOD_RANGE_BEARING));
    const Report *empty = findReport(again, CR_PT_MODULE_DATA_BASE + CR_MOD_RANGE_BEARING);
    QVERIFY(empty);
    QCOMPARE(empty->payload, (std::vector<uint8_t>{0xB0, 0x04, 0, 0, 0}));
    // A shorter reach leaves the far tag out.
    auto s = settingsOf(r, CR_MOD_RANGE_BEARING);
    s[4] = 0xE8, s[5] = 0x03;  // max_range 1000 mm
    QCOMPARE(ackStatus(r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_RANGE_BEARING, s),
                       CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_RANGE_BEARING),
             0);
    // The update restarted the countdowns a phase apart; the scan's report still goes out
    // in the scan's own tick.
    r.hw.sent.clear();
    const int scans = r.hw.landmarkScans;
    const Report *one = nullptr;
    std::vector<Report> near;
    for (int i = 0; i < 12 && !one; ++i) {
      r.tick();
      near = r.reports();
      for (const Report &rep : near)
        if (rep.type == CR_PT_MODULE_DATA_BASE + CR_MOD_RANGE_BEARING && rep.payload[4] > 0) one = &rep;  // after time u32
      if (!one) QCOMPARE(r.hw.landmarkScans, scans);  // no scan went unreported past its tick
    }
    QVERIFY(one);
    QCOMPARE(r.hw.landmarkScans, scans + 1);
    QCOMPARE(int(one->payload[4]), 1);
    QCOMPARE(int(one->payload[5]), 12);
  }

  // The vision_heading module: one report per frame the camera finished, in the tick it
  // finished, stamped with the frame's own time and its age; nothing in a tick without a
  // frame, only the newest of two finished together, nothing for a frame older than max_age.
  void visionHeadingReportsEachFrameInItsTick() {
    FakeRobot r;
    r.tick(5);  // the fake clock: 1000 ms at start, 20 ms a tick
    QCOMPARE(countReports(r.reports(), CR_PT_MODULE_DATA_BASE + CR_MOD_VISION_HEADING), 0);
    QVERIFY(r.hw.visionPolls >= 5);
    QCOMPARE(r.hw.nowMs, 1100u);
    r.hw.visionFrames = {
        {1160, 1060, 123.45f}, {1300, 1200, 359.996f}, {1400, 1340, 10.0f}, {1400, 1360, 20.0f}, {1500, 400, 30.0f}};
    std::map<uint32_t, std::vector<uint8_t>> sentAt;  // tick time → the vision report's payload
    while (r.hw.nowMs < 1600) {
      r.hw.sent.clear();
      r.tick();
      for (const Report &rep : r.reports())
        if (rep.type == CR_PT_MODULE_DATA_BASE + CR_MOD_VISION_HEADING) {
          QVERIFY2(!sentAt.count(r.hw.nowMs), "two reports in one tick");
          sentAt[r.hw.nowMs] = rep.payload;
        }
    }
    auto payload = [](uint32_t time, uint16_t cdeg, uint16_t latency) {
      return std::vector<uint8_t>{uint8_t(time), uint8_t(time >> 8), uint8_t(time >> 16), uint8_t(time >> 24),
                                  uint8_t(cdeg), uint8_t(cdeg >> 8), uint8_t(latency),    uint8_t(latency >> 8)};
    };
    const std::map<uint32_t, std::vector<uint8_t>> expected{
        {1160, payload(1060, 12345, 100)}, {1300, payload(1200, 0, 100)}, {1400, payload(1360, 2000, 40)}};
    QCOMPARE(sentAt, expected);
    QCOMPARE(r.robot->vision_heading.frames_total, 4u);
    QCOMPARE(r.robot->vision_heading.frames_stale, 1u);
    // Asked for, the last frame again: same time, so a consumer knows it for a repeat.
    const auto again = r.command(CR_PT_GET_MODULE_DATA, u8(CR_MOD_VISION_HEADING));
    const Report *d = findReport(again, CR_PT_MODULE_DATA_BASE + CR_MOD_VISION_HEADING);
    QVERIFY(d);
    QCOMPARE(d->payload, payload(1360, 2000, uint16_t(r.hw.nowMs - 1360)));
  }

  void updateThenDefaultForEveryModule() {
    FakeRobot r;
    for (uint8_t m = 1; m <= CR_MODULE_COUNT; ++m) {
      const auto defaults = settingsOf(r, m);
      auto changed = defaults;
      changed[3] = 7;                                  // report_interval
      changed[1] = uint8_t(defaults[1] == 3 ? 4 : 3);  // scan_interval
      auto reports = r.command(uint8_t(CR_PT_UPDATE_SETTINGS_BASE + m), changed);
      QCOMPARE(ackStatus(reports, uint8_t(CR_PT_UPDATE_SETTINGS_BASE + m)), int(CR_ACK_OK));
      QCOMPARE(settingsOf(r, m), changed);
      reports = r.command(CR_PT_DEFAULT_MODULE_SETTINGS, u8(m));
      QCOMPARE(ackStatus(reports, CR_PT_DEFAULT_MODULE_SETTINGS), int(CR_ACK_OK));
      QCOMPARE(settingsOf(r, m), defaults);
    }
  }

  void updateChangesBehaviour() {
    FakeRobot r;
    // Dead reckoning: a new wheel diameter doubles the distance per count.
    auto s = settingsOf(r, CR_MOD_DEAD_RECKONING);
    const float diameter = 0.2f;
    std::memcpy(&s[4], &diameter, 4);
    QCOMPARE(ackStatus(r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_DEAD_RECKONING, s),
                       CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_DEAD_RECKONING),
             0);
    QCOMPARE(r.robot->dead_reckoning.settings.wheel_diameter_m, 0.2f);
    // Communication: a new robot ID answers at once; the old one no longer does.
    auto comm = settingsOf(r, CR_MOD_COMMUNICATION);
    comm[4] = 9;
    r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_COMMUNICATION, comm);
    QCOMPARE(int(cr_robot_id(r.robot)), 9);
    r.hw.sent.clear();
    r.send(CR_PT_GET_MODULE_SETTINGS, u8(1), 5);
    r.tick();
    QCOMPARE(countReports(r.reports(), CR_PT_MODULE_SETTINGS_BASE + 1), 0);
    r.send(CR_PT_GET_MODULE_SETTINGS, u8(1), 9);
    r.tick();
    const auto answered = r.reports();
    const Report *rep = findReport(answered, CR_PT_MODULE_SETTINGS_BASE + 1);
    QVERIFY(rep);
    QCOMPARE(int(rep->src), 9);
  }

  void rejectsEveryOutOfRangeField() {
    FakeRobot r;
    for (uint8_t m = 1; m <= CR_MODULE_COUNT; ++m) {
      const cr_module_info *info = cr_module_find(m);
      const auto original = settingsOf(r, m);
      const cr_layout *layout = info->settings_layout;
      std::vector<std::vector<uint8_t>> bad;
      for (int g = 0; g < 4; ++g) {  // general settings: enable 0..1, intervals 1..255
        auto p = original;
        p[size_t(g)] = (g == 0 || g == 2) ? 2 : 0;
        bad.push_back(p);
      }
      for (int i = 0; i < layout->count; ++i) {
        const cr_field &f = layout->fields[i];
        if (!f.has_range) continue;
        const int offset = wireOffset(layout, i);
        if (f.type == CR_T_F32) {
          for (float v : {f.f_max * 2.0f + 1.0f, f.f_min - 1.0f, std::nanf("")}) {
            auto p = original;
            std::memcpy(&p[size_t(offset)], &v, 4);
            bad.push_back(p);
          }
          continue;
        }
        const int bytes = cr_type_size(f.type);
        const bool isSigned = f.type == CR_T_I8 || f.type == CR_T_I16 || f.type == CR_T_I32;
        const int64_t typeMin = isSigned ? -(int64_t(1) << (8 * bytes - 1)) : 0;
        const int64_t typeMax = isSigned ? (int64_t(1) << (8 * bytes - 1)) - 1 : (int64_t(1) << (8 * bytes)) - 1;
        if (f.raw_min > typeMin) {
          auto p = original;
          writeRaw(p, offset, f.type, f.raw_min - 1);
          bad.push_back(p);
        }
        if (f.raw_max < typeMax) {
          auto p = original;
          writeRaw(p, offset, f.type, f.raw_max + 1);
          bad.push_back(p);
        }
      }
      for (const auto &p : bad) {
        auto reports = r.command(uint8_t(CR_PT_UPDATE_SETTINGS_BASE + m), p);
        QCOMPARE(ackStatus(reports, uint8_t(CR_PT_UPDATE_SETTINGS_BASE + m)), int(CR_ACK_OUT_OF_RANGE));
        QCOMPARE(settingsOf(r, m), original);  // nothing applied
      }
    }
    // Rules across fields: stop beyond slow distance; a laser scan too long to hold.
    auto oa = settingsOf(r, CR_MOD_OBSTACLE_AVOIDANCE);
    oa[4] = 0xE8;
    oa[5] = 0x03;  // stop 1.0 m
    oa[6] = 0xF4;
    oa[7] = 0x01;  // slow 0.5 m
    QCOMPARE(ackStatus(r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_OBSTACLE_AVOIDANCE, oa),
                       CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_OBSTACLE_AVOIDANCE),
             int(CR_ACK_OUT_OF_RANGE));
    auto laser = settingsOf(r, CR_MOD_LASER);
    laser[6] = 1;  // 0.01 degree over 180 degrees: 18001 ranges
    QCOMPARE(ackStatus(r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_LASER, laser), CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_LASER),
             int(CR_ACK_OUT_OF_RANGE));
  }

  void malformedCommands() {
    FakeRobot r;
    auto s = settingsOf(r, CR_MOD_COMPASS);
    const std::vector<uint8_t> shorter(s.begin(), s.end() - 1);
    std::vector<uint8_t> longer(s.size() + 1, 0);  // (push_back here trips a GCC 12 -Warray-bounds false positive)
    std::copy(s.begin(), s.end(), longer.begin());
    const uint8_t update = CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_COMPASS;
    QCOMPARE(ackStatus(r.command(update, shorter), update), int(CR_ACK_BAD_PAYLOAD));
    QCOMPARE(ackStatus(r.command(update, longer), update), int(CR_ACK_BAD_PAYLOAD));
    QCOMPARE(ackStatus(r.command(CR_PT_GET_MODULE_SETTINGS, {}), CR_PT_GET_MODULE_SETTINGS), int(CR_ACK_BAD_PAYLOAD));
    QCOMPARE(ackStatus(r.command(CR_PT_VELOCITY, {1, 2, 3}), CR_PT_VELOCITY), int(CR_ACK_BAD_PAYLOAD));
    QCOMPARE(ackStatus(r.command(CR_PT_GET_MODULE_SETTINGS, u8(CR_MODULE_COUNT + 1)), CR_PT_GET_MODULE_SETTINGS),
             int(CR_ACK_NO_SUCH_MODULE));
    QCOMPARE(ackStatus(r.command(CR_PT_GET_MODULE_DATA, u8(200)), CR_PT_GET_MODULE_DATA), int(CR_ACK_NO_SUCH_MODULE));
    QCOMPARE(ackStatus(r.command(0x60, {}), 0x60), int(CR_ACK_UNKNOWN_COMMAND));
    const uint8_t afterLastUpdate = CR_PT_UPDATE_SETTINGS_BASE + CR_MODULE_COUNT + 1;
    QCOMPARE(ackStatus(r.command(afterLastUpdate, {}), afterLastUpdate), int(CR_ACK_UNKNOWN_COMMAND));
  }

  void aModuleWithoutHardwareIsAbsent() {
    FakeHardware hw;
    cr_hal hal = hw.hal();
    hal.gps = nullptr;
    hal.laser_scan = nullptr;
    auto *robot = new cr_robot;
    cr_robot_init(robot, &hal, 4);
    const auto boot = parseReports(hw.sent).front();
    const int mask = boot.payload[3] | boot.payload[4] << 8 | boot.payload[5] << 16 | boot.payload[6] << 24;
    QCOMPARE(mask, 0x3FFFE & ~(1 << CR_MOD_GPS) & ~(1 << CR_MOD_LASER));
    hw.sent.clear();
    auto f = commandFrame(4, CR_PT_GET_MODULE_SETTINGS, u8(CR_MOD_GPS));
    cr_robot_receive(robot, f.data(), f.size());
    cr_robot_tick(robot);
    QCOMPARE(ackStatus(parseReports(hw.sent), CR_PT_GET_MODULE_SETTINGS), int(CR_ACK_NO_SUCH_MODULE));
    delete robot;
  }

  void acknowledgementsFollowTheCommunicationSettings() {
    FakeRobot r;
    auto comm = settingsOf(r, CR_MOD_COMMUNICATION);
    comm[5] = 254;  // report destination
    comm[6] = 253;  // ack destination
    auto reports = r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_COMMUNICATION, comm);
    const Report *ack = findReport(reports, CR_PT_ACK);
    QVERIFY(ack);
    QCOMPARE(int(ack->dst), 253);
    reports = r.command(CR_PT_GET_MODULE_SETTINGS, u8(CR_MOD_IMU));
    QCOMPARE(int(findReport(reports, CR_PT_MODULE_SETTINGS_BASE + CR_MOD_IMU)->dst), 254);
    QCOMPARE(int(findReport(reports, CR_PT_ACK)->dst), 253);
    comm[7] = 0;  // auto_ack off
    r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_COMMUNICATION, comm);
    reports = r.command(CR_PT_VELOCITY, velocityPayload(100, 0));
    QCOMPARE(countReports(reports, CR_PT_ACK), 0);
    reports = r.command(CR_PT_GET_MODULE_SETTINGS, u8(CR_MOD_IMU));
    QCOMPARE(countReports(reports, CR_PT_ACK), 0);
    QCOMPARE(countReports(reports, CR_PT_MODULE_SETTINGS_BASE + CR_MOD_IMU), 1);
  }

  void velocityDrivesTheMotorsAndTimesOut() {
    FakeRobot r;
    auto reports = r.command(CR_PT_VELOCITY, velocityPayload(300, 0));
    QCOMPARE(ackStatus(reports, CR_PT_VELOCITY), int(CR_ACK_OK));
    r.tick(5);
    QVERIFY(r.hw.lastMotor.left_duty_percent > 0);
    QVERIFY(r.hw.lastMotor.right_duty_percent > 0);
    QCOMPARE(r.robot->velocity_pid.left.target, 0.3f);
    // A turn on the spot: wheels in opposite directions, v_R = w b / 2.
    r.command(CR_PT_VELOCITY, velocityPayload(0, 1000));
    QVERIFY(std::fabs(r.robot->velocity_pid.right.target - 0.175f) < 1e-5f);
    QVERIFY(std::fabs(r.robot->velocity_pid.left.target + 0.175f) < 1e-5f);
    // No command for about a second: the robot stops by itself.
    r.tick(48);
    QVERIFY(r.robot->velocity_pid.right.target != 0.0f);
    r.tick(3);
    QCOMPARE(r.robot->velocity_pid.right.target, 0.0f);
    QCOMPARE(r.robot->velocity_pid.left.target, 0.0f);
    // Too fast for the wheels: scaled down to max_wheel_speed, curvature kept.
    r.command(CR_PT_VELOCITY, velocityPayload(3000, 3000));
    const float left = r.robot->velocity_pid.left.target, right = r.robot->velocity_pid.right.target;
    QVERIFY(std::fabs(right - 1.0f) < 1e-5f);
    QVERIFY(std::fabs(left / right - (3.0f - 3.0f * 0.175f) / (3.0f + 3.0f * 0.175f)) < 1e-4f);
  }

  void modeCommand() {
    FakeRobot r;
    for (uint8_t mode : {uint8_t(1), uint8_t(2), uint8_t(0)}) {
      QCOMPARE(ackStatus(r.command(CR_PT_MODE, u8(mode)), CR_PT_MODE), int(CR_ACK_OK));
      auto reports = r.command(CR_PT_GET_MODULE_DATA, u8(CR_MOD_WAYPOINT_NAVIGATION));
      QCOMPARE(int(findReport(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_WAYPOINT_NAVIGATION)->payload[0]), int(mode));
    }
    QCOMPARE(ackStatus(r.command(CR_PT_MODE, u8(3)), CR_PT_MODE), int(CR_ACK_OUT_OF_RANGE));
    QCOMPARE(int(r.robot->mode), 0);
    // Autonomous mode does not take velocity commands.
    r.command(CR_PT_MODE, u8(2));
    r.command(CR_PT_VELOCITY, velocityPayload(300, 0));
    QCOMPARE(r.robot->velocity_pid.left.target, 0.0f);
  }

  void waypointsReplaceAndAppend() {
    FakeRobot r;
    QCOMPARE(ackStatus(r.command(CR_PT_WAYPOINTS, waypointsPayload(0, 2)), CR_PT_WAYPOINTS), int(CR_ACK_OK));
    QCOMPARE(int(r.robot->waypoint_navigation.count), 2);
    QCOMPARE(r.robot->waypoint_navigation.list[1].x, 0.1f);
    QCOMPARE(r.robot->waypoint_navigation.list[1].y, -0.05f);
    QCOMPARE(ackStatus(r.command(CR_PT_WAYPOINTS, waypointsPayload(1, 25, 2)), CR_PT_WAYPOINTS), int(CR_ACK_OK));
    QCOMPARE(ackStatus(r.command(CR_PT_WAYPOINTS, waypointsPayload(1, 5, 27)), CR_PT_WAYPOINTS), int(CR_ACK_OK));
    auto reports = r.command(CR_PT_GET_MODULE_DATA, u8(CR_MOD_WAYPOINT_NAVIGATION));
    QCOMPARE(int(findReport(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_WAYPOINT_NAVIGATION)->payload[3]), 32);
    QCOMPARE(r.robot->waypoint_navigation.list[31].x, 3.1f);
    // Beyond the capacity: rejected whole.
    r.command(CR_PT_WAYPOINTS, waypointsPayload(1, 25, 32));
    QCOMPARE(ackStatus(r.command(CR_PT_WAYPOINTS, waypointsPayload(1, 25, 57)), CR_PT_WAYPOINTS), int(CR_ACK_OUT_OF_RANGE));
    QCOMPARE(int(r.robot->waypoint_navigation.count), 57);
    // Count and length disagree; append flag other than 0 or 1.
    auto broken = waypointsPayload(0, 3);
    broken[1] = 4;
    QCOMPARE(ackStatus(r.command(CR_PT_WAYPOINTS, broken), CR_PT_WAYPOINTS), int(CR_ACK_BAD_PAYLOAD));
    QCOMPARE(ackStatus(r.command(CR_PT_WAYPOINTS, waypointsPayload(2, 1)), CR_PT_WAYPOINTS), int(CR_ACK_OUT_OF_RANGE));
    // Replace starts over.
    r.command(CR_PT_WAYPOINTS, waypointsPayload(0, 1));
    QCOMPARE(int(r.robot->waypoint_navigation.count), 1);
    QCOMPARE(int(r.robot->waypoint_navigation.index), 0);
  }

  void periodicReportsAtTheirIntervals() {
    FakeRobot r;
    r.hw.sent.clear();
    r.tick(500);
    auto reports = r.reports();
    QCOMPARE(countReports(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_DEAD_RECKONING), 100);  // 10 Hz
    QCOMPARE(countReports(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_COMPASS), 10);          // 1 Hz
    QCOMPARE(countReports(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_LASER), 200);           // 5 Hz x 4 fragments
    QCOMPARE(countReports(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_COMMUNICATION), 0);     // auto_report off
    for (const auto &rep : reports) QCOMPARE(int(rep.dst), 0);
    // A new interval, and auto_report off, and a disabled module.
    auto dr = settingsOf(r, CR_MOD_DEAD_RECKONING);
    dr[2] = 0;
    r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_DEAD_RECKONING, dr);
    auto laser = settingsOf(r, CR_MOD_LASER);
    laser[0] = 0;
    r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_LASER, laser);
    auto compass = settingsOf(r, CR_MOD_COMPASS);
    compass[3] = 7;
    r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_COMPASS, compass);  // its countdown starts in this tick
    const int scansBefore = r.hw.laserScans;
    r.hw.sent.clear();
    r.tick(500);
    reports = r.reports();
    QCOMPARE(countReports(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_COMPASS), 71);
    QCOMPARE(countReports(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_DEAD_RECKONING), 0);
    QCOMPARE(countReports(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_LASER), 0);
    QCOMPARE(r.hw.laserScans, scansBefore);  // disabled: not even scanned
  }

  // Depth clouds: 40 x 30 points streamed as 30 fragments of 40, in order, one cloud a
  // second, never dropped for a full queue; every fragment carries the capture's time.
  void depthCloudsAreStreamedInFragments() {
    FakeRobot r;
    r.hw.sent.clear();
    r.tick(170);  // 3.4 s: clouds at 1, 2 and 3 s, the last one out after 15 ticks
    std::map<int, std::vector<const Report *>> clouds;
    const auto reports = r.reports();
    for (const auto &rep : reports)
      if (rep.type == CR_PT_MODULE_DATA_BASE + CR_MOD_DEPTH_CAMERA) clouds[rep.payload[4] | rep.payload[5] << 8].push_back(&rep);
    QCOMPARE(int(clouds.size()), 3);
    for (const auto &[id, fragments] : clouds) {
      QCOMPARE(int(fragments.size()), 30);
      int next = 0;
      for (int f = 0; f < 30; ++f) {
        const auto &p = fragments[std::size_t(f)]->payload;
        QCOMPARE(std::vector<uint8_t>(p.begin(), p.begin() + 4),
                 std::vector<uint8_t>(fragments[0]->payload.begin(), fragments[0]->payload.begin() + 4));
        QCOMPARE(int(p[6]), f);
        QCOMPARE(int(p[7]), 30);
        QCOMPARE(int(p[8] | p[9] << 8), next);
        const int n = int(p.size() - CR_DEPTH_FRAGMENT_HEADER) / 6;
        QCOMPARE(int(p.size() - CR_DEPTH_FRAGMENT_HEADER) % 6, 0);
        QCOMPARE(n, 40);
        for (int k = 0; k < n; ++k) {
          QCOMPARE(int(int16_t(p[10 + 6 * k] | p[11 + 6 * k] << 8)), 2000);      // x: the wall
          QCOMPARE(int(int16_t(p[12 + 6 * k] | p[13 + 6 * k] << 8)), next + k);  // y: the point's index
        }
        next += n;
      }
    }
    QCOMPARE(r.robot->depth_camera.clouds_sent, uint32_t(3));
    QCOMPARE(r.robot->tx_dropped, uint32_t(0));
    // The laser keeps its 5 Hz beside the stream.
    QCOMPARE(countReports(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_LASER), 17 * 4);
  }

  void depthCloudSettings() {
    FakeRobot r;
    auto s = settingsOf(r, CR_MOD_DEPTH_CAMERA);
    QCOMPARE(s, (std::vector<uint8_t>{1, 50, 1, 50, 40, 30, 0xA8, 0x16, 0x94, 0x11, 0xA0, 0x0F}));
    s[4] = 41;  // 41 x 30 > CR_DEPTH_MAX_POINTS: each field in range, the product not
    const uint8_t update = CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_DEPTH_CAMERA;
    QCOMPARE(ackStatus(r.command(update, s), update), int(CR_ACK_OUT_OF_RANGE));
    s[4] = 8;
    s[5] = 6;
    QCOMPARE(ackStatus(r.command(update, s), update), int(CR_ACK_OK));
    // An empty cloud (nothing in range) is still one fragment, with no points.
    r.hw.depthPointsLeftOut = 48;
    auto reports = r.command(CR_PT_GET_MODULE_DATA, u8(CR_MOD_DEPTH_CAMERA));
    const Report *d = findReport(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_DEPTH_CAMERA);
    QVERIFY(d);
    QCOMPARE(int(d->payload.size()), int(CR_DEPTH_FRAGMENT_HEADER));
    QCOMPARE(int(d->payload[7]), 1);
  }

  void ultrasonicSensorsArePolledInTurn() {
    FakeRobot r;  // 8 sensors, one every 2 ticks
    for (int i = 0; i < 8; ++i) r.hw.echo[i] = uint16_t(1000 + i);
    r.tick(16);
    for (int i = 0; i < 8; ++i) QCOMPARE(r.hw.echoPolls[i], 1);
    auto reports = r.command(CR_PT_GET_MODULE_DATA, u8(CR_MOD_ULTRASONIC));
    const Report *us = findReport(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_ULTRASONIC);
    QCOMPARE(int(us->payload.size()), 1 + 16);
    QCOMPARE(int(us->payload[0]), 8);
    QCOMPARE(int(us->payload[15] | us->payload[16] << 8), 1007);
  }

  void reportQueueOverflowIsCountedAndReported() {
    FakeRobot r;
    r.hw.writeBudget = 0;  // the link takes nothing
    r.tick(200);
    const uint32_t dropped = r.robot->tx_dropped;
    QVERIFY(dropped > 0);
    r.hw.writeBudget = SIZE_MAX;
    r.hw.sent.clear();
    r.tick(2);
    auto reports = r.reports();
    const Report *error = nullptr;  // the last one carries the final count
    for (const auto &rep : reports)
      if (rep.type == CR_PT_ERROR && rep.payload[1] == CR_ERR_QUEUE_OVERFLOW) error = &rep;
    QVERIFY(error);
    QCOMPARE(int(error->payload[0]), int(CR_MOD_COMMUNICATION));
    QVERIFY(r.robot->tx_dropped >= dropped);
    QCOMPARE(uint32_t(error->payload[2] | error->payload[3] << 8), r.robot->tx_dropped);
    reports = r.command(CR_PT_GET_MODULE_DATA, u8(CR_MOD_COMMUNICATION));
    const Report *comm = findReport(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_COMMUNICATION);
    QCOMPARE(uint32_t(comm->payload[6] | comm->payload[7] << 8), r.robot->tx_dropped);
    // A link that takes a few bytes at a time still gets whole frames, in order.
    r.hw.sent.clear();
    for (int i = 0; i < 100; ++i) {
      r.hw.writeBudget = 7;
      r.tick();
    }
    cr_framer_stats stats;
    parseReports(r.hw.sent, &stats);
    QCOMPARE(stats.bad_checksum, uint32_t(0));
    QCOMPARE(stats.garbage, uint32_t(0));
  }

  void failedPollsAndEventsQueueErrors() {
    FakeRobot r;
    r.hw.ultrasonicFails = true;
    r.hw.sent.clear();
    r.tick(4);
    int pollErrors = 0;
    for (const auto &rep : r.reports())
      if (rep.type == CR_PT_ERROR && rep.payload[0] == CR_MOD_ULTRASONIC && rep.payload[1] == CR_ERR_POLL_FAILED) ++pollErrors;
    QCOMPARE(pollErrors, 2);  // sensors 0 and 1, once each
    r.hw.sent.clear();
    r.tick(14);  // every sensor index once more
    pollErrors = 0;
    for (const auto &rep : r.reports())
      if (rep.type == CR_PT_ERROR && rep.payload[1] == CR_ERR_POLL_FAILED) ++pollErrors;
    QCOMPARE(pollErrors, 6);  // sensors 2..7; 0 and 1 are known to fail already
    r.hw.ultrasonicFails = false;

    r.hw.sent.clear();
    r.hw.bumpers = 0x01;
    r.tick(2);
    bool contact = false;
    for (const auto &rep : r.reports())
      contact |= rep.type == CR_PT_ERROR && rep.payload[1] == CR_ERR_BUMPER_CONTACT && rep.payload[2] == 1;
    QVERIFY(contact);

    r.hw.sent.clear();
    r.hw.battery.voltage_v = 10.5f;
    r.tick(50);
    bool low = false;
    for (const auto &rep : r.reports())
      low |= rep.type == CR_PT_ERROR && rep.payload[1] == CR_ERR_LOW_BATTERY && (rep.payload[2] | rep.payload[3] << 8) == 10500;
    QVERIFY(low);
  }
};

QTEST_APPLESS_MAIN(TestFwCommands)
#include "test_fw_commands.moc"
