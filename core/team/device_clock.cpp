#include "team/device_clock.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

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
  lastDelay_ = arrival - toLocal(device);
}

// residual = offset + drift·device: the line under every bucket's minimum that lies
// closest to them on average (Moon, Skelly and Towsley's linear-programming estimate of
// clock skew). Delays only add, so the line rests on the fastest reports, and a stretch of
// slow ones (a busy console, a queue filling) cannot tilt it as it tilts a least-squares
// fit. The optimum is the edge of the minima's lower convex hull above their mean device
// time. The drift's spread is the tilt that moves the line by the minima's typical (median)
// height above it across the window, over √n buckets: a rough, conservative figure (the
// tests find the drift well inside it), robust to the slow stretches the line ignores.
void DeviceClock::fit() {
  const std::size_t n = buckets_.size();
  driftSigma_ = std::numeric_limits<double>::infinity();
  if (n == 1) {
    offset_ = buckets_.front().residual;
    drift_ = 0.0;
    return;
  }
  std::vector<const Bucket *> hull;  // lower hull, by device time (the buckets are in order)
  for (const Bucket &b : buckets_) {
    while (hull.size() >= 2) {
      const Bucket &p = *hull[hull.size() - 2], &q = *hull.back();
      // q lies on or above the segment p–b: not on the lower hull.
      if ((q.residual - p.residual) * (b.device - p.device) >= (b.residual - p.residual) * (q.device - p.device))
        hull.pop_back();
      else
        break;
    }
    hull.push_back(&b);
  }
  double md = 0;
  for (const Bucket &b : buckets_) md += b.device;
  md /= double(n);
  std::size_t edge = 0;
  while (edge + 2 < hull.size() && hull[edge + 1]->device < md) ++edge;
  const Bucket &a = *hull[edge], &b = *hull[edge + 1];
  drift_ = b.device > a.device ? (b.residual - a.residual) / (b.device - a.device) : 0.0;
  offset_ = a.residual - drift_ * a.device;
  std::vector<double> above;
  above.reserve(n);
  for (const Bucket &k : buckets_) above.push_back(k.residual - (offset_ + drift_ * k.device));
  std::nth_element(above.begin(), above.begin() + long(n / 2), above.end());
  const double span = buckets_.back().device - buckets_.front().device;
  if (n > 2 && span > 0)  // at least the millisecond the clock is read in
    driftSigma_ = std::max(2.0 * above[n / 2], 1e-3) / span / std::sqrt(double(n));
}

double DeviceClock::toLocal(double device) const {
  if (!valid() || !std::isfinite(device)) return std::numeric_limits<double>::quiet_NaN();
  return offset_ + (1.0 + drift_) * device;
}

}  // namespace cairn
