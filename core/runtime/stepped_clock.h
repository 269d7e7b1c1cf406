#pragma once
// Simulated time for a faster-than-real-time run (`cairn run --speed X|max`): the clock file
// of firmware/host/sim_clock.h, made here and advanced by a thread of this object, and
// installed as the process's run clock (common/run_clock.h) so links, coordinator, tour
// controller and SLAM feed all stamp and schedule by it.
//
// Time moves on only when (1) every robot has run each of its ticks up to the current time,
// (2) the SLAM thread has at most `slamBacklog` calls waiting, (3) the console's thread has
// handled what was queued before (a fence through its event loop) and the links have read
// and stamped every byte the robots wrote (setBeforeAdvance), and (4) with a finite
// speed, the wall clock allows it. So every tick of every robot runs, and the console is
// never more than one robot tick behind the robots, whatever the machine's load: a run
// gives the same results in distribution at any speed, only the wall time differs.
// One clock per process at a time.

#include <QObject>
#include <QString>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <thread>

struct sim_clock;

namespace cairn::runtime {

struct SteppedClockOptions {
  double speed = 0.0;    ///< simulated seconds per wall second; 0: as fast as the machine allows
  int slamBacklog = 32;  ///< time waits while more calls than this wait for the SLAM thread
};

struct SteppedClockFigures {
  double simulatedSeconds = 0.0;  ///< the clock's time now
  double wallSeconds = 0.0;       ///< since the first advance
  long advances = 0;
  long slamWaits = 0;  ///< advances held back by the SLAM thread's backlog
};

class SteppedClock {
 public:
  /// `context` lives on the console's thread (its fence runs there); `slamBacklog` is read
  /// from the clock's thread (TeamRuntime::slamBacklog).
  SteppedClock(SteppedClockOptions options, QObject *context, std::shared_ptr<const std::atomic<int>> slamBacklog);
  ~SteppedClock();  ///< stops, uninstalls the run clock, removes nothing (the file's folder is the caller's)
  SteppedClock(const SteppedClock &) = delete;
  SteppedClock &operator=(const SteppedClock &) = delete;

  /// Creates the clock file at `path` with time 0 at the current wall time and installs it as
  /// the run clock. False with a message when the file cannot be made or another clock runs.
  bool create(const QString &path, QString *error);
  QString path() const { return path_; }
  /// Starts advancing once robots in slots 0..robots-1 have attached (a robot that ended is
  /// no longer waited for).
  void start(int robots);
  /// Stops advancing and tells the robots the run is over (they end their loops).
  void stop();
  /// Run on the console's thread in each fence, before time moves on: what must have taken
  /// in everything up to now (the links' drain: Link::drainNow). Set before start().
  void setBeforeAdvance(std::function<void()> call) { beforeAdvance_ = std::move(call); }

  double seconds() const;  ///< simulated time now
  SteppedClockFigures figures() const;

 private:
  void run(int robots);
  bool fence();  ///< true once the console's thread ran a call queued now; false when stopping

  SteppedClockOptions options_;
  QObject *context_;
  std::function<void()> beforeAdvance_;
  std::shared_ptr<const std::atomic<int>> slamBacklog_;
  std::unique_ptr<sim_clock> clock_;
  QString path_;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<long> advances_{0}, slamWaits_{0};
  std::atomic<double> wallSeconds_{0.0};
};

}  // namespace cairn::runtime
