#pragma once
// Versioned local-map transfer from a coordinator to the center over a link that loses,
// duplicates, reorders and truncates: the coordinator sends deltas against the version the
// center acknowledged, fragmented to fit a frame, resent until acknowledged; the center
// applies a version once, whole, and only on top of the version it holds.
// State machine: core/center/README.md. Plain C++, not thread-safe (one owner thread each).

#include "center/center_messages.h"
#include "slam/slam_snapshot.h"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cairn::center {

struct MapTransferOptions {
  double positionTolerance = 0.005;  ///< [m] a line's ρ or end points, a point, a plane's ρ or corners moving less is not resent
  double angleTolerance = 0.002;     ///< [rad] α, θ, φ
  double covarianceTolerance = 0.1;  ///< relative change of a covariance entry (of the largest diagonal entry)
  double resendTimeout = 0.5;        ///< [s] first resend of an unacknowledged fragment
  double maxResendTimeout = 4.0;     ///< [s] the backoff doubles up to this
  double reassemblyTimeout = 10.0;   ///< [s] center: a version not complete by then is dropped
  double fullRequestInterval = 1.0;  ///< [s] center: at most one full-map request per interval
  std::size_t maxPendingVersions = 4;  ///< center: versions in reassembly at once; the oldest beyond is dropped
};

/// The map as the wire carries it: every value rounded to the layout's scale and covariances
/// to f32, plane boundaries cut to kMaxPlaneCorners, features sorted by id; robots and
/// statistics left out. A feature the wire cannot carry (negative id, value out of range or
/// not finite) is left out and named in `problems`.
slam::SlamSnapshot wireQuantized(const slam::SlamSnapshot &map, std::vector<std::string> *problems = nullptr);

struct SenderCounters {
  uint64_t versions = 0;          ///< versions made
  uint64_t fullVersions = 0;      ///< of them full maps
  uint64_t fragmentsSent = 0;     ///< first sends
  uint64_t fragmentsResent = 0;
  uint64_t acks = 0;
  uint64_t staleAcks = 0;         ///< acks of an older state than known (reordered)
  uint64_t fullRequests = 0;
  uint64_t superseded = 0;        ///< versions in flight given up: the center asked for a full map or moved past their base
  uint64_t featuresRefused = 0;   ///< features the wire cannot carry (see wireQuantized)
};

/// Coordinator side.
class LocalMapSender {
 public:
  explicit LocalMapSender(MapTransferOptions options = {}, uint32_t firstVersion = 1);

  /// The newest local map. Makes a new version when it differs from what the center holds
  /// beyond the tolerances (or a full map was asked for); returns whether it did. While a
  /// version is in flight the map is kept and the next version made when that one is held.
  bool setMap(const slam::SlamSnapshot &map);
  /// Fragments to send now: new ones, and those of the current version not acknowledged
  /// within their resend timeout (doubling per resend).
  std::vector<LocalMapFragment> packetsToSend(double now);
  void onAck(const MapAck &ack);
  /// The next version is a full map (base 0), made at once from the newest map.
  void onFullMapRequested();

  uint32_t ackedVersion() const { return ackedVersion_; }
  /// What the center holds by the acknowledgements (wire-quantised).
  const slam::SlamSnapshot &ackedMap() const { return acked_; }
  /// Version in flight, 0 when the center has everything.
  uint32_t pendingVersion() const { return current_ ? current_->version : 0; }
  bool idle() const { return !current_; }
  const SenderCounters &counters() const { return counters_; }
  /// Why the last feature was refused or the last version could not be made; empty if never.
  const std::string &lastError() const { return lastError_; }

 private:
  struct Outgoing {
    LocalMapFragment fragment;
    bool held = false;
    int sends = 0;
    double lastSent = 0.0;
  };
  struct Version {
    uint32_t version = 0, base = 0;
    slam::SlamSnapshot map;  ///< the whole map this version leaves at the center
    std::vector<Outgoing> fragments;
  };
  bool makeVersion();

  MapTransferOptions options_;
  uint32_t nextVersion_;
  bool wantFull_ = false;
  slam::SlamSnapshot newest_;  ///< quantised
  slam::SlamSnapshot acked_;
  uint32_t ackedVersion_ = 0;
  std::optional<Version> current_;
  std::map<uint32_t, slam::SlamSnapshot> sentMaps_;  ///< versions sent whose fate is not known yet
  SenderCounters counters_;
  std::string lastError_;
};

struct ReceiverCounters {
  uint64_t fragments = 0;           ///< fragments received, whatever became of them
  uint64_t duplicates = 0;          ///< a fragment already held
  uint64_t stale = 0;               ///< of a version held or superseded, or a delta against an older base
  uint64_t inconsistent = 0;        ///< disagrees with the other fragments of its version
  uint64_t reassemblyTimeouts = 0;  ///< versions dropped incomplete (timed out, or too many in reassembly)
  uint64_t fullRequests = 0;        ///< full maps asked for
  uint64_t versionsApplied = 0;
};

/// What the center answers a fragment with.
struct ReceiverReply {
  MapAck ack;
  std::optional<RequestFullMap> fullMap;  ///< a delta against a version not held arrived
};

/// Center side, one per coordinator. reset() when the coordinator restarts (a new boot epoch).
class LocalMapReceiver {
 public:
  explicit LocalMapReceiver(MapTransferOptions options = {}) : options_(options) {}

  ReceiverReply accept(const LocalMapFragment &fragment, double now);
  /// Drops versions whose reassembly began more than reassemblyTimeout ago.
  void expire(double now);
  void reset();

  const slam::SlamSnapshot &map() const { return map_; }
  uint32_t version() const { return held_; }
  const ReceiverCounters &counters() const { return counters_; }

 private:
  struct Reassembly {
    uint32_t base = 0;
    uint16_t count = 0;
    double started = 0.0;
    std::vector<std::optional<LocalMapFragment>> fragments;
    std::size_t have = 0;
  };
  MapAck ackFor(uint32_t version) const;
  void apply(uint32_t version, const Reassembly &r);

  MapTransferOptions options_;
  slam::SlamSnapshot map_;
  uint32_t held_ = 0;
  std::map<uint32_t, Reassembly> pending_;
  std::optional<double> lastFullRequest_;
  ReceiverCounters counters_;
};

}  // namespace cairn::center
