#include "EkfSlam.h"

#include "Angle.h"
#include "ChiSquare.h"
#include "LineModel.h"
#include "PlaneBoundary.h"
#include "PlaneModel.h"
#include "RangeBearingModel.h"
#include "RobotRangeBearingModel.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <ctime>
#include <cmath>
#include <limits>
#include <numbers>

namespace cairn::slam {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// CPU time of the calling thread [s]: the filter's own timing is not inflated by other load.
double threadSeconds()
{
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double mahalanobis2(const EkfState &state, const LinearisedObservation &obs)
{
    const Eigen::MatrixXd S = state.innovationCovariance({obs});
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (llt.info() != Eigen::Success)
        return kInfinity;
    return llt.matrixL().solve(obs.innovation).squaredNorm();
}

double jointMahalanobis2(const EkfState &state, const std::vector<LinearisedObservation> &stack)
{
    const Eigen::MatrixXd S = state.innovationCovariance(stack);
    Eigen::VectorXd nu(S.rows());
    int row = 0;
    for (const auto &o : stack) {
        nu.segment(row, o.dimension()) = o.innovation;
        row += o.dimension();
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (llt.info() != Eigen::Success)
        return kInfinity;
    return llt.matrixL().solve(nu).squaredNorm();
}

struct InverseResult {
    Eigen::VectorXd feature;
    Eigen::MatrixXd Gr;
    Eigen::MatrixXd GzRGzT;
};

template <class Inv> InverseResult toInverse(const Inv &g, const Eigen::MatrixXd &R)
{
    return {g.feature, g.Gr, g.Gz * R * g.Gz.transpose()};
}

template <class Pred>
LinearisedObservation linearised(const Eigen::VectorXd &nu, const Eigen::MatrixXd &R, const Pred &p,
                                 int robotOffset, int featureOffset)
{
    LinearisedObservation L;
    L.innovation = nu;
    L.noise = R;
    L.blocks[0] = {robotOffset, p.Hr};
    L.blocks[1] = {featureOffset, p.Hf};
    L.blockCount = 2;
    return L;
}

// Per-kind plumbing for the generic association and update of EkfSlam::observeFeatures.
struct PointTraits {
    using Observation = PointObservation;
    static constexpr FeatureKind kind = FeatureKind::Point;
    static constexpr int dim = 2;

    static bool valid(const Observation &o)
    {
        return o.z.allFinite() && o.noise.allFinite() && o.z(0) >= 0.0;
    }
    static void embed(const Eigen::VectorXd &f, double *out)
    {
        out[0] = f(0);
        out[1] = f(1);
    }
    LinearisedObservation linearise(const Eigen::Vector3d &robot, int ro, const Eigen::VectorXd &f,
                                    int fo, const Observation &o) const
    {
        const auto p = RangeBearingModel::predict(robot, f.head<2>());
        return linearised(RangeBearingModel::residual(o.z, p.z), o.noise, p, ro, fo);
    }
    InverseResult inverse(const Eigen::Vector3d &robot, const Observation &o) const
    {
        return toInverse(RangeBearingModel::inverse(robot, o.z), o.noise);
    }
    static int signature(const Observation &o) { return o.signature; }
    bool extentCompatible(const EkfSlam::FeatureRecord &, const Eigen::VectorXd &, const Observation &,
                          const Eigen::Vector3d &, double) const
    {
        return true;
    }
    static LineSegment globalSegment(const Observation &, const Eigen::Vector3d &,
                                     const Eigen::VectorXd &)
    {
        return {};
    }
    std::vector<Eigen::Vector3d> globalBoundary(const Observation &, const Eigen::Vector3d &) const { return {}; }
};

struct LineTraits {
    using Observation = LineObservation;
    static constexpr FeatureKind kind = FeatureKind::Line;
    static constexpr int dim = 2;

    static bool valid(const Observation &o)
    {
        return o.z.allFinite() && o.noise.allFinite() && o.segment.a.allFinite() &&
               o.segment.b.allFinite();
    }
    // (ρ, cos α, sin α): continuous across the ±π seam of α.
    static void embed(const Eigen::VectorXd &f, double *out)
    {
        out[0] = f(0);
        out[1] = std::cos(f(1));
        out[2] = std::sin(f(1));
    }
    LinearisedObservation linearise(const Eigen::Vector3d &robot, int ro, const Eigen::VectorXd &f,
                                    int fo, const Observation &o) const
    {
        const auto p = LineModel::predict(robot, f.head<2>());
        return linearised(LineModel::residual(o.z, p.z), o.noise, p, ro, fo);
    }
    InverseResult inverse(const Eigen::Vector3d &robot, const Observation &o) const
    {
        return toInverse(LineModel::inverse(robot, o.z), o.noise);
    }
    static int signature(const Observation &) { return -1; }
    static LineSegment globalSegment(const Observation &o, const Eigen::Vector3d &robot,
                                     const Eigen::VectorXd &f)
    {
        return o.segment.transformed(robot).projectedOnto(f(0), f(1));
    }
    bool extentCompatible(const EkfSlam::FeatureRecord &mapped, const Eigen::VectorXd &f, const Observation &o,
                          const Eigen::Vector3d &robot, double tolerance) const
    {
        return globalSegment(o, robot, f).overlaps(mapped.segment.projectedOnto(f(0), f(1)), tolerance);
    }
    std::vector<Eigen::Vector3d> globalBoundary(const Observation &, const Eigen::Vector3d &) const { return {}; }
};

struct PlaneTraits {
    using Observation = PlaneObservation;
    static constexpr FeatureKind kind = FeatureKind::Plane;
    static constexpr int dim = 3;
    PlaneModel model;
    double polarAngle = 0.0; ///< [rad] see EkfSlamOptions::planePolarAngle

    static bool valid(const Observation &o) { return o.z.allFinite() && o.noise.allFinite(); }
    // (ρ, n): the unit normal makes θ's seam and the poles harmless.
    static void embed(const Eigen::VectorXd &f, double *out)
    {
        out[0] = f(0);
        out[1] = std::cos(f(1)) * std::sin(f(2));
        out[2] = std::sin(f(1)) * std::sin(f(2));
        out[3] = std::cos(f(2));
    }
    LinearisedObservation linearise(const Eigen::Vector3d &robot, int ro, const Eigen::VectorXd &f,
                                    int fo, const Observation &o) const
    {
        const auto p = model.predict(robot, f.head<3>());
        LinearisedObservation L = linearised(PlaneModel::residual(o.z, p.z), o.noise, p, ro, fo);
        // A floor or ceiling (normal within polarAngle of ±z): θ is the azimuth of an almost
        // vertical normal, i.e. noise; fed to the filter it would make P confident about a
        // meaningless angle and later sightings would fail the gate. Only ρ and φ are used.
        if (std::abs(std::cos(o.z(2))) > std::cos(polarAngle) || std::abs(std::cos(p.z(2))) > std::cos(polarAngle)) {
            const int rows[2] = {0, 2};
            LinearisedObservation R;
            R.innovation = Eigen::Vector2d(L.innovation(0), L.innovation(2));
            R.noise = Eigen::Matrix2d::Zero();
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b)
                    R.noise(a, b) = L.noise(rows[a], rows[b]);
            for (int k = 0; k < 2; ++k) {
                R.blocks[k].offset = L.blocks[k].offset;
                R.blocks[k].H = Eigen::MatrixXd(2, L.blocks[k].H.cols());
                R.blocks[k].H.row(0) = L.blocks[k].H.row(0);
                R.blocks[k].H.row(1) = L.blocks[k].H.row(2);
            }
            R.blockCount = 2;
            return R;
        }
        return L;
    }
    InverseResult inverse(const Eigen::Vector3d &robot, const Observation &o) const
    {
        return toInverse(model.inverse(robot, o.z), o.noise);
    }
    static int signature(const Observation &) { return -1; }
    // Same (ρ, θ, φ) but apart in the plane (two tables, two walls of a corridor's ends):
    // different features, like collinear segments that do not overlap.
    bool extentCompatible(const EkfSlam::FeatureRecord &mapped, const Eigen::VectorXd &f, const Observation &o,
                          const Eigen::Vector3d &robot, double tolerance) const
    {
        return boundariesOverlap(mapped.boundary, globalBoundary(o, robot), f.head<3>(), tolerance);
    }
    static LineSegment globalSegment(const Observation &, const Eigen::Vector3d &,
                                     const Eigen::VectorXd &)
    {
        return {};
    }
    std::vector<Eigen::Vector3d> globalBoundary(const Observation &o, const Eigen::Vector3d &robot) const
    {
        return transformBoundary(o.boundary, robot, model.sensorHeight());
    }
};

struct Candidate {
    int featureId = 0;
    double d2 = kInfinity;
    LinearisedObservation obs;
};

// Joint compatibility branch and bound (Neira & Tardós 2001): the largest set of pairings
// that is jointly inside the χ² gate; ties go to the smaller joint distance.
class JointCompatibility {
public:
    JointCompatibility(const EkfState &state, const std::vector<std::vector<Candidate>> &candidates,
                       double probability)
        : state_(state), candidates_(candidates), probability_(probability),
          current_(candidates.size(), -1), best_(candidates.size(), -1)
    {
    }

    std::vector<int> solve()
    {
        recurse(0, 0);
        return best_;
    }

private:
    void recurse(size_t i, int pairs)
    {
        if (i == candidates_.size()) {
            const double d2 = pairs > 0 ? jointDistance() : 0.0;
            if (pairs > bestPairs_ || (pairs == bestPairs_ && d2 < bestD2_)) {
                bestPairs_ = pairs;
                bestD2_ = d2;
                best_ = current_;
            }
            return;
        }
        for (size_t c = 0; c < candidates_[i].size(); ++c) {
            const int fid = candidates_[i][c].featureId;
            bool used = false;
            for (size_t k = 0; k < i; ++k)
                used = used || (current_[k] >= 0 && candidates_[k][static_cast<size_t>(current_[k])].featureId == fid);
            if (used)
                continue;
            current_[i] = static_cast<int>(c);
            if (jointlyCompatible())
                recurse(i + 1, pairs + 1);
            current_[i] = -1;
        }
        const int remaining = static_cast<int>(candidates_.size() - i - 1);
        if (pairs + remaining >= bestPairs_)
            recurse(i + 1, pairs);
    }

    std::vector<LinearisedObservation> stack(int &dof) const
    {
        std::vector<LinearisedObservation> s;
        dof = 0;
        for (size_t k = 0; k < current_.size(); ++k)
            if (current_[k] >= 0) {
                s.push_back(candidates_[k][static_cast<size_t>(current_[k])].obs);
                dof += s.back().dimension();
            }
        return s;
    }
    double jointDistance() const
    {
        int dof = 0;
        return jointMahalanobis2(state_, stack(dof));
    }
    bool jointlyCompatible() const
    {
        int dof = 0;
        const auto s = stack(dof);
        return jointMahalanobis2(state_, s) < chiSquareQuantile(dof, probability_);
    }

    const EkfState &state_;
    const std::vector<std::vector<Candidate>> &candidates_;
    double probability_;
    std::vector<int> current_;
    std::vector<int> best_;
    int bestPairs_ = -1;
    double bestD2_ = kInfinity;
};

} // namespace

EkfSlam::EkfSlam(EkfSlamOptions options) : options_(options), motion_(options.motion)
{
    if (options_.reserveState > 0)
        state_.reserve(options_.reserveState);
}

EkfSlam::RobotRecord *EkfSlam::findRobot(int robotId)
{
    for (auto &r : robots_)
        if (r.id == robotId)
            return &r;
    return nullptr;
}

const EkfSlam::RobotRecord *EkfSlam::findRobot(int robotId) const
{
    for (const auto &r : robots_)
        if (r.id == robotId)
            return &r;
    return nullptr;
}

std::optional<std::string> EkfSlam::addRobot(int robotId, const Eigen::Vector3d &pose,
                                             const Eigen::Matrix3d &covariance, double time)
{
    if (findRobot(robotId))
        return "robot " + std::to_string(robotId) + " is already in the filter";
    if (!pose.allFinite() || !covariance.allFinite())
        return "initial pose of robot " + std::to_string(robotId) + " is not finite";
    Eigen::Vector3d p = pose;
    p(2) = normaliseAngle(p(2));
    RobotRecord r;
    r.id = robotId;
    r.offset = state_.appendUncorrelated(p, covariance);
    r.lastAccepted = time;
    robots_.push_back(r);
    rebuildAngleIndices();
    return std::nullopt;
}

bool EkfSlam::hasRobot(int robotId) const
{
    return findRobot(robotId) != nullptr;
}

int EkfSlam::robotOffset(int robotId) const
{
    const auto *r = findRobot(robotId);
    return r ? r->offset : -1;
}

Eigen::Vector3d EkfSlam::robotPose(int robotId) const
{
    const auto *r = findRobot(robotId);
    return r ? Eigen::Vector3d(state_.mean().segment<3>(r->offset)) : Eigen::Vector3d::Zero();
}

Eigen::Matrix3d EkfSlam::robotCovariance(int robotId) const
{
    const auto *r = findRobot(robotId);
    return r ? Eigen::Matrix3d(state_.covarianceBlock(r->offset, 3, r->offset, 3))
             : Eigen::Matrix3d::Zero();
}

std::optional<std::string> EkfSlam::predict(int robotId, const OdometryIncrement &u, double)
{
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

void EkfSlam::reject(const std::string &reason, int count)
{
    stats_.rejected[reason] += count;
}

void EkfSlam::rebuildAngleIndices()
{
    angleIndices_.clear();
    for (const auto &r : robots_)
        angleIndices_.push_back(r.offset + 2);
    for (const auto &f : features_)
        if (f.kind != FeatureKind::Point)
            angleIndices_.push_back(f.offset + 1);
}

void EkfSlam::normaliseFeatureParameters()
{
    // Keep lines and planes at ρ ≥ 0 (SPEC §7): flipping the normal is a reparametrisation
    // whose Jacobian is a sign change of ρ (and of φ for planes).
    auto &x = state_.mean();
    for (const auto &f : features_) {
        if (f.kind == FeatureKind::Point || x(f.offset) >= 0.0)
            continue;
        state_.negateEntry(f.offset);
        x(f.offset + 1) = normaliseAngle(x(f.offset + 1) + std::numbers::pi);
        if (f.kind == FeatureKind::Plane) {
            state_.negateEntry(f.offset + 2);
            x(f.offset + 2) += std::numbers::pi; // −φ + π
        }
    }
}

void EkfSlam::noteUpdate(const UpdateResult &result, const std::vector<int> &touchedOffsets)
{
    ++stats_.updates;
    if (!result.ok) {
        ++stats_.failedUpdates;
        stats_.lastError = result.error;
        return;
    }
    for (double &s : shiftSinceBuild_)
        s += result.maxCorrection;
    normaliseFeatureParameters();
    if (!options_.checkConsistency)
        return;
    for (const int o : touchedOffsets) {
        for (int k = 0; k < 2; ++k) {
            const double v = state_.covariance(o + k, o + k);
            if (!(v > 0.0) || !std::isfinite(v) || !std::isfinite(state_.mean()(o + k))) {
                ++stats_.consistencyFailures;
                stats_.lastError = "covariance lost positivity at state index " + std::to_string(o + k);
                return;
            }
        }
    }
}

UpdateResult EkfSlam::applyLinearised(const std::vector<LinearisedObservation> &observations)
{
    if (observations.empty())
        return {true, {}, 0.0, 0.0};
    std::vector<int> touched;
    for (const auto &o : observations)
        for (int b = 0; b < o.blockCount; ++b)
            touched.push_back(o.blocks[static_cast<size_t>(b)].offset);
    const UpdateResult result = state_.update(observations, options_.covarianceForm, angleIndices_);
    noteUpdate(result, touched);
    return result;
}

int EkfSlam::appendFeatureRecord(FeatureKind kind, int offset, int signature)
{
    FeatureRecord rec;
    rec.id = nextFeatureId_++;
    rec.kind = kind;
    rec.offset = offset;
    rec.signature = signature;
    rec.observations = 1;
    featureById_[rec.id] = static_cast<int>(features_.size());
    features_.push_back(rec);
    if (signature >= 0)
        signatureToFeature_[signature] = rec.id;
    indexDirty_[indexSlot(kind)] = true;
    rebuildAngleIndices();
    ++stats_.featuresAugmented;
    return rec.id;
}

int EkfSlam::addFeature(FeatureKind kind, const Eigen::VectorXd &params,
                        const Eigen::MatrixXd &covariance, int signature, const LineSegment &segment)
{
    const int offset = state_.appendUncorrelated(params, covariance);
    const int id = appendFeatureRecord(kind, offset, signature);
    if (kind == FeatureKind::Line)
        features_.back().segment = segment.projectedOnto(params(0), params(1));
    return id;
}

void EkfSlam::removeFeatureAt(int index)
{
    const FeatureRecord rec = features_[static_cast<size_t>(index)];
    const int dim = featureDimension(rec.kind);
    state_.removeBlock(rec.offset, dim);
    features_.erase(features_.begin() + index);
    for (auto &f : features_)
        if (f.offset > rec.offset)
            f.offset -= dim;
    for (auto &r : robots_)
        if (r.offset > rec.offset)
            r.offset -= dim;
    featureById_.clear();
    for (size_t i = 0; i < features_.size(); ++i)
        featureById_[features_[i].id] = static_cast<int>(i);
    if (rec.signature >= 0) {
        const auto it = signatureToFeature_.find(rec.signature);
        if (it != signatureToFeature_.end() && it->second == rec.id)
            signatureToFeature_.erase(it);
    }
    indexDirty_[indexSlot(rec.kind)] = true;
    rebuildAngleIndices();
}

int EkfSlam::featureCount(FeatureKind kind) const
{
    return static_cast<int>(std::count_if(features_.begin(), features_.end(),
                                          [&](const auto &f) { return f.kind == kind; }));
}

bool EkfSlam::robotIsSuspect(const RobotRecord &robot) const
{
    return options_.recovery.enabled && robot.rejectedInARow * 2 >= options_.recovery.rejectedInARow;
}

void EkfSlam::dropStaleTentatives(double time)
{
    const auto before = tentatives_.size();
    std::erase_if(tentatives_, [&](const TentativeFeature &t) {
        return time - t.lastSeen > options_.association.tentativeTimeout;
    });
    stats_.tentativesDropped += static_cast<long>(before - tentatives_.size());
}

template <class Traits> void EkfSlam::refreshIndex(const Traits &)
{
    const int slot = indexSlot(Traits::kind);
    if (!indexDirty_[slot] && shiftSinceBuild_[slot] < options_.association.indexMargin)
        return;
    const int edim = indices_[slot].dimension();
    std::vector<double> coords;
    std::vector<int> keys;
    double maxVar = 0.0;
    for (const auto &f : features_) {
        if (f.kind != Traits::kind)
            continue;
        const size_t at = coords.size();
        coords.resize(at + static_cast<size_t>(edim));
        Traits::embed(state_.mean().segment(f.offset, Traits::dim), coords.data() + at);
        keys.push_back(f.id);
        double trace = 0.0;
        for (int k = 0; k < Traits::dim; ++k)
            trace += state_.covariance(f.offset + k, f.offset + k);
        maxVar = std::max(maxVar, trace);
    }
    indices_[slot].rebuild(std::move(coords), std::move(keys));
    ++stats_.indexRebuilds;
    maxFeatureVariance_[slot] = maxVar;
    indexDirty_[slot] = false;
    shiftSinceBuild_[slot] = 0.0;
}

template <class Traits>
int EkfSlam::augmentFeature(const RobotRecord &robot, const typename Traits::Observation &obs,
                            const Traits &traits)
{
    const Eigen::Vector3d pose = state_.mean().segment<3>(robot.offset);
    const InverseResult g = traits.inverse(pose, obs);
    const int offset = state_.appendFromObservation(g.feature, robot.offset, g.Gr, g.GzRGzT);
    const int id = appendFeatureRecord(Traits::kind, offset, Traits::signature(obs));
    auto &rec = features_[static_cast<size_t>(featureById_[id])];
    rec.segment = Traits::globalSegment(obs, pose, g.feature);
    if constexpr (Traits::kind == FeatureKind::Plane)
        rec.boundary = mergedBoundary(traits.globalBoundary(obs, pose), {}, g.feature);
    return id;
}

template <class Traits>
ObservationOutcome EkfSlam::observeFeatures(int robotId, double time,
                                            const std::vector<typename Traits::Observation> &all,
                                            const Traits &traits)
{
    ObservationOutcome outcome;
    const double tStart = threadSeconds();
    RobotRecord *robot = findRobot(robotId);
    if (!robot) {
        reject("observation by an unknown robot", static_cast<int>(all.size()));
        outcome.rejected = static_cast<int>(all.size());
        return outcome;
    }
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
    if (obs.empty())
        return outcome;

    const auto &ao = options_.association;
    const bool known = ao.method == AssociationMethod::KnownIds;
    const int zdim = static_cast<int>(obs.front().z.size());
    const double gate = chiSquareQuantile(zdim, ao.gateProbability);
    const double newGate = chiSquareQuantile(zdim, ao.newFeatureProbability);
    const int slot = indexSlot(Traits::kind);
    const size_t M = obs.size();
    dropStaleTentatives(time);

    std::vector<std::vector<Candidate>> candidates;
    std::vector<int> choice;
    std::vector<double> minD2;
    std::vector<bool> near;
    std::vector<bool> unseenSignature;
    std::vector<bool> inconsistent;
    std::vector<bool> ambiguous;
    for (int attempt = 0; attempt < 2; ++attempt) {
        const Eigen::Vector3d pose = state_.mean().segment<3>(robot->offset);
        candidates.assign(M, {});
        minD2.assign(M, kInfinity);
        near.assign(M, false);
        unseenSignature.assign(M, false);
        if (!known)
            refreshIndex(traits);
        for (size_t i = 0; i < M; ++i) {
            const auto &o = obs[i];
            // Returns false when the feature cannot be the one seen (segments apart).
            auto consider = [&](const FeatureRecord &f) {
                ++stats_.candidatesConsidered;
                const Eigen::VectorXd params = state_.mean().segment(f.offset, Traits::dim);
                if (!traits.extentCompatible(f, params, o, pose, ao.segmentOverlapTolerance))
                    return false;
                Candidate c;
                c.featureId = f.id;
                c.obs = traits.linearise(pose, robot->offset, params, f.offset, o);
                c.d2 = mahalanobis2(state_, c.obs);
                minD2[i] = std::min(minD2[i], c.d2);
                if (c.d2 < gate || (known && !options_.gateKnownIds))
                    candidates[i].push_back(std::move(c));
                return true;
            };
            if (known) {
                const int sig = Traits::signature(o);
                const auto it = signatureToFeature_.find(sig);
                if (sig < 0 || it == signatureToFeature_.end()) {
                    unseenSignature[i] = true;
                    continue;
                }
                near[i] = true;
                consider(features_[static_cast<size_t>(featureById_[it->second])]);
                continue;
            }
            const InverseResult g = traits.inverse(pose, o);
            const Eigen::MatrixXd C = g.Gr * state_.covarianceBlock(robot->offset, 3, robot->offset, 3) *
                                          g.Gr.transpose() + g.GzRGzT;
            double q[4] = {0, 0, 0, 0};
            Traits::embed(g.feature, q);
            const double radius =
                std::max(std::sqrt(newGate * (C.trace() + maxFeatureVariance_[slot])),
                         ao.lostSearchRadius) + shiftSinceBuild_[slot];
            for (const int fid : indices_[slot].within(q, radius)) {
                const auto &f = features_[static_cast<size_t>(featureById_[fid])];
                double e[4] = {0, 0, 0, 0};
                Traits::embed(state_.mean().segment(f.offset, Traits::dim), e);
                double dist2 = 0.0;
                for (int k = 0; k < indices_[slot].dimension(); ++k)
                    dist2 += (e[k] - q[k]) * (e[k] - q[k]);
                const bool close = dist2 < ao.lostSearchRadius * ao.lostSearchRadius;
                if (consider(f) && close)
                    near[i] = true;
            }
        }
        for (auto &c : candidates)
            std::sort(c.begin(), c.end(), [](const auto &a, const auto &b) { return a.d2 < b.d2; });
        // A sighting that fits two features standing apart about equally well says nothing about
        // which one it saw: taken anyway, the wrong one turns the robot (MRCLAM: a robot that has
        // just spun round sees a tube whose bearing fits landmarks 1 m apart, and one wrong pick
        // turned it by 0.3 rad and lost it). Features close together (a cluster fused into one
        // feature, a wall in pieces) are no such risk.
        ambiguous.assign(M, false);
        if (!known && ao.ambiguityMargin > 0.0) {
            for (size_t i = 0; i < M; ++i) {
                const auto &c = candidates[i];
                if (c.size() < 2)
                    continue;
                const auto &best = features_[static_cast<size_t>(featureById_[c.front().featureId])];
                double eb[4] = {0, 0, 0, 0};
                Traits::embed(state_.mean().segment(best.offset, Traits::dim), eb);
                for (size_t k = 1; k < c.size() && c[k].d2 - c.front().d2 < ao.ambiguityMargin; ++k) {
                    const auto &f = features_[static_cast<size_t>(featureById_[c[k].featureId])];
                    double e[4] = {0, 0, 0, 0};
                    Traits::embed(state_.mean().segment(f.offset, Traits::dim), e);
                    double d2 = 0.0;
                    for (int j = 0; j < 4; ++j)
                        d2 += (e[j] - eb[j]) * (e[j] - eb[j]);
                    if (d2 > ao.ambiguityDistance * ao.ambiguityDistance) {
                        ambiguous[i] = true;
                        break;
                    }
                }
                if (ambiguous[i]) {
                    candidates[i].clear();
                    near[i] = false; // not lost: it fits too much, not too little
                }
            }
        }

        choice.assign(M, -1);
        inconsistent.assign(M, false);
        if (ao.method == AssociationMethod::Jcbb && static_cast<int>(M) <= ao.jcbbMaxMeasurements) {
            choice = JointCompatibility(state_, candidates, ao.gateProbability).solve();
        } else {
            // Greedy nearest neighbour: best pairs first, one measurement per feature.
            struct Pair {
                size_t i;
                int c;
                double d2;
            };
            std::vector<Pair> pairs;
            for (size_t i = 0; i < M; ++i)
                for (size_t c = 0; c < candidates[i].size(); ++c)
                    pairs.push_back({i, static_cast<int>(c), candidates[i][c].d2});
            std::sort(pairs.begin(), pairs.end(), [](const auto &a, const auto &b) { return a.d2 < b.d2; });
            std::vector<int> usedFeatures;
            for (const auto &p : pairs) {
                const int fid = candidates[p.i][static_cast<size_t>(p.c)].featureId;
                if (choice[p.i] >= 0 ||
                    std::find(usedFeatures.begin(), usedFeatures.end(), fid) != usedFeatures.end())
                    continue;
                choice[p.i] = p.c;
                usedFeatures.push_back(fid);
            }
        }

        // Scan consistency: pairings that each pass the gate can still disagree about where the
        // robot is (one wall taken for its neighbour). While the joint distance of the chosen set
        // fails the χ² test, drop the pairing whose removal lowers it most.
        if (!known && ao.jointConsistency) {
            for (;;) {
                std::vector<size_t> chosen;
                for (size_t i = 0; i < M; ++i)
                    if (choice[i] >= 0)
                        chosen.push_back(i);
                if (chosen.size() < 2)
                    break;
                auto jointOf = [&](size_t skip, int &dof) {
                    std::vector<LinearisedObservation> st;
                    dof = 0;
                    for (const size_t i : chosen)
                        if (i != skip) {
                            st.push_back(candidates[i][static_cast<size_t>(choice[i])].obs);
                            dof += st.back().dimension();
                        }
                    return jointMahalanobis2(state_, st);
                };
                int dof = 0;
                const double all = jointOf(M, dof);
                if (all < chiSquareQuantile(dof, ao.gateProbability))
                    break;
                size_t worst = chosen.front();
                double bestRest = kInfinity;
                for (const size_t i : chosen) {
                    int d = 0;
                    const double rest = jointOf(i, d);
                    if (rest < bestRest) {
                        bestRest = rest;
                        worst = i;
                    }
                }
                choice[worst] = -1;
                inconsistent[worst] = true;
                reject("jointly inconsistent with the scan");
            }
        }

        const bool anyMatch = std::any_of(choice.begin(), choice.end(), [](int c) { return c >= 0; });
        int nearRejections = 0;
        for (size_t i = 0; i < M; ++i)
            if (choice[i] < 0 && near[i])
                ++nearRejections;
        if (anyMatch || nearRejections == 0 || !options_.recovery.enabled)
            break;
        // Every measurement near a mapped feature failed: count towards "lost".
        if (robot->rejectedInARow == 0)
            robot->firstRejected = time;
        robot->rejectedInARow += nearRejections;
        const auto &ro = options_.recovery;
        if (attempt > 0 || robot->rejectedInARow < ro.rejectedInARow ||
            time - robot->lastAccepted < ro.minSecondsLost)
            break;
        Eigen::MatrixXd Q = Eigen::Matrix3d::Zero();
        Q.diagonal() << ro.positionSigma * ro.positionSigma, ro.positionSigma * ro.positionSigma,
            ro.headingSigma * ro.headingSigma;
        state_.addToDiagonalBlock(robot->offset, Q);
        ++stats_.recoveries;
        outcome.recovered = true;
        robot->rejectedInARow = 0;
    }

    // Update with every accepted pairing in one pass over P.
    std::vector<LinearisedObservation> stack;
    std::vector<int> matchedIds;
    std::vector<size_t> matchedObs;
    std::vector<int> touched = {robot->offset};
    for (size_t i = 0; i < M; ++i) {
        if (choice[i] < 0)
            continue;
        const auto &c = candidates[i][static_cast<size_t>(choice[i])];
        stack.push_back(c.obs);
        matchedIds.push_back(c.featureId);
        matchedObs.push_back(i);
        touched.push_back(c.obs.blocks[1].offset);
    }
    const double tAssociated = threadSeconds();
    stats_.associationSeconds += tAssociated - tStart;
    if (!stack.empty()) {
        const UpdateResult result = state_.update(stack, options_.covarianceForm, angleIndices_);
        noteUpdate(result, touched);
        stats_.updateSeconds += threadSeconds() - tAssociated;
        if (!result.ok) {
            outcome.updateFailed = true;
            reject("update refused: " + result.error, static_cast<int>(stack.size()));
            outcome.rejected += static_cast<int>(stack.size());
        } else {
            outcome.matched = static_cast<int>(stack.size());
            stats_.measurementsUsed += outcome.matched;
            robot->rejectedInARow = 0;
            robot->lastAccepted = time;
            const Eigen::Vector3d pose = state_.mean().segment<3>(robot->offset);
            for (size_t k = 0; k < matchedIds.size(); ++k) {
                auto &f = features_[static_cast<size_t>(featureById_[matchedIds[k]])];
                ++f.observations;
                if (Traits::kind == FeatureKind::Line) {
                    const Eigen::VectorXd params = state_.mean().segment(f.offset, Traits::dim);
                    f.segment = LineSegment::merged(
                        f.segment, Traits::globalSegment(obs[matchedObs[k]], pose, params),
                        params(0), params(1));
                }
                if constexpr (Traits::kind == FeatureKind::Plane) {
                    const Eigen::Vector3d params = state_.mean().segment<3>(f.offset);
                    f.boundary = mergedBoundary(f.boundary, traits.globalBoundary(obs[matchedObs[k]], pose), params);
                }
            }
        }
    }

    // Unmatched measurements: new features, tentative ones, or rejections.
    std::vector<int> touchedTentatives;
    for (size_t i = 0; i < M; ++i) {
        if (choice[i] >= 0)
            continue;
        if (known) {
            if (unseenSignature[i] && Traits::signature(obs[i]) >= 0) {
                augmentFeature(*robot, obs[i], traits);
                ++outcome.augmented;
            } else {
                reject(Traits::signature(obs[i]) < 0 ? "missing signature" : "outside the gate");
                ++outcome.rejected;
            }
            continue;
        }
        if (inconsistent[i]) {
            ++outcome.rejected; // counted above; it matched something, so it is no new feature
            continue;
        }
        if (ambiguous[i]) {
            reject("fits features apart equally well");
            ++outcome.rejected;
            continue;
        }
        if (minD2[i] < newGate) {
            reject(minD2[i] < gate ? "lost to a better pairing" : "ambiguous");
            ++outcome.rejected;
            continue;
        }
        const Eigen::Vector3d pose = state_.mean().segment<3>(robot->offset);
        const InverseResult g = traits.inverse(pose, obs[i]);
        const LineSegment seg = Traits::globalSegment(obs[i], pose, g.feature);
        const std::vector<Eigen::Vector3d> boundary = traits.globalBoundary(obs[i], pose);
        double e[4] = {0, 0, 0, 0};
        Traits::embed(g.feature, e);
        int best = -1;
        double bestDist = ao.tentativeMatchDistance;
        for (size_t t = 0; t < tentatives_.size(); ++t) {
            const auto &tf = tentatives_[t];
            if (tf.kind != Traits::kind ||
                std::find(touchedTentatives.begin(), touchedTentatives.end(), static_cast<int>(t)) !=
                    touchedTentatives.end())
                continue;
            double d = 0.0;
            if constexpr (Traits::kind == FeatureKind::Line) {
                // Origin-free test: distance of the new segment's end points from the tentative
                // line, and the angle between them. A difference in global ρ would carry the
                // lever arm of the α error (σ_ρ ≈ |foot point − segment| σ_α), so far from the
                // origin the same wall seen twice failed a ρ test and never got validated.
                if (!seg.overlaps(tf.segment.projectedOnto(g.feature(0), g.feature(1)), ao.segmentOverlapTolerance))
                    continue;
                const double ta = tf.params(1);
                const Eigen::Vector2d n(std::cos(ta), std::sin(ta));
                const double da = std::abs(normaliseAngle(g.feature(1) - ta));
                if (da > ao.tentativeLineAngle)
                    continue;
                d = std::max(std::abs(n.dot(seg.a) - tf.params(0)), std::abs(n.dot(seg.b) - tf.params(0)));
            } else {
                if (Traits::kind == FeatureKind::Plane &&
                    !boundariesOverlap(tf.boundary, boundary, g.feature, ao.segmentOverlapTolerance))
                    continue;
                double et[4] = {0, 0, 0, 0};
                Traits::embed(tf.params, et);
                for (int k = 0; k < 4; ++k)
                    d += (et[k] - e[k]) * (et[k] - e[k]);
                d = std::sqrt(d);
            }
            if (d < bestDist) {
                bestDist = d;
                best = static_cast<int>(t);
            }
        }
        if (best < 0) {
            TentativeFeature tf;
            tf.kind = Traits::kind;
            tf.params = g.feature;
            tf.observations = 1;
            tf.lastSeen = time;
            tf.segment = seg;
            tf.boundary = boundary;
            tentatives_.push_back(tf);
            best = static_cast<int>(tentatives_.size() - 1);
        } else {
            auto &tf = tentatives_[static_cast<size_t>(best)];
            ++tf.observations;
            tf.lastSeen = time;
            // Follow the latest sighting, so the robot's drift during validation does not add up.
            tf.params = g.feature;
            if (Traits::kind == FeatureKind::Line)
                tf.segment = LineSegment::merged(tf.segment, seg, g.feature(0), g.feature(1));
            if (Traits::kind == FeatureKind::Plane)
                tf.boundary = mergedBoundary(tf.boundary, boundary, g.feature);
        }
        touchedTentatives.push_back(best);
        ++outcome.tentative;
        if (tentatives_[static_cast<size_t>(best)].observations >= ao.validationObservations &&
            !robotIsSuspect(*robot)) {
            const LineSegment extent = tentatives_[static_cast<size_t>(best)].segment;
            const std::vector<Eigen::Vector3d> area = tentatives_[static_cast<size_t>(best)].boundary;
            const int id = augmentFeature(*robot, obs[i], traits);
            if (Traits::kind == FeatureKind::Line) {
                auto &f = features_[static_cast<size_t>(featureById_[id])];
                const Eigen::VectorXd params = state_.mean().segment(f.offset, Traits::dim);
                f.segment = LineSegment::merged(f.segment, extent, params(0), params(1));
            }
            if (Traits::kind == FeatureKind::Plane) {
                auto &f = features_[static_cast<size_t>(featureById_[id])];
                f.boundary = mergedBoundary(f.boundary, area, state_.mean().segment<3>(f.offset));
            }
            tentatives_[static_cast<size_t>(best)].observations = -1; // consumed
            ++outcome.augmented;
            --outcome.tentative;
            if (ao.mergeDuplicates)
                tryMergeAround(featureById_[id]);
        }
    }
    std::erase_if(tentatives_, [](const TentativeFeature &t) { return t.observations < 0; });
    stats_.observeSeconds += threadSeconds() - tStart;
    ++stats_.observeCalls;
    return outcome;
}

ObservationOutcome EkfSlam::observePoints(int robotId, double time,
                                          const std::vector<PointObservation> &observations)
{
    return observeFeatures(robotId, time, observations, PointTraits{});
}

ObservationOutcome EkfSlam::observeLines(int robotId, double time,
                                         const std::vector<LineObservation> &observations)
{
    return observeFeatures(robotId, time, observations, LineTraits{});
}

ObservationOutcome EkfSlam::observePlanes(int robotId, double time,
                                          const std::vector<PlaneObservation> &observations)
{
    return observeFeatures(robotId, time, observations, PlaneTraits{PlaneModel(options_.planeSensorHeight), options_.planePolarAngle});
}

ObservationOutcome EkfSlam::observeRobots(int robotId, double time,
                                          const std::vector<RobotObservation> &observations)
{
    ObservationOutcome outcome;
    const double tStart = threadSeconds();
    const RobotRecord *observer = findRobot(robotId);
    if (!observer) {
        reject("observation by an unknown robot", static_cast<int>(observations.size()));
        outcome.rejected = static_cast<int>(observations.size());
        return outcome;
    }
    const double gate = chiSquareQuantile(2, options_.association.gateProbability);
    const Eigen::Vector3d pose = state_.mean().segment<3>(observer->offset);
    std::vector<LinearisedObservation> stack;
    std::vector<int> touched = {observer->offset};
    for (const auto &o : observations) {
        const RobotRecord *target = findRobot(o.targetRobot);
        if (!target || target == observer) {
            reject(target ? "robot sighted itself" : "sighting of an unknown robot");
            ++outcome.rejected;
            continue;
        }
        if (!o.z.allFinite() || !o.noise.allFinite() || o.z(0) < 0.0) {
            reject("measurement not finite or negative range");
            ++outcome.rejected;
            continue;
        }
        const auto p = RobotRangeBearingModel::predict(pose, state_.mean().segment<3>(target->offset));
        LinearisedObservation L;
        L.innovation = RobotRangeBearingModel::residual(o.z, p.z);
        L.noise = o.noise;
        L.blocks[0] = {observer->offset, p.Hobserver};
        L.blocks[1] = {target->offset, p.Htarget};
        L.blockCount = 2;
        if (mahalanobis2(state_, L) >= gate) {
            reject("robot sighting outside the gate");
            ++outcome.rejected;
            continue;
        }
        stack.push_back(std::move(L));
        touched.push_back(target->offset);
    }
    const double tAssociated = threadSeconds();
    stats_.associationSeconds += tAssociated - tStart;
    if (!stack.empty()) {
        const UpdateResult result = state_.update(stack, options_.covarianceForm, angleIndices_);
        noteUpdate(result, touched);
        stats_.updateSeconds += threadSeconds() - tAssociated;
        if (result.ok) {
            outcome.matched = static_cast<int>(stack.size());
            stats_.measurementsUsed += outcome.matched;
        } else {
            outcome.updateFailed = true;
            outcome.rejected += static_cast<int>(stack.size());
        }
    }
    (void)time;
    return outcome;
}

Eigen::MatrixXd EkfSlam::comparedRows(FeatureKind kind, const Eigen::VectorXd &params) const
{
    // A floor's θ is the azimuth of a vertical normal: two floors are compared (and fused) by
    // ρ and φ alone, like their sightings (PlaneTraits::linearise).
    if (kind == FeatureKind::Plane && std::abs(std::cos(params(2))) > std::cos(options_.planePolarAngle)) {
        Eigen::MatrixXd sel = Eigen::MatrixXd::Zero(2, 3);
        sel(0, 0) = 1.0;
        sel(1, 2) = 1.0;
        return sel;
    }
    const int dim = featureDimension(kind);
    return Eigen::MatrixXd::Identity(dim, dim);
}

bool EkfSlam::fuseFeatures(int keepIndex, int dropIndex)
{
    const FeatureRecord keep = features_[static_cast<size_t>(keepIndex)];
    const FeatureRecord drop = features_[static_cast<size_t>(dropIndex)];
    const int dim = featureDimension(keep.kind);
    // Pseudo-measurement f_keep − f_drop = 0 with (almost) no noise, then forget f_drop.
    LinearisedObservation L;
    Eigen::VectorXd diff = state_.mean().segment(keep.offset, dim) - state_.mean().segment(drop.offset, dim);
    if (keep.kind != FeatureKind::Point)
        diff(1) = normaliseAngle(diff(1));
    const Eigen::MatrixXd sel = comparedRows(keep.kind, state_.mean().segment(keep.offset, dim));
    L.innovation = -sel * diff;
    L.noise = 1e-9 * Eigen::MatrixXd::Identity(sel.rows(), sel.rows());
    L.blocks[0] = {keep.offset, sel};
    L.blocks[1] = {drop.offset, -sel};
    L.blockCount = 2;
    const UpdateResult result = state_.update({L}, options_.covarianceForm, angleIndices_);
    noteUpdate(result, {keep.offset, drop.offset});
    if (!result.ok)
        return false;
    auto &k = features_[static_cast<size_t>(keepIndex)];
    k.observations += drop.observations;
    if (k.signature < 0 && drop.signature >= 0) {
        k.signature = drop.signature;
        signatureToFeature_[drop.signature] = k.id;
    }
    if (k.kind == FeatureKind::Line) {
        const Eigen::VectorXd params = state_.mean().segment(k.offset, dim);
        k.segment = LineSegment::merged(k.segment, drop.segment, params(0), params(1));
    }
    if (k.kind == FeatureKind::Plane)
        k.boundary = mergedBoundary(k.boundary, drop.boundary, state_.mean().segment<3>(k.offset));
    removeFeatureAt(dropIndex);
    ++stats_.duplicatesMerged;
    return true;
}

int EkfSlam::tryMergeAround(int featureIndex)
{
    const FeatureRecord f = features_[static_cast<size_t>(featureIndex)];
    const int dim = featureDimension(f.kind);
    const double gate = chiSquareQuantile(dim, options_.association.duplicateProbability);
    for (size_t j = 0; j < features_.size(); ++j) {
        const auto &g = features_[j];
        if (g.id == f.id || g.kind != f.kind)
            continue;
        if (f.signature >= 0 && g.signature >= 0 && f.signature != g.signature)
            continue;
        Eigen::VectorXd diff = state_.mean().segment(f.offset, dim) - state_.mean().segment(g.offset, dim);
        if (f.kind != FeatureKind::Point)
            diff(1) = normaliseAngle(diff(1));
        if ((comparedRows(f.kind, state_.mean().segment(f.offset, dim)) * diff).norm() >
            options_.association.lostSearchRadius)
            continue;
        if (f.kind == FeatureKind::Line &&
            !f.segment.overlaps(g.segment, options_.association.segmentOverlapTolerance))
            continue;
        if (f.kind == FeatureKind::Plane &&
            !boundariesOverlap(f.boundary, g.boundary, state_.mean().segment<3>(f.offset),
                               options_.association.segmentOverlapTolerance))
            continue;
        LinearisedObservation L;
        const Eigen::MatrixXd sel = comparedRows(f.kind, state_.mean().segment(f.offset, dim));
        L.innovation = -sel * diff;
        L.noise = Eigen::MatrixXd::Zero(sel.rows(), sel.rows());
        L.blocks[0] = {f.offset, sel};
        L.blocks[1] = {g.offset, -sel};
        L.blockCount = 2;
        const auto &ao = options_.association;
        const bool sameWall = f.kind == FeatureKind::Line && ao.lineDuplicateRho > 0.0 &&
                              std::abs(diff(0)) < ao.lineDuplicateRho &&
                              std::abs(diff(1)) < ao.lineDuplicateAlpha;
        if (!sameWall && mahalanobis2(state_, L) >= gate)
            continue;
        // Keep the older, better-observed feature.
        const bool keepOther = g.observations >= f.observations;
        if (fuseFeatures(keepOther ? static_cast<int>(j) : featureIndex,
                         keepOther ? featureIndex : static_cast<int>(j)))
            return 1;
        return 0;
    }
    return 0;
}

int EkfSlam::mergeDuplicates()
{
    int merged = 0;
    for (bool again = true; again;) {
        again = false;
        for (size_t i = 0; i < features_.size(); ++i) {
            if (tryMergeAround(static_cast<int>(i)) > 0) {
                ++merged;
                again = true;
                break;
            }
        }
    }
    return merged;
}

std::optional<std::string> EkfSlam::checkConsistency() const
{
    const int n = state_.size();
    if (!state_.mean().allFinite())
        return "state mean is not finite";
    for (int i = 0; i < n; ++i) {
        const double v = state_.covariance(i, i);
        if (!(v > 0.0) || !std::isfinite(v))
            return "covariance diagonal not positive at index " + std::to_string(i);
    }
    return std::nullopt;
}

SlamSnapshot EkfSlam::snapshot(double time) const
{
    SlamSnapshot s;
    s.time = time;
    const auto &x = state_.mean();
    for (const auto &r : robots_)
        s.robots.push_back({r.id, x.segment<3>(r.offset), state_.covarianceBlock(r.offset, 3, r.offset, 3)});
    for (const auto &f : features_) {
        const int d = featureDimension(f.kind);
        const Eigen::MatrixXd C = state_.covarianceBlock(f.offset, d, f.offset, d);
        switch (f.kind) {
        case FeatureKind::Point:
            s.points.push_back({f.id, f.signature, x.segment<2>(f.offset), C, f.observations});
            break;
        case FeatureKind::Line:
            s.lines.push_back({f.id, x.segment<2>(f.offset), C, f.segment, f.observations});
            break;
        case FeatureKind::Plane:
            s.planes.push_back({f.id, x.segment<3>(f.offset), C, f.observations, f.boundary});
            break;
        }
    }
    s.tentativeFeatures = static_cast<int>(tentatives_.size());
    s.statistics = stats_;
    return s;
}

} // namespace cairn::slam
