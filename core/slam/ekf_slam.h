#pragma once
// The cooperative EKF-SLAM filter skeleton (SPEC §7): R robots and point, line and plane
// features in one state. Motion and observation models plug in through
// LinearisedObservation. This class is the orchestration: the map, its KD indices and duplicate
// fusion are internal/feature_map.h, the association strategies internal/*_association.h,
// the lost-robot policy internal/lost_robot_recovery.h, the per-kind traits
// internal/feature_traits.h.
// Not thread-safe: one thread owns a filter; others read snapshot() copies.

#include "slam/body_motion_model.h"
#include "slam/ekf_slam_options.h"
#include "slam/ekf_state.h"
#include "slam/feature_kind.h"
#include "slam/internal/association.h"
#include "slam/internal/feature_map.h"
#include "slam/odometry_increment.h"
#include "slam/slam_observations.h"
#include "slam/slam_snapshot.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace cairn::slam {

class EkfSlam {
 public:
  explicit EkfSlam(EkfSlamOptions options = {});

  const EkfSlamOptions &options() const { return options_; }
  EkfSlamOptions &options() { return options_; }

  /// A robot joins with a known pose (uncorrelated with the map). Error text if it exists.
  std::optional<std::string> addRobot(int robotId, const Eigen::Vector3d &pose, const Eigen::Matrix3d &covariance,
                                      double time = 0.0);
  bool hasRobot(int robotId) const;
  Eigen::Vector3d robotPose(int robotId) const;
  Eigen::Matrix3d robotCovariance(int robotId) const;
  int robotOffset(int robotId) const;

  /// Prediction of one robot (O(n)); error text for an unknown robot or a non-finite input.
  std::optional<std::string> predict(int robotId, const OdometryIncrement &u, double time = 0.0);
  /// Prediction of a robot that moves sideways too (body_motion_model.h); same errors.
  std::optional<std::string> predictBody(int robotId, const BodyMotionIncrement &u, double time = 0.0);

  ObservationOutcome observePoints(int robotId, double time, const std::vector<PointObservation> &observations);
  ObservationOutcome observeRobots(int robotId, double time, const std::vector<RobotObservation> &observations);
  ObservationOutcome observeLines(int robotId, double time, const std::vector<LineObservation> &observations);
  ObservationOutcome observePlanes(int robotId, double time, const std::vector<PlaneObservation> &observations);

  /// Adds a feature directly (tests, prior maps, benchmarks); a line keeps `segment` as its
  /// extent. Returns its ID.
  int addFeature(FeatureKind kind, const Eigen::VectorXd &params, const Eigen::MatrixXd &covariance, int signature = -1,
                 const LineSegment &segment = {});
  /// Fuses every pair of features that pass the duplicate test; returns how many were removed.
  int mergeDuplicates();
  /// Applies measurements linearised outside the filter in one update of the joint state,
  /// counted in statistics() as the filter's own (PriorMap: walls of a fixed map, kept out
  /// of the state, so H touches the robot only).
  UpdateResult applyLinearised(const std::vector<LinearisedObservation> &observations);

  int featureCount() const { return map_.size(); }
  int featureCount(FeatureKind kind) const;
  int tentativeCount() const { return map_.tentativeCount(); }
  const EkfState &state() const { return state_; }
  const SlamStatistics &statistics() const { return stats_; }
  SlamSnapshot snapshot(double time = 0.0) const;
  /// How far back a snapshot lists the robot sightings used (SlamSnapshot::robotSightings).
  static constexpr double kRecentSightingSeconds = 1.0;
  /// Full check of the covariance (diagonal positive, mean finite); O(n). Error text on failure.
  std::optional<std::string> checkConsistency() const;

  // The records beside the state vector (core/slam/internal/feature_record.h).
  using FeatureRecord = internal::FeatureRecord;
  using RobotRecord = internal::RobotRecord;
  using TentativeFeature = internal::TentativeFeature;

 private:
  // observe{Points,Lines,Planes} in named steps (ekf_slam.cpp): valid measurements, candidate
  // search and choice (with lost-robot recovery), the update, then the unmatched ones.
  template <class Traits>
  ObservationOutcome observeFeatures(int robotId, double time, const std::vector<typename Traits::Observation> &observations,
                                     const Traits &traits);
  template <class Traits>
  std::vector<typename Traits::Observation> validObservations(const std::vector<typename Traits::Observation> &all,
                                                              ObservationOutcome &outcome);
  template <class Traits>
  void associate(RobotRecord &robot, double time, const std::vector<typename Traits::Observation> &obs, const Traits &traits,
                 const internal::Gates &gates, internal::ScanAssociation &scan, ObservationOutcome &outcome);
  template <class Traits>
  void searchCandidates(const RobotRecord &robot, const std::vector<typename Traits::Observation> &obs, const Traits &traits,
                        const internal::Gates &gates, internal::ScanAssociation &scan);
  void chooseAssociation(internal::ScanAssociation &scan);
  template <class Traits>
  void updateMatched(RobotRecord &robot, double time, const std::vector<typename Traits::Observation> &obs, const Traits &traits,
                     const internal::ScanAssociation &scan, ObservationOutcome &outcome, double tStart);
  template <class Traits>
  void mergeMatchedExtents(const RobotRecord &robot, const std::vector<typename Traits::Observation> &obs, const Traits &traits,
                           const std::vector<int> &matchedIds, const std::vector<size_t> &matchedObs);
  template <class Traits>
  void handleUnmatched(RobotRecord &robot, double time, const std::vector<typename Traits::Observation> &obs,
                       const Traits &traits, const internal::Gates &gates, const internal::ScanAssociation &scan,
                       ObservationOutcome &outcome);
  template <class Traits>
  void augmentOrRejectKnown(const RobotRecord &robot, const typename Traits::Observation &o, const Traits &traits,
                            bool unseenSignature, ObservationOutcome &outcome);
  bool mayBeNewFeature(size_t i, const internal::Gates &gates, const internal::ScanAssociation &scan,
                       ObservationOutcome &outcome);
  template <class Traits>
  void sightTentative(const RobotRecord &robot, double time, const typename Traits::Observation &o, const Traits &traits,
                      std::vector<int> &touchedTentatives, ObservationOutcome &outcome);
  template <class Traits>
  int nearestTentative(const internal::InverseResult &g, const LineSegment &seg, const std::vector<Eigen::Vector3d> &boundary,
                       const std::vector<int> &touchedTentatives) const;
  template <class Traits>
  void promoteTentative(const RobotRecord &robot, const typename Traits::Observation &o, const Traits &traits, int tentative,
                        ObservationOutcome &outcome);

  RobotRecord *findRobot(int robotId);
  const RobotRecord *findRobot(int robotId) const;
  void reject(const std::string &reason, int count = 1);

  EkfSlamOptions options_;
  DifferentialDriveModel motion_;
  EkfState state_;
  std::vector<RobotRecord> robots_;
  SlamStatistics stats_;
  std::vector<SlamSnapshot::RobotSighting> recentSightings_;     ///< used ones, the last kRecentSightingSeconds
  internal::FeatureMap map_{state_, robots_, stats_, options_};  ///< features, KD indices, tentatives
};

}  // namespace cairn::slam
