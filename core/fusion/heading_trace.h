#pragma once
// HeadingTrace: one robot's headings from each source over the last seconds, as the
// pose-fusion view draws them (issue 16): the wheels' and the gyro's own integration, the
// filter's fused heading, and every absolute reading (compass, vision) with whether the
// filter used it. What the filter did, not how: it is filled by its owner from the
// filter's inputs and outputs. Plain C++; one owner.
#include <deque>
#include <limits>

namespace cairn::fusion {

class HeadingTrace {
 public:
  /// One filter step. Headings in radians, CCW from world +x where the robot's start
  /// heading is known (else in its odometry frame), unwrapped (continuous across ±π).
  struct Step {
    double time;    ///< the step's end, seconds on the robot's clock
    double wheels;  ///< the wheel dead reckoning's own heading (the robot's report)
    double gyro;    ///< the raw gyro integrated from the start, nothing corrected
    double fused;   ///< the filter's heading
  };
  /// One absolute heading reading, in the same frame, wrapped to (−π, π].
  struct Reading {
    double time;  ///< when it was taken, robot's clock
    double heading;
    bool used;  ///< applied by the filter (else refused: by the firmware, the field rule or the gate)
    double latency = std::numeric_limits<double>::quiet_NaN();  ///< s from taking to arrival (vision)
  };

  explicit HeadingTrace(double keepSeconds = 120.0) : keepSeconds_(keepSeconds) {}

  void addStep(const Step &step) {
    steps_.push_back(step);
    trim(step.time);
  }
  void addCompass(const Reading &reading) { compass_.push_back(reading); }
  void addVision(const Reading &reading) { vision_.push_back(reading); }

  const std::deque<Step> &steps() const { return steps_; }
  const std::deque<Reading> &compass() const { return compass_; }
  const std::deque<Reading> &vision() const { return vision_; }
  /// The latest step's time, or NaN before the first.
  double latestTime() const { return steps_.empty() ? std::numeric_limits<double>::quiet_NaN() : steps_.back().time; }
  double keepSeconds() const { return keepSeconds_; }

 private:
  void trim(double now) {
    const double from = now - keepSeconds_;
    while (!steps_.empty() && steps_.front().time < from) steps_.pop_front();
    while (!compass_.empty() && compass_.front().time < from) compass_.pop_front();
    while (!vision_.empty() && vision_.front().time < from) vision_.pop_front();
  }

  double keepSeconds_;
  std::deque<Step> steps_;
  std::deque<Reading> compass_, vision_;
};

}  // namespace cairn::fusion
