#pragma once
// A robot's clock on the coordinator's (issue 16, "device time"): the robot stamps its
// reports with its own clock (ms since boot; the `time` field of layout version 2), the
// coordinator stamps them on arrival. Arrival = offset + (1 + drift)·device + latency with
// latency ≥ 0, so the pairs lie above a line, and the fastest reports lie on it. The
// estimate keeps, per bucket of device time, the pair with the least latency (the lower
// envelope) and lays the line under them over a sliding window: the offset and the
// drift, free of the latency's jitter. toLocal() is then when a report taken at that device
// time would have arrived by the fastest path seen — the same shift for every report of the
// robot, so scans and odometry stay in step whatever the link's jitter.
//
// A clock that goes back by more than `jumpSeconds` (the robot rebooted, the u32 wrapped) or
// jumps by more than that against the fit starts the estimate afresh (resets()). Older
// times within that are normal: a scan's fragments go out over later ticks.
// Plain C++; no Qt. One owner, no threads.

#include <deque>
#include <limits>

namespace cairn {

/// What times a robot's reports for the filters: its own clock where it sends one (mapped by
/// its DeviceClock), or their arrival.
enum class ReportTiming { Device, Arrival };

struct DeviceClockOptions {
  double bucketSeconds = 1.0;   ///< device time per bucket of the lower envelope
  double windowSeconds = 60.0;  ///< device time the line is fitted over
  double jumpSeconds = 5.0;     ///< a pair this far off the fit: the clock was reset
};

class DeviceClock {
 public:
  explicit DeviceClock(DeviceClockOptions options = {}) : options_(options) {}

  /// One report: its device time and its arrival time [s]. A non-finite pair is ignored.
  void observe(double deviceSeconds, double arrivalSeconds);
  /// The local (coordinator) time of a device time; NaN before the first observe().
  double toLocal(double deviceSeconds) const;
  bool valid() const { return !buckets_.empty(); }

  /// arrival ≈ offset() + (1 + drift())·device on the lower envelope.
  double offset() const { return offset_; }
  double drift() const { return drift_; }
  /// How much faster the robot's clock runs than the coordinator's (a crystal 80 ppm fast:
  /// 80e-6; drift() is then about −80e-6).
  double clockFast() const { return 1.0 / (1.0 + drift_) - 1.0; }
  /// How far to trust drift() and clockFast(), a rough spread (device_clock.cpp; infinite
  /// with fewer than three buckets).
  double driftSigma() const { return driftSigma_; }
  /// How often the estimate started afresh (reboot, wrap, jump).
  int resets() const { return resets_; }
  long observations() const { return observations_; }
  /// How much later than the fastest path seen the latest report arrived [s]: the link's
  /// delay beyond its least (queueing, jitter).
  double lastDelay() const { return lastDelay_; }

 private:
  struct Bucket {
    long index = 0;       ///< floor(device / bucketSeconds)
    double device = 0;    ///< of the least-latency pair
    double residual = 0;  ///< arrival − device of that pair
  };
  void fit();

  DeviceClockOptions options_;
  std::deque<Bucket> buckets_;  ///< oldest first, by index
  double offset_ = 0.0, drift_ = 0.0;
  double driftSigma_ = std::numeric_limits<double>::infinity();
  double lastDevice_ = 0.0;
  double lastDelay_ = 0.0;
  int resets_ = 0;
  long observations_ = 0;
};

}  // namespace cairn
