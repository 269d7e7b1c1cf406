#pragma once
// Replay as a link like any other (issue 3): reads a recorded session's incoming raw
// packets from the team database in time order, a chunk at a time, and feeds their bytes
// through the link's framer with the original spacing divided by the speed (0: as fast
// as the owner takes them). Each packet keeps the time it was recorded at, so the
// coordinator decodes the same reports with the same times as in the live session.
// A row that is not one whole frame, or has no usable time (not a number, beyond ±1e10 s),
// is counted and skipped; a silence of more than a minute of session time is skipped.
// Commands sent to a replayed robot go nowhere. Thread affinity: the link's thread.

#include "links/link_worker.h"

#include "store/replay_reader.h"

#include <QElapsedTimer>
#include <QTimer>

#include <deque>
#include <memory>

namespace cairn {

class ReplayLinkWorker final : public LinkWorker {
  Q_OBJECT
 public:
  explicit ReplayLinkWorker(LinkSettings settings);
  ~ReplayLinkWorker() override;

  void setReplayPaused(bool paused) override;
  void seekReplay(double positionS) override;
  void setReplaySpeed(double speed) override;

  /// True when `frame` is exactly one well-formed frame (header, size, checksum).
  static bool isWholeFrame(const QByteArray &frame);

 protected:
  void openTransport() override;
  void closeTransport() override;
  qint64 writeTransport(const QByteArray &bytes) override;

 private:
  void pump();
  bool refill();  ///< false: the database failed (the link is then lost)
  double clockPosition() const;
  void schedule(int delayMs);
  void publishProgress(bool force);
  void lose(const QString &reason);

  std::unique_ptr<ReplayReader> reader_;
  std::deque<RecordedFrame> buffer_;  ///< read ahead, at most a couple of chunks
  bool exhausted_ = false;            ///< the reader has no rows after buffer_
  bool finished_ = false;
  bool paused_ = false;
  double speed_;
  double anchorS_ = 0;  ///< session position when clock_ last restarted
  QElapsedTimer clock_;
  double lastSentS_ = 0;
  double resumeAtS_ = -1;  ///< after a lost database: where to go on
  quint64 packetsSent_ = 0;
  quint64 corruptRows_ = 0;
  QTimer timer_;
  QElapsedTimer progressClock_;
};

}  // namespace cairn
