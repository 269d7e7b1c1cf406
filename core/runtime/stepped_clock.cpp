#include "runtime/stepped_clock.h"

#include "common/run_clock.h"
#include "sim_clock.h"

#include <QMetaObject>
#include <QSemaphore>

#include <algorithm>
#include <chrono>
#include <limits>

namespace cairn::runtime {

namespace {

/// The installed clock, for the run-clock source (a plain function pointer).
std::atomic<const sim_clock *> installedClock{nullptr};

std::int64_t installedClockMs() {
  const sim_clock *c = installedClock.load(std::memory_order_acquire);
  if (!c) return wallClockMs();  // uninstalled between the source's load and this call
  return sim_clock_origin_unix_ms(c) + sim_clock_now_ns(c) / 1000000;
}

double steadySeconds() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

constexpr std::int64_t kIdleStepNs = 10'000'000;  ///< with no robot running, time still moves in 10 ms steps

}  // namespace

SteppedClock::SteppedClock(SteppedClockOptions options, QObject *context, std::shared_ptr<const std::atomic<int>> slamBacklog)
    : options_(options), context_(context), slamBacklog_(std::move(slamBacklog)), clock_(std::make_unique<sim_clock>()) {
  clock_->shared = nullptr;
  clock_->slot = -1;
}

SteppedClock::~SteppedClock() {
  stop();
  if (!clock_->shared) return;
  const sim_clock *self = clock_.get();
  if (installedClock.compare_exchange_strong(self, nullptr)) installRunClock(nullptr);
  sim_clock_close(clock_.get());
}

bool SteppedClock::create(const QString &path, QString *error) {
  const sim_clock *none = nullptr;
  if (installedClock.load() != nullptr || runClockSimulated()) {
    *error = QStringLiteral("another simulated clock runs in this process");
    return false;
  }
  char why[512];
  if (sim_clock_create(clock_.get(), path.toLocal8Bit().constData(), wallClockMs(), why, sizeof why) != 0) {
    *error = QString::fromLocal8Bit(why);
    return false;
  }
  if (!installedClock.compare_exchange_strong(none, clock_.get())) {
    sim_clock_close(clock_.get());
    *error = QStringLiteral("another simulated clock runs in this process");
    return false;
  }
  installRunClock(&installedClockMs);
  path_ = path;
  return true;
}

void SteppedClock::start(int robots) {
  if (!clock_->shared || thread_.joinable()) return;
  stopping_ = false;
  thread_ = std::thread([this, robots] { run(robots); });
}

void SteppedClock::stop() {
  stopping_ = true;
  if (clock_->shared) sim_clock_stop(clock_.get());
  if (thread_.joinable()) thread_.join();
}

double SteppedClock::seconds() const { return clock_->shared ? sim_clock_now_ns(clock_.get()) * 1e-9 : 0.0; }

SteppedClockFigures SteppedClock::figures() const {
  SteppedClockFigures f;
  f.advances = advances_;
  f.slamWaits = slamWaits_;
  f.wallSeconds = wallSeconds_;
  f.simulatedSeconds = seconds();
  return f;
}

bool SteppedClock::fence() {
  auto done = std::make_shared<QSemaphore>(0);
  QMetaObject::invokeMethod(
      context_,
      [done, before = beforeAdvance_] {
        if (before) before();
        done->release();
      },
      Qt::QueuedConnection);
  while (!done->tryAcquire(1, 50))
    if (stopping_) return false;
  return true;
}

void SteppedClock::run(int robots) {
  const int slotCount = std::clamp(robots, 0, SIM_CLOCK_SLOTS);
  double wallStart = -1.0;
  std::int64_t simStart = 0;
  while (!stopping_) {
    const std::uint32_t seen = sim_clock_progress(clock_.get());
    const std::int64_t now = sim_clock_now_ns(clock_.get());
    // The earliest tick a robot has not run yet; none may be due at or before `now`.
    std::int64_t next = std::numeric_limits<std::int64_t>::max();
    bool waiting = false;
    for (int s = 0; s < slotCount && !waiting; ++s) {
      const std::uint32_t state = sim_clock_slot_state(clock_.get(), s);
      if (state == SIM_CLOCK_SLOT_ENDED) continue;
      const std::int64_t done = sim_clock_slot_done_ns(clock_.get(), s);
      if (state == SIM_CLOCK_SLOT_FREE || done <= now)
        waiting = true;
      else
        next = std::min(next, done);
    }
    if (waiting) {
      sim_clock_wait_progress(clock_.get(), seen, 50);
      continue;
    }
    if (next == std::numeric_limits<std::int64_t>::max()) next = now + kIdleStepNs;
    if (slamBacklog_ && slamBacklog_->load(std::memory_order_relaxed) > options_.slamBacklog) {
      ++slamWaits_;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    if (!fence()) break;
    if (wallStart < 0) {
      wallStart = steadySeconds();
      simStart = now;
    }
    if (options_.speed > 0) {
      const double due = wallStart + double(next - simStart) * 1e-9 / options_.speed;
      const double wait = due - steadySeconds();
      if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    }
    sim_clock_advance(clock_.get(), next);
    ++advances_;
    wallSeconds_ = steadySeconds() - wallStart;
  }
}

}  // namespace cairn::runtime
