#include "slam/ekf_slam.h"

#include "slam/angle.h"
#include "slam/chi_square.h"
#include "slam/internal/ambiguity.h"
#include "slam/internal/feature_traits.h"
#include "slam/internal/gating.h"
#include "slam/internal/jcbb_association.h"
#include "slam/internal/known_ids_association.h"
#include "slam/internal/lost_robot_recovery.h"
#include "slam/internal/nearest_neighbour_association.h"
#include "slam/plane_boundary.h"
#include "slam/plane_model.h"
#include "slam/robot_range_bearing_model.h"
#include "slam/robot_relative_pose_model.h"

#include <algorithm>
#include <cmath>

namespace cairn::slam {

using internal::InverseResult;
using internal::mahalanobis2;
using internal::threadSeconds;

EkfSlam::EkfSlam(EkfSlamOptions options) : options_(options), motion_(options.motion) {
  if (options_.reserveState > 0) state_.reserve(options_.reserveState);
}

EkfSlam::RobotRecord *EkfSlam::findRobot(int robotId) {
  for (auto &r : robots_)
    if (r.id == robotId) return &r;
  return nullptr;
}

const EkfSlam::RobotRecord *EkfSlam::findRobot(int robotId) const {
  for (const auto &r : robots_)
    if (r.id == robotId) return &r;
  return nullptr;
}

std::optional<std::string> EkfSlam::addRobot(int robotId, const Eigen::Vector3d &pose, const Eigen::Matrix3d &covariance,
                                             double time) {
  if (findRobot(robotId)) return "robot " + std::to_string(robotId) + " is already in the filter";
  if (!pose.allFinite() || !covariance.allFinite()) return "initial pose of robot " + std::to_string(robotId) + " is not finite";
  Eigen::Vector3d p = pose;
  p(2) = normaliseAngle(p(2));
  RobotRecord r;
  r.id = robotId;
  r.offset = state_.appendUncorrelated(p, covariance);
  r.lastAccepted = time;
  robots_.push_back(r);
  map_.rebuildAngleIndices();
  return std::nullopt;
}

bool EkfSlam::hasRobot(int robotId) const { return findRobot(robotId) != nullptr; }

int EkfSlam::robotOffset(int robotId) const {
  const auto *r = findRobot(robotId);
  return r ? r->offset : -1;
}

Eigen::Vector3d EkfSlam::robotPose(int robotId) const {
  const auto *r = findRobot(robotId);
  return r ? Eigen::Vector3d(state_.mean().segment<3>(r->offset)) : Eigen::Vector3d::Zero();
}

Eigen::Matrix3d EkfSlam::robotCovariance(int robotId) const {
  const auto *r = findRobot(robotId);
  return r ? Eigen::Matrix3d(state_.covarianceBlock(r->offset, 3, r->offset, 3)) : Eigen::Matrix3d::Zero();
}

std::optional<std::string> EkfSlam::predict(int robotId, const OdometryIncrement &u, double) {
  auto *r = findRobot(robotId);
  if (!r) {
    reject("odometry of an unknown robot");
    return "unknown robot " + std::to_string(robotId);
  }
  if (!std::isfinite(u.distance) || !std::isfinite(u.heading) || !std::isfinite(u.duration)) {
    reject("odometry not finite");
    return "odometry increment is not finite";
  }
  const Eigen::Vector3d pose = state_.mean().segment<3>(r->offset);
  const auto J = DifferentialDriveModel::jacobians(pose, u);
  const Eigen::Matrix3d Q = motion_.poseNoise(pose, u);
  state_.transformBlock(r->offset, J.Fx, Q);
  state_.mean().segment<3>(r->offset) = DifferentialDriveModel::predict(pose, u);
  ++stats_.predictions;
  return std::nullopt;
}

std::optional<std::string> EkfSlam::predictBody(int robotId, const BodyMotionIncrement &u, double) {
  auto *r = findRobot(robotId);
  if (!r) {
    reject("odometry of an unknown robot");
    return "unknown robot " + std::to_string(robotId);
  }
  if (!u.delta.allFinite() || !u.covariance.allFinite() || !std::isfinite(u.duration)) {
    reject("odometry not finite");
    return "body motion increment is not finite";
  }
  const Eigen::Vector3d pose = state_.mean().segment<3>(r->offset);
  state_.transformBlock(r->offset, BodyMotionModel::jacobians(pose, u).Fx, BodyMotionModel::poseNoise(pose, u));
  state_.mean().segment<3>(r->offset) = BodyMotionModel::predict(pose, u);
  ++stats_.predictions;
  return std::nullopt;
}

void EkfSlam::reject(const std::string &reason, int count) { stats_.rejected[reason] += count; }

UpdateResult EkfSlam::applyLinearised(const std::vector<LinearisedObservation> &observations) {
  if (observations.empty()) return {true, {}, 0.0, 0.0};
  std::vector<int> touched;
  for (const auto &o : observations)
    for (int b = 0; b < o.blockCount; ++b) touched.push_back(o.blocks[static_cast<size_t>(b)].offset);
  return map_.update(observations, touched);
}

int EkfSlam::addFeature(FeatureKind kind, const Eigen::VectorXd &params, const Eigen::MatrixXd &covariance, int signature,
                        const LineSegment &segment) {
  return map_.addFeature(kind, params, covariance, signature, segment);
}

int EkfSlam::mergeDuplicates() { return map_.mergeDuplicates(); }

int EkfSlam::featureCount(FeatureKind kind) const { return map_.count(kind); }

// ---- observe{Points,Lines,Planes}: one scan of one kind, in steps ----

template <class Traits>
ObservationOutcome EkfSlam::observeFeatures(int robotId, double time, const std::vector<typename Traits::Observation> &all,
                                            const Traits &traits) {
  ObservationOutcome outcome;
  const double tStart = threadSeconds();
  RobotRecord *robot = findRobot(robotId);
  if (!robot) {
    reject("observation by an unknown robot", static_cast<int>(all.size()));
    outcome.rejected = static_cast<int>(all.size());
    return outcome;
  }
  const std::vector<typename Traits::Observation> obs = validObservations<Traits>(all, outcome);
  if (obs.empty()) return outcome;

  const auto &ao = options_.association;
  const int zdim = static_cast<int>(obs.front().z.size());
  const internal::Gates gates{chiSquareQuantile(zdim, ao.gateProbability), chiSquareQuantile(zdim, ao.newFeatureProbability)};
  map_.dropStaleTentatives(time);

  internal::ScanAssociation scan;
  associate(*robot, time, obs, traits, gates, scan, outcome);
  updateMatched(*robot, time, obs, traits, scan, outcome, tStart);
  handleUnmatched(*robot, time, obs, traits, gates, scan, outcome);
  map_.eraseConsumedTentatives();
  stats_.observeSeconds += threadSeconds() - tStart;
  ++stats_.observeCalls;
  return outcome;
}

template <class Traits>
std::vector<typename Traits::Observation> EkfSlam::validObservations(const std::vector<typename Traits::Observation> &all,
                                                                     ObservationOutcome &outcome) {
  std::vector<typename Traits::Observation> obs;
  obs.reserve(all.size());
  for (const auto &o : all) {
    if (Traits::valid(o))
      obs.push_back(o);
    else {
      reject("measurement not finite or negative range");
      ++outcome.rejected;
    }
  }
  return obs;
}

// Candidates, choice and, when every measurement near a feature failed, the lost-robot
// policy: a lost robot's pose is widened and the scan associated once more.
template <class Traits>
void EkfSlam::associate(RobotRecord &robot, double time, const std::vector<typename Traits::Observation> &obs,
                        const Traits &traits, const internal::Gates &gates, internal::ScanAssociation &scan,
                        ObservationOutcome &outcome) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    searchCandidates(robot, obs, traits, gates, scan);
    scan.sortCandidates();
    chooseAssociation(scan);
    if (!internal::countTowardsLost(robot, scan, time, attempt, options_.recovery)) break;
    internal::widenPose(state_, robot, options_.recovery);
    ++stats_.recoveries;
    outcome.recovered = true;
  }
}

template <class Traits>
void EkfSlam::searchCandidates(const RobotRecord &robot, const std::vector<typename Traits::Observation> &obs,
                               const Traits &traits, const internal::Gates &gates, internal::ScanAssociation &scan) {
  const bool known = options_.association.method == AssociationMethod::KnownIds;
  const Eigen::Vector3d pose = state_.mean().segment<3>(robot.offset);
  scan.resetCandidates(obs.size());
  if (!known) map_.refreshIndex(Traits::kind);
  const internal::SearchContext ctx{state_, stats_, options_.association, gates.gate, known && !options_.gateKnownIds};
  if (known)
    internal::searchKnownIds(ctx, map_, traits, obs, pose, robot.offset, scan);
  else
    internal::searchFeatureIndex(ctx, map_, traits, obs, pose, robot.offset, gates.newGate, scan);
}

void EkfSlam::chooseAssociation(internal::ScanAssociation &scan) {
  const auto &ao = options_.association;
  const bool known = ao.method == AssociationMethod::KnownIds;
  const size_t M = scan.size();
  scan.ambiguous.assign(M, false);
  if (!known && ao.ambiguityMargin > 0.0) internal::dropAmbiguous(map_, ao, scan);
  scan.choice.assign(M, -1);
  scan.inconsistent.assign(M, false);
  if (ao.method == AssociationMethod::Jcbb && static_cast<int>(M) <= ao.jcbbMaxMeasurements)
    scan.choice = internal::chooseJointlyCompatible(state_, scan.candidates, ao.gateProbability);
  else
    scan.choice = internal::chooseNearestNeighbours(scan.candidates);
  if (!known && ao.jointConsistency) internal::dropJointlyInconsistent(state_, ao.gateProbability, scan, stats_);
}

// Update with every accepted pairing in one pass over P.
template <class Traits>
void EkfSlam::updateMatched(RobotRecord &robot, double time, const std::vector<typename Traits::Observation> &obs,
                            const Traits &traits, const internal::ScanAssociation &scan, ObservationOutcome &outcome,
                            double tStart) {
  std::vector<LinearisedObservation> stack;
  std::vector<int> matchedIds;
  std::vector<size_t> matchedObs;
  std::vector<int> touched = {robot.offset};
  for (size_t i = 0; i < scan.size(); ++i) {
    if (scan.choice[i] < 0) continue;
    const auto &c = scan.candidates[i][static_cast<size_t>(scan.choice[i])];
    stack.push_back(c.obs);
    matchedIds.push_back(c.featureId);
    matchedObs.push_back(i);
    touched.push_back(c.obs.blocks[1].offset);
  }
  const double tAssociated = threadSeconds();
  stats_.associationSeconds += tAssociated - tStart;
  if (stack.empty()) return;
  const UpdateResult result = map_.update(stack, touched);
  stats_.updateSeconds += threadSeconds() - tAssociated;
  if (!result.ok) {
    outcome.updateFailed = true;
    reject("update refused: " + result.error, static_cast<int>(stack.size()));
    outcome.rejected += static_cast<int>(stack.size());
    return;
  }
  outcome.matched = static_cast<int>(stack.size());
  stats_.measurementsUsed += outcome.matched;
  robot.rejectedInARow = 0;
  robot.lastAccepted = time;
  mergeMatchedExtents(robot, obs, traits, matchedIds, matchedObs);
}

template <class Traits>
void EkfSlam::mergeMatchedExtents(const RobotRecord &robot, const std::vector<typename Traits::Observation> &obs,
                                  const Traits &traits, const std::vector<int> &matchedIds,
                                  const std::vector<size_t> &matchedObs) {
  const Eigen::Vector3d pose = state_.mean().segment<3>(robot.offset);
  for (size_t k = 0; k < matchedIds.size(); ++k) {
    auto &f = map_.byId(matchedIds[k]);
    ++f.observations;
    if (Traits::kind == FeatureKind::Line) {
      const Eigen::VectorXd params = state_.mean().segment(f.offset, Traits::dim);
      f.segment = LineSegment::merged(f.segment, Traits::globalSegment(obs[matchedObs[k]], pose, params), params(0), params(1));
    }
    if constexpr (Traits::kind == FeatureKind::Plane) {
      const Eigen::Vector3d params = state_.mean().segment<3>(f.offset);
      f.boundary = mergedBoundary(f.boundary, traits.globalBoundary(obs[matchedObs[k]], pose), params);
    }
  }
}

// Unmatched measurements: new features, tentative ones, or rejections.
template <class Traits>
void EkfSlam::handleUnmatched(RobotRecord &robot, double time, const std::vector<typename Traits::Observation> &obs,
                              const Traits &traits, const internal::Gates &gates, const internal::ScanAssociation &scan,
                              ObservationOutcome &outcome) {
  const bool known = options_.association.method == AssociationMethod::KnownIds;
  std::vector<int> touchedTentatives;
  for (size_t i = 0; i < scan.size(); ++i) {
    if (scan.choice[i] >= 0) continue;
    if (known)
      augmentOrRejectKnown(robot, obs[i], traits, scan.unseenSignature[i], outcome);
    else if (mayBeNewFeature(i, gates, scan, outcome))
      sightTentative(robot, time, obs[i], traits, touchedTentatives, outcome);
  }
}

template <class Traits>
void EkfSlam::augmentOrRejectKnown(const RobotRecord &robot, const typename Traits::Observation &o, const Traits &traits,
                                   bool unseenSignature, ObservationOutcome &outcome) {
  if (unseenSignature && Traits::signature(o) >= 0) {
    map_.augment(robot, o, traits);
    ++outcome.augmented;
  } else {
    reject(Traits::signature(o) < 0 ? "missing signature" : "outside the gate");
    ++outcome.rejected;
  }
}

bool EkfSlam::mayBeNewFeature(size_t i, const internal::Gates &gates, const internal::ScanAssociation &scan,
                              ObservationOutcome &outcome) {
  if (scan.inconsistent[i]) {
    ++outcome.rejected;  // counted when dropped; it matched something, so it is no new feature
    return false;
  }
  if (scan.ambiguous[i]) {
    reject("fits features apart equally well");
    ++outcome.rejected;
    return false;
  }
  if (scan.minD2[i] < gates.newGate) {
    reject(scan.minD2[i] < gates.gate ? "lost to a better pairing" : "ambiguous");
    ++outcome.rejected;
    return false;
  }
  return true;
}

// A measurement beyond every feature: a sighting of a tentative feature (a new one when none
// is near), which joins the map at the validation count unless the robot is suspect.
template <class Traits>
void EkfSlam::sightTentative(const RobotRecord &robot, double time, const typename Traits::Observation &o, const Traits &traits,
                             std::vector<int> &touchedTentatives, ObservationOutcome &outcome) {
  auto &tentatives = map_.tentatives();
  const Eigen::Vector3d pose = state_.mean().segment<3>(robot.offset);
  const InverseResult g = traits.inverse(pose, o);
  const LineSegment seg = Traits::globalSegment(o, pose, g.feature);
  const std::vector<Eigen::Vector3d> boundary = traits.globalBoundary(o, pose);
  int best = nearestTentative<Traits>(g, seg, boundary, touchedTentatives);
  if (best < 0) {
    TentativeFeature tf;
    tf.kind = Traits::kind;
    tf.params = g.feature;
    tf.observations = 1;
    tf.lastSeen = time;
    tf.segment = seg;
    tf.boundary = boundary;
    tentatives.push_back(tf);
    best = static_cast<int>(tentatives.size() - 1);
  } else {
    auto &tf = tentatives[static_cast<size_t>(best)];
    ++tf.observations;
    tf.lastSeen = time;
    // Follow the latest sighting, so the robot's drift during validation does not add up.
    tf.params = g.feature;
    if (Traits::kind == FeatureKind::Line) tf.segment = LineSegment::merged(tf.segment, seg, g.feature(0), g.feature(1));
    if (Traits::kind == FeatureKind::Plane) tf.boundary = mergedBoundary(tf.boundary, boundary, g.feature);
  }
  touchedTentatives.push_back(best);
  ++outcome.tentative;
  if (tentatives[static_cast<size_t>(best)].observations >= options_.association.validationObservations &&
      !internal::robotIsSuspect(robot, options_.recovery))
    promoteTentative(robot, o, traits, best, outcome);
}

// The tentative feature of this kind (not yet sighted in this scan) closest to the sighting,
// within tentativeMatchDistance; −1 when none.
template <class Traits>
int EkfSlam::nearestTentative(const InverseResult &g, const LineSegment &seg, const std::vector<Eigen::Vector3d> &boundary,
                              const std::vector<int> &touchedTentatives) const {
  const auto &ao = options_.association;
  const auto &tentatives = map_.tentatives();
  double e[4] = {0, 0, 0, 0};
  Traits::embed(g.feature, e);
  int best = -1;
  double bestDist = ao.tentativeMatchDistance;
  for (size_t t = 0; t < tentatives.size(); ++t) {
    const auto &tf = tentatives[t];
    if (tf.kind != Traits::kind ||
        std::find(touchedTentatives.begin(), touchedTentatives.end(), static_cast<int>(t)) != touchedTentatives.end())
      continue;
    double d = 0.0;
    if constexpr (Traits::kind == FeatureKind::Line) {
      // Origin-free test: distance of the new segment's end points from the tentative
      // line, and the angle between them. A difference in global ρ would carry the
      // lever arm of the α error (σ_ρ ≈ |foot point − segment| σ_α), so far from the
      // origin the same wall seen twice failed a ρ test and never got validated.
      if (!seg.overlaps(tf.segment.projectedOnto(g.feature(0), g.feature(1)), ao.segmentOverlapTolerance)) continue;
      const double ta = tf.params(1);
      const Eigen::Vector2d n(std::cos(ta), std::sin(ta));
      const double da = std::abs(normaliseAngle(g.feature(1) - ta));
      if (da > ao.tentativeLineAngle) continue;
      d = std::max(std::abs(n.dot(seg.a) - tf.params(0)), std::abs(n.dot(seg.b) - tf.params(0)));
    } else {
      if (Traits::kind == FeatureKind::Plane && !boundariesOverlap(tf.boundary, boundary, g.feature, ao.segmentOverlapTolerance))
        continue;
      double et[4] = {0, 0, 0, 0};
      Traits::embed(tf.params, et);
      for (int k = 0; k < 4; ++k) d += (et[k] - e[k]) * (et[k] - e[k]);
      d = std::sqrt(d);
    }
    if (d < bestDist) {
      bestDist = d;
      best = static_cast<int>(t);
    }
  }
  return best;
}

template <class Traits>
void EkfSlam::promoteTentative(const RobotRecord &robot, const typename Traits::Observation &o, const Traits &traits,
                               int tentative, ObservationOutcome &outcome) {
  auto &tf = map_.tentatives()[static_cast<size_t>(tentative)];
  const LineSegment extent = tf.segment;
  const std::vector<Eigen::Vector3d> area = tf.boundary;
  const int id = map_.augment(robot, o, traits);
  if (Traits::kind == FeatureKind::Line) {
    auto &f = map_.byId(id);
    const Eigen::VectorXd params = state_.mean().segment(f.offset, Traits::dim);
    f.segment = LineSegment::merged(f.segment, extent, params(0), params(1));
  }
  if (Traits::kind == FeatureKind::Plane) {
    auto &f = map_.byId(id);
    f.boundary = mergedBoundary(f.boundary, area, state_.mean().segment<3>(f.offset));
  }
  tf.observations = -1;  // consumed
  ++outcome.augmented;
  --outcome.tentative;
  if (options_.association.mergeDuplicates) map_.tryMergeAround(map_.indexOf(id));
}

ObservationOutcome EkfSlam::observePoints(int robotId, double time, const std::vector<PointObservation> &observations) {
  return observeFeatures(robotId, time, observations, internal::PointTraits{});
}

ObservationOutcome EkfSlam::observeLines(int robotId, double time, const std::vector<LineObservation> &observations) {
  return observeFeatures(robotId, time, observations, internal::LineTraits{});
}

ObservationOutcome EkfSlam::observePlanes(int robotId, double time, const std::vector<PlaneObservation> &observations) {
  return observeFeatures(robotId, time, observations,
                         internal::PlaneTraits{PlaneModel(options_.planeSensorHeight), options_.planePolarAngle});
}

ObservationOutcome EkfSlam::observeRobots(int robotId, double time, const std::vector<RobotObservation> &observations) {
  ObservationOutcome outcome;
  const double tStart = threadSeconds();
  const RobotRecord *observer = findRobot(robotId);
  if (!observer) {
    reject("observation by an unknown robot", static_cast<int>(observations.size()));
    outcome.rejected = static_cast<int>(observations.size());
    return outcome;
  }
  const Eigen::Vector3d pose = state_.mean().segment<3>(observer->offset);
  // χ² gates of the 2- and 3-row measurements (position, or position and heading).
  const double gates[2] = {chiSquareQuantile(2, options_.association.gateProbability),
                           chiSquareQuantile(3, options_.association.gateProbability)};
  std::vector<LinearisedObservation> stack;
  std::vector<int> touched = {observer->offset};
  std::vector<int> targets;
  for (const auto &o : observations) {
    const RobotRecord *target = findRobot(o.targetRobot);
    if (!target || target == observer) {
      reject(target ? "robot sighted itself" : "sighting of an unknown robot");
      ++outcome.rejected;
      continue;
    }
    const bool relative = o.kind == RobotObservation::Kind::RelativePosition;
    if (!o.z.allFinite() || !o.noise.allFinite() || (!relative && o.z(0) < 0.0) ||
        (relative && o.hasHeading && (!std::isfinite(o.heading) || !(o.headingVariance > 0.0)))) {
      reject("measurement not finite or negative range");
      ++outcome.rejected;
      continue;
    }
    const Eigen::Vector3d targetPose = state_.mean().segment<3>(target->offset);
    LinearisedObservation L;
    if (relative) {
      // Rows (x, y) and, with a heading marker, the heading difference.
      const auto p = RobotRelativePoseModel::predict(pose, targetPose);
      const int m = o.hasHeading ? 3 : 2;
      Eigen::Vector3d z(o.z(0), o.z(1), o.heading);
      Eigen::Vector3d nu = z - p.z;
      nu(2) = normaliseAngle(nu(2));
      L.innovation = nu.head(m);
      L.noise = Eigen::MatrixXd::Zero(m, m);
      L.noise.topLeftCorner<2, 2>() = o.noise;
      if (o.hasHeading) L.noise(2, 2) = o.headingVariance;
      L.blocks[0] = {observer->offset, p.Hobserver.topRows(m)};
      L.blocks[1] = {target->offset, p.Htarget.topRows(m)};
    } else {
      const auto p = RobotRangeBearingModel::predict(pose, targetPose);
      L.innovation = RobotRangeBearingModel::residual(o.z, p.z);
      L.noise = o.noise;
      L.blocks[0] = {observer->offset, p.Hobserver};
      L.blocks[1] = {target->offset, p.Htarget};
    }
    L.blockCount = 2;
    if (mahalanobis2(state_, L) >= gates[L.dimension() - 2]) {
      reject("robot sighting outside the gate");
      ++outcome.rejected;
      continue;
    }
    stack.push_back(std::move(L));
    touched.push_back(target->offset);
    targets.push_back(o.targetRobot);
  }
  const double tAssociated = threadSeconds();
  stats_.associationSeconds += tAssociated - tStart;
  if (!stack.empty()) {
    const UpdateResult result = map_.update(stack, touched);
    stats_.updateSeconds += threadSeconds() - tAssociated;
    if (result.ok) {
      outcome.matched = static_cast<int>(stack.size());
      stats_.measurementsUsed += outcome.matched;
      std::erase_if(recentSightings_, [time](const auto &s) { return s.time < time - kRecentSightingSeconds || s.time > time; });
      for (const int target : targets) recentSightings_.push_back({robotId, target, time});
    } else {
      outcome.updateFailed = true;
      outcome.rejected += static_cast<int>(stack.size());
    }
  }
  return outcome;
}

std::optional<std::string> EkfSlam::checkConsistency() const {
  const int n = state_.size();
  if (!state_.mean().allFinite()) return "state mean is not finite";
  for (int i = 0; i < n; ++i) {
    const double v = state_.covariance(i, i);
    if (!(v > 0.0) || !std::isfinite(v)) return "covariance diagonal not positive at index " + std::to_string(i);
  }
  return std::nullopt;
}

SlamSnapshot EkfSlam::snapshot(double time) const {
  SlamSnapshot s;
  s.time = time;
  const auto &x = state_.mean();
  for (const auto &r : robots_)
    s.robots.push_back({r.id, x.segment<3>(r.offset), state_.covarianceBlock(r.offset, 3, r.offset, 3)});
  for (const auto &f : map_.records()) {
    const int d = featureDimension(f.kind);
    const Eigen::MatrixXd C = state_.covarianceBlock(f.offset, d, f.offset, d);
    switch (f.kind) {
      case FeatureKind::Point: s.points.push_back({f.id, f.signature, x.segment<2>(f.offset), C, f.observations}); break;
      case FeatureKind::Line: s.lines.push_back({f.id, x.segment<2>(f.offset), C, f.segment, f.observations}); break;
      case FeatureKind::Plane: s.planes.push_back({f.id, x.segment<3>(f.offset), C, f.observations, f.boundary}); break;
    }
  }
  for (const auto &sighting : recentSightings_)
    if (sighting.time >= time - kRecentSightingSeconds && sighting.time <= time) s.robotSightings.push_back(sighting);
  s.tentativeFeatures = map_.tentativeCount();
  s.statistics = stats_;
  return s;
}

}  // namespace cairn::slam
