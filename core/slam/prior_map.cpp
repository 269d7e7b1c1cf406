#include "slam/prior_map.h"

#include "slam/chi_square.h"
#include "slam/line_model.h"

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>

namespace cairn::slam {

PriorMap::PriorMap(std::vector<PriorLine> lines, PriorMapOptions options) : lines_(std::move(lines)), options_(options) {
  for (auto &l : lines_) l.line = LineModel::normalise(l.line);
}

PriorMap PriorMap::translated(const Eigen::Vector2d &shift) const {
  std::vector<PriorLine> moved = lines_;
  for (PriorLine &p : moved) {
    const Eigen::Vector2d n(std::cos(p.line.y()), std::sin(p.line.y()));
    p.line = LineModel::normalise(Eigen::Vector2d(p.line.x() + shift.dot(n), p.line.y()));
    p.segment.a += shift;
    p.segment.b += shift;
  }
  return PriorMap(std::move(moved), options_);
}

int PriorMap::associate(const Eigen::Vector3d &pose, const Eigen::Matrix3d &poseCovariance, const LineObservation &observation,
                        double *mahalanobis2) const {
  const double gate = chiSquareQuantile(2, options_.gateProbability);
  const Eigen::Matrix2d mapNoise =
      Eigen::Vector2d(options_.mapRhoSigma * options_.mapRhoSigma, options_.mapAlphaSigma * options_.mapAlphaSigma).asDiagonal();
  const LineSegment seen = observation.segment.transformed(pose);
  const bool hasExtent = seen.length() > 0.0;
  int best = -1;
  double bestD2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    const PriorLine &p = lines_[i];
    const LineModel::Prediction pred = LineModel::predict(pose, p.line);
    const Eigen::Vector2d nu = LineModel::residual(observation.z, pred.z);
    // The map's error seen from the robot: Hf Σ_map Hfᵀ.
    const Eigen::Matrix2d S =
        pred.Hr * poseCovariance * pred.Hr.transpose() + observation.noise + pred.Hf * mapNoise * pred.Hf.transpose();
    const Eigen::LLT<Eigen::Matrix2d> llt(S);
    if (llt.info() != Eigen::Success) continue;
    const double d2 = nu.dot(llt.solve(nu));
    if (!(d2 <= gate) || d2 >= bestD2) continue;
    if (hasExtent && p.segment.length() > 0.0 &&
        !p.segment.overlaps(seen.projectedOnto(p.line(0), p.line(1)), options_.overlapTolerance))
      continue;
    best = static_cast<int>(i);
    bestD2 = d2;
  }
  if (mahalanobis2) *mahalanobis2 = bestD2;
  return best;
}

PriorMapOutcome PriorMap::localize(EkfSlam &slam, int robotId, const std::vector<LineObservation> &observations) const {
  PriorMapOutcome out;
  if (!slam.hasRobot(robotId)) {
    out.error = "prior map: unknown robot " + std::to_string(robotId);
    return out;
  }
  const Eigen::Vector3d pose = slam.robotPose(robotId);
  const Eigen::Matrix3d P = slam.robotCovariance(robotId);
  const int offset = slam.robotOffset(robotId);
  const Eigen::Matrix2d mapNoise =
      Eigen::Vector2d(options_.mapRhoSigma * options_.mapRhoSigma, options_.mapAlphaSigma * options_.mapAlphaSigma).asDiagonal();
  std::vector<LinearisedObservation> stack;
  stack.reserve(observations.size());
  for (const LineObservation &obs : observations) {
    const int i = associate(pose, P, obs);
    if (i < 0) {
      ++out.unmatched;
      continue;
    }
    const LineModel::Prediction pred = LineModel::predict(pose, lines_[static_cast<std::size_t>(i)].line);
    LinearisedObservation L;
    L.innovation = LineModel::residual(obs.z, pred.z);
    L.noise = obs.noise + pred.Hf * mapNoise * pred.Hf.transpose();
    L.blocks[0].offset = offset;
    L.blocks[0].H = pred.Hr;
    L.blockCount = 1;
    stack.push_back(std::move(L));
  }
  out.matched = static_cast<int>(stack.size());
  if (stack.empty()) return out;
  const UpdateResult r = slam.applyLinearised(stack);
  out.updated = r.ok;
  if (!r.ok) out.error = "prior map: " + r.error;
  return out;
}

}  // namespace cairn::slam
