#pragma once
// The part of a link that lives on the link's own thread: opens the transport, frames
// incoming bytes, reconnects with back-off, counts. Subclasses only move bytes.

#include "links/link.h"

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

#include <atomic>

namespace cairn {

class LinkWorker : public QObject {
  Q_OBJECT
 public:
  explicit LinkWorker(LinkSettings settings);
  static LinkWorker *create(const LinkSettings &settings);
  /// Called on the owner's thread when it has handled a packetsReceived batch.
  void batchConsumed() { batchesInFlight_.fetch_sub(1, std::memory_order_relaxed); }

 public slots:
  void start();
  void stop();
  void write(const QByteArray &bytes);
  /// Reads and delivers what the transport holds now (a stepped clock's fence: every byte a
  /// robot wrote before the clock moves on is stamped with the time it was written in).
  void drainNow() { drainTransport(); }
  // Replay controls (ReplayLinkWorker); a live link has nothing to pause or seek.
  virtual void setReplayPaused(bool) {}
  virtual void seekReplay(double) {}
  virtual void setReplaySpeed(double) {}

 signals:
  void stateChanged(cairn::LinkState state, const QString &reason);
  void packetsReceived(const QList<cairn::ReceivedPacket> &packets);
  void frameRejected(const cairn::Rejection &rejection);
  void statisticsUpdated(const cairn::LinkStatistics &stats);
  void replayProgressed(const cairn::ReplayProgress &progress);

 protected:
  /// Opens the transport; report the outcome with setUp() or failed().
  virtual void openTransport() = 0;
  virtual void closeTransport() = 0;
  /// Writes bytes; returns the count written or -1.
  virtual qint64 writeTransport(const QByteArray &bytes) = 0;
  /// Reads and delivers whatever the transport holds now, without waiting: called before
  /// a frame is given up for a gap, since a late thread is not a quiet link.
  virtual void drainTransport() {}

  void setUp();
  /// Received bytes the link does not accept (a datagram from an address it does not
  /// expect): counted as refused packets, never framed.
  void refuseDatagram() { ++stats_.refusedPackets; }
  void failed(const QString &reason);  ///< lost or could not open: close, retry later
  /// Where the bytes handed to deliver() end: a stream goes on (a frame may continue in
  /// the next read); a datagram is whole (frames never span datagrams: a frame still
  /// open at its end is rejected as truncated and the bytes after its header rescanned).
  enum class Boundary { Stream, Datagram };
  /// Frames and forwards received bytes; returns the sources of the packets found.
  QList<uint8_t> deliver(const char *data, qint64 n, Boundary boundary = Boundary::Stream);
  /// Frames bytes that arrived at known times (a replay): one batch, each packet with its time.
  struct TimedBytes {
    QByteArray bytes;
    qint64 atMs = 0;
  };
  void deliverTimed(const QList<TimedBytes> &chunks);
  /// The transport has nothing more to send (a replay at its end): Closed with the reason,
  /// without retrying. A later setUp() (a seek back) brings the link up again.
  void ended(const QString &reason);
  /// Batches emitted that the owner has not handled yet.
  int batchesInFlight() const { return batchesInFlight_.load(std::memory_order_relaxed); }

  const LinkSettings settings_;

 private:
  void setState(LinkState state, const QString &reason);
  /// Emits what one feed found (packets as one batch, rejections); returns the sources.
  template <class Sink>
  QList<uint8_t> publish(const Sink &sink);
  /// The stream stayed quiet inside a frame for frameGapMs: give up on it.
  void resynchronise();
  void publishStatistics();

  PacketFramer framer_;
  LinkStatistics stats_;
  LinkState state_ = LinkState::Closed;
  bool running_ = false;
  int backoffMs_;
  QTimer reconnectTimer_;
  QTimer statsTimer_;
  QTimer frameGapTimer_;
  QElapsedTimer rateClock_;
  quint64 rateBytes_ = 0;
  quint64 ratePackets_ = 0;
  /// (frames accepted, frames rejected) at the last statistics ticks, oldest first: the
  /// quality window.
  QList<QPair<quint64, quint64>> qualityHistory_;
  std::atomic<int> batchesInFlight_{0};
};

}  // namespace cairn
