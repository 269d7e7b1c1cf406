#pragma once
// Every tunable of the cooperative EKF-SLAM in one place, with the defaults that were
// measured on MRCLAM (see README in this folder).

#include "slam/differential_drive_model.h"
#include "slam/ekf_state.h"

namespace cairn::slam {

enum class AssociationMethod {
  KnownIds,          ///< measurements carry the feature's signature
  NearestNeighbour,  ///< smallest Mahalanobis distance inside the gate, per measurement
  Jcbb,              ///< joint compatibility branch and bound over a scan's measurements
};

struct AssociationOptions {
  AssociationMethod method = AssociationMethod::NearestNeighbour;
  double gateProbability = 0.95;         ///< χ² gate: 2 dof → 5.99, 3 dof → 7.81
  double newFeatureProbability = 0.999;  ///< beyond this quantile of every feature a measurement is new
  int validationObservations = 4;        ///< a tentative feature joins the map at this count
  double tentativeTimeout = 20.0;        ///< [s] a tentative feature not seen for this long is dropped
  double tentativeMatchDistance = 0.3;   ///< [m or m-equivalent] re-sighting radius of a tentative feature
  double tentativeLineAngle = 0.1;       ///< [rad] a tentative line is re-sighted within this angle (and
                                         ///< tentativeMatchDistance of its end points from the line)
  double segmentOverlapTolerance = 0.2;  ///< [m] lines almost touching still count as overlapping
  double indexMargin = 0.5;              ///< [m] rebuild the KD-tree after this much accumulated correction
  double lostSearchRadius = 1.0;         ///< [m] a failed match with a feature this close counts as a rejection
  bool mergeDuplicates = true;           ///< fuse two features that are statistically the same
  double duplicateProbability = 0.95;    ///< χ² quantile of the difference test for duplicates
  /// Overlapping lines closer than this in ρ [m] and α [rad] are one wall even when the χ²
  /// test fails (an over-confident pair would otherwise stay doubled); 0 = χ² test only.
  double lineDuplicateRho = 0.0;
  double lineDuplicateAlpha = 0.0;
  /// Nearest-neighbour pairings of one batch must also pass the joint χ² test; the worst are
  /// dropped until they do (a cheap stand-in for JCBB that catches one wrong wall in a scan).
  bool jointConsistency = true;
  /// A measurement is not used when a second feature farther than `ambiguityDistance` (in the
  /// feature index's parameters: metres for points) from its best one is within this much of
  /// the best χ² distance; 0 = off.
  double ambiguityMargin = 0.0;
  double ambiguityDistance = 0.5;
  int jcbbMaxMeasurements = 12;  ///< larger scans fall back to nearest neighbour
};

/// When every measurement of a robot fails the gate for a while the robot has drifted
/// outside its covariance; adding process noise to its pose block lets the map re-capture it.
struct RecoveryOptions {
  bool enabled = true;
  int rejectedInARow = 8;       ///< consecutive gate failures (landmarks near prediction) …
  double minSecondsLost = 2.0;  ///< … spanning at least this long
  double positionSigma = 0.5;   ///< [m] standard deviation added to x and y
  double headingSigma = 0.35;   ///< [rad] standard deviation added to θ
};

struct EkfSlamOptions {
  MotionNoiseOptions motion;
  AssociationOptions association;
  RecoveryOptions recovery;
  CovarianceUpdateForm covarianceForm = CovarianceUpdateForm::Cholesky;
  double planeSensorHeight = 0.0;  ///< z_r of the depth sensor [m]
  /// [rad] planes whose normal is this close to ±z (floors, ceilings) are updated with ρ and
  /// φ only: their θ (azimuth of the normal) is undefined at the pole.
  double planePolarAngle = 5.0 * 3.14159265358979323846 / 180.0;
  bool gateKnownIds = true;      ///< known IDs are still checked against the χ² gate
  bool checkConsistency = true;  ///< verify touched blocks after every update
  int reserveState = 0;          ///< pre-allocate P for this many entries
};

}  // namespace cairn::slam
