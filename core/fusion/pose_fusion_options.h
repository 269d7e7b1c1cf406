#pragma once
// Settings of the pose-fusion filter (SPEC §8): one struct, defaults in class. The
// defaults are the built-in simulator's sensor models (core/sim/sensors.h); a robot with
// other sensors sets its own. Units: metres, radians, seconds.
#include <cmath>

namespace cairn::fusion {

/// When a late absolute heading (vision) is applied.
enum class DelayHandling {
  AtMeasurementTime,  ///< at the time it was taken: back in the history, then re-propagated
  OnArrival,          ///< as if it were current (the delay ignored), for comparison
};

struct PoseFusionOptions {
  double wheelBase = 0.35;  ///< nominal wheel distance b, metres

  // Uncertainty at the start (standard deviations).
  double positionSigma = 0.0;                    ///< metres
  double headingSigma = 0.1 * M_PI / 180.0;      ///< radians
  double wheelScaleSigma = 0.003;                ///< k_L, k_R
  double wheelBaseSigma = 0.01;                  ///< k_b
  double gyroScaleSigma = 0.01;                  ///< k_g
  double gyroBiasSigma = 0.003;                  ///< b_g, rad/s
  double accelVelocitySigma = 0.01;              ///< v_a, m/s (the robot starts at rest)
  double accelScaleSigma = 0.02;                 ///< k_a
  double accelBiasSigma = 0.05;                  ///< b_a, m/s²
  double compassBiasSigma = 2.0 * M_PI / 180.0;  ///< b_c, radians

  // Process noise.
  double slipSigma = 0.001;  ///< wheel travel noise, metres per √metre
  double gyroSigma = 0.002;  ///< gyro reading noise at rest, rad/s
  /// Rate noise that grows with the wheels' speed (the body's vibration and slip jitter that
  /// a sampled rate sensor reads), rad/s per √(m/s): variance gyroSigma² + gyroVibration² s,
  /// s the mean wheel speed (|u_L| + |u_R|)/(2 dt). The built-in simulator's gyro samples the
  /// heading rate of one 10 ms physics step, slip jitter included: slipSigma / (b √0.01).
  double gyroVibration = 0.001 / (0.35 * 0.1);
  double gyroBiasRandomWalk = 0.0005;  ///< rad/s per √s
  double accelSigma = 0.02;            ///< accelerometer reading noise at rest, m/s²
  /// Reading noise that grows with speed (vibration, the wheels' slip jitter), m/s² per
  /// √(m/s): variance accelSigma² + accelVibration² s (s as above). The built-in simulator's
  /// accelerometer differentiates the slipping body speed of each 10 ms physics step:
  /// slipSigma / 0.01^1.5 = 1.0.
  double accelVibration = 1.0;
  double scaleRandomWalk = 1e-6;  ///< scale factors' drift per √s (keeps them adaptable)

  // Measurements.
  bool useWheelHeading = true;               ///< wheels and gyro must agree on the heading
  bool useAccelerometer = true;              ///< wheels and accelerometer must agree on the speed
  double headingAgreementSigma = 1e-5;       ///< radians; the agreement is exact, this keeps S > 0
  double compassSigma = 0.5 * M_PI / 180.0;  ///< radians
  double fieldThresholdPercent = 20.0;       ///< firmware field_threshold: |B| within this % of its start value
  /// Innovation gate for the compass (0 = none): 3σ refuses 0.3 % of good readings and
  /// some of the deflected ones near iron that the field threshold lets through.
  double compassGateSigmas = 3.0;
  /// Lock-out recovery (0 = none). A filter that has become too sure of a wrong heading
  /// refuses every compass reading by its gate and never comes back. A consistent filter
  /// refuses a good reading with probability 0.27 %, on one side 0.13 %: this many refusals
  /// in a row on the same side, spanning at least compassRecoverSeconds with the field
  /// calm throughout, say the estimate is wrong, not the compass (about 2·10⁻⁹ for three).
  /// Then the common heading's variance is widened by the latest innovation² and the
  /// reading applied. Only for readings judged alone (compassConfirmSeconds = 0).
  int compassRecoverReadings = 3;
  double compassRecoverSeconds = 2.0;  ///< a brief deflection near iron is not a lock-out
  /// 0: the thesis's rule (each reading judged alone). > 0: a reading counts only when no
  /// reading within this many seconds before or after it left the threshold — at the rim
  /// of a disturbance the field barely changes while the heading is already deflected. The
  /// reading is held that long and applied at its time (must be < historySeconds).
  double compassConfirmSeconds = 0.0;
  double visionSigma = 0.3 * M_PI / 180.0;  ///< absolute (vision) heading, radians

  // Late measurements.
  DelayHandling delay = DelayHandling::AtMeasurementTime;
  double historySeconds = 1.0;  ///< how far back a late measurement may be; older ones are refused
};

}  // namespace cairn::fusion
