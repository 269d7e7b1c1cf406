#pragma once
// Reads a recorded session's raw packets back for replay (issue 3): the sessions that
// have any, and their incoming frames in time order, a chunk at a time, so a long session
// is never held in memory. Opens the database read-only: a replay never changes it.
// Thread affinity: the thread that called open() (its connection is that thread's).

#include "store/store_connection.h"

#include "protocol/protocol_layout.h"

#include <QByteArray>
#include <QHash>
#include <QString>
#include <QVariant>

#include <array>
#include <memory>
#include <vector>

namespace cairn {

/// A session as the replay chooser shows it.
struct RecordedSession {
  qint64 id = 0;
  QString name;
  QString source;         ///< "live", "mrclam", …
  double startedAtS = 0;  ///< when the session began (seconds since the epoch)
  qint64 packets = 0;     ///< incoming raw packets, the ones a replay sends
  double firstS = 0;      ///< time of the first and last of them with a plausible time
  double lastS = 0;
  double durationS() const { return packets > 0 ? lastS - firstS : 0.0; }
};

/// A raw packet time beyond ± this (the year 2286) is a damaged row: the replay skips it
/// and the session's span leaves it out.
inline constexpr double kMaxPlausibleReplayTimeS = 1e10;

/// One stored frame. `timeOk` false: the row's time is not a number or not plausible
/// (|t| ≥ kMaxPlausibleReplayTimeS): a damaged row.
struct RecordedFrame {
  qint64 id = 0;
  double timeS = 0;
  bool timeOk = true;
  QByteArray frame;  ///< header to checksum, as received
};

class ReplayReader {
 public:
  /// `settings` is used read-only whatever it says.
  explicit ReplayReader(StoreSettings settings);
  ~ReplayReader();

  /// Every session with at least one incoming raw packet, oldest first. Returns an error.
  static QString listSessions(const StoreSettings &settings, std::vector<RecordedSession> *sessions);

  /// The protocol layout of each robot of the session that has one stored (a dataset
  /// robot, dataset_import.h), by radio ID: a replay consumer decodes their packets by it
  /// (Coordinator::setRobotLayout). Robots without one use the consumer's default layout.
  /// Session 0: the newest with raw packets, as open(0).
  static QString robotLayouts(const StoreSettings &settings, qint64 sessionId, QHash<int, ProtocolLayoutPtr> *layouts);
  /// The session's subjects that are robots of it (a dataset's barcode table: MRCLAM's
  /// robots carry barcodes like its landmarks), subject → radio ID: a replay consumer
  /// turns range-bearing sightings of them into robot-to-robot observations. Session 0: the
  /// newest with raw packets.
  static QString robotSubjects(const StoreSettings &settings, qint64 sessionId, QHash<int, int> *subjects);
  /// Each robot's first reference pose of the session (a dataset's ground truth), radio ID →
  /// (x, y, θ): where a replay consumer starts the robot in SLAM, so a dataset is mapped in
  /// its own frame and its robots' sightings of each other fit. Empty without reference poses.
  static QString startPoses(const StoreSettings &settings, qint64 sessionId, QHash<int, std::array<double, 3>> *poses);

  /// Opens the database and finds the session (0: the newest one with raw packets).
  /// Fails with a message naming the problem: no file, not a Cairn database, no such
  /// session, a session without raw packets.
  QString open(qint64 sessionId);
  void close();
  const RecordedSession &session() const { return session_; }

  /// The next read starts at the first frame at or after `timeS` (seconds since the epoch).
  void seek(double timeS);
  /// Up to `maxRows` next frames in (time, id) order; none left: `rows` empty. Returns an
  /// error (the connection was lost, the table is unreadable).
  QString next(int maxRows, std::vector<RecordedFrame> *rows);

 private:
  const StoreSettings settings_;
  std::unique_ptr<StoreConnection> connection_;
  RecordedSession session_;
  // Keyset cursor: the (time_s, id) of the last row read, as the database returned the
  // time (a damaged row's text time still orders where the database puts it).
  QVariant cursorTime_;
  qint64 cursorId_ = 0;
  bool fromStart_ = true;  ///< no row read yet since open or seek
  double seekS_ = 0;       ///< with fromStart_: the first time to read
};

}  // namespace cairn
