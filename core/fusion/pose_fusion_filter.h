#pragma once
// PoseFusionFilter: the indirect feedback Kalman filter of SPEC §8 / App. A. Wheel
// encoders, gyro and accelerometer drive the dead reckoning (error_models.h); the filter
// estimates the errors of the pose and of the sensors from the wheels' and the gyro's
// agreement on the heading, the wheels' and the accelerometer's agreement on the speed,
// the compass (only while the field strength stays near its start value) and late
// absolute headings (vision). After each update the estimated errors are fed back into
// the dead reckoning and reset to zero.
//
// Late measurements: every step's input and the state before it are kept for
// `historySeconds`; a heading taken at time t is applied to the state at t and the steps
// after it are run again (with every measurement they had). Older than the history: refused.
// Not thread-safe: one owner.
#include "fusion/error_models.h"
#include "fusion/fusion_state.h"
#include "fusion/pose_fusion_options.h"

#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

namespace cairn::fusion {

enum class CompassVerdict {
  Accepted,
  FieldDisturbed,   ///< |B| left the threshold around its start value
  Innovation,       ///< further from the estimate than compassGateSigmas allows
  Invalid,          ///< a non-finite heading or field strength
  Held,             ///< waiting compassConfirmSeconds for the field to stay calm around it
  NearDisturbance,  ///< within compassConfirmSeconds after a disturbed reading
};

enum class DelayedVerdict {
  Applied,
  TooOld,    ///< taken before the oldest step the history holds
  InFuture,  ///< taken after the filter's current time
  Invalid,   ///< a non-finite time or heading
};

struct FusionCounters {
  uint64_t steps = 0;
  uint64_t invalidInputs = 0;  ///< steps and readings refused for non-finite numbers or dt ≤ 0
  uint64_t compassAccepted = 0, compassDisturbed = 0, compassInnovation = 0;
  uint64_t compassNearDisturbance = 0;  ///< refused or dropped for a disturbed reading within compassConfirmSeconds
  uint64_t compassTooOld = 0;           ///< held longer than the history reaches
  uint64_t compassRecoveries = 0;       ///< gate lock-outs ended (options' compassRecoverReadings)
  uint64_t visionApplied = 0, visionTooOld = 0, visionInFuture = 0;
  uint64_t replayedSteps = 0;  ///< steps run again for late measurements
};

class PoseFusionFilter {
 public:
  PoseFusionFilter(PoseFusionOptions options, double x, double y, double theta, double time);

  /// One dead-reckoning step with its increments (u.time is the step's end). False (and
  /// nothing changed) for a non-finite number or dt ≤ 0.
  bool step(const MotionInput &u);
  /// A compass heading (radians, CCW from world +x like θ) with the magnetometer's
  /// field strength; the first call sets the reference field. With compassConfirmSeconds
  /// > 0 an accepted reading is held that long and applied at its own time only if no
  /// reading within that time before or after it left the field threshold.
  CompassVerdict addCompass(double time, double heading, double fieldStrength);
  /// An absolute heading taken at `time` (vision); late ones per options().delay.
  DelayedVerdict addAbsoluteHeading(double time, double heading);

  const State &state() const { return x_; }
  const Covariance &covariance() const { return P_; }
  double time() const { return time_; }
  double x() const { return x_[kX]; }
  double y() const { return x_[kY]; }
  double heading() const { return x_[kGyroHeading]; }  ///< unwrapped
  /// The calibrated odometry: each step's dead-reckoning increment with the sensor errors
  /// estimated so far (wheel scales, gyro scale and bias) taken out, integrated from the
  /// start pose — without the updates' pose corrections (the compass's and vision's jumps
  /// of the heading). A relative-motion input whose error grows smoothly with the travel,
  /// as a SLAM motion model expects; (x, y, θ unwrapped).
  const Eigen::Vector3d &calibratedPose() const { return calibrated_; }
  /// The error state: always zero between calls, the estimate having been fed back.
  State errorState() const { return State::Zero(); }
  /// The error estimate the last update fed back.
  const State &lastCorrection() const { return lastCorrection_; }
  const FusionCounters &counters() const { return counters_; }
  const PoseFusionOptions &options() const { return options_; }
  std::size_t historySize() const { return history_.size(); }
  /// The reference field strength (µT), or 0 before the first compass reading.
  double referenceField() const { return referenceField_; }

 private:
  enum class AbsoluteKind : uint8_t { Compass, Vision };
  struct Absolute {
    AbsoluteKind kind;
    double time, value, lead, gyroRate;
  };
  /// The rates the scale factors' Jacobians are taken at: the past readings, smoothed.
  /// The step's own reading would correlate its noise with the innovation and pull k_g
  /// and k_a away from the truth (errors in variables).
  struct Regressor {
    double gyroRate = 0.0, accel = 0.0;
  };
  struct Record {
    MotionInput input;
    State before;
    Covariance beforeP;
    Regressor regressor;
    std::vector<Absolute> absolutes;  ///< applied after this step, in order
  };

  void predictAndAgree(const MotionInput &u);
  void applyAbsolute(const Absolute &a);
  void update(double innovation, const RowJacobian &H, double variance);
  void trimHistory();
  bool passesCompassGate(double heading) const;
  /// After a gate refusal of `heading` at `time`: whether the refusals in a row amount to a
  /// lock-out; if so the heading's variance is widened so the reading can be applied.
  bool recoverFromLockOut(double time, double heading);
  /// Applies `a` at its time (back in the history, then the later steps again); with
  /// compassGate, only if it passes the compass gate there. Returns whether it was applied.
  bool insertAt(Absolute a, bool compassGate);
  void confirmCompass();

  PoseFusionOptions options_;
  State x_;
  Covariance P_;
  double time_ = 0.0;
  State lastCorrection_ = State::Zero();
  Eigen::Vector3d calibrated_;
  double referenceField_ = 0.0;
  Regressor regressor_;
  std::deque<Record> history_;
  std::deque<Absolute> heldCompass_;
  double lastDisturbed_ = -std::numeric_limits<double>::infinity();
  /// The compass readings refused by the gate in a row (a lock-out in the making).
  struct GateStreak {
    int count = 0;
    double since = 0.0;  ///< the first one's time
    double side = 0.0;   ///< the sign of their innovations
  } gateStreak_;
  FusionCounters counters_;
};

}  // namespace cairn::fusion
