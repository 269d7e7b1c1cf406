#pragma once
// Links: one interface over serial (Qt SerialPort), UDP and TCP. Each link runs a
// LinkWorker on its own QThread; the Link facade lives on the owner's thread and talks
// to the worker only through queued signals and invocations (no shared mutable state).

#include "protocol/packet_framer.h"
#include "links/usarsim_settings.h"

#include <QByteArray>
#include <QList>
#include <QMetaType>
#include <QObject>
#include <QString>
#include <QStringList>

#include <memory>
#include <optional>

class QThread;

namespace cairn {

enum class LinkKind { Serial, Udp, TcpClient, Replay, Usarsim };
enum class LinkState { Closed, Connecting, Up, Lost };
QString toString(LinkState state);
QString toString(LinkKind kind);

/// Everything a link needs to open; copied into the worker (immutable snapshot).
struct LinkSettings {
  LinkKind kind = LinkKind::Serial;
  QString name;        ///< shown to the user; unique per console
  QString serialPort;  ///< device path or port name, e.g. /dev/ttyUSB0
  qint32 baudRate = 57600;
  QString host = QStringLiteral("127.0.0.1");                    ///< UDP peer or TCP server
  quint16 port = 0;                                              ///< UDP peer port (0: answer whoever sent last) or TCP port
  quint16 localPort = 0;                                         ///< UDP port to listen on
  FramerOptions framing{true, false, false, frame::kConsoleId};  ///< the console takes reports
  int reconnectMinMs = 250;                                      ///< back-off after a failure doubles up to reconnectMaxMs
  int reconnectMaxMs = 4000;
  /// A byte stream quiet this long inside a frame abandons it and rescans after its
  /// header: a sender writes a frame's bytes back to back (USB-serial latency timers hold
  /// them ≤ 16 ms), so a longer gap means a stray header, whose claimed size would
  /// otherwise swallow the next commands. 40 ms keeps a Stop after one under 100 ms.
  int frameGapMs = 40;
  /// A live link hands its owner at most this many batches (one a read) not yet handled;
  /// past it a read's packets are dropped and counted (LinkStatistics::droppedPackets). At
  /// one batch a read this is seconds of a busy link: only a flood or a stuck owner gets there.
  int maxBatchesInFlight = 1024;
  /// Serial, UDP and TCP: only these robot IDs are taken (empty: any); frames from others
  /// are counted and dropped. UDP also: only datagrams from these addresses (empty: any).
  QList<uint8_t> acceptedRobots;
  QStringList acceptedAddresses;
  // Replay (replay_link_worker.h): a recorded session's raw packets sent again.
  QString replayDatabase;    ///< an SQLite file or a postgresql:// URI (StoreSettings::fromUri)
  qint64 replaySession = 0;  ///< 0: the newest session with raw packets
  double replaySpeed = 1.0;  ///< 1: real time, N: N times faster, 0: as fast as possible
  // USARSim (usarsim_link_worker.h): robots spawned on a Gamebots server at host:port.
  UsarsimSettings usarsim;

  /// "serial:/dev/ttyUSB0@57600", "udp:5600", "udp:5600>10.0.0.7:5601", "tcp:host:port",
  /// each with an optional "?robots=1,2,5-7" (and for UDP "&from=10.0.0.7,10.0.0.8"),
  /// "replay:DBFILE[#SESSION][@SPEED]" (SPEED: 1, 4x, 0.5, max),
  /// "usarsim:HOST:PORT?robots=ID@X,Y,YAW[;…][&class=…&wheelbase=…&wheelradius=…&maxrange=…]".
  static std::optional<LinkSettings> fromUri(const QString &uri, QString *error = nullptr);
  QString uri() const;
};

/// An accepted packet with when it arrived (ms since the epoch, the console's clock).
struct ReceivedPacket {
  Packet packet;
  qint64 receivedAtMs = 0;
};

struct LinkStatistics {
  quint64 bytesIn = 0;
  quint64 bytesOut = 0;
  quint64 packetsOut = 0;
  FramerStats framer;          ///< packets in, rejections by reason
  quint64 refusedPackets = 0;  ///< from a robot ID or an address the link does not accept
  /// Accepted, but dropped because the owner had not handled the batches before them yet
  /// (a flood faster than the coordinator's thread): the queue to the owner is bounded.
  quint64 droppedPackets = 0;
  double bytesInPerSecond = 0;
  double packetsInPerSecond = 0;
  /// Link quality: the share of frames accepted over the last kQualityWindowMs, 0–1. A
  /// window in which nothing was heard has none (0), as has a link that is not up; -1
  /// while the link is up and has heard nothing yet.
  double quality = -1;
  static constexpr int kQualityWindowMs = 2000;
  int reconnects = 0;
};

/// Where a replay link is in its session (positions in seconds from its first packet).
struct ReplayProgress {
  qint64 sessionId = 0;
  QString sessionName;
  double positionS = 0;  ///< time of the last packet sent
  double durationS = 0;
  double speed = 1.0;  ///< 0: as fast as possible
  quint64 packetsSent = 0;
  quint64 corruptRows = 0;  ///< rows skipped: not a whole frame, or no usable time
  bool paused = false;
  bool finished = false;  ///< the end of the session was reached
};

class LinkWorker;

/// Owner-side handle of one link. Thread affinity: the thread that created it.
class Link : public QObject {
  Q_OBJECT
 public:
  explicit Link(LinkSettings settings, QObject *parent = nullptr);
  ~Link() override;

  const LinkSettings &settings() const { return settings_; }
  LinkState state() const { return state_; }
  QString stateReason() const { return stateReason_; }
  const LinkStatistics &statistics() const { return stats_; }

  void start();  ///< opens, and keeps reopening with back-off after a failure
  void stop();
  /// Returns once the link's thread has read and stamped what its transport holds now
  /// (LinkWorker::drainNow); the packets follow as usual, queued.
  void drainNow();
  /// Queues a frame for sending; returns false (and sends nothing) when it does not fit.
  bool send(const Packet &packet);
  void sendRaw(const QByteArray &frameBytes);

  // Replay links only; other kinds ignore them.
  void setReplayPaused(bool paused);
  void seekReplay(double positionS);  ///< seconds from the session's first packet
  void setReplaySpeed(double speed);  ///< 0: as fast as possible
  const ReplayProgress &replayProgress() const { return replay_; }

 signals:
  void stateChanged(cairn::LinkState state, const QString &reason);
  void packetsReceived(const QList<cairn::ReceivedPacket> &packets);
  void frameRejected(const cairn::Rejection &rejection);
  void statisticsUpdated(const cairn::LinkStatistics &stats);
  void replayProgressed(const cairn::ReplayProgress &progress);

 private:
  LinkSettings settings_;
  LinkState state_ = LinkState::Closed;
  QString stateReason_;
  LinkStatistics stats_;
  ReplayProgress replay_;
  QThread *thread_ = nullptr;
  LinkWorker *worker_ = nullptr;
};

}  // namespace cairn

Q_DECLARE_METATYPE(cairn::LinkState)
Q_DECLARE_METATYPE(cairn::ReceivedPacket)
Q_DECLARE_METATYPE(cairn::Rejection)
Q_DECLARE_METATYPE(cairn::LinkStatistics)
Q_DECLARE_METATYPE(cairn::ReplayProgress)
