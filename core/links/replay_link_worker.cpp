#include "links/replay_link_worker.h"

#include "store/store_settings.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cairn {

namespace {
constexpr int kChunkRows = 512;        // rows per database read
constexpr int kMaxBatchPackets = 256;  // packets per packetsReceived batch
// Batches the owner may have queued and not handled yet before the replay waits: at
// "as fast as possible" this is what keeps a whole session out of the event queue.
constexpr int kMaxBatchesInFlight = 4;
// A silence longer than this (session time) is skipped rather than waited out: a stray row
// years before the rest must not stall the replay.
constexpr double kMaxSilenceS = 60.0;
}  // namespace

ReplayLinkWorker::ReplayLinkWorker(LinkSettings settings)
    : LinkWorker(std::move(settings)), speed_(std::max(0.0, settings_.replaySpeed)), timer_(this) {
  timer_.setSingleShot(true);
  timer_.setTimerType(Qt::PreciseTimer);
  connect(&timer_, &QTimer::timeout, this, &ReplayLinkWorker::pump);
}

ReplayLinkWorker::~ReplayLinkWorker() = default;

bool ReplayLinkWorker::isWholeFrame(const QByteArray &frame) {
  if (frame.size() < static_cast<qsizetype>(frame::kOverheadBytes)) return false;
  // Structure only: which directions and destinations count is the link framer's call,
  // exactly as for live bytes.
  PacketFramer check(FramerOptions{true, true, false, frame::kConsoleId});
  int packets = 0;
  int rejections = 0;
  CallbackSink sink([&](const Packet &, uint64_t) { ++packets; }, [&](const Rejection &) { ++rejections; });
  check.feed(std::span(reinterpret_cast<const uint8_t *>(frame.constData()), static_cast<std::size_t>(frame.size())), sink);
  check.finish(sink);
  return packets == 1 && rejections == 0 && check.stats().garbageBytes == 0;
}

void ReplayLinkWorker::openTransport() {
  closeTransport();
  QString error;
  const auto store = StoreSettings::fromUri(settings_.replayDatabase, &error);
  if (!store) {
    failed(QStringLiteral("replay: %1").arg(error));
    return;
  }
  reader_ = std::make_unique<ReplayReader>(*store);
  if (error = reader_->open(settings_.replaySession); !error.isEmpty()) {
    reader_.reset();
    failed(QStringLiteral("replay: %1").arg(error));
    return;
  }
  const double start = resumeAtS_ >= 0 ? resumeAtS_ : 0.0;
  resumeAtS_ = -1;
  if (start == 0.0) packetsSent_ = corruptRows_ = 0;
  reader_->seek(reader_->session().firstS + start);
  exhausted_ = finished_ = false;
  anchorS_ = lastSentS_ = start;
  clock_.start();
  progressClock_.start();
  setUp();
  publishProgress(true);
  if (!paused_) schedule(0);
}

void ReplayLinkWorker::closeTransport() {
  timer_.stop();
  reader_.reset();
  buffer_.clear();
}

qint64 ReplayLinkWorker::writeTransport(const QByteArray &) { return -1; }  // nobody listens to a recording

void ReplayLinkWorker::lose(const QString &reason) {
  resumeAtS_ = lastSentS_;
  failed(reason);
}

bool ReplayLinkWorker::refill() {
  if (exhausted_ || !reader_) return true;
  std::vector<RecordedFrame> rows;
  if (const QString error = reader_->next(kChunkRows, &rows); !error.isEmpty()) {
    lose(QStringLiteral("replay: %1").arg(error));
    return false;
  }
  if (rows.empty()) exhausted_ = true;
  for (RecordedFrame &f : rows) buffer_.push_back(std::move(f));
  return true;
}

double ReplayLinkWorker::clockPosition() const {
  if (speed_ <= 0 || paused_ || !clock_.isValid()) return anchorS_;
  return anchorS_ + static_cast<double>(clock_.elapsed()) / 1000.0 * speed_;
}

void ReplayLinkWorker::schedule(int delayMs) { timer_.start(std::clamp(delayMs, 0, 1000)); }

void ReplayLinkWorker::pump() {
  if (!reader_ || paused_ || finished_) return;
  if (batchesInFlight() >= kMaxBatchesInFlight) {
    schedule(2);  // the owner is behind: let it catch up before sending more
    return;
  }
  const double first = reader_->session().firstS;
  const double now = speed_ > 0 ? clockPosition() : std::numeric_limits<double>::infinity();
  QList<TimedBytes> batch;
  while (batch.size() < kMaxBatchPackets) {
    if (buffer_.size() < kChunkRows / 4 && !exhausted_ && !refill()) return;
    if (buffer_.empty()) break;
    const RecordedFrame &f = buffer_.front();
    if (!f.timeOk || !isWholeFrame(f.frame)) {
      ++corruptRows_;
      buffer_.pop_front();
      continue;
    }
    const double at = f.timeS - first;
    if (at > now) break;
    batch.append(TimedBytes{f.frame, std::llround(f.timeS * 1000.0)});
    lastSentS_ = std::max(lastSentS_, at);
    ++packetsSent_;
    buffer_.pop_front();
  }
  if (!batch.isEmpty()) deliverTimed(batch);
  if (buffer_.empty() && exhausted_) {
    finished_ = true;
    anchorS_ = lastSentS_;
    publishProgress(true);
    ended(QStringLiteral("end of session %1 '%2': %3 packets replayed, %4 corrupt rows skipped")
              .arg(reader_->session().id)
              .arg(reader_->session().name)
              .arg(packetsSent_)
              .arg(corruptRows_));
    return;
  }
  publishProgress(false);
  if (speed_ <= 0 || batch.size() >= kMaxBatchPackets || buffer_.empty()) {
    schedule(0);
    return;
  }
  const RecordedFrame &next = buffer_.front();
  if (next.timeOk && next.timeS - first - lastSentS_ > kMaxSilenceS) {
    anchorS_ = next.timeS - first;  // on to the next packet now, the clock from there
    clock_.restart();
    schedule(0);
    return;
  }
  const double dueS = next.timeOk ? next.timeS - first - clockPosition() : 0.0;
  schedule(static_cast<int>(std::ceil(dueS / speed_ * 1000.0)));
}

void ReplayLinkWorker::publishProgress(bool force) {
  if (!force && progressClock_.isValid() && progressClock_.elapsed() < 200) return;
  progressClock_.restart();
  ReplayProgress p;
  if (reader_) {
    p.sessionId = reader_->session().id;
    p.sessionName = reader_->session().name;
    p.durationS = reader_->session().durationS();
  }
  p.positionS = lastSentS_;
  p.speed = speed_;
  p.packetsSent = packetsSent_;
  p.corruptRows = corruptRows_;
  p.paused = paused_;
  p.finished = finished_;
  emit replayProgressed(p);
}

void ReplayLinkWorker::setReplayPaused(bool paused) {
  if (paused == paused_) return;
  if (paused) {
    anchorS_ = lastSentS_;  // resume where the last packet left, not where the clock got to
    paused_ = true;
    timer_.stop();
  } else {
    paused_ = false;
    clock_.restart();
    if (reader_) schedule(0);
  }
  publishProgress(true);
}

void ReplayLinkWorker::seekReplay(double positionS) {
  if (!reader_) {
    resumeAtS_ = std::max(0.0, positionS);  // applied when the database opens
    return;
  }
  const double to = std::clamp(positionS, 0.0, reader_->session().durationS());
  timer_.stop();
  buffer_.clear();
  reader_->seek(reader_->session().firstS + to);
  exhausted_ = false;
  anchorS_ = lastSentS_ = to;
  clock_.restart();
  if (finished_) {
    finished_ = false;
    setUp();
  }
  publishProgress(true);
  if (!paused_) schedule(0);
}

void ReplayLinkWorker::setReplaySpeed(double speed) {
  anchorS_ = paused_ || speed_ <= 0 ? lastSentS_ : clockPosition();
  clock_.restart();
  speed_ = std::max(0.0, speed);
  publishProgress(true);
  if (reader_ && !paused_ && !finished_) schedule(0);
}

}  // namespace cairn
