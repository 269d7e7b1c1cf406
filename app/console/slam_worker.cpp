#include "slam_worker.h"

#include "EkfSlam.h"
#include "OdometryIncrement.h"

#include <QMetaType>
#include <QTimer>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cairn::console {

SlamWorker::SlamWorker(SlamWorkerOptions options, QObject *parent)
    : QObject(parent), options_(std::move(options)), slam_(std::make_unique<slam::EkfSlam>(options_.filter)),
      extractor_(options_.lines), throttle_(new QTimer(this))
{
    qRegisterMetaType<cairn::LaserScan>();
    qRegisterMetaType<cairn::slam::SlamSnapshot>();
    clock_.start();
    throttle_->setSingleShot(true);
    connect(throttle_, &QTimer::timeout, this, &SlamWorker::publish);
}

SlamWorker::~SlamWorker() = default;

void SlamWorker::addRobot(int robot, double x, double y, double theta, double time)
{
    const double s = options_.initialPoseSigma;
    const Eigen::Vector3d pose(x, y, theta);
    if (const auto err = slam_->addRobot(robot, pose, Eigen::Vector3d(s * s, s * s, s * s).asDiagonal(), time)) {
        emit problem(QString::fromStdString("SLAM: " + *err));
        return;
    }
    lastDataTime_ = std::max(lastDataTime_, time);
    changed();
}

void SlamWorker::deadReckoning(int robot, double x, double y, double theta, double time)
{
    ++counters_.odometryReports;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta) || !std::isfinite(time)) {
        emit problem(QString("SLAM: dead-reckoning report of robot %1 is not finite; ignored").arg(robot));
        return;
    }
    RobotTrack &t = tracks_[robot];
    const Eigen::Vector3d now(x, y, theta);
    if (t.hasReport && time < t.lastTime) {
        ++counters_.timeWentBackwards;
        return;
    }
    if (t.hasReport && slam_->hasRobot(robot)) {
        // The dead-reckoning frame is the robot's own; its increments are frame-free.
        for (const auto &u : slam::incrementsBetween(t.lastReport, now, time - t.lastTime))
            slam_->predict(robot, u, time);
        changed();
    } else if (!slam_->hasRobot(robot)) {
        ++counters_.odometryBeforeJoin;
    }
    t.lastReport = now;
    t.lastTime = time;
    t.hasReport = true;
    lastDataTime_ = std::max(lastDataTime_, time);
}

void SlamWorker::laserScan(const cairn::LaserScan &scan)
{
    ++counters_.scans;
    const int robot = scan.robot;
    if (!slam_->hasRobot(robot)) {
        ++counters_.scansOfUnknownRobots;
        return;
    }
    const auto &lines = extractor_.extract(scan.ranges, scan.angleMin, scan.angleStep);
    std::vector<slam::LineObservation> obs;
    obs.reserve(lines.size());
    for (const auto &l : lines)
        obs.push_back(slam::toLineObservation(l, options_.rhoSigmaFloor, options_.alphaSigmaFloor));
    const double time = std::max(scan.receivedAt, lastDataTime_);
    if (!obs.empty())
        slam_->observeLines(robot, time, obs);
    if (time - lastDuplicateCheck_ > options_.duplicateCheckPeriod) {
        slam_->mergeDuplicates();
        lastDuplicateCheck_ = time;
    }
    lastDataTime_ = time;
    const long failures = slam_->statistics().consistencyFailures;
    if (failures > reportedConsistencyFailures_) {
        reportedConsistencyFailures_ = failures;
        emit problem(QString::fromStdString("SLAM consistency check failed: " + slam_->statistics().lastError));
    }
    changed();
}

void SlamWorker::reset()
{
    slam_ = std::make_unique<slam::EkfSlam>(options_.filter);
    extractor_.resetStats();
    tracks_.clear();
    lastDataTime_ = 0.0;
    lastDuplicateCheck_ = 0.0;
    reportedConsistencyFailures_ = 0;
    changed();
}

void SlamWorker::publishNow()
{
    throttle_->stop();
    publish();
}

// Coalesces changes: at most one snapshot per 1/maxSnapshotRate, and the last change is
// always published (the timer fires once the interval has passed).
void SlamWorker::changed()
{
    dirty_ = true;
    if (throttle_->isActive())
        return;
    const qint64 interval = static_cast<qint64>(std::ceil(1000.0 / std::max(options_.maxSnapshotRate, 0.1)));
    const qint64 now = clock_.elapsed();
    const qint64 since = lastPublishMs_ < 0 ? interval : now - lastPublishMs_;
    if (since >= interval)
        publish();
    else
        throttle_->start(static_cast<int>(interval - since));
}

void SlamWorker::publish()
{
    if (!dirty_ && lastPublishMs_ >= 0)
        return;
    dirty_ = false;
    lastPublishMs_ = clock_.elapsed();
    ++counters_.snapshots;
    emit snapshotReady(slam_->snapshot(lastDataTime_));
}

} // namespace cairn::console
