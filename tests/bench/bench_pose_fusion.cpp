// Pose fusion (issue 16, SPEC §8): the thesis's two experiments reproduced in the
// built-in simulator over many seeds, then the filter's cost per step (Google Benchmark).
//  (a) the straight run: 700 cm along a wall at 28 cm/s past ferromagnetic zones; end
//      error across and along the corridor for wheels only, gyro only and fused;
//  (b) gyro + stereo: turns of −358° in all with a late, bounded vision heading; heading
//      RMSE for the gyro alone, vision applied on arrival and vision at its own time;
//  (c) consistency: NEES of pose and heading against the 95 % χ² bounds over the seeds,
//      and how often the estimated scale factors and gyro bias end within 2σ of the truth.
// The filter's settings come from the simulator's noise models (SimModel below), never from
// a seed's outcome. Seeds 1–10 were the development seeds; the figures printed are seeds
// 11–30 (--tuning-seeds prints 1–10 instead; --no-figures runs only the timings,
// --figures-only only the figures).
// Diagnostics: --no-zones (no magnetic interference), --no-slip-events, --per-seed (the
// straight run's end state per seed).
#include "common/angle.h"
#include "fusion/pose_fusion_filter.h"
#include "sim/simulator.h"
#include "slam/chi_square.h"
#include "core/fusion/sim_fusion_feed.h"

#include <Eigen/Cholesky>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace {

using namespace cairn;
constexpr double kDeg = M_PI / 180.0;
constexpr double kPhysicsStep = 0.01;  ///< s, the simulator's step
// Diagnostics (command line): what the figures owe to the slip events and the zones.
bool gNoSlipEvents = false, gNoZones = false, gPerSeed = false;

// ---- the simulator's models, per seed ----------------------------------------------------

/// How the simulated robots' sensor errors are drawn per seed (the "factory spread") and
/// the sensors' noise: the one source of both the simulation and the filter's settings.
struct SimModel {
  double wheelScaleSigma = 0.002;  ///< left/right wheel diameter error
  double wheelBaseSigma = 0.005;
  double gyroBiasSigma = 0.002;    ///< rad/s at power-on
  double gyroScaleSigma = 0.005;
  double accelBiasSigma = 0.03;    ///< m/s²
  double accelScaleSigma = 0.01;
  sim::BodyOptions body;           ///< slip noise
  sim::GyroOptions gyro;           ///< white noise, bias random walk
  sim::AccelerometerOptions accel;
  sim::CompassOptions compass;
  sim::VisionHeadingOptions vision;
};

SimModel simModel() {
  SimModel m;
  m.body.slipEventRate = gNoSlipEvents ? 0.0 : 0.05;  // one slip event per 20 m, each 10 cm of 10 % loss on one wheel
  m.body.slipEventLength = 0.1;
  m.body.slipEventLoss = 0.1;
  m.gyro.rateHz = 50.0;
  m.accel.rateHz = 50.0;
  m.compass.rateHz = 10.0;
  m.vision.rateHz = 5.0;
  m.vision.latency = 0.3;
  m.vision.sigmaDeg = 0.3;
  m.vision.boundDeg = 1.0;
  m.vision.dropout = 0.1;
  return m;
}

/// The filter's settings derived from the model.
fusion::PoseFusionOptions filterOptions(const SimModel &m) {
  fusion::PoseFusionOptions o;
  o.wheelBase = m.body.wheelBase;
  o.headingSigma = 0.01 * kDeg;  // the start pose is where the robot was put
  o.wheelScaleSigma = m.wheelScaleSigma;
  o.wheelBaseSigma = m.wheelBaseSigma;
  o.gyroScaleSigma = m.gyroScaleSigma;
  o.gyroBiasSigma = m.gyroBiasSigma;
  o.accelScaleSigma = m.accelScaleSigma;
  o.accelBiasSigma = m.accelBiasSigma;
  o.slipSigma = m.body.slipSigma;
  o.gyroSigma = m.gyro.sigma;
  // The simulated gyro reads the heading rate of one physics step, which carries the
  // wheels' slip jitter: σ² = slipSigma² · 2 s Δt / b² per step over Δt², half of the
  // steps sampled at 50 Hz — slipSigma / (b √Δt) per √(m/s).
  o.gyroVibration = m.body.slipSigma / (m.body.wheelBase * std::sqrt(kPhysicsStep));
  o.gyroBiasRandomWalk = m.gyro.biasRandomWalk;
  o.accelSigma = m.accel.sigma;
  // The simulated accelerometer reads Δv/Δt of each physics step, Δv carrying the wheels'
  // slip noise: σ² = slipSigma² |v| / Δt³ on top of its own noise.
  o.accelVibration = m.body.slipSigma / std::pow(kPhysicsStep, 1.5);
  o.compassSigma = m.compass.sigmaDeg * kDeg;
  // Field strength |B| = √(h² + v²) read with σ per axis: accept within 3σ of the start.
  // (3 √2 σ, the difference of two noisy readings, was tried on seeds 1–10: it lets more
  // deflected readings through at the zones' rims, heading NEES 5.0 against 2.0.)
  const double field = std::hypot(m.compass.horizontalFieldUt, m.compass.verticalFieldUt);
  o.fieldThresholdPercent = 100.0 * 3.0 * m.compass.fieldSigmaUt / field;
  o.visionSigma = m.vision.sigmaDeg * kDeg;
  o.historySeconds = 1.0;
  // Chosen on seeds 1–10 (0.3, 0.5, 0.8 s tried): at 28 cm/s a zone's rim of about 20 cm.
  o.compassConfirmSeconds = 0.8;
  return o;
}

struct Truths {
  double left, right, base, gyroScale, gyroBias0, accelBias, accelScale;
};

Truths drawTruths(const SimModel &m, uint64_t seed) {
  sim::Rng rng(sim::Rng::derive(seed, 7777));
  Truths t;
  t.left = rng.gaussian(m.wheelScaleSigma);
  t.right = rng.gaussian(m.wheelScaleSigma);
  t.base = rng.gaussian(m.wheelBaseSigma);
  t.gyroScale = rng.gaussian(m.gyroScaleSigma);
  t.gyroBias0 = rng.gaussian(m.gyroBiasSigma);
  t.accelBias = rng.gaussian(m.accelBiasSigma);
  t.accelScale = rng.gaussian(m.accelScaleSigma);
  return t;
}

sim::RobotOptions robotOptions(const SimModel &m, const Truths &t, uint64_t seed, sim::Pose2D start, bool vision, bool compass) {
  sim::RobotOptions r;
  r.seed = sim::Rng::derive(seed, 1);
  r.start = start;
  r.body = m.body;
  r.body.leftWheelError = t.left;
  r.body.rightWheelError = t.right;
  r.body.wheelBaseError = t.base;
  sim::SensorSetOptions &s = r.sensors;
  s = sim::SensorSetOptions{};
  s.laser.enabled = s.ultrasonic.enabled = s.infrared.enabled = s.bumpers.enabled = false;
  s.landmarks.enabled = s.battery.enabled = s.gps.enabled = s.depthCamera.enabled = false;
  s.odometry.rateHz = m.gyro.rateHz;  // encoder increments at the gyro's rate: one filter step each
  s.gyro = m.gyro;
  s.gyro.bias = t.gyroBias0;
  s.gyro.scaleError = t.gyroScale;
  s.accelerometer = m.accel;
  s.accelerometer.bias = t.accelBias;
  s.accelerometer.scaleError = t.accelScale;
  s.compass = m.compass;
  s.compass.enabled = compass;
  s.visionHeading = m.vision;
  s.visionHeading.enabled = vision;
  return r;
}

// ---- one run -------------------------------------------------------------------------------

struct Motion {
  double v, w, seconds;
};

/// Every estimator of one run, stepped together on the same readings.
struct Estimators {
  std::vector<fusion::PoseFusionFilter> filters;
  double gyroOnlyX = 0, gyroOnlyY = 0, gyroOnlyTheta = 0;  // wheel travel + raw gyro heading
};

struct Sample {
  double t;
  double tx, ty, ttheta;  ///< truth, θ unwrapped
  double wx, wy, wtheta;  ///< wheels only (the simulator's dead reckoning), θ unwrapped
  double gx, gy, gtheta;  ///< gyro only
  std::vector<fusion::State> est;
  std::vector<fusion::Covariance> cov;
};

struct RunResult {
  std::vector<Sample> samples;  ///< every filter step
  Truths truth;
  double gyroBiasEnd = 0;
  std::vector<fusion::FusionCounters> counters;
};

RunResult run(const SimModel &m, uint64_t seed, sim::World world, sim::Pose2D start, const std::vector<Motion> &script,
              const std::vector<fusion::PoseFusionOptions> &variants, bool vision, bool compass) {
  RunResult out;
  out.truth = drawTruths(m, seed);
  sim::Simulator simulator(std::move(world), sim::SimulatorOptions{kPhysicsStep, seed});
  sim::Robot &robot = simulator.addRobot(robotOptions(m, out.truth, seed, start, vision, compass));
  std::vector<fusion::PoseFusionFilter> filters;
  for (const auto &o : variants) filters.emplace_back(o, start.x, start.y, start.theta, 0.0);
  fusion::testing::SimFusionFeed feed(m.body);
  double gx = start.x, gy = start.y, gth = start.theta;
  double trueTheta = start.theta, lastTrue = start.theta, wheelTheta = start.theta, lastWheel = start.theta;
  std::size_t phase = 0;
  double phaseEnd = script.empty() ? 0 : script[0].seconds;
  if (!script.empty()) robot.setVelocity(script[0].v, script[0].w);
  double total = 0;
  for (const Motion &s : script) total += s.seconds;
  while (simulator.time() < total - 1e-9) {
    if (simulator.time() >= phaseEnd - 1e-9 && phase + 1 < script.size()) {
      ++phase;
      phaseEnd += script[phase].seconds;
      robot.setVelocity(script[phase].v, script[phase].w);
    }
    simulator.step();
    trueTheta += normaliseAngle(robot.pose().theta - lastTrue);
    lastTrue = robot.pose().theta;
    const fusion::testing::FeedStep in = feed.take(robot.takeReadings());
    if (in.motion) {
      const fusion::MotionInput &u = *in.motion;
      const sim::OdometryReading &odo = *in.odometry;
      const double ds = 0.5 * (u.leftTravel + u.rightTravel);
      gx += ds * std::cos(gth + 0.5 * u.gyroRate * u.dt);
      gy += ds * std::sin(gth + 0.5 * u.gyroRate * u.dt);
      gth += u.gyroRate * u.dt;
      wheelTheta += normaliseAngle(odo.theta - lastWheel);
      lastWheel = odo.theta;
      for (auto &f : filters) f.step(u);
      if (in.compass)
        for (auto &f : filters) f.addCompass(in.compass->time, in.compass->heading, in.compass->fieldStrength);
      for (const auto &v : in.vision)
        for (auto &f : filters) f.addAbsoluteHeading(v.time, v.theta);
      Sample s{u.time, robot.pose().x, robot.pose().y, trueTheta, odo.x, odo.y, wheelTheta, gx, gy, gth, {}, {}};
      for (auto &f : filters) {
        s.est.push_back(f.state());
        s.cov.push_back(f.covariance());
      }
      out.samples.push_back(std::move(s));
    }
  }
  out.gyroBiasEnd = robot.gyroBias();
  for (auto &f : filters) out.counters.push_back(f.counters());
  return out;
}

// ---- statistics ----------------------------------------------------------------------------

struct Spread {
  double min, q1, median, q3, max;
};

Spread spread(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto q = [&](double p) {
    const double at = p * double(v.size() - 1);
    const std::size_t i = std::size_t(at);
    const double f = at - double(i);
    return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
  };
  return {v.front(), q(0.25), q(0.5), q(0.75), v.back()};
}

void printRow(const char *name, const Spread &s, double scale, const char *unit) {
  std::printf("  %-28s median %7.2f %s   IQR %6.2f–%-6.2f  min %6.2f  max %7.2f\n", name, s.median * scale, unit, s.q1 * scale,
              s.q3 * scale, s.min * scale, s.max * scale);
}

sim::World corridor(uint64_t seed) {
  // A wall along y = 0 (the reference wall), a far wall at y = 3, ends closed.
  sim::World w = sim::World::fromSegments({{-2, 0, 10, 0}, {-2, 3, 10, 3}, {-2, 0, -2, 3}, {10, 0, 10, 3}});
  sim::Rng rng(sim::Rng::derive(seed, 4242));
  // Ferromagnetic interference in and behind the wall: steel columns, cables.
  for (double x : {1.5, 3.5, 5.5}) {
    if (gNoZones) break;
    sim::MagneticZone z;
    z.x = x + (rng.uniform() - 0.5) * 0.6;
    z.y = -0.1;
    z.radius = 0.9;
    z.deflectionDeg = (rng.uniform() < 0.5 ? -1 : 1) * (15.0 + 10.0 * rng.uniform());
    z.fieldScale = 1.3 + 0.3 * rng.uniform();
    w.addMagneticZone(z);
  }
  return w;
}

sim::World room() { return sim::World::fromSegments({{-6, -6, 6, -6}, {6, -6, 6, 6}, {6, 6, -6, 6}, {-6, 6, -6, -6}}); }

double nees(const fusion::State &e, const fusion::Covariance &P, std::initializer_list<int> idx, const Eigen::VectorXd &err) {
  const int n = int(idx.size());
  Eigen::MatrixXd S(n, n);
  int i = 0;
  for (int a : idx) {
    int j = 0;
    for (int b : idx) S(i, j++) = P(a, b);
    ++i;
  }
  (void)e;
  return err.dot(S.ldlt().solve(err));
}

struct Nees {
  std::vector<double> sumPose, sumHeading;  ///< per sample time, over seeds
  int seeds = 0;
  void add(const RunResult &r, int filter, int every) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < r.samples.size(); i += std::size_t(every), ++k) {
      const Sample &s = r.samples[i];
      const fusion::State &x = s.est[std::size_t(filter)];
      const fusion::Covariance &P = s.cov[std::size_t(filter)];
      Eigen::Vector3d e(x[fusion::kX] - s.tx, x[fusion::kY] - s.ty, x[fusion::kGyroHeading] - s.ttheta);
      if (sumPose.size() <= k) {
        sumPose.push_back(0);
        sumHeading.push_back(0);
      }
      sumPose[k] += nees(x, P, {fusion::kX, fusion::kY, fusion::kGyroHeading}, e);
      sumHeading[k] += e[2] * e[2] / P(fusion::kGyroHeading, fusion::kGyroHeading);
    }
    ++seeds;
  }
  void print(const char *name) const {
    auto line = [&](const char *what, const std::vector<double> &sum, int dof) {
      const double lo = slam::chiSquareQuantile(dof * seeds, 0.025) / seeds, hi = slam::chiSquareQuantile(dof * seeds, 0.975) / seeds;
      double mean = 0;
      int inside = 0, n = 0;
      // The first second is skipped: the pose starts known exactly (NEES 0/0).
      for (std::size_t k = 1; k < sum.size(); ++k, ++n) {
        const double v = sum[k] / seeds;
        mean += v;
        inside += v >= lo && v <= hi;
      }
      std::printf("  %-22s %-8s mean NEES %6.2f (dof %d; 95%% bounds of a %d-seed mean %.2f–%.2f), inside at %3.0f %% of %d times\n",
                  name, what, mean / std::max(1, n), dof, seeds, lo, hi, 100.0 * inside / std::max(1, n), n);
    };
    line("pose", sumPose, 3);
    line("heading", sumHeading, 1);
  }
};

struct Within2Sigma {
  int n = 0, left = 0, right = 0, base = 0, bias = 0, gyroScale = 0;
  void add(const RunResult &r, int filter) {
    const fusion::State &x = r.samples.back().est[std::size_t(filter)];
    const fusion::Covariance &P = r.samples.back().cov[std::size_t(filter)];
    auto in = [&](int i, double truth) { return std::fabs(x[i] - truth) <= 2.0 * std::sqrt(P(i, i)); };
    ++n;
    left += in(fusion::kLeftScale, r.truth.left);
    right += in(fusion::kRightScale, r.truth.right);
    base += in(fusion::kBaseError, r.truth.base);
    bias += in(fusion::kGyroBias, r.gyroBiasEnd);
    gyroScale += in(fusion::kGyroScale, r.truth.gyroScale);
  }
  void print(const char *name) const {
    std::printf("  %-22s within 2σ of the truth at the end: k_L %d/%d, k_R %d/%d, k_b %d/%d, gyro bias %d/%d, gyro scale %d/%d\n", name,
                left, n, right, n, base, n, bias, n, gyroScale, n);
  }
};

void figures(uint64_t firstSeed, uint64_t lastSeed) {
  const SimModel m = simModel();
  const fusion::PoseFusionOptions fused = filterOptions(m);
  const int seeds = int(lastSeed - firstSeed + 1);
  std::printf("Pose fusion (issue 16): seeds %llu–%llu (%s); filter settings from the simulator's noise models\n",
              (unsigned long long)firstSeed, (unsigned long long)lastSeed,
              firstSeed == 1 ? "the development seeds" : "report seeds; 1–10 were used for development");
  std::printf("  compass field threshold %.2f %% of the start value (3σ of the magnetometer's field noise), confirmed over ±%.1f s, "
              "innovation gate %.0fσ%s%s\n\n",
              fused.fieldThresholdPercent, fused.compassConfirmSeconds, fused.compassGateSigmas, gNoZones ? "; DIAGNOSTIC: no magnetic zones" : "",
              gNoSlipEvents ? "; DIAGNOSTIC: no slip events" : "");

  // (a) The straight run.
  {
    const std::vector<Motion> script{{0, 0, 2.0}, {0.28, 0, 25.0}, {0, 0, 2.0}};
    fusion::PoseFusionOptions noCompass = fused;
    noCompass.fieldThresholdPercent = -1;  // never accepted
    std::vector<double> across[4], along[4];
    Nees nees;
    Within2Sigma within;
    uint64_t accepted = 0, disturbed = 0, near = 0, gated = 0;
    for (uint64_t seed = firstSeed; seed <= lastSeed; ++seed) {
      const RunResult r = run(m, seed, corridor(seed), {0.0, 0.6, 0.0}, script, {fused, noCompass}, false, true);
      const Sample &e = r.samples.back();
      // The corridor runs along x: across = y error, along = x error.
      across[0].push_back(std::fabs(e.wy - e.ty));
      along[0].push_back(std::fabs(e.wx - e.tx));
      across[1].push_back(std::fabs(e.gy - e.ty));
      along[1].push_back(std::fabs(e.gx - e.tx));
      for (int f = 0; f < 2; ++f) {
        across[2 + f].push_back(std::fabs(e.est[std::size_t(f)][fusion::kY] - e.ty));
        along[2 + f].push_back(std::fabs(e.est[std::size_t(f)][fusion::kX] - e.tx));
      }
      nees.add(r, 0, 25);
      within.add(r, 0);
      if (gPerSeed) {
        const auto &x = e.est[0];
        const auto &P = e.cov[0];
        std::printf("  seed %llu kg %.5f±%.5f truth %.5f | bg %.5f±%.5f truth %.5f | kL %.4f±%.4f t %.4f kR %.4f±%.4f t %.4f | herr %.3f° σ %.3f° | ex %.3f ey %.3f σx %.3f σy %.3f\n",
                    (unsigned long long)seed, x[fusion::kGyroScale], std::sqrt(P(fusion::kGyroScale, fusion::kGyroScale)), r.truth.gyroScale,
                    x[fusion::kGyroBias], std::sqrt(P(fusion::kGyroBias, fusion::kGyroBias)), r.gyroBiasEnd, x[fusion::kLeftScale],
                    std::sqrt(P(fusion::kLeftScale, fusion::kLeftScale)), r.truth.left, x[fusion::kRightScale],
                    std::sqrt(P(fusion::kRightScale, fusion::kRightScale)), r.truth.right, (x[fusion::kGyroHeading] - e.ttheta) / kDeg,
                    std::sqrt(P(fusion::kGyroHeading, fusion::kGyroHeading)) / kDeg, x[fusion::kX] - e.tx, x[fusion::kY] - e.ty,
                    std::sqrt(P(0, 0)), std::sqrt(P(1, 1)));
      }
      accepted += r.counters[0].compassAccepted;
      disturbed += r.counters[0].compassDisturbed;
      gated += r.counters[0].compassInnovation;
      near += r.counters[0].compassNearDisturbance;
    }
    std::printf("(a) straight run, 700 cm along a wall at 28 cm/s past 3 ferromagnetic zones, %d seeds\n", seeds);
    std::printf("    end error of the estimate against the truth (thesis: 4 cm across, 15 cm along; goal ≤ 2 / ≤ 5 cm, median)\n");
    const char *names[] = {"wheels only", "gyro only (raw gyro heading)", "fused", "fused, compass off"};
    for (int k = 0; k < 4; ++k) {
      std::printf(" %s\n", names[k]);
      printRow("across", spread(across[k]), 100, "cm");
      printRow("along", spread(along[k]), 100, "cm");
    }
    std::printf("  compass readings: %llu accepted, %llu refused for the field, %llu near a refused one, %llu refused by the innovation gate\n\n",
                (unsigned long long)accepted, (unsigned long long)disturbed, (unsigned long long)near, (unsigned long long)gated);
    std::printf("(c) consistency, straight run (fused)\n");
    nees.print("straight run");
    within.print("straight run");
    std::printf("\n");
  }

  // (b) Gyro + stereo: a square of four right turns and a wiggle, −358° in all.
  {
    std::vector<Motion> script{{0, 0, 2.0}};
    const double w = -0.5;
    for (double turnDeg : {-90.0, -90.0, -90.0, -88.0}) {
      script.push_back({0.3, 0, 5.0});
      script.push_back({0, w, turnDeg * kDeg / w});
      script.push_back({0, 0, 0.5});
    }
    script.push_back({0, 0.5, 30.0 * kDeg / 0.5});
    script.push_back({0, -0.5, 30.0 * kDeg / 0.5});
    script.push_back({0, 0, 1.0});
    fusion::PoseFusionOptions heading = fused;
    heading.useWheelHeading = false;  // the thesis's second filter: gyro and vision only
    fusion::PoseFusionOptions arrival = heading;
    arrival.delay = fusion::DelayHandling::OnArrival;
    std::vector<double> rmse[4], endErr[4], totalTruth, totalGyro, totalFused;
    Nees nees;
    Within2Sigma within;
    uint64_t applied = 0, tooOld = 0;
    for (uint64_t seed = firstSeed; seed <= lastSeed; ++seed) {
      const RunResult r = run(m, seed, room(), {-2.0, 2.0, 0.0}, script, {arrival, heading, fused}, true, false);
      double sum[4] = {0, 0, 0, 0};
      for (const Sample &s : r.samples) {
        sum[0] += std::pow(s.gtheta - s.ttheta, 2);
        for (int f = 0; f < 3; ++f) sum[1 + f] += std::pow(s.est[std::size_t(f)][fusion::kGyroHeading] - s.ttheta, 2);
      }
      const Sample &e = r.samples.back();
      for (int k = 0; k < 4; ++k) rmse[k].push_back(std::sqrt(sum[k] / double(r.samples.size())));
      endErr[0].push_back(std::fabs(e.gtheta - e.ttheta));
      for (int f = 0; f < 3; ++f) endErr[1 + f].push_back(std::fabs(e.est[std::size_t(f)][fusion::kGyroHeading] - e.ttheta));
      totalTruth.push_back(e.ttheta);
      totalGyro.push_back(e.gtheta);
      totalFused.push_back(e.est[1][fusion::kGyroHeading]);
      nees.add(r, 1, 25);
      within.add(r, 1);
      applied += r.counters[1].visionApplied;
      tooOld += r.counters[1].visionTooOld;
    }
    std::printf("(b) gyro + stereo heading: turns of −358° in all, vision 5 Hz, 0.3 s late, σ 0.3° bounded at 1°, 10 %% dropouts; %d seeds\n",
                seeds);
    std::printf("    end heading, median: truth %.1f°, raw gyro %.1f°, fused %.1f° (thesis: −358.3°, −334.1°, −355.6°)\n",
                spread(totalTruth).median / kDeg, spread(totalGyro).median / kDeg, spread(totalFused).median / kDeg);
    const char *names[] = {"gyro alone", "vision on arrival", "vision at its time", "+ wheels, vision at its time"};
    for (int k = 0; k < 4; ++k) {
      std::printf(" %s\n", names[k]);
      printRow("heading RMSE over the run", spread(rmse[k]), 1 / kDeg, "°");
      printRow("heading error at the end", spread(endErr[k]), 1 / kDeg, "°");
    }
    std::printf("  vision headings applied %llu, refused as older than the history %llu (goal: end error ≤ 0.5°)\n\n",
                (unsigned long long)applied, (unsigned long long)tooOld);
    std::printf("(c) consistency, gyro + stereo (vision at its time)\n");
    nees.print("gyro + stereo");
    within.print("gyro + stereo");
    std::printf("\n");
  }
}

// ---- timings -------------------------------------------------------------------------------

fusion::MotionInput input(int k) {
  fusion::MotionInput u;
  u.time = 0.02 * (k + 1);
  u.dt = 0.02;
  u.leftTravel = 0.0055;
  u.rightTravel = 0.0058;
  u.gyroRate = 0.05;
  u.accel = 0.01;
  return u;
}

void BM_FilterStep(benchmark::State &state) {
  fusion::PoseFusionFilter f(filterOptions(simModel()), 0, 0, 0, 0);
  int k = 0;
  for (auto _ : state) {
    f.step(input(k++));
    benchmark::DoNotOptimize(f.state());
  }
}
BENCHMARK(BM_FilterStep);

// A compass reading applied at once (no confirmation hold).
void BM_CompassUpdate(benchmark::State &state) {
  fusion::PoseFusionOptions o = filterOptions(simModel());
  o.compassConfirmSeconds = 0.0;
  fusion::PoseFusionFilter f(o, 0, 0, 0, 0);
  f.step(input(0));
  for (auto _ : state) {
    f.addCompass(f.time(), f.heading(), 47.0);
    benchmark::DoNotOptimize(f.state());
  }
}
BENCHMARK(BM_CompassUpdate);

// The vision case: ten steps (0.2 s at 50 Hz) and one heading 0.3 s late (back 15 steps,
// update, those steps again) per iteration.
void BM_TenStepsAndALateHeading(benchmark::State &state) {
  fusion::PoseFusionFilter f(filterOptions(simModel()), 0, 0, 0, 0);
  int k = 0;
  for (; k < 60; ++k) f.step(input(k));
  for (auto _ : state) {
    for (int i = 0; i < 10; ++i) f.step(input(k++));
    f.addAbsoluteHeading(f.time() - 0.3, f.heading());
    benchmark::DoNotOptimize(f.state());
  }
}
BENCHMARK(BM_TenStepsAndALateHeading);

}  // namespace

int main(int argc, char **argv) {
  bool figuresOn = true, timingsOn = true;
  uint64_t first = 11, last = 30;
  std::vector<char *> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-figures"))
      figuresOn = false;
    else if (!std::strcmp(argv[i], "--figures-only"))
      timingsOn = false;
    else if (!std::strcmp(argv[i], "--tuning-seeds"))
      first = 1, last = 10;
    else if (!std::strcmp(argv[i], "--no-slip-events"))
      gNoSlipEvents = true;
    else if (!std::strcmp(argv[i], "--no-zones"))
      gNoZones = true;
    else if (!std::strcmp(argv[i], "--per-seed"))
      gPerSeed = true;
    else
      rest.push_back(argv[i]);
  }
  if (figuresOn) figures(first, last);
  if (!timingsOn) return 0;
  int n = int(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
