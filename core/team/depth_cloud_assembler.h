#pragma once
// Reassembles depth clouds sent as fragments (docs/protocol.md, "Depth clouds"). Unlike
// a laser scan, a cloud with a lost fragment is dropped, not delivered partial: a plane
// fitted to a cloud with a hole is worse than none, and the next cloud is a second away.
// Not thread-safe: owned by the thread that decodes a link's packets (the Coordinator's).

#include "protocol/payload_codec.h"

#include <QMetaType>

#include <cstdint>
#include <limits>
#include <map>
#include <vector>

namespace cairn {

struct DepthCloud {
  uint8_t robot = 0;
  uint16_t cloudId = 0;
  std::vector<float> xyz;  ///< x0 y0 z0 x1 y1 z1 …: camera frame (x forward, y left, z up), metres
  double receivedAt = 0;   ///< seconds, clock of the caller, at the first fragment
  /// Robot clock [s] when the cloud was taken (layout version 2); NaN from older firmware.
  double deviceTime = std::numeric_limits<double>::quiet_NaN();
  /// When it was taken on the consumer's clock (SlamFeed: deviceTime through the robot's
  /// DeviceClock); NaN: unknown, placed as of its arrival.
  double takenAt = std::numeric_limits<double>::quiet_NaN();
  std::size_t pointCount() const { return xyz.size() / 3; }
};

struct DepthAssemblerStats {
  uint64_t fragments = 0;
  uint64_t duplicates = 0;
  uint64_t cloudsComplete = 0;
  uint64_t cloudsDropped = 0;       ///< a fragment never came (newer cloud or timeout)
  uint64_t cloudsInconsistent = 0;  ///< fragments contradict each other, or one is malformed
};

class DepthCloudAssembler {
 public:
  /// Seconds an incomplete cloud waits for its missing fragments.
  explicit DepthCloudAssembler(double timeoutSeconds = 2.0) : timeout_(timeoutSeconds) {}

  /// True for a decoded payload that is a depth fragment (fields cloud_id, fragment,
  /// fragment_count, first_index, point.x/y/z), whatever the packet is called.
  static bool isFragment(const DecodedPayload &payload);

  /// Adds one decoded fragment. Returns the cloud it completes, if any (at most one).
  /// `stampS` is the report's time (the cloud's receivedAt); `arrivalS` the caller's wall
  /// clock, which alone the timeout is measured on (a replay's stamps are the dataset's).
  std::vector<DepthCloud> add(uint8_t robot, const DecodedPayload &fragment, double stampS, double arrivalS);
  /// Drops clouds that waited longer than the timeout since their first fragment arrived
  /// (counted as cloudsDropped).
  void expire(double arrivalS);

  const DepthAssemblerStats &stats() const { return stats_; }

 private:
  struct Pending {
    DepthCloud cloud;
    double arrivalS = 0;  ///< wall clock at the first fragment
    uint8_t fragmentCount = 0;
    std::vector<bool> received;  ///< per fragment
    std::vector<bool> filled;    ///< per point index
  };

  double timeout_;
  std::map<uint8_t, Pending> pending_;  ///< at most one cloud in flight per robot
  DepthAssemblerStats stats_;
};

}  // namespace cairn

Q_DECLARE_METATYPE(cairn::DepthCloud)
