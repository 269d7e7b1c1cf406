#pragma once
// The map part of the filter: the feature records beside the state vector (ID, signature,
// offset, extent), the KD index of each kind and its upkeep, augmentation, removal, the
// tentative features, and duplicate fusion. It shares the state, the robots' records and the
// statistics with its EkfSlam, which owns them; removing a block shifts the robots' offsets.

#include "slam/ekf_slam_options.h"
#include "slam/ekf_state.h"
#include "slam/feature_index.h"
#include "slam/feature_kind.h"
#include "slam/internal/feature_record.h"
#include "slam/internal/feature_traits.h"
#include "slam/linearised_observation.h"
#include "slam/slam_snapshot.h"

#include <Eigen/Core>

#include <unordered_map>
#include <vector>

namespace cairn::slam::internal {

class FeatureMap {
 public:
  FeatureMap(EkfState &state, std::vector<RobotRecord> &robots, SlamStatistics &stats, const EkfSlamOptions &options)
      : state_(state), robots_(robots), stats_(stats), options_(options) {}

  // Records
  const std::vector<FeatureRecord> &records() const { return features_; }
  int size() const { return static_cast<int>(features_.size()); }
  int count(FeatureKind kind) const;
  FeatureRecord &byId(int id) { return features_[static_cast<size_t>(featureById_[id])]; }
  int indexOf(int id) { return featureById_[id]; }
  /// The feature carrying `signature`, or nullptr.
  FeatureRecord *bySignature(int signature);

  // Tentative features (validation gate)
  std::vector<TentativeFeature> &tentatives() { return tentatives_; }
  const std::vector<TentativeFeature> &tentatives() const { return tentatives_; }
  int tentativeCount() const { return static_cast<int>(tentatives_.size()); }
  void dropStaleTentatives(double time);
  void eraseConsumedTentatives();

  // KD index of one kind
  void refreshIndex(FeatureKind kind);
  const FeatureIndex &index(FeatureKind kind) const { return indices_[slot(kind)]; }
  double maxFeatureVariance(FeatureKind kind) const { return maxFeatureVariance_[slot(kind)]; }
  double shiftSinceBuild(FeatureKind kind) const { return shiftSinceBuild_[slot(kind)]; }
  /// The embedding of mapped feature `f` (as the KD index holds it).
  void embed(const FeatureRecord &f, double *out) const;

  // Angles of the state (robot headings, line and plane angles) for the update
  const std::vector<int> &angleIndices() const { return angleIndices_; }
  void rebuildAngleIndices();

  // Changes of the map
  int addFeature(FeatureKind kind, const Eigen::VectorXd &params, const Eigen::MatrixXd &covariance, int signature,
                 const LineSegment &segment);
  template <class Traits>
  int augment(const RobotRecord &robot, const typename Traits::Observation &obs, const Traits &traits);
  void removeAt(int featureIndex);

  /// One update of the joint state with `observations` and its bookkeeping (noteUpdate).
  UpdateResult update(const std::vector<LinearisedObservation> &observations, const std::vector<int> &touchedOffsets);
  void noteUpdate(const UpdateResult &result, const std::vector<int> &touchedOffsets);

  // Duplicates
  /// Fuses every pair of features that pass the duplicate test; returns how many were removed.
  int mergeDuplicates();
  /// Fuses feature `featureIndex` with the first duplicate found; 1 if one was removed.
  int tryMergeAround(int featureIndex);

 private:
  static int slot(FeatureKind kind) { return static_cast<int>(kind); }
  int appendRecord(FeatureKind kind, int offset, int signature);
  void normaliseParameters();
  Eigen::MatrixXd comparedRows(FeatureKind kind, const Eigen::VectorXd &params) const;
  bool isDuplicate(const FeatureRecord &f, const FeatureRecord &g) const;
  bool fuse(int keepIndex, int dropIndex);

  EkfState &state_;
  std::vector<RobotRecord> &robots_;
  SlamStatistics &stats_;
  const EkfSlamOptions &options_;
  std::vector<FeatureRecord> features_;              ///< in no particular order; offsets point into state_
  std::unordered_map<int, int> featureById_;         ///< feature ID → index in features_
  std::unordered_map<int, int> signatureToFeature_;  ///< signature → feature ID
  std::vector<TentativeFeature> tentatives_;
  std::vector<int> angleIndices_;
  FeatureIndex indices_[3] = {FeatureIndex(2), FeatureIndex(3), FeatureIndex(4)};
  bool indexDirty_[3] = {true, true, true};
  double maxFeatureVariance_[3] = {0, 0, 0};
  double shiftSinceBuild_[3] = {0, 0, 0};
  int nextFeatureId_ = 1;
};

template <class Traits>
int FeatureMap::augment(const RobotRecord &robot, const typename Traits::Observation &obs, const Traits &traits) {
  const Eigen::Vector3d pose = state_.mean().segment<3>(robot.offset);
  const InverseResult g = traits.inverse(pose, obs);
  const int offset = state_.appendFromObservation(g.feature, robot.offset, g.Gr, g.GzRGzT);
  const int id = appendRecord(Traits::kind, offset, Traits::signature(obs));
  auto &rec = byId(id);
  rec.segment = Traits::globalSegment(obs, pose, g.feature);
  if constexpr (Traits::kind == FeatureKind::Plane)
    rec.boundary = mergedBoundary(traits.globalBoundary(obs, pose), {}, g.feature);
  return id;
}

}  // namespace cairn::slam::internal
