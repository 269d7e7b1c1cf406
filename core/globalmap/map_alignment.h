#pragma once
// The transform between two local maps from their common features: hypotheses from pairs
// of line correspondences (and point pairs), each verified by how many of the other map's
// features land on a reference feature within a Mahalanobis gate with overlapping extents,
// the best refined by weighted least squares. Accepted only when unambiguous; otherwise the
// result says why in words an operator can act on.

#include "slam/slam_snapshot.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace cairn::globalmap {

struct AlignmentOptions {
  /// χ² quantile of the 2-dof gate a transformed feature must pass against a reference one
  /// (feature covariances plus the hypothesis' own uncertainty).
  double gateProbability = 0.99;
  /// χ² quantile (3 dof) beyond which two hypotheses are different solutions rather than one
  /// solution seen through noise; each hypothesis carries the covariance of the features it
  /// was computed from.
  double distinctProbability = 0.999;
  /// Distinct hypotheses also differ by at least this much: below it both describe the same
  /// placement for every practical purpose (a fraction of the laser's 2 cm accuracy would
  /// otherwise split one solution by its rounding).
  double minDistinctTranslation = 0.2;  ///< [m]
  double minDistinctHeadingDeg = 1.0;   ///< [deg]
  /// The rule of thumb: fewer matched walls than this is not a map overlap anyone
  /// should trust, however well they fit (five walls over-determine three unknowns with room
  /// for one wrong pairing to show up in the residuals).
  int minWalls = 5;
  /// Matched walls along one direction fix nothing along it: the matched walls' directions
  /// must span at least this angle.
  double minDirectionSpreadDeg = 30.0;
  /// Total overlap along the matched walls below which a match is refused: a few short wall
  /// stubs (door frames) match nearly everywhere in a building.
  double minOverlapLength = 4.0;  ///< [m]
  /// A second distinct hypothesis with at least this share of the best one's support makes
  /// the match ambiguous. Overlap between two partial maps leaves many walls unmatched, so a
  /// wrong placement of a repeated pattern can come close; 0.75 allows a quarter of the best
  /// one's support to be partial views before two hypotheses count as comparable.
  double ambiguityRatio = 0.75;
  /// When both maps hold landmarks with known IDs (RFID tags: unique by construction), a
  /// placement needs this many of them matched: walls repeat in a building (the shipped one
  /// is nearly symmetric under a half turn, and a live run placed two coordinators there
  /// 180° wrong on 14–18 walls), a tag's ID does not. Two, so one misread ID is not enough.
  int minCommonTags = 2;
  /// … or is fewer than this many features behind: a wall missed by one map or matched by
  /// chance in the other moves a count by one, so a lead of one or two decides nothing.
  int minSupportMargin = 3;
  /// Conflicting walls (Support::conflicts) allowed per matched feature: each map misses
  /// walls the other saw (occlusion, a robot that turned away, the SLAM's own misses; the
  /// test maps drop 10 % of walls each), so a right placement has some; a wrong one that
  /// slides a repeated pattern over the map has many.
  double maxConflictShare = 0.34;
  /// Segments whose extents, once on the same line, come within this distance of each other
  /// overlap (the SLAM's segmentOverlapTolerance: a wall seen to its end by one map and
  /// stopping short in the other).
  double overlapTolerance = 0.2;  ///< [m]
  /// Lines shorter than this do not generate hypotheses (they still verify): their direction
  /// is poorly known and short clutter is the commonest spurious line.
  double minGeneratorLength = 1.0;  ///< [m]
  /// At most this many of each map's longest lines generate hypotheses: bounds the search
  /// (pairs² × pairs²) on large maps; long walls are the likeliest to be seen by both.
  int maxGeneratorLines = 40;
  /// Two generating lines must be at least this far from parallel: their intersection fixes
  /// the translation with an error growing as 1/sin(angle).
  double generatorMinAngleDeg = 20.0;
  /// The best-supported distinct solutions that are refined and compared: the true one and
  /// the likeliest impostors (a mirrored wing, a room shifted by one period) rank first.
  int polishedSolutions = 12;
  int refineIterations = 10;
};

enum class AlignmentStatus { Aligned, NotEnoughOverlap, Ambiguous, InvalidInput };

const char *statusName(AlignmentStatus status);

struct LineMatch {
  int referenceIndex = -1;  ///< into reference.lines
  int otherIndex = -1;      ///< into other.lines
  double overlap = 0.0;     ///< [m] along the line
  double mahalanobis2 = 0.0;
};

struct PointMatch {
  int referenceIndex = -1;
  int otherIndex = -1;
  double mahalanobis2 = 0.0;
};

/// One verified hypothesis' support.
struct Support {
  int walls = 0;               ///< distinct reference lines matched
  int points = 0;              ///< distinct reference points matched
  double overlapLength = 0.0;  ///< [m] summed overlap of the matched lines
  /// Walls of either map (at least minGeneratorLength long) that land wholly inside the
  /// other map's explored area (the convex hull of its walls) and match nothing there.
  int conflicts = 0;
  /// Landmarks with a known ID (signature) that T puts at two places: the ID seen by both
  /// maps but out of the gate, or two different IDs in one place. Tags are unique, so a
  /// hypothesis with one is wrong, however many walls it matches.
  int tagConflicts = 0;
  /// The conflicts inside the area both maps cover (the hull of the matched walls): what the
  /// acceptance test reads. A map's own hull overstates what its robots explored along
  /// L-shaped corridors, so real local maps conflict there even at the right placement; the
  /// whole count still ranks the hypotheses.
  int commonConflicts = 0;
  int tags = 0;  ///< of `points`, landmarks matched by their known ID (signature) on both sides
  int score() const { return walls + points; }
  /// What hypotheses are ranked and compared by: a wrong placement can match as many walls
  /// as the right one in a building of repeated lines, but it puts walls where the other map
  /// saw none, and tags where they are not.
  int net() const { return tagConflicts > 0 ? -1 : walls + points - conflicts; }
};

struct Alignment {
  AlignmentStatus status = AlignmentStatus::NotEnoughOverlap;
  Eigen::Vector3d transform = Eigen::Vector3d::Zero();  ///< other's frame in the reference frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::vector<LineMatch> lines;
  std::vector<PointMatch> points;
  Support best;
  Support second;  ///< the best hypothesis distinct from `best` (empty when none)
  Eigen::Vector3d secondTransform = Eigen::Vector3d::Zero();
  double secondDistance = 0.0;      ///< [m] translation between best and second
  double secondHeadingDeg = 0.0;    ///< [deg] heading between them
  int hypotheses = 0;               ///< generated (before verification)
  int verified = 0;                 ///< distinct ones verified
  double directionSpreadDeg = 0.0;  ///< largest angle between the matched walls' directions
  bool bothTagged = false;          ///< both maps hold landmarks with known IDs (minCommonTags applies)
  std::string reason;               ///< plain words for the operator
  bool aligned() const { return status == AlignmentStatus::Aligned; }
};

/// T (other's frame in the reference frame) from the maps' common features.
Alignment alignMaps(const slam::SlamSnapshot &reference, const slam::SlamSnapshot &other, const AlignmentOptions &options = {});

/// Verify and refine a known estimate only (a coordinator already placed whose map grew):
/// no search, the same acceptance rules except the second-hypothesis test.
Alignment refineAlignment(const slam::SlamSnapshot &reference, const slam::SlamSnapshot &other, const Eigen::Vector3d &initial,
                          const Eigen::Matrix3d &initialCov, const AlignmentOptions &options = {});

/// A picked pair of features: a line or a point of each map (indices into lines or points).
struct FeaturePair {
  enum class Kind { Line, Point };
  Kind kind = Kind::Line;
  int referenceIndex = -1;
  int otherIndex = -1;
};

/// T from two hand-picked pairs (two non-parallel lines, two points, or a line and a point),
/// refined by least squares on just those pairs. Status Aligned or InvalidInput with a reason.
Alignment alignByPairs(const slam::SlamSnapshot &reference, const slam::SlamSnapshot &other, const FeaturePair &first,
                       const FeaturePair &second);

}  // namespace cairn::globalmap
