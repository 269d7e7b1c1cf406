#pragma once
// The control center's global map: every coordinator's local map put into one frame — by a
// known frame from the deployment, by a hand anchor, or by aligning it against the maps
// already placed — and fused, duplicates merged by the segment-overlap rule: a coordinator's
// own (its SLAM mapped a wall twice) in its frame, then every pair of the placed maps' lines
// in the global frame. A coordinator that cannot be placed unambiguously stays apart, in its
// own frame.

#include "globalmap/map_alignment.h"
#include "slam/slam_snapshot.h"

#include <Eigen/Core>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace cairn::globalmap {

struct GlobalMapOptions {
  AlignmentOptions alignment;
  /// χ² quantile (2 dof) of the test that two lines (of two coordinators, or of one) or two
  /// points are one feature.
  /// Higher than the SLAM's 0.95: only features whose extents already overlap are tested,
  /// and at 0.95 one true pair in twenty would stay a duplicate wall.
  double mergeProbability = 0.999;
  /// χ² quantile (3 dof) beyond which a refit that moves a placed coordinator is reported as
  /// a contradiction instead of applied.
  double contradictionProbability = 0.999;
};

enum class PlacementKind { Unplaced, Reference, Known, Aligned, Manual };
const char *placementName(PlacementKind kind);

struct Placement {
  PlacementKind kind = PlacementKind::Unplaced;
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  ///< the coordinator's frame in the global frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  int via = -1;            ///< aligned against this coordinator; −1: the union of the placed maps
  int contradictions = 0;  ///< refits that disagreed with the kept placement
  std::string reason;
  bool placed() const { return kind != PlacementKind::Unplaced; }
};

/// The last alignment tried between two local maps (`reference` −1: against the union of
/// every placed map, in the global frame).
struct PairState {
  int reference = -1;
  int other = -1;
  int referenceVersion = -1;
  int otherVersion = -1;
  Alignment alignment;
};

class GlobalMap {
 public:
  explicit GlobalMap(GlobalMapOptions options = {});

  /// Takes `map` (in the coordinator's own frame) when `version` is newer than the one held;
  /// an older or repeated version is ignored and counted. Unusable features are dropped and
  /// counted (map_transform.h sanitise).
  bool setLocalMap(int coordinator, const slam::SlamSnapshot &map, int version);
  /// The coordinator's frame in the global frame, from a deployment file.
  void setKnownFrame(int coordinator, const Eigen::Vector3d &pose, const Eigen::Matrix3d &covariance);
  /// The operator's anchor: b's frame in a's from two picked feature pairs (indices into a's
  /// and b's local maps). Kept and applied by update() once a is placed.
  Alignment anchorByHand(int a, int b, const FeaturePair &first, const FeaturePair &second);

  /// Places what can be placed and rebuilds the fused map; alignments are tried again only
  /// for coordinators whose map, or a placed map, changed since their last try.
  void update();

  const slam::SlamSnapshot &fused() const { return fused_; }
  Placement placement(int coordinator) const;
  /// The coordinator's local map in its own frame, for drawing apart while it is unplaced.
  const slam::SlamSnapshot *localMap(int coordinator) const;
  std::vector<int> coordinators() const;
  std::vector<int> unplaced() const;
  /// The coordinator whose frame is the global one: the lowest id with a known frame, else
  /// the lowest id. −1 before any map.
  int referenceCoordinator() const;
  const std::map<std::pair<int, int>, PairState> &pairStates() const { return pairs_; }

  long updateCount() const { return updateCount_; }
  long alignmentsTried() const { return alignmentsTried_; }
  long ignoredVersions() const { return ignoredVersions_; }
  long rejectedFeatures() const { return rejectedFeatures_; }
  /// Lines merged into the fused map: within a placed coordinator's own map and across them.
  long mergedLines() const { return mergedLines_; }
  /// Of mergedLines(), those merged within a placed coordinator's own map.
  long ownMergedLines() const { return ownMergedLines_; }
  long mergedPoints() const { return mergedPoints_; }
  /// [s] thread CPU time of the last update() and of all of them.
  double lastUpdateSeconds() const { return lastUpdateSeconds_; }
  double totalUpdateSeconds() const { return totalUpdateSeconds_; }

 private:
  struct Local {
    slam::SlamSnapshot map;
    int version = -1;
  };
  struct Anchor {
    int a = -1;
    Eigen::Vector3d pose = Eigen::Vector3d::Zero();
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  };
  using Versions = std::map<int, int>;  ///< coordinator → version a try was made with

  Versions placedVersions(int self) const;
  slam::SlamSnapshot placedUnion(int exclude) const;
  bool tryPlace(int c);
  void refit(int c);
  void rebuildFused();

  GlobalMapOptions options_;
  std::map<int, Local> locals_;
  std::map<int, std::pair<Eigen::Vector3d, Eigen::Matrix3d>> known_;
  std::map<int, Anchor> anchors_;  ///< by b
  std::map<int, Placement> placements_;
  std::map<std::pair<int, int>, PairState> pairs_;
  std::map<int, Versions> lastTry_;
  std::map<int, Versions> lastRefit_;
  Versions fusedVersions_;
  int lastReference_ = -1;  ///< the reference of the last update()
  slam::SlamSnapshot fused_;
  bool fusedDirty_ = true;
  long updateCount_ = 0;
  long alignmentsTried_ = 0;
  long ignoredVersions_ = 0;
  long rejectedFeatures_ = 0;
  long mergedLines_ = 0;
  long ownMergedLines_ = 0;
  long mergedPoints_ = 0;
  double lastUpdateSeconds_ = 0.0;
  double totalUpdateSeconds_ = 0.0;
};

/// `map` with its own duplicate lines merged: two of its lines whose extents overlap along
/// the line and whose difference passes the χ² gate (2 dof, `mergeProbability`) become one,
/// the information-weighted mean, closest pair first, until no pair passes. The gate comes
/// from the lines' own covariances, so two parallel walls (a thin wall's faces, a corridor)
/// stay apart unless the map cannot tell them apart. The count merged through the pointer.
slam::SlamSnapshot mergeOwnLines(const slam::SlamSnapshot &map, double mergeProbability, long *mergedLines = nullptr);

/// Every map of `maps` (already in one frame) fused: two lines merge when collinear within the
/// χ² gate and their extents overlap (lines of different sources: within `overlapTolerance`),
/// closest pair first, merged lines again with the rest, also two lines holding one source
/// (unless `mergeWithinSources` is false: then only lines of disjoint sources merge); points
/// merge on equal signatures or within the gate. Returns the merge counts through the pointers.
slam::SlamSnapshot fuseMaps(const std::vector<std::pair<int, slam::SlamSnapshot>> &maps, double mergeProbability,
                            double overlapTolerance, long *mergedLines = nullptr, long *mergedPoints = nullptr,
                            bool mergeWithinSources = true);

}  // namespace cairn::globalmap
