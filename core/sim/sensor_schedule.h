#pragma once
// When a simulated sensor reads next: every 1/rate seconds of its robot's time, from
// 1/rate on. Shared by the ground and aerial robots so both fire on the same instants.

namespace cairn::sim {

struct SensorSchedule {
  double period = 0;  ///< s; 0 = off
  double next = 0;

  static SensorSchedule every(bool enabled, double rateHz) {
    return enabled && rateHz > 0.0 ? SensorSchedule{1.0 / rateHz, 1.0 / rateHz} : SensorSchedule{};
  }
  /// Whether a reading is due at `time` (1 ns of slack for the physics step's rounding);
  /// if so, `next` moves to the first instant after it (no burst after a long step).
  bool due(double time) {
    const double t = time + 1e-9;
    if (period <= 0.0 || t < next) return false;
    while (next <= t) next += period;
    return true;
  }
};

}  // namespace cairn::sim
