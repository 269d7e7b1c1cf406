#include "eval/mrclam_runner.h"

#include "slam/differential_drive_model.h"
#include "slam/ekf_slam.h"
#include "eval/trajectory_metrics.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>

namespace cairn::eval {

using namespace cairn::slam;

EkfSlamOptions defaultMrclamFilterOptions() {
  EkfSlamOptions o;
  o.motion.distanceVariancePerMetre = 0.03;
  o.motion.headingVariancePerRadian = 0.02;
  o.motion.headingVariancePerMetre = 0.05;
  o.motion.headingVariancePerSecond = 1e-5;
  o.association.gateProbability = 0.99;
  // Unknown association: a sighting that fits two landmarks 0.5 m apart within 6 in χ² (a
  // likelihood ratio under 20) is not used (see docs/experiments/slam.md, MRCLAM figures).
  o.association.ambiguityMargin = 6.0;
  return o;
}

EkfSlamOptions mrclamFilterOptions(const MrclamOptions &opt) {
  EkfSlamOptions fo = opt.filter;
  fo.association.method = opt.association;
  return fo;
}

namespace {

struct Event {
  double time;
  int robot;  // index into dataset.robots
  int kind;   // 0 odometry, 1 measurement
  size_t index;
};

struct FilterRun {
  std::map<int, std::vector<PoseSample>> samples;        // robot ID → filter samples
  std::map<int, std::vector<PoseSample>> deadReckoning;  // robot ID → odometry-only samples
  SlamSnapshot snapshot;
  double observeSeconds = 0.0;
  long observeCalls = 0;
  std::map<std::string, long> rejected;
};

Eigen::Matrix2d measurementNoise(double sr, double sb) {
  Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
  R.diagonal() << sr * sr, sb * sb;
  return R;
}

// Odometry and measurements of the selected robots in time order (ties: robot, odometry
// first, file order).
std::vector<Event> sortedEvents(const MrclamDataset &d, const std::vector<size_t> &robotIdx) {
  std::vector<Event> events;
  for (const size_t r : robotIdx) {
    const auto &log = d.robots[r];
    for (size_t i = 0; i < log.odometry.size(); ++i) events.push_back({log.odometry[i].time, static_cast<int>(r), 0, i});
    for (size_t i = 0; i < log.measurements.size(); ++i) events.push_back({log.measurements[i].time, static_cast<int>(r), 1, i});
  }
  std::sort(events.begin(), events.end(), [](const Event &a, const Event &b) {
    if (a.time != b.time) return a.time < b.time;
    if (a.robot != b.robot) return a.robot < b.robot;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.index < b.index;
  });
  return events;
}

// The measurements of one robot at one instant (events[e] onwards) as one batch; returns the
// index of the first event after it.
size_t collectBatch(const std::vector<Event> &events, size_t e, const MrclamRobotLog &log, const MrclamOptions &opt,
                    const std::set<int> &inRun, std::vector<PointObservation> &points, std::vector<RobotObservation> &sightings,
                    std::map<std::string, long> &rejected) {
  const Event ev = events[e];
  size_t k = e;
  for (; k < events.size() && events[k].time == ev.time && events[k].robot == ev.robot && events[k].kind == 1; ++k) {
    const auto &m = log.measurements[events[k].index];
    const Eigen::Vector2d z(m.range, m.bearing);
    if (m.subject >= 1 && m.subject <= 5) {
      if (!opt.robotSightings || opt.alone || !inRun.count(m.subject)) {
        ++rejected["sighting of a robot not in this filter"];
        continue;
      }
      sightings.push_back({m.subject, z, measurementNoise(opt.robotRangeSigma, opt.robotBearingSigma)});
    } else {
      const double base = opt.association == AssociationMethod::KnownIds ? opt.rangeSigma : opt.rangeSigmaUnknownAssociation;
      const double sr = base + opt.rangeSigmaPerMetre * m.range;
      const int signature = opt.association == AssociationMethod::KnownIds ? m.subject : -1;
      points.push_back({z, measurementNoise(sr, opt.bearingSigma), signature});
    }
  }
  return k;
}

SlamSnapshot finalSnapshot(const EkfSlam &slam, double time) {
  SlamSnapshot snapshot = slam.snapshot(time);
  if (const auto bad = slam.checkConsistency()) {
    ++snapshot.statistics.consistencyFailures;
    snapshot.statistics.lastError = *bad;
  }
  return snapshot;
}

// One pass of the filter over the selected robots' events: the filter, each robot's state
// and what the run records. Its steps share this state, so they are members.
class FilterReplay {
 public:
  FilterReplay(const MrclamDataset &d, const MrclamOptions &opt) : d_(d), opt_(opt), slam_(mrclamFilterOptions(opt)) {}

  // Every robot starts at its ground truth at t0; false (error set) where there is none.
  bool addRobots(const std::vector<size_t> &robotIdx, double t0, std::string &error) {
    const double s0 = opt_.initialPoseSigma;
    for (const size_t r : robotIdx) {
      const auto &log = d_.robots[r];
      const auto start = MrclamDataset::interpolate(log.groundTruth, t0, 1.0);
      if (!start) {
        error = "no ground truth for robot " + std::to_string(log.robot) + " at the start";
        return false;
      }
      const Eigen::Vector3d pose(start->x, start->y, start->theta);
      slam_.addRobot(log.robot, pose, Eigen::Vector3d(s0 * s0, s0 * s0, s0 * s0).asDiagonal(), t0);
      robots_[static_cast<int>(r)] = {log.robot, t0, 0.0, 0.0, pose};
    }
    for (const auto &[r, rs] : robots_) inRun_.insert(rs.id);
    nextSample_ = t0;
    lastDuplicateCheck_ = t0;
    return true;
  }

  // Handles events[e] (an odometry command, or a batch of measurements); returns the
  // index of the next event.
  size_t handle(const std::vector<Event> &events, size_t e) {
    const Event ev = events[e];
    sampleUpTo(ev.time);
    const auto &log = d_.robots[static_cast<size_t>(ev.robot)];
    if (ev.kind == 0) {
      advance(ev.robot, ev.time);
      auto &rs = robots_[ev.robot];
      rs.v = log.odometry[ev.index].v;
      rs.omega = log.odometry[ev.index].omega;
      return e + 1;
    }
    // All measurements of this robot at this instant form one batch.
    std::vector<PointObservation> points;
    std::vector<RobotObservation> sightings;
    const size_t next = collectBatch(events, e, log, opt_, inRun_, points, sightings, run_.rejected);
    advance(ev.robot, ev.time);
    observe(log.robot, ev.time, points, sightings);
    return next;
  }

  FilterRun finish(double lastTime) {
    if (opt_.association != AssociationMethod::KnownIds) slam_.mergeDuplicates();
    run_.snapshot = finalSnapshot(slam_, lastTime);
    return std::move(run_);
  }

 private:
  struct RobotState {
    int id;
    double lastTime;
    double v = 0.0, omega = 0.0;
    Eigen::Vector3d deadReckoning;
  };

  // Predicts robot r (dataset index) and its dead reckoning forward to t with the
  // command in force.
  void advance(int r, double t) {
    auto &rs = robots_[r];
    const double dt = t - rs.lastTime;
    if (dt <= 0.0) return;
    const auto u = OdometryIncrement::fromVelocity(rs.v, rs.omega, dt);
    slam_.predict(rs.id, u, t);
    rs.deadReckoning = DifferentialDriveModel::predict(rs.deadReckoning, u);
    rs.lastTime = t;
  }

  // Records the trajectory samples (filter and dead reckoning against ground truth) due
  // up to t, every trajectoryPeriod.
  void sampleUpTo(double t) {
    while (nextSample_ <= t) {
      for (const auto &[r, rs] : robots_) {
        const auto gt = MrclamDataset::interpolate(d_.robots[static_cast<size_t>(r)].groundTruth, nextSample_);
        if (!gt) continue;
        const Eigen::Vector3d truth(gt->x, gt->y, gt->theta);
        run_.samples[rs.id].push_back({nextSample_, slam_.robotPose(rs.id), truth, slam_.robotCovariance(rs.id)});
        run_.deadReckoning[rs.id].push_back({nextSample_, rs.deadReckoning, truth, Eigen::Matrix3d::Zero()});
      }
      nextSample_ += opt_.trajectoryPeriod;
    }
  }

  // One batch into the filter (timed): landmark points, then sightings of robots (each
  // sighted robot predicted to the same instant first), then the periodic duplicate merge.
  void observe(int robot, double time, const std::vector<PointObservation> &points,
               const std::vector<RobotObservation> &sightings) {
    const auto started = std::chrono::steady_clock::now();
    if (!points.empty()) {
      slam_.observePoints(robot, time, points);
      ++run_.observeCalls;
    }
    if (!sightings.empty()) {
      for (const auto &s : sightings)
        for (auto &[r, rs] : robots_)
          if (rs.id == s.targetRobot) advance(r, time);
      slam_.observeRobots(robot, time, sightings);
      ++run_.observeCalls;
    }
    if (opt_.association != AssociationMethod::KnownIds && time - lastDuplicateCheck_ > opt_.duplicateCheckPeriod) {
      slam_.mergeDuplicates();
      lastDuplicateCheck_ = time;
    }
    run_.observeSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }

  const MrclamDataset &d_;
  const MrclamOptions &opt_;
  EkfSlam slam_;
  std::map<int, RobotState> robots_;  // dataset index → state
  std::set<int> inRun_;               // robot IDs in this filter
  FilterRun run_;
  double nextSample_ = 0.0;
  double lastDuplicateCheck_ = 0.0;
};

FilterRun runFilter(const MrclamDataset &d, const std::vector<size_t> &robotIdx, const MrclamOptions &opt, std::string &error) {
  const std::vector<Event> events = sortedEvents(d, robotIdx);
  if (events.empty()) {
    error = "no odometry or measurements in the selected robots";
    return {};
  }
  const double t0 = events.front().time;
  const double tEnd = opt.endTime > 0 ? t0 + opt.endTime : std::numeric_limits<double>::infinity();
  FilterReplay replay(d, opt);
  if (!replay.addRobots(robotIdx, t0, error)) return {};
  for (size_t e = 0; e < events.size();) {
    if (events[e].time > tEnd) break;
    e = replay.handle(events, e);
  }
  return replay.finish(events.back().time);
}

struct LandmarkScore {
  double sumSquared = 0.0;
  int count = 0;
  int duplicates = 0;
};

// Known IDs pair a point with its own landmark; otherwise with the nearest true landmark.
// Every mapped point beyond one per real landmark counts as a duplicate.
LandmarkScore scoreLandmarks(const MrclamDataset &d, const SlamSnapshot &s) {
  LandmarkScore score;
  std::set<int> claimed;
  for (const auto &p : s.points) {
    int subject = p.signature;
    if (!d.landmarks.count(subject)) {
      double best = std::numeric_limits<double>::infinity();
      for (const auto &[id, pos] : d.landmarks) {
        const double dist = (pos - p.position).norm();
        if (dist < best) {
          best = dist;
          subject = id;
        }
      }
    }
    if (!d.landmarks.count(subject)) continue;
    score.sumSquared += (d.landmarks.at(subject) - p.position).squaredNorm();
    ++score.count;
    if (!claimed.insert(subject).second) ++score.duplicates;
  }
  return score;
}

}  // namespace

RunReport runMrclam(const MrclamOptions &options) {
  const auto loaded = loadMrclam(options.dataDirectory, options.robots);
  if (!loaded.dataset) {
    RunReport r;
    r.error = loaded.error;
    return r;
  }
  return runMrclam(*loaded.dataset, options);
}

RunReport runMrclam(const MrclamDataset &d, const MrclamOptions &opt) {
  RunReport report;
  const auto wallStart = std::chrono::steady_clock::now();
  const char *assoc = opt.association == AssociationMethod::KnownIds           ? "known"
                      : opt.association == AssociationMethod::NearestNeighbour ? "unknown-nn"
                                                                               : "unknown-jcbb";
  report.mode = std::string(opt.alone ? "alone" : "together") + ", association " + assoc;
  std::vector<std::vector<size_t>> groups;
  if (opt.alone) {
    for (size_t r = 0; r < d.robots.size(); ++r) groups.push_back({r});
  } else {
    std::vector<size_t> all(d.robots.size());
    for (size_t r = 0; r < all.size(); ++r) all[r] = r;
    groups.push_back(all);
  }
  report.rejected = d.rejected;
  double observeSeconds = 0.0;
  long observeCalls = 0;
  LandmarkScore total;
  for (const auto &group : groups) {
    std::string error;
    FilterRun run = runFilter(d, group, opt, error);
    if (!error.empty()) {
      report.error = error;
      return report;
    }
    observeSeconds += run.observeSeconds;
    observeCalls += run.observeCalls;
    for (const auto &[id, samples] : run.samples) {
      const TrajectoryErrors fe = evaluateTrajectory(samples, opt.rpeWindow);
      const TrajectoryErrors de = evaluateTrajectory(run.deadReckoning[id], opt.rpeWindow);
      RobotFigures rr;
      setSlamErrors(rr, fe);
      rr.deadReckoningAteRmse = de.ateAligned;
      for (const auto &s : samples) rr.trajectory.push_back({s.time, s.estimate(0), s.estimate(1), s.estimate(2)});
      report.robots[id] = std::move(rr);
    }
    const LandmarkScore ls = scoreLandmarks(d, run.snapshot);
    total.sumSquared += ls.sumSquared;
    total.count += ls.count;
    total.duplicates += ls.duplicates;
    report.features.points += static_cast<int>(run.snapshot.points.size());
    report.features.lines += static_cast<int>(run.snapshot.lines.size());
    report.features.planes += static_cast<int>(run.snapshot.planes.size());
    const auto &st = run.snapshot.statistics;
    for (const auto &[reason, count] : st.rejected) report.rejected["filter: " + reason] += count;
    for (const auto &[reason, count] : run.rejected) report.rejected["runner: " + reason] += count;
    report.recoveries += st.recoveries;
    report.consistencyFailures += st.consistencyFailures;
    report.counters["duplicates_merged"] += st.duplicatesMerged;
    report.counters["features_augmented"] += st.featuresAugmented;
  }
  report.landmarks.mapped = total.count;
  report.landmarks.rmse = total.count > 0 ? std::sqrt(total.sumSquared / total.count) : 0.0;
  report.features.duplicates = total.duplicates;
  report.updateMicrosMean = observeCalls > 0 ? 1e6 * observeSeconds / static_cast<double>(observeCalls) : 0.0;
  report.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  report.ok = true;
  return report;
}

}  // namespace cairn::eval
