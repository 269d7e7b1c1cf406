#pragma once
// The cooperative EKF-SLAM filter skeleton (SPEC §7): R robots and point, line and plane
// features in one state. Motion and observation models plug in through
// LinearisedObservation; association (known IDs, nearest neighbour, JCBB), the validation
// gate for new features, duplicate fusion and lost-robot recovery live here.
// Not thread-safe: one thread owns a filter; others read snapshot() copies.

#include "EkfSlamOptions.h"
#include "EkfState.h"
#include "FeatureIndex.h"
#include "FeatureKind.h"
#include "OdometryIncrement.h"
#include "SlamObservations.h"
#include "SlamSnapshot.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace cairn::slam {

class EkfSlam {
public:
    explicit EkfSlam(EkfSlamOptions options = {});

    const EkfSlamOptions &options() const { return options_; }
    EkfSlamOptions &options() { return options_; }

    /// A robot joins with a known pose (uncorrelated with the map). Error text if it exists.
    std::optional<std::string> addRobot(int robotId, const Eigen::Vector3d &pose,
                                        const Eigen::Matrix3d &covariance, double time = 0.0);
    bool hasRobot(int robotId) const;
    Eigen::Vector3d robotPose(int robotId) const;
    Eigen::Matrix3d robotCovariance(int robotId) const;
    int robotOffset(int robotId) const;

    /// Prediction of one robot (O(n)); error text for an unknown robot or a non-finite input.
    std::optional<std::string> predict(int robotId, const OdometryIncrement &u, double time = 0.0);

    ObservationOutcome observePoints(int robotId, double time,
                                     const std::vector<PointObservation> &observations);
    ObservationOutcome observeRobots(int robotId, double time,
                                     const std::vector<RobotObservation> &observations);
    ObservationOutcome observeLines(int robotId, double time,
                                    const std::vector<LineObservation> &observations);
    ObservationOutcome observePlanes(int robotId, double time,
                                     const std::vector<PlaneObservation> &observations);

    /// Adds a feature directly (tests, prior maps, benchmarks); a line keeps `segment` as its
    /// extent. Returns its ID.
    int addFeature(FeatureKind kind, const Eigen::VectorXd &params, const Eigen::MatrixXd &covariance,
                   int signature = -1, const LineSegment &segment = {});
    /// Fuses every pair of features that pass the duplicate test; returns how many were removed.
    int mergeDuplicates();
    /// Applies measurements linearised outside the filter in one update of the joint state,
    /// counted in statistics() as the filter's own (PriorMap: walls of a fixed map, kept out
    /// of the state, so H touches the robot only).
    UpdateResult applyLinearised(const std::vector<LinearisedObservation> &observations);

    int featureCount() const { return static_cast<int>(features_.size()); }
    int featureCount(FeatureKind kind) const;
    int tentativeCount() const { return static_cast<int>(tentatives_.size()); }
    const EkfState &state() const { return state_; }
    const SlamStatistics &statistics() const { return stats_; }
    SlamSnapshot snapshot(double time = 0.0) const;
    /// Full check of the covariance (diagonal positive, mean finite); O(n). Error text on failure.
    std::optional<std::string> checkConsistency() const;

    // Per-kind association plumbing, public so the traits in EkfSlam.cpp can reach it.
    struct FeatureRecord {
        int id = 0;
        FeatureKind kind = FeatureKind::Point;
        int offset = 0;
        int signature = -1;
        int observations = 0;
        LineSegment segment; ///< lines only, global frame
        std::vector<Eigen::Vector3d> boundary; ///< planes only: convex polygon on the plane, global frame
    };
    struct RobotRecord {
        int id = 0;
        int offset = 0;
        int rejectedInARow = 0;
        double lastAccepted = 0.0;
        double firstRejected = 0.0;
    };
    struct TentativeFeature {
        FeatureKind kind = FeatureKind::Point;
        Eigen::VectorXd params;
        int observations = 0;
        double lastSeen = 0.0;
        LineSegment segment;
        std::vector<Eigen::Vector3d> boundary;
    };

private:
    template <class Traits>
    ObservationOutcome observeFeatures(int robotId, double time,
                                       const std::vector<typename Traits::Observation> &observations,
                                       const Traits &traits);
    template <class Traits>
    int augmentFeature(const RobotRecord &robot, const typename Traits::Observation &obs,
                       const Traits &traits);
    template <class Traits>
    void refreshIndex(const Traits &traits);

    RobotRecord *findRobot(int robotId);
    const RobotRecord *findRobot(int robotId) const;
    int appendFeatureRecord(FeatureKind kind, int offset, int signature);
    void removeFeatureAt(int featureIndex);
    bool fuseFeatures(int keepIndex, int dropIndex);
    Eigen::MatrixXd comparedRows(FeatureKind kind, const Eigen::VectorXd &params) const;
    int tryMergeAround(int featureIndex);
    void rebuildAngleIndices();
    void normaliseFeatureParameters();
    void noteUpdate(const UpdateResult &result, const std::vector<int> &touchedOffsets);
    void reject(const std::string &reason, int count = 1);
    void dropStaleTentatives(double time);
    bool robotIsSuspect(const RobotRecord &robot) const;
    int indexSlot(FeatureKind kind) const { return static_cast<int>(kind); }

    EkfSlamOptions options_;
    DifferentialDriveModel motion_;
    EkfState state_;
    std::vector<RobotRecord> robots_;
    std::vector<FeatureRecord> features_; ///< in no particular order; offsets point into state_
    std::unordered_map<int, int> featureById_;      ///< feature ID → index in features_
    std::unordered_map<int, int> signatureToFeature_; ///< signature → feature ID
    std::vector<TentativeFeature> tentatives_;
    std::vector<int> angleIndices_;
    FeatureIndex indices_[3] = {FeatureIndex(2), FeatureIndex(3), FeatureIndex(4)};
    bool indexDirty_[3] = {true, true, true};
    double maxFeatureVariance_[3] = {0, 0, 0};
    double shiftSinceBuild_[3] = {0, 0, 0};
    int nextFeatureId_ = 1;
    SlamStatistics stats_;
};

} // namespace cairn::slam
