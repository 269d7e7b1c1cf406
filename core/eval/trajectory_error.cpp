#include "eval/trajectory_error.h"

#include "slam/angle.h"

#include <algorithm>
#include <cmath>

namespace cairn::eval {

std::optional<Eigen::Vector3d> truthAt(const std::vector<TruthSample> &truth, double t) {
  const auto it = std::lower_bound(truth.begin(), truth.end(), t, [](const TruthSample &s, double v) { return s.time < v; });
  if (it == truth.end() || it == truth.begin()) return std::nullopt;
  const TruthSample &b = *it, &a = *(it - 1);
  if (b.time - a.time > 1.0) return std::nullopt;
  const double u = (t - a.time) / std::max(b.time - a.time, 1e-9);
  const Eigen::Vector3d p = a.pose + u * (b.pose - a.pose);
  return Eigen::Vector3d(p.x(), p.y(), slam::normaliseAngle(a.pose.z() + u * slam::normaliseAngle(b.pose.z() - a.pose.z())));
}

std::optional<Eigen::Vector3d> nearestTruth(const std::vector<TruthSample> &truth, double t) {
  if (const auto p = truthAt(truth, t)) return p;
  if (truth.empty()) return std::nullopt;
  return std::min_element(truth.begin(), truth.end(),
                          [t](const TruthSample &a, const TruthSample &b) { return std::abs(a.time - t) < std::abs(b.time - t); })
      ->pose;
}

TrajectoryErrors errorsOf(const std::vector<TimedPose> &track, const std::vector<TruthSample> &truth) {
  std::vector<PoseSample> samples;
  for (const TimedPose &p : track)
    if (const auto t = truthAt(truth, p.time)) samples.push_back({p.time, p.pose, *t, p.covariance});
  return evaluateTrajectory(samples, 1.0);
}

double distanceDriven(const std::vector<TruthSample> &truth) {
  double d = 0.0;
  for (std::size_t k = 1; k < truth.size(); ++k) d += (truth[k].pose.head<2>() - truth[k - 1].pose.head<2>()).norm();
  return d;
}

}  // namespace cairn::eval
