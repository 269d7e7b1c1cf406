// In-memory HAL for the firmware tests: a fake clock, captured transport bytes, a fake
// EEPROM and sensor values the test sets. Header-only; every test program includes it.
#pragma once

#include <cstring>
#include <vector>

#include "cr_frame.h"
#include "cr_packets.h"
#include "cr_robot.h"

struct Report {
  uint8_t dst, src, type;
  std::vector<uint8_t> payload;
};

struct FakeHardware {
  uint32_t nowMs = 1000;
  std::vector<uint8_t> sent;      // every byte the firmware wrote
  size_t writeBudget = SIZE_MAX;  // bytes the link still takes (to provoke overflow)
  std::vector<uint8_t> eeprom = std::vector<uint8_t>(1024, 0xFF);
  bool eepromFails = false;
  int32_t encoderLeft = 0, encoderRight = 0;
  cr_motor_output lastMotor{};
  int motorCalls = 0;
  uint16_t echo[16] = {};
  int echoPolls[16] = {};
  bool ultrasonicFails = false;
  uint16_t infrared[16] = {};
  uint8_t bumpers = 0;
  cr_compass_sample compass{90.0f, 0.0f, 22.0f, 42.0f};
  cr_imu_sample imu{0.1f, -0.2f, 9.81f, 0.01f, -0.02f, 0.5f};
  cr_battery_sample battery{12.5f, 1.0f};
  cr_gps_sample gps{458150000, 159819000, 12000, 2, 9};
  int laserScans = 0;
  int depthClouds = 0;
  uint16_t depthPointsLeftOut = 0;  // pixels without a return at the end of each cloud
  // Tags the range-bearing sensor sees: barcode, subject, range mm, bearing mrad.
  std::vector<cr_landmark_sighting> landmarks{{7, 7, 2345, 1571}, {12, 0, 812, -250}};
  int landmarkScans = 0;
  cr_landmark_request lastLandmarkRequest{};
  // Vision frames the camera will have finished: each poll hands over every one whose
  // finishedMs has come, the newest of them (as cr_hal.h says), none between.
  struct VisionFrame {
    uint32_t finishedMs, takenMs;
    float headingDeg;
  };
  std::vector<VisionFrame> visionFrames;
  int visionPolls = 0;

  cr_hal hal() {
    cr_hal h;
    std::memset(&h, 0, sizeof h);
    h.user = this;
    h.now_ms = [](void *u) { return self(u)->nowMs; };
    h.write = [](void *u, const uint8_t *b, size_t n) {
      auto *s = self(u);
      size_t take = n < s->writeBudget ? n : s->writeBudget;
      s->sent.insert(s->sent.end(), b, b + take);
      if (s->writeBudget != SIZE_MAX) s->writeBudget -= take;
      return take;
    };
    h.eeprom_read = [](void *u, uint16_t a, uint8_t *b, uint16_t n) {
      auto *s = self(u);
      if (s->eepromFails || a + n > s->eeprom.size()) return -1;
      std::memcpy(b, s->eeprom.data() + a, n);
      return 0;
    };
    h.eeprom_write = [](void *u, uint16_t a, const uint8_t *b, uint16_t n) {
      auto *s = self(u);
      if (s->eepromFails || a + n > s->eeprom.size()) return -1;
      std::memcpy(s->eeprom.data() + a, b, n);
      return 0;
    };
    h.motor_output = [](void *u, const cr_motor_output *o) {
      self(u)->lastMotor = *o;
      self(u)->motorCalls++;
      return 0;
    };
    h.motor_status = [](void *, cr_motor_status *st) {
      st->left_current_dA = 12;
      st->right_current_dA = 13;
      st->temperature_c = 31;
      return 0;
    };
    h.encoders = [](void *u, int32_t *l, int32_t *r) {
      *l = self(u)->encoderLeft;
      *r = self(u)->encoderRight;
      return 0;
    };
    h.ultrasonic_echo = [](void *u, uint8_t i, uint16_t, uint16_t *e) {
      auto *s = self(u);
      if (s->ultrasonicFails) return -1;
      s->echoPolls[i]++;
      *e = s->echo[i];
      return 0;
    };
    h.infrared_range = [](void *u, uint8_t i, uint16_t *r) {
      *r = self(u)->infrared[i];
      return 0;
    };
    h.bumpers = [](void *u, uint8_t *p) {
      *p = self(u)->bumpers;
      return 0;
    };
    h.compass = [](void *u, cr_compass_sample *c) {
      *c = self(u)->compass;
      return 0;
    };
    h.imu = [](void *u, cr_imu_sample *i) {
      *i = self(u)->imu;
      return 0;
    };
    h.battery = [](void *u, cr_battery_sample *b) {
      *b = self(u)->battery;
      return 0;
    };
    h.gps = [](void *u, cr_gps_sample *g) {
      *g = self(u)->gps;
      return 0;
    };
    h.laser_scan = [](void *u, const cr_laser_request *rq, uint16_t *ranges) {
      self(u)->laserScans++;
      for (uint16_t i = 0; i < rq->count; ++i) ranges[i] = static_cast<uint16_t>(1000 + i);
      return 0;
    };
    // A wall 2 m ahead filling the image; point i carries its index in y so the tests
    // can check the order of a reassembled cloud.
    h.depth_cloud = [](void *u, const cr_depth_request *rq, cr_depth_point *points, uint16_t *count) {
      auto *s = self(u);
      s->depthClouds++;
      const int n = rq->width * rq->height - s->depthPointsLeftOut;
      for (int i = 0; i < n; ++i) points[i] = {2000, int16_t(i), int16_t(300 - i % rq->height)};
      *count = uint16_t(n < 0 ? 0 : n);
      return 0;
    };
    h.landmarks = [](void *u, const cr_landmark_request *rq, cr_landmark_sighting *out, uint8_t *count) {
      auto *s = self(u);
      s->landmarkScans++;
      s->lastLandmarkRequest = *rq;
      uint8_t n = 0;
      for (const auto &l : s->landmarks)
        if (n < rq->capacity && l.range_mm <= rq->max_range_mm) out[n++] = l;
      *count = n;
      return 0;
    };
    h.vision_heading = [](void *u, cr_vision_heading_sample *out) {
      auto *s = self(u);
      s->visionPolls++;
      out->fresh = 0;
      while (!s->visionFrames.empty() && s->visionFrames.front().finishedMs <= s->nowMs) {
        *out = {1, s->visionFrames.front().takenMs, s->visionFrames.front().headingDeg};
        s->visionFrames.erase(s->visionFrames.begin());
      }
      return 0;
    };
    return h;
  }
  static FakeHardware *self(void *u) { return static_cast<FakeHardware *>(u); }
};

// A firmware transport's send callback that appends what it sends to the
// std::vector<uint8_t> its context points to.
inline size_t appendSent(void *context, const uint8_t *bytes, size_t n) {
  auto *sent = static_cast<std::vector<uint8_t> *>(context);
  sent->insert(sent->end(), bytes, bytes + n);
  return n;
}

// Splits captured bytes into report frames with the firmware's own framer.
inline std::vector<Report> parseReports(const std::vector<uint8_t> &bytes, cr_framer_stats *stats = nullptr) {
  std::vector<Report> out;
  cr_framer framer;
  cr_framer_init(&framer, CR_HEADER_REPORT, 0);
  framer.accept_all = 1;
  cr_framer_feed(
      &framer, bytes.data(), bytes.size(),
      [](void *ctx, const cr_packet *p) {
        static_cast<std::vector<Report> *>(ctx)->push_back(
            Report{p->dst, p->src, p->type, std::vector<uint8_t>(p->payload, p->payload + p->payload_length)});
      },
      &out);
  if (stats) *stats = framer.stats;
  return out;
}

inline std::vector<uint8_t> commandFrame(uint8_t dst, uint8_t type, const std::vector<uint8_t> &payload, uint8_t src = 254) {
  std::vector<uint8_t> f(CR_MAX_FRAME);
  uint16_t n = cr_frame_build(f.data(), CR_HEADER_COMMAND, dst, src, type, payload.data(), static_cast<uint16_t>(payload.size()));
  f.resize(n);
  return f;
}

// A firmware instance on fake hardware.
struct FakeRobot {
  FakeHardware hw;
  cr_hal hal;
  cr_robot *robot = new cr_robot;  // several kB: keep it off the stack
  uint8_t id;

  explicit FakeRobot(uint8_t robotId = 5) : id(robotId) { start(); }
  ~FakeRobot() { delete robot; }
  FakeRobot(const FakeRobot &) = delete;
  FakeRobot &operator=(const FakeRobot &) = delete;

  void start() {
    hal = hw.hal();
    cr_robot_init(robot, &hal, id);
  }
  // A restart keeps the EEPROM, as a power cycle would.
  void restart() {
    hw.sent.clear();
    start();
  }
  void tick(int n = 1) {
    for (int i = 0; i < n; ++i) {
      hw.nowMs += cr_robot_tick_ms(robot);
      cr_robot_tick(robot);
    }
  }
  void send(uint8_t type, const std::vector<uint8_t> &payload, uint8_t dst = 0xFF) {
    auto f = commandFrame(dst == 0xFF ? cr_robot_id(robot) : dst, type, payload);
    cr_robot_receive(robot, f.data(), f.size());
  }
  // Sends a command, runs one tick and returns the reports it caused.
  std::vector<Report> command(uint8_t type, const std::vector<uint8_t> &payload) {
    hw.sent.clear();
    send(type, payload);
    tick();
    return parseReports(hw.sent);
  }
  std::vector<Report> reports() const { return parseReports(hw.sent); }
};

inline const Report *findReport(const std::vector<Report> &reports, uint8_t type) {
  for (const auto &r : reports)
    if (r.type == type) return &r;
  return nullptr;
}

inline int countReports(const std::vector<Report> &reports, uint8_t type) {
  int n = 0;
  for (const auto &r : reports) n += r.type == type;
  return n;
}

// The Ack for `command` among the reports, or status -1 when there is none.
inline int ackStatus(const std::vector<Report> &reports, uint8_t command) {
  for (const auto &r : reports)
    if (r.type == CR_PT_ACK && r.payload.size() == 3 && r.payload[0] == command) return r.payload[2];
  return -1;
}
