#include "eval/aerial_tracking.h"

#include "eval/trajectory_metrics.h"
#include "fusion/inertial_odometry.h"
#include "sim/simulator.h"
#include "slam/angle.h"
#include "slam/ekf_slam.h"
#include "slam/laser_line_extractor.h"
#include "slam/odometry_increment.h"

#include "cr_tracking.h"
#include "modules/mod_waypoint_navigation.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace cairn::eval {
namespace {

constexpr int kGround = 1;
constexpr int kAerial = 2;
constexpr double kCalibrationSeconds = 2.0;  ///< on the ground before take-off: the IMU's biases
constexpr double kFlyingAltitude = 0.1;      ///< [m] the inertial odometry counts samples above it as flight

sim::RobotOptions groundRobot(const AerialTrackingOptions &o) {
  sim::RobotOptions r;
  r.name = "pioneer";
  r.start = {o.squareCorner.x(), o.squareCorner.y(), 0.0};
  r.seed = sim::Rng::derive(o.seed, 1);
  // The thesis's Pioneer: wheel encoders and a SICK laser; nothing else is read here.
  sim::SensorSetOptions &s = r.sensors;
  s.ultrasonic.enabled = s.infrared.enabled = s.bumpers.enabled = s.compass.enabled = false;
  s.gyro.enabled = s.accelerometer.enabled = s.landmarks.enabled = s.battery.enabled = false;
  return r;
}

sim::AerialRobotOptions aerialRobot(const AerialTrackingOptions &o, sim::Rng &spread) {
  sim::AerialRobotOptions a;
  a.start = {o.squareCorner.x() - 0.8, o.squareCorner.y() + 0.3, 0.0};
  a.seed = sim::Rng::derive(o.seed, 2);
  a.imu.accelBiasX = spread.gaussian(o.accelBiasSigma);
  a.imu.accelBiasY = spread.gaussian(o.accelBiasSigma);
  a.imu.gyroBias = spread.gaussian(o.gyroBiasSigma);
  a.body.rotorDrag *= 1.0 + spread.gaussian(o.rotorDragRelativeSigma);
  return a;
}

/// The odometry's settings from the simulator's noise models (never from a run's outcome).
fusion::InertialOdometryOptions inertialOptions(const AerialTrackingOptions &o) {
  const sim::AerialRobotOptions nominal;
  fusion::InertialOdometryOptions io;
  io.rotorDrag = nominal.body.rotorDrag;
  io.rotorDragRelativeSigma = o.rotorDragRelativeSigma;
  io.accelSigma = nominal.imu.accelSigma;
  io.accelBiasRandomWalk = nominal.imu.accelBiasRandomWalk;
  io.gyroSigma = nominal.imu.gyroSigma;
  io.gyroBiasRandomWalk = nominal.imu.gyroBiasRandomWalk;
  return io;
}

std::vector<cr_waypoint> squareTour(const AerialTrackingOptions &o) {
  const float x0 = static_cast<float>(o.squareCorner.x()), y0 = static_cast<float>(o.squareCorner.y());
  const float l = static_cast<float>(o.squareSide), half = static_cast<float>(M_PI / 2);
  std::vector<cr_waypoint> tour;
  for (int lap = 0; lap < o.laps; ++lap) {
    tour.push_back({x0 + l, y0, half});
    tour.push_back({x0 + l, y0 + l, 2 * half});
    tour.push_back({x0, y0 + l, -half});
    tour.push_back({x0, y0, 0.0f});
  }
  return tour;
}

Eigen::Vector3d poseOf(const sim::Pose2D &p) { return {p.x, p.y, p.theta}; }

}  // namespace

AerialTrackingFigures runAerialTracking(const AerialTrackingOptions &o) {
  AerialTrackingFigures f;
  auto world = sim::World::load(o.worldPath);
  if (!world) {
    f.error = world.error();
    return f;
  }
  sim::Simulator simulator(std::move(world).value(), sim::SimulatorOptions{0.01, o.seed});
  const std::vector<Eigen::Vector2d> corners = {o.squareCorner, o.squareCorner + Eigen::Vector2d(o.squareSide, 0),
                                                o.squareCorner + Eigen::Vector2d(o.squareSide, o.squareSide),
                                                o.squareCorner + Eigen::Vector2d(0, o.squareSide)};
  for (const Eigen::Vector2d &corner : corners)
    if (!simulator.world().isFree(corner.x(), corner.y(), 0.4)) {
      f.error = "the square's corner (" + std::to_string(corner.x()) + ", " + std::to_string(corner.y()) +
                ") is within 0.4 m of a wall";
      return f;
    }
  sim::Rng spread(sim::Rng::derive(o.seed, 3));
  sim::Robot &ground = simulator.addRobot(groundRobot(o));
  sim::AerialRobot &aerial = simulator.addAerialRobot(aerialRobot(o, spread));
  aerial.setWatchedRobots({{kGround, &ground, true}});

  slam::EkfSlam team, alone;
  const Eigen::Matrix3d small = Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal();
  team.addRobot(kGround, poseOf(ground.pose()), small);
  team.addRobot(kAerial, poseOf(aerial.pose()), small);
  alone.addRobot(kGround, poseOf(ground.pose()), small);
  fusion::InertialOdometry imuAlone(inertialOptions(o));  // its own pose: the quad on its IMU only
  imuAlone.setPose(poseOf(aerial.pose()));
  fusion::InertialOdometry imuTeam(inertialOptions(o));  // its increments: the team filter's motion input
  slam::LaserLineExtractor extractor;
  std::vector<double> ranges;

  const std::vector<cr_waypoint> tour = squareTour(o);
  uint8_t waypoint = 0, phase = CR_NAV_IDLE;
  cr_waypoint_navigation_settings navigationSettings = *cr_waypoint_navigation_defaults();
  navigationSettings.max_v_mm_s = static_cast<uint16_t>(std::clamp(o.groundSpeed, 0.05, 2.0) * 1000.0);
  const cr_waypoint_navigation_settings *navigation = &navigationSettings;
  cr_tracking_settings tracking = *cr_tracking_defaults();
  tracking.altitude = static_cast<float>(o.altitude);

  bool touring = false, finished = false;
  double tourStart = 0.0, measuredAltitude = 0.0;
  sim::OdometryReading lastOdometry{};
  bool haveOdometry = false;
  double targetSpeed = 0.0, targetTurn = 0.0;
  long inViewSteps = 0, tourSteps = 0;
  double trackingSquares = 0.0;
  std::vector<PoseSample> aerialTracked, aerialImu, groundWith, groundWithout;

  while (simulator.time() < o.timeout && !finished) {
    simulator.step();
    const double t = simulator.time();
    for (const sim::SensorReading &reading : ground.takeReadings()) {
      if (const auto *odo = std::get_if<sim::OdometryReading>(&reading)) {
        if (haveOdometry) {
          const Eigen::Vector3d from(lastOdometry.x, lastOdometry.y, lastOdometry.theta), to(odo->x, odo->y, odo->theta);
          const double dt = odo->time - lastOdometry.time;
          for (const auto &u : slam::incrementsBetween(from, to, dt)) {
            team.predict(kGround, u, t);
            alone.predict(kGround, u, t);
          }
          if (dt > 0) {  // the target's velocity for the tracker's feed-forward, from its own reports
            targetSpeed = (to.head<2>() - from.head<2>()).norm() / dt;
            targetTurn = normaliseAngle(to(2) - from(2)) / dt;
          }
        }
        lastOdometry = *odo;
        haveOdometry = true;
        // The ground robot steers by its own SLAM pose once the quad is up.
        float v = 0.0f, w = 0.0f, distance = 0.0f;
        if (touring) {
          const Eigen::Vector3d p = alone.robotPose(kGround);
          if (!cr_waypoint_control(navigation, tour.data(), static_cast<uint8_t>(tour.size()), &waypoint, &phase,
                                   static_cast<float>(p(0)), static_cast<float>(p(1)), static_cast<float>(p(2)), &v, &w,
                                   &distance)) {
            finished = true;
            f.tourCompleted = true;
          }
        }
        ground.setVelocity(v, w);
        if (!touring) continue;
        groundWith.push_back({t, team.robotPose(kGround), poseOf(ground.pose()), team.robotCovariance(kGround)});
        groundWithout.push_back({t, alone.robotPose(kGround), poseOf(ground.pose()), alone.robotCovariance(kGround)});
      } else if (const auto *scan = std::get_if<sim::LaserScan>(&reading)) {
        ranges.assign(scan->ranges.begin(), scan->ranges.end());  // 0 = no return, as the extractor reads it
        std::vector<slam::LineObservation> lines;
        for (const auto &l : extractor.extract(ranges, scan->angleMin, scan->angleStep))
          lines.push_back(slam::toLineObservation(l, slam::kLineRhoSigmaFloor, slam::kLineAlphaSigmaFloor));
        if (!lines.empty()) {
          team.observeLines(kGround, t, lines);
          alone.observeLines(kGround, t, lines);
        }
      }
    }

    for (const sim::AerialReading &reading : aerial.takeReadings()) {
      if (const auto *imu = std::get_if<sim::AerialImuReading>(&reading)) {
        const bool flying = measuredAltitude > kFlyingAltitude;
        imuAlone.addSample(imu->time, imu->ax, imu->ay, imu->wz, flying);
        imuTeam.addSample(imu->time, imu->ax, imu->ay, imu->wz, flying);
      } else if (const auto *alt = std::get_if<sim::AltitudeReading>(&reading)) {
        measuredAltitude = alt->altitude;
      } else if (const auto *frame = std::get_if<sim::TrackerReading>(&reading)) {
        team.predictBody(kAerial, imuTeam.takeIncrement(), t);
        const Eigen::Vector3d self = team.robotPose(kAerial), target = team.robotPose(kGround);
        std::vector<slam::RobotObservation> sightings;
        // The controller takes the sighting nearest to where the filter expects the target.
        const double c = std::cos(self(2)), s = std::sin(self(2));
        const Eigen::Vector2d expected(c * (target(0) - self(0)) + s * (target(1) - self(1)),
                                       -s * (target(0) - self(0)) + c * (target(1) - self(1)));
        const sim::TrackedRobot *best = nullptr;
        for (const sim::TrackedRobot &seen : frame->seen) {
          if (seen.id != kGround) continue;
          ++f.sightings;
          slam::RobotObservation ob;
          ob.targetRobot = kGround;
          ob.kind = slam::RobotObservation::Kind::RelativePosition;
          ob.z = Eigen::Vector2d(seen.x, seen.y);
          ob.noise << seen.varX, seen.covXY, seen.covXY, seen.varY;
          ob.hasHeading = seen.hasHeading;
          ob.heading = seen.heading;
          ob.headingVariance = seen.headingSigma * seen.headingSigma;
          // The filter holds the ground robot where its last odometry report put it, up to one
          // odometry period ago: what it moved since (at its reported speed, along its heading)
          // is added to the sighting's noise rather than taken for an error of the map.
          const double age = std::max(0.0, t - lastOdometry.time);
          const Eigen::Vector2d along(std::cos(target(2) - self(2)), std::sin(target(2) - self(2)));
          ob.noise += std::pow(targetSpeed * age, 2) * along * along.transpose();
          ob.headingVariance += std::pow(targetTurn * age, 2);
          sightings.push_back(ob);
          if (!best ||
              (Eigen::Vector2d(seen.x, seen.y) - expected).norm() < (Eigen::Vector2d(best->x, best->y) - expected).norm())
            best = &seen;
        }
        if (!sightings.empty()) f.sightingsUsed += team.observeRobots(kAerial, t, sightings).matched;
        const Eigen::Vector3d own = team.robotPose(kAerial), ground1 = team.robotPose(kGround);
        cr_tracking_input in{};
        in.target_x = static_cast<float>(ground1(0));
        in.target_y = static_cast<float>(ground1(1));
        in.target_theta = static_cast<float>(ground1(2));
        in.target_v = touring ? static_cast<float>(targetSpeed) : 0.0f;
        in.target_w = touring ? static_cast<float>(targetTurn) : 0.0f;
        in.x = static_cast<float>(own(0));
        in.y = static_cast<float>(own(1));
        in.theta = static_cast<float>(own(2));
        in.altitude = static_cast<float>(frame->altitude);
        // A sighting far from the expectation (a false detection) does not steer.
        if (best && (Eigen::Vector2d(best->x, best->y) - expected).norm() < 1.0) {
          in.seen = 1;
          in.seen_x = static_cast<float>(best->x);
          in.seen_y = static_cast<float>(best->y);
          in.seen_heading = best->hasHeading ? 1 : 0;
          in.seen_heading_difference = static_cast<float>(best->heading);
        }
        cr_tracking_command command{};
        if (t >= kCalibrationSeconds) cr_tracking_control(&tracking, &in, &command);
        aerial.setCommand({command.forward, command.lateral, command.climb, command.yaw_rate});
        if (aerial.state().altitude > 0.9 * o.altitude && !touring && !finished) {
          touring = true;
          tourStart = t;
        }
        if (touring) {
          aerialTracked.push_back({t, own, poseOf(aerial.pose()), team.robotCovariance(kAerial)});
          aerialImu.push_back({t, imuAlone.pose(), poseOf(aerial.pose()), Eigen::Matrix3d::Zero()});
        }
      }
    }

    if (touring) {
      ++tourSteps;
      const sim::Pose2D &g = ground.pose();
      if (aerial.inView(g.x, g.y)) ++inViewSteps;
      // Where the quad should be: right at the commanded offset from the ground robot.
      const double c = std::cos(g.theta), s = std::sin(g.theta);
      const double wantX = g.x + c * tracking.offset_forward - s * tracking.offset_left;
      const double wantY = g.y + s * tracking.offset_forward + c * tracking.offset_left;
      trackingSquares += std::pow(aerial.pose().x - wantX, 2) + std::pow(aerial.pose().y - wantY, 2);
    }
  }
  if (!touring) {
    f.error = "the quad-rotor never reached its tracking altitude";
    return f;
  }
  if (!f.tourCompleted) f.error = "the ground robot did not finish its tour within the timeout";
  f.duration = simulator.time() - tourStart;
  f.inViewShare = tourSteps > 0 ? static_cast<double>(inViewSteps) / static_cast<double>(tourSteps) : 0.0;
  f.trackingErrorRms = tourSteps > 0 ? std::sqrt(trackingSquares / static_cast<double>(tourSteps)) : 0.0;
  const TrajectoryErrors tracked = evaluateTrajectory(aerialTracked, 1.0);
  f.aerialAteTracked = tracked.ateUnaligned;
  f.aerialNees = tracked.neesMean;
  f.aerialAteImu = evaluateTrajectory(aerialImu, 1.0).ateUnaligned;
  f.groundAteWith = evaluateTrajectory(groundWith, 1.0).ateUnaligned;
  f.groundAteWithout = evaluateTrajectory(groundWithout, 1.0).ateUnaligned;
  f.falseDetections = aerial.trackerCounters().falseDetections;
  return f;
}

}  // namespace cairn::eval
