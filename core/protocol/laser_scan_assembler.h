#pragma once
// Reassembles laser scans sent as fragments (docs/protocol.md, "Laser scans").
// Not thread-safe: owned by the thread that decodes a link's packets.

#include "protocol/payload_codec.h"

#include <QMetaType>

#include <cstdint>
#include <limits>
#include <map>
#include <vector>

namespace cairn {

struct LaserScan {
  uint8_t robot = 0;
  uint16_t scanId = 0;
  double angleMin = 0;         ///< radians, robot frame
  double angleStep = 0;        ///< radians
  std::vector<double> ranges;  ///< metres; NaN = missing fragment or no return
  bool complete = true;
  double receivedAt = 0;  ///< seconds, clock of the caller, at the first fragment
  /// Robot clock [s] when the scan was taken (layout version 2); NaN from older firmware.
  double deviceTime = std::numeric_limits<double>::quiet_NaN();
  /// When it was taken on the consumer's clock (SlamFeed: deviceTime through the robot's
  /// DeviceClock); NaN: unknown, placed as of its arrival.
  double takenAt = std::numeric_limits<double>::quiet_NaN();
};

struct LaserAssemblerStats {
  uint64_t fragments = 0;
  uint64_t duplicates = 0;
  uint64_t scansComplete = 0;
  uint64_t scansPartial = 0;       ///< delivered with ranges missing
  uint64_t scansInconsistent = 0;  ///< dropped: fragments contradict each other
};

class LaserScanAssembler {
 public:
  /// Seconds an incomplete scan waits for its missing fragments.
  explicit LaserScanAssembler(double timeoutSeconds = 1.0) : timeout_(timeoutSeconds) {}

  /// Adds one decoded fragment (fields scan_id, fragment, fragment_count, first_index,
  /// angle_min, angle_step, range). Returns the scans finished by it: the scan it
  /// completes, and an older scan of the same robot it forces out as partial.
  /// `stampS` is the report's time (the scan's receivedAt: a replay's is the dataset's);
  /// `arrivalS` the caller's wall clock, which alone the timeout is measured on.
  std::vector<LaserScan> add(uint8_t robot, const DecodedPayload &fragment, double stampS, double arrivalS);
  /// Scans that waited longer than the timeout since their first fragment arrived
  /// (`arrivalS` on the clock add() was given), delivered as partial.
  std::vector<LaserScan> expire(double arrivalS);

  const LaserAssemblerStats &stats() const { return stats_; }

 private:
  struct Pending {
    LaserScan scan;
    double arrivalS = 0;  ///< wall clock at the first fragment
    uint8_t fragmentCount = 0;
    std::vector<bool> received;     ///< per fragment
    std::vector<bool> rangeFilled;  ///< per range index
  };
  LaserScan finish(Pending &pending);

  double timeout_;
  std::map<uint8_t, Pending> pending_;  ///< at most one scan in flight per robot
  LaserAssemblerStats stats_;
};

}  // namespace cairn

Q_DECLARE_METATYPE(cairn::LaserScan)
