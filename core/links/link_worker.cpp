#include "links/link_worker.h"

#include "common/run_clock.h"
#include "links/replay_link_worker.h"
#include "links/usarsim_link_worker.h"
#include "links/serial_link_worker.h"
#include "links/tcp_link_worker.h"
#include "links/udp_link_worker.h"

namespace cairn {

namespace {
constexpr int kStatisticsIntervalMs = 1000;

// Collects one read's packets so the owner gets one queued signal per read, not per packet.
class BatchSink final : public FrameSink {
 public:
  void onPacket(const Packet &p, uint64_t) override { batch.append(ReceivedPacket{p, now}); }
  void onRejection(const Rejection &r) override { rejections.append(r); }
  QList<ReceivedPacket> batch;
  QList<Rejection> rejections;
  qint64 now = runClockMs();
};
}  // namespace

LinkWorker::LinkWorker(LinkSettings settings)
    : settings_(std::move(settings)),
      framer_(settings_.framing),
      backoffMs_(settings_.reconnectMinMs),
      reconnectTimer_(this),
      statsTimer_(this),
      frameGapTimer_(this) {
  reconnectTimer_.setSingleShot(true);
  connect(&reconnectTimer_, &QTimer::timeout, this, [this] {
    if (!running_) return;
    setState(LinkState::Connecting, QStringLiteral("opening %1").arg(settings_.uri()));
    openTransport();
  });
  frameGapTimer_.setSingleShot(true);
  frameGapTimer_.setTimerType(Qt::PreciseTimer);
  connect(&frameGapTimer_, &QTimer::timeout, this, &LinkWorker::resynchronise);
  statsTimer_.setInterval(kStatisticsIntervalMs);
  connect(&statsTimer_, &QTimer::timeout, this, &LinkWorker::publishStatistics);
}

LinkWorker *LinkWorker::create(const LinkSettings &settings) {
  switch (settings.kind) {
    case LinkKind::Serial: return new SerialLinkWorker(settings);
    case LinkKind::Udp: return new UdpLinkWorker(settings);
    case LinkKind::TcpClient: return new TcpLinkWorker(settings);
    case LinkKind::Replay: return new ReplayLinkWorker(settings);
    case LinkKind::Usarsim: return new UsarsimLinkWorker(settings);
  }
  return nullptr;
}

void LinkWorker::start() {
  if (running_) return;
  running_ = true;
  backoffMs_ = settings_.reconnectMinMs;
  rateClock_.start();
  qualityHistory_ = {{framer_.stats().packets, framer_.stats().rejectedFrames()}};  // the window starts here
  statsTimer_.start();
  setState(LinkState::Connecting, QStringLiteral("opening %1").arg(settings_.uri()));
  openTransport();
}

void LinkWorker::stop() {
  running_ = false;
  reconnectTimer_.stop();
  statsTimer_.stop();
  closeTransport();
  framer_.reset();
  setState(LinkState::Closed, QStringLiteral("stopped"));
  publishStatistics();
}

void LinkWorker::write(const QByteArray &bytes) {
  if (state_ != LinkState::Up) return;  // a command to a lost link is dropped, not queued for later
  const qint64 n = writeTransport(bytes);
  if (n < 0) return;
  stats_.bytesOut += static_cast<quint64>(n);
  ++stats_.packetsOut;
}

void LinkWorker::setUp() {
  backoffMs_ = settings_.reconnectMinMs;
  setState(LinkState::Up, QStringLiteral("connected to %1").arg(settings_.uri()));
}

void LinkWorker::failed(const QString &reason) {
  closeTransport();
  framer_.reset();  // a half frame from before the loss must not join bytes after it
  if (!running_) return;
  setState(LinkState::Lost, reason);
  ++stats_.reconnects;
  reconnectTimer_.start(backoffMs_);
  backoffMs_ = std::min(backoffMs_ * 2, settings_.reconnectMaxMs);
}

template <class Sink>
QList<uint8_t> LinkWorker::publish(const Sink &sink) {
  ratePackets_ += static_cast<quint64>(sink.batch.size());
  if (!sink.batch.isEmpty() && settings_.kind != LinkKind::Replay && batchesInFlight() >= settings_.maxBatchesInFlight) {
    stats_.droppedPackets += static_cast<quint64>(sink.batch.size());  // a replay waits instead (replay_link_worker)
  } else if (!sink.batch.isEmpty()) {
    batchesInFlight_.fetch_add(1, std::memory_order_relaxed);
    emit packetsReceived(sink.batch);
  }
  for (const auto &r : sink.rejections)
    if (r.reason != RejectReason::Garbage) emit frameRejected(r);
  QList<uint8_t> sources;
  for (const auto &rp : sink.batch)
    if (!sources.contains(rp.packet.src)) sources.append(rp.packet.src);
  return sources;
}

QList<uint8_t> LinkWorker::deliver(const char *data, qint64 n, Boundary boundary) {
  if (n <= 0) return {};
  BatchSink sink;
  framer_.feed(std::span(reinterpret_cast<const uint8_t *>(data), static_cast<std::size_t>(n)), sink);
  if (boundary == Boundary::Datagram) framer_.finish(sink);
  rateBytes_ += static_cast<quint64>(n);
  if (!settings_.acceptedRobots.isEmpty())
    stats_.refusedPackets += static_cast<quint64>(
        sink.batch.removeIf([this](const ReceivedPacket &rp) { return !settings_.acceptedRobots.contains(rp.packet.src); }));
  // Restarted by every read: only a gap inside a frame abandons it.
  if (framer_.bufferedBytes() > 0)
    frameGapTimer_.start(settings_.frameGapMs);
  else
    frameGapTimer_.stop();
  return publish(sink);
}

void LinkWorker::resynchronise() {
  if (framer_.bufferedBytes() == 0) return;
  const uint64_t before = framer_.stats().bytes;
  drainTransport();
  if (framer_.stats().bytes != before) return;  // more came: deliver() restarted the gap timer if it is still needed
  BatchSink sink;
  framer_.finish(sink);
  publish(sink);
}

void LinkWorker::deliverTimed(const QList<TimedBytes> &chunks) {
  BatchSink sink;
  for (const TimedBytes &c : chunks) {
    sink.now = c.atMs;
    framer_.feed(std::span(reinterpret_cast<const uint8_t *>(c.bytes.constData()), static_cast<std::size_t>(c.bytes.size())),
                 sink);
    rateBytes_ += static_cast<quint64>(c.bytes.size());
  }
  publish(sink);
}

void LinkWorker::ended(const QString &reason) {
  framer_.reset();
  setState(LinkState::Closed, reason);
  publishStatistics();
}

void LinkWorker::setState(LinkState state, const QString &reason) {
  if (state == state_ && state != LinkState::Lost) return;
  state_ = state;
  emit stateChanged(state, reason);
}

void LinkWorker::publishStatistics() {
  const double seconds = std::max(0.001, rateClock_.restart() / 1000.0);
  stats_.framer = framer_.stats();
  stats_.bytesIn = framer_.stats().bytes;
  stats_.bytesInPerSecond = static_cast<double>(rateBytes_) / seconds;
  stats_.packetsInPerSecond = static_cast<double>(ratePackets_) / seconds;
  rateBytes_ = ratePackets_ = 0;
  // Quality over the window: accepted / (accepted + rejected) among the frames of the last
  // ticks; none heard in it is no quality at all, not the share the last frames had.
  const QPair<quint64, quint64> count{stats_.framer.packets, stats_.framer.rejectedFrames()};
  qualityHistory_.append(count);
  while (qualityHistory_.size() > LinkStatistics::kQualityWindowMs / kStatisticsIntervalMs + 1) qualityHistory_.removeFirst();
  const quint64 ok = count.first - qualityHistory_.first().first, bad = count.second - qualityHistory_.first().second;
  if (state_ != LinkState::Up)
    stats_.quality = 0;
  else if (ok + bad > 0)
    stats_.quality = double(ok) / double(ok + bad);
  else
    stats_.quality = count.first + count.second > 0 ? 0.0 : -1.0;
  emit statisticsUpdated(stats_);
}

}  // namespace cairn
