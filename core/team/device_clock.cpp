#include "team/device_clock.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cairn {

void DeviceClock::observe(double device, double arrival) {
  if (!std::isfinite(device) || !std::isfinite(arrival)) return;
  ++observations_;
  const double residual = arrival - device;
  if (valid()) {
    // Reports of one tick carry older acquisition times (a scan's fragments go out over
    // later ticks), so only a clock far behind the newest time seen went back.
    const bool wentBack = device < lastDevice_ - options_.jumpSeconds;
    const bool jumped = std::abs(arrival - toLocal(device)) > options_.jumpSeconds;
    if (wentBack || jumped) {
      buckets_.clear();
      ++resets_;
    }
  }
  lastDevice_ = buckets_.empty() ? device : std::max(lastDevice_, device);
  const long index = static_cast<long>(std::floor(device / options_.bucketSeconds));
  if (buckets_.empty() || buckets_.back().index != index) {
    buckets_.push_back({index, device, residual});
  } else if (residual < buckets_.back().residual) {
    buckets_.back().device = device;
    buckets_.back().residual = residual;
  }
  const long keep = static_cast<long>(std::ceil(options_.windowSeconds / options_.bucketSeconds));
  while (buckets_.size() > 1 && buckets_.back().index - buckets_.front().index >= keep) buckets_.pop_front();
  fit();
}

// residual = offset + drift·device: the slope by least squares through the buckets' minima
// (with one bucket, zero), the line then lowered onto the lowest of them.
void DeviceClock::fit() {
  const std::size_t n = buckets_.size();
  if (n == 1) {
    offset_ = buckets_.front().residual;
    drift_ = 0.0;
    return;
  }
  double md = 0, mr = 0;
  for (const Bucket &b : buckets_) md += b.device, mr += b.residual;
  md /= double(n);
  mr /= double(n);
  double sdd = 0, sdr = 0;
  for (const Bucket &b : buckets_) {
    sdd += (b.device - md) * (b.device - md);
    sdr += (b.device - md) * (b.residual - mr);
  }
  drift_ = sdd > 0 ? sdr / sdd : 0.0;
  // The line through the centroid, lowered to touch the lowest minimum: every bucket's
  // fastest report then arrived at or after its device time mapped, never before.
  double lowest = std::numeric_limits<double>::infinity();
  for (const Bucket &b : buckets_) lowest = std::min(lowest, b.residual - (mr + drift_ * (b.device - md)));
  offset_ = mr - drift_ * md + lowest;
}

double DeviceClock::toLocal(double device) const {
  if (!valid() || !std::isfinite(device)) return std::numeric_limits<double>::quiet_NaN();
  return offset_ + (1.0 + drift_) * device;
}

}  // namespace cairn
