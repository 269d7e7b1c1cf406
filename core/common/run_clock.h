#pragma once
// The time the runtime stamps reports and schedules by: Unix milliseconds of the wall
// clock, or of a simulated clock installed for the length of a faster-than-real-time run
// (runtime::SteppedClock, `cairn run --speed`). One function, so links, the coordinator,
// the tour controller and the SLAM feed never disagree about what "now" is.

#include <atomic>
#include <chrono>
#include <cstdint>

namespace cairn {

using RunClockSource = std::int64_t (*)();

namespace detail {
inline std::atomic<RunClockSource> &runClockSource() {
  static std::atomic<RunClockSource> source{nullptr};
  return source;
}
}  // namespace detail

inline std::int64_t wallClockMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// Now in Unix milliseconds: the installed clock's, else the wall clock's.
inline std::int64_t runClockMs() {
  const RunClockSource source = detail::runClockSource().load(std::memory_order_acquire);
  return source ? source() : wallClockMs();
}

/// Makes `source` the run's clock (nullptr: the wall clock again).
inline void installRunClock(RunClockSource source) { detail::runClockSource().store(source, std::memory_order_release); }

/// True while a simulated clock is installed.
inline bool runClockSimulated() { return detail::runClockSource().load(std::memory_order_acquire) != nullptr; }

}  // namespace cairn
