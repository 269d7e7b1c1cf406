#pragma once
// What the control center keeps in the central database (issue 17): a session of its own
// (source "center"), and in map_snapshots, every `interval` seconds and at the end, three rows
// of the team map (robot_id NULL) in the global frame:
//   map_kind "features"   — the fused global map (runtime/map_snapshot_format.h);
//   map_kind "placements" — feature_count = coordinators placed; features_json = a JSON array,
//     one object per coordinator of the deployment:
//       {"coordinator": n, "placement": "reference|known|aligned|manual|unplaced",
//        "pose": [x, y, θ] (its frame in the global one), "covariance": [9, row-major],
//        "reason": "…", "map_version": n}
//   map_kind "missions"   — feature_count = commands; features_json = a JSON array:
//       {"command": id, "coordinator": n, "message": "Waypoints|Stop|Explore", "robot": r,
//        "tries": n, "status": "accepted|done|unknown_robot|rejected|failed|unanswered"}
// The coordinators write their own sessions (their robots' reports, estimates, local maps).
// Lives on the center's thread.

#include "center/control_center.h"

#include <QString>

#include <memory>

namespace cairn {
class Coordinator;
}

namespace cairn::runtime {
class RecordingSession;
}

namespace cairn::center {

inline constexpr char kPlacementsKind[] = "placements";
inline constexpr char kMissionsKind[] = "missions";

class CenterRecording {
 public:
  CenterRecording();
  ~CenterRecording();  ///< end()

  /// Opens the database and begins the center's session. Empty on success, else why not.
  QString begin(const QString &databaseUri, const QString &sessionName);
  /// The three rows now, at `time` seconds since the Unix epoch.
  void record(const ControlCenter &center, double time);
  /// Ends the session and writes what is queued; safe to call twice.
  void end();
  bool recording() const;
  qint64 sessionId() const;
  long snapshots() const { return snapshots_; }

 private:
  std::unique_ptr<Coordinator> coordinator_;  ///< the recorder's stream source; the center has no robot links
  std::unique_ptr<runtime::RecordingSession> session_;
  long snapshots_ = 0;
};

}  // namespace cairn::center
