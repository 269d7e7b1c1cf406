#pragma once
// PoseFusionFeed: the pose-fusion filter (core/fusion, SPEC §8) fed from a robot's decoded
// reports, for SlamFeed's fused motion input (issue 16's wiring, headless runtime).
//
// Per robot, in the order the robot sent them (one link, one device clock):
//   DeadReckoningData  time, left_ticks, right_ticks (and x, y, θ: where the filter starts)
//   ImuData            time, gz (yaw rate), ax (longitudinal)
//   CompassData        heading (clockwise from north, degrees), field (µT), accepted
//   VisionHeadingData  time (when the frame was taken), heading (clockwise from north, as
//                      the compass), latency
// One filter step per dead-reckoning report: the encoder travel since the last report and
// the gyro's mean rate over the same device-time interval (trapezoid over the IMU samples,
// interpolated at the two report times). A report waits until an IMU sample at or after its
// time has arrived (the firmware sends ImuData after DeadReckoningData in the same tick).
// A robot is fused from its first dead-reckoning report after its first ImuData; the filter
// starts at that report's wheel pose, so the motion input continues without a jump. A robot
// that never sends ImuData stays on its wheels. The compass is used only when the robot's
// world start heading is known (setStartHeading: the odometry frame is the start pose) and
// the firmware accepted the reading (its field_threshold rule); the filter applies its own,
// tighter field rule and innovation gate on top. A vision heading, late by its camera's
// processing, goes into the same odometry frame as the compass and is applied at the time
// its frame was taken (the filter's history replays the steps since); one taken after the
// filter's latest step waits for the step that reaches it. One that arrives before the
// filter started, or without a start heading, is dropped and counted.
//
// Plain C++ (no QObject); the owner's thread only.
#include "fusion/heading_trace.h"
#include "fusion/pose_fusion_filter.h"

#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <vector>

namespace cairn {
struct DecodedReport;
}

namespace cairn::runtime {

/// What SLAM's motion input is built from.
enum class MotionSource {
  Wheels,  ///< the robot's own wheel dead reckoning (x, y, θ of DeadReckoningData)
  Fused,   ///< wheels + gyro + compass through the pose-fusion filter, where the robot has them
  /// The filter's calibrated odometry: wheels and gyro with the sensor errors it estimated
  /// taken out, without its absolute heading corrections (no compass or vision jumps).
  Calibrated,
};

const char *motionSourceName(MotionSource source);  ///< "wheels", "fused"
std::optional<MotionSource> motionSourceFromName(const char *name);

struct PoseFusionFeedSettings {
  fusion::PoseFusionOptions filter;
  double metresPerTick = 0.0;  ///< encoder count → nominal wheel travel
  bool useAccelerometer = false;
  bool useCompass = true;
  bool useVision = true;  ///< the vision heading (VisionHeadingData), where the robot has it
};

/// The settings for a built-in robot (cairn-robot: firmware defaults on the simulator's
/// body and sensors), derived from their noise models and report rates; see the .cpp.
PoseFusionFeedSettings builtInRobotFusionSettings();

/// One fused pose, due for one dead-reckoning report.
struct FusedMotion {
  int robot = 0;
  double deviceTime = 0.0;     ///< the report's time on the robot's clock, seconds
  int64_t receivedAtMs = 0;    ///< when the report arrived (the SLAM feed's clock)
  Eigen::Vector3d fused;       ///< odometry frame, θ wrapped to (−π, π]
  Eigen::Vector3d wheels;      ///< the report's own wheel pose, odometry frame
  Eigen::Vector3d calibrated;  ///< the filter's calibrated odometry, odometry frame, θ wrapped
};

struct PoseFusionFeedCounters {
  long steps = 0;                   ///< filter steps
  long compassApplied = 0;          ///< readings handed to the filter and accepted by it
  long compassRefused = 0;          ///< by the firmware's flag, the filter's field rule or its gate (all three)
  long compassFieldRefused = 0;     ///< … of those by the filter's field rule (|B| off its start value)
  long compassGateRefused = 0;      ///< … of those by the filter's innovation gate
  long compassFirmwareRefused = 0;  ///< … of those by the firmware's flag (or a non-finite reading)
  long imuReports = 0;
  long outOfOrder = 0;         ///< reports older than the last one of their kind, dropped
  long visionApplied = 0;      ///< vision headings the filter applied at their frame's time
  long visionRefused = 0;      ///< not applied, for any of the reasons below
  long visionBeforeStart = 0;  ///< … arrived before the filter started or without a start heading
  long visionTooOld = 0;       ///< … taken before the filter's history reaches back
  long visionInFuture = 0;     ///< … taken after the filter's time
  /// The last applied heading's delay on the robot's clock [s]: the report's own latency
  /// (robot clock at sending − frame time), NaN before the first.
  double visionLatency = std::numeric_limits<double>::quiet_NaN();
};

class PoseFusionFeed {
 public:
  explicit PoseFusionFeed(PoseFusionFeedSettings settings = builtInRobotFusionSettings());
  ~PoseFusionFeed();

  /// The world heading of the robot's odometry frame (its start pose's θ): the compass,
  /// a world heading, is turned into that frame. Without it the compass is not used.
  void setStartHeading(int robot, double theta);

  /// Takes any report; returns the fused poses that became due, oldest first.
  std::vector<FusedMotion> onReport(const DecodedReport &report);
  /// True once the robot's dead reckoning goes through the filter (it sent ImuData).
  bool fuses(int robot) const;
  /// The robot's filter, or null before it started.
  const fusion::PoseFusionFilter *filter(int robot) const;
  PoseFusionFeedCounters counters(int robot) const;
  /// The robot's headings by source over the last two minutes (the pose-fusion view), or
  /// null before its filter started.
  const fusion::HeadingTrace *trace(int robot) const;
  const PoseFusionFeedSettings &settings() const { return settings_; }

 private:
  struct Sample {
    double time, gyro, accel;
  };
  struct Pending {
    double time;
    int64_t receivedAtMs;
    int32_t left, right;
    Eigen::Vector3d wheels;
  };
  struct Compass {
    double time, heading, field;  ///< heading in the odometry frame
  };
  struct Vision {
    double time, heading, latency;  ///< heading in the odometry frame
  };
  struct Robot {
    std::optional<double> startHeading;
    std::deque<Sample> imu;  ///< the last second or so
    std::deque<Pending> pending;
    std::deque<Compass> compass;  ///< waiting for the step at their time
    std::deque<Vision> vision;    ///< taken after the filter's latest step: waiting for the step past them
    double lastVisionTime = -1.0;
    std::unique_ptr<fusion::PoseFusionFilter> filter;
    double lastTime = 0.0;
    int32_t lastLeft = 0, lastRight = 0;
    double lastDeviceTime = -1.0;  ///< the latest device time any report gave
    fusion::HeadingTrace trace;
    double gyroOnly = 0.0;         ///< the raw gyro integrated from the filter's start (odometry frame)
    double wheelsUnwrapped = 0.0;  ///< the reports' wheel heading, unwrapped (odometry frame)
    PoseFusionFeedCounters counters;
  };
  void drain(int robot, Robot &r, std::vector<FusedMotion> &out);
  void applyCompass(Robot &r, const Compass &c);
  void applyVision(Robot &r, const Vision &v);
  void onVision(Robot &r, const DecodedReport &report);
  /// A bearing as the compass and the vision heading report it (degrees clockwise from
  /// north) in the robot's odometry frame (its start pose; startHeading must be set).
  static double odometryHeading(const Robot &r, double bearingDeg);
  /// Mean of `value` over [t0, t1] (piecewise linear through the samples; held past the ends).
  static double meanOver(const std::deque<Sample> &samples, double t0, double t1, double Sample::*value);

  PoseFusionFeedSettings settings_;
  std::map<int, Robot> robots_;
};

}  // namespace cairn::runtime
