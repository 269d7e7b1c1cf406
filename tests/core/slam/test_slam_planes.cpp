// Depth pipeline (SPEC §7 Planes): RANSAC and randomized Hough find the known planes of a
// synthetic room with noise and outliers, the fit covariance matches a Monte Carlo run, the
// boundary is the inliers' convex hull, and an EKF that maps planes from extracted depth
// frames converges with one feature per real plane.

#include "slam/differential_drive_model.h"
#include "slam/ekf_slam.h"
#include "slam/plane_boundary.h"
#include "slam/plane_extractor.h"

#include <stdexcept>
#include "core/slam/plane_test_helpers.h"

#include <Eigen/Eigenvalues>
#include <QtTest>

#include <numbers>
#include <stdexcept>

using namespace cairn::slam;
using namespace cairn::slam::test;

Q_DECLARE_METATYPE(cairn::slam::PlaneMethod)

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double normalAngle(const Eigen::Vector3d &a, const Eigen::Vector3d &b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

// The true plane an extracted one is (normal within 3°, ρ within 5 cm), or −1.
int matchTruth(const ExtractedPlane &p, const std::vector<TruePlane> &truth) {
  for (size_t k = 0; k < truth.size(); ++k)
    if (normalAngle(p.normal, truth[k].normal) < 3 * kDeg && std::abs(p.params(0) - truth[k].rho) < 0.05)
      return static_cast<int>(k);
  return -1;
}

// World room for the EKF run; no plane through the origin (ρ = 0 is the parametrisation's seam).
std::vector<TruePlane> worldRoom() {
  return {{{1, 0, 0}, 3.5}, {{-1, 0, 0}, 2.5}, {{0, 1, 0}, 3.0}, {{0, -1, 0}, 2.0}, {{0, 0, -1}, 0.3}, {{0, 0, 1}, 2.2}};
}

std::vector<TruePlane> toSensorFrame(const std::vector<TruePlane> &world, const Eigen::Vector3d &pose, double h) {
  std::vector<TruePlane> out;
  const double c = std::cos(pose(2)), s = std::sin(pose(2));
  for (const auto &w : world) {
    TruePlane p;
    p.normal = Eigen::Vector3d(c * w.normal.x() + s * w.normal.y(), -s * w.normal.x() + c * w.normal.y(), w.normal.z());
    p.rho = w.rho - w.normal.dot(Eigen::Vector3d(pose(0), pose(1), h));
    if (p.rho < 0) {
      p.rho = -p.rho;
      p.normal = -p.normal;
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace

class TestSlamPlanes : public QObject {
  Q_OBJECT

 private slots:
  void extractorsFindTheRoom_data() {
    // organised: extract(cloud, width), 3×3 means for the sampled points and the shorter
    // Hough give-up (houghMaxTrialsOrganised); the 640×480 rows are the benchmark's frame,
    // where the working set is every 13th point.
    QTest::addColumn<PlaneMethod>("method");
    QTest::addColumn<bool>("organised");
    QTest::addColumn<int>("width");
    QTest::newRow("ransac") << PlaneMethod::Ransac << false << 320;
    QTest::newRow("hough") << PlaneMethod::RandomizedHough << false << 320;
    QTest::newRow("ransac organised") << PlaneMethod::Ransac << true << 320;
    QTest::newRow("hough organised") << PlaneMethod::RandomizedHough << true << 320;
    QTest::newRow("ransac organised 640") << PlaneMethod::Ransac << true << 640;
    QTest::newRow("hough organised 640") << PlaneMethod::RandomizedHough << true << 640;
  }

  void extractorsFindTheRoom() {
    QFETCH(PlaneMethod, method);
    QFETCH(bool, organised);
    QFETCH(int, width);
    const auto truth = roomInSensorFrame();
    DepthCamera cam;
    cam.width = width;
    cam.height = width * 3 / 4;
    PlaneExtractionOptions o;
    o.method = method;
    int framesAllFound = 0;
    for (unsigned seed = 1; seed <= 5; ++seed) {
      std::mt19937_64 rng(seed);
      std::vector<int> hit;
      const auto cloud = depthFrame(cam, truth, o.noise, 0.05, rng, &hit);
      o.seed = seed;
      PlaneExtractor ex(o);
      const auto planes = organised ? ex.extract(cloud, cam.width) : ex.extract(cloud);
      // The smoothing must actually happen on an organised cloud, and only there.
      QCOMPARE(ex.stats().smoothedPoints > 0, organised);
      QVERIFY(ex.stats().workingPoints <= o.workingPoints);
      std::vector<int> found(truth.size(), 0);
      for (const auto &p : planes) {
        const int k = matchTruth(p, truth);
        QVERIFY2(k >= 0, qPrintable(QString("spurious plane rho %1 theta %2 phi %3 with %4 inliers")
                                        .arg(p.params(0))
                                        .arg(p.params(1) / kDeg)
                                        .arg(p.params(2) / kDeg)
                                        .arg(p.inliers)));
        ++found[static_cast<size_t>(k)];
        const TruePlane &t = truth[static_cast<size_t>(k)];
        // Tolerances: 0.5° and 1.5 cm for these plane sizes and σ 3–65 mm.
        QVERIFY2(normalAngle(p.normal, t.normal) < 0.5 * kDeg,
                 qPrintable(QString("%1: %2 deg").arg(k).arg(normalAngle(p.normal, t.normal) / kDeg)));
        QVERIFY2(std::abs(p.params(0) - t.rho) < 0.015, qPrintable(QString("%1: rho error %2").arg(k).arg(p.params(0) - t.rho)));
        QVERIFY(p.boundary.size() >= 3);
        QVERIFY(p.covariance.allFinite());
        QVERIFY(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(p.covariance).eigenvalues().minCoeff() >= 0);
        // Most of the plane's pixels are among its inliers.
        const long pixels = std::count(hit.begin(), hit.end(), k);
        QVERIFY2(p.inliers > 0.8 * static_cast<double>(pixels), qPrintable(QString("%1 of %2").arg(p.inliers).arg(pixels)));
      }
      bool all = true;
      for (size_t k = 0; k < truth.size(); ++k) {
        QVERIFY2(found[k] <= 1, "a plane was found twice");
        // Planes out of view (right wall, ceiling) or barely in it need not be found.
        if (std::count(hit.begin(), hit.end(), static_cast<int>(k)) >= 1000) all = all && found[k] == 1;
      }
      framesAllFound += all ? 1 : 0;
      qInfo("seed %u: %zu planes, %ld samples, %ld candidates", seed, planes.size(), ex.stats().samples, ex.stats().candidates);
    }
    QCOMPARE(framesAllFound, 5);
  }

  void organisedCloudNeedsWholeRows() {
    PlaneExtractor ex;
    const std::vector<Eigen::Vector3f> cloud(100, Eigen::Vector3f(1, 0, 0));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, ex.extract(cloud, 7));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, ex.extract(cloud, 0));
    QVERIFY(ex.extract(cloud, 10).empty());  // 10 rows of 10: fine, but no plane of 400 points
  }

  void workingSetMatchesFullCloud() {
    // The working set only makes the hypotheses; the planes are refitted on all points. Its
    // planes must be those of a run on every point (workingPoints = 0) to well within σ.
    DepthCamera cam;
    cam.width = 320;
    cam.height = 240;
    std::mt19937_64 rng(11);
    PlaneExtractionOptions o;
    o.method = PlaneMethod::Ransac;
    const auto cloud = depthFrame(cam, roomInSensorFrame(), o.noise, 0.05, rng);
    PlaneExtractor thinned(o);
    o.workingPoints = 0;
    PlaneExtractor full(o);
    const auto a = thinned.extract(cloud, cam.width), b = full.extract(cloud, cam.width);
    QVERIFY(thinned.stats().workingPoints <= 24000 && thinned.stats().workingPoints > 10000);
    QCOMPARE(full.stats().workingPoints, full.stats().validPoints);
    QCOMPARE(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k) {
      const double sigmaRho = std::sqrt(b[k].covariance(0, 0));
      QVERIFY2(std::abs(a[k].params(0) - b[k].params(0)) < std::max(0.3 * sigmaRho, 2e-4),
               qPrintable(QString("plane %1: rho %2 vs %3").arg(k).arg(a[k].params(0)).arg(b[k].params(0))));
      QVERIFY(normalAngle(a[k].normal, b[k].normal) < 0.05 * kDeg);
      QVERIFY(std::abs(a[k].inliers - b[k].inliers) < 0.01 * b[k].inliers);
    }
  }

  void emptyAndTinyClouds() {
    for (const auto method : {PlaneMethod::Ransac, PlaneMethod::RandomizedHough}) {
      PlaneExtractionOptions o;
      o.method = method;
      PlaneExtractor ex(o);
      QVERIFY(ex.extract({}).empty());
      const float nan = std::numeric_limits<float>::quiet_NaN();
      QVERIFY(ex.extract(std::vector<Eigen::Vector3f>(1000, Eigen::Vector3f(nan, nan, nan))).empty());
      QCOMPARE(ex.stats().validPoints, 0L);
    }
  }

  void fitCovarianceMatchesMonteCarlo() {
    // One tilted wall patch seen by the camera; the same pixels every run, fresh noise.
    const double theta = -25 * kDeg, phi = 75 * kDeg;
    const TruePlane wall{planeNormal({0, theta, phi}), 2.5};
    DepthCamera cam;
    cam.width = 80;
    cam.height = 60;
    DepthNoiseModel noise;
    std::mt19937_64 rng(11);
    std::vector<int> hit;
    const int runs = 3000;
    std::vector<Eigen::Vector3d> params;
    Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
    double nees = 0.0;
    const Eigen::Vector3d truthParams = planeParameters(wall.normal, wall.rho);
    for (int k = 0; k < runs; ++k) {
      const auto cloud = depthFrame(cam, {wall}, noise, 0.0, rng, &hit);
      std::vector<int> idx;
      for (size_t i = 0; i < hit.size(); ++i)
        if (hit[i] == 0) idx.push_back(static_cast<int>(i));
      const PlaneFitResult f = fitPlane(cloud, idx, noise);
      QVERIFY(f.ok);
      params.push_back(f.params);
      predicted += f.covariance / runs;
      const Eigen::Vector3d e = f.params - truthParams;
      nees += e.dot(f.covariance.ldlt().solve(e)) / runs;
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto &p : params) mean += p / runs;
    Eigen::Matrix3d empirical = Eigen::Matrix3d::Zero();
    for (const auto &p : params) empirical += (p - mean) * (p - mean).transpose() / (runs - 1);
    qInfo(
        "empirical/predicted var rho %.3f theta %.3f phi %.3f, corr(rho,theta) %.3f vs %.3f, NEES %.3f, "
        "sigma rho %.2f mm",
        empirical(0, 0) / predicted(0, 0), empirical(1, 1) / predicted(1, 1), empirical(2, 2) / predicted(2, 2),
        empirical(0, 1) / std::sqrt(empirical(0, 0) * empirical(1, 1)),
        predicted(0, 1) / std::sqrt(predicted(0, 0) * predicted(1, 1)), nees, 1e3 * std::sqrt(predicted(0, 0)));
    for (int d = 0; d < 3; ++d) {
      const double ratio = empirical(d, d) / predicted(d, d);
      QVERIFY2(ratio > 0.9 && ratio < 1.1, qPrintable(QString("dim %1 ratio %2").arg(d).arg(ratio)));
    }
    // Unbiased to well within one σ (without the noise-scatter correction of fitPlane, total
    // least squares with noise along the rays was biased by −0.8 σ in ρ and θ, NEES 4.0),
    // and the NEES of a 3-dof estimate is 3.
    for (int d = 0; d < 3; ++d) {
      const double bias = (mean(d) - truthParams(d)) / std::sqrt(predicted(d, d));
      qInfo("dim %d: bias %.3f sigma", d, bias);
      QVERIFY2(std::abs(bias) < 0.2, qPrintable(QString("dim %1 bias %2 sigma").arg(d).arg(bias)));
    }
    QVERIFY2(nees > 2.85 && nees < 3.15, qPrintable(QString::number(nees)));
  }

  void boundaryIsTheConvexHull() {
    // Points of a 2 m × 1 m rectangle on the plane x = 3, plus interior points.
    std::vector<Eigen::Vector3f> cloud;
    std::vector<int> idx;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<float> uy(-1.0f, 1.0f), uz(-0.5f, 0.5f);
    for (int k = 0; k < 2000; ++k) {
      cloud.emplace_back(3.0f, uy(rng), uz(rng));
      idx.push_back(k);
    }
    for (const auto &c : {Eigen::Vector3f(3, -1, -0.5f), Eigen::Vector3f(3, 1, -0.5f), Eigen::Vector3f(3, 1, 0.5f),
                          Eigen::Vector3f(3, -1, 0.5f)}) {
      idx.push_back(static_cast<int>(cloud.size()));
      cloud.push_back(c);
    }
    const Eigen::Vector3d params(3.0, 0.0, std::numbers::pi / 2);
    const auto hull = planeBoundary(cloud, idx, planeNormal(params), 3.0);
    QCOMPARE(static_cast<int>(hull.size()), 4);
    QVERIFY(std::abs(boundaryArea(hull, params) - 2.0) < 1e-6);
    for (const auto &p : hull) QVERIFY(std::abs(p.x() - 3.0) < 1e-9);
    // Overlap and merge: a second rectangle shifted by 1.5 m overlaps; one 3 m away does not.
    auto shifted = [&](double dy) {
      std::vector<Eigen::Vector3d> s = hull;
      for (auto &p : s) p.y() += dy;
      return s;
    };
    QVERIFY(boundariesOverlap(hull, shifted(1.5), params, 0.0));
    QVERIFY(!boundariesOverlap(hull, shifted(3.0), params, 0.5));
    QVERIFY(boundariesOverlap(hull, shifted(2.3), params, 0.5));
    QVERIFY(std::abs(boundaryArea(mergedBoundary(hull, shifted(1.5), params), params) - 3.5) < 1e-6);
  }

  void ekfWithPlanesConverges() {
    // A robot drives a circle in a room, a depth camera (0.5 m up) looks ahead, RANSAC
    // extracts the planes of every frame and the EKF maps them.
    const double h = 0.5;
    const auto world = worldRoom();
    EkfSlamOptions fo;
    fo.planeSensorHeight = h;
    fo.motion.distanceVariancePerMetre = 0.002;
    fo.motion.headingVariancePerRadian = 0.002;
    fo.motion.headingVariancePerMetre = 0.002;
    EkfSlam slam(fo);
    Eigen::Vector3d truth(0.5, 0.5, 0.0);
    slam.addRobot(1, truth, Eigen::Matrix3d::Identity() * 1e-6);
    Eigen::Vector3d dead = truth;
    PlaneExtractionOptions po;
    po.method = PlaneMethod::Ransac;
    po.minInliers = 150;
    PlaneExtractor ex(po);
    DepthCamera cam;
    cam.width = 80;
    cam.height = 60;
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g(0, 1);
    double sq = 0.0, sqDead = 0.0, nees = 0.0;
    int steps = 0, matched = 0;
    for (int k = 0; k < 240; ++k) {
      const OdometryIncrement u = OdometryIncrement::fromPoseIncrement(0.04, 3.0 * kDeg);
      truth = DifferentialDriveModel::predict(truth, u);
      OdometryIncrement noisy = u;
      // Drift at the filter's noise level (σ² per metre and per radian as configured).
      noisy.distance += std::sqrt(0.002 * 0.04) * g(rng);
      noisy.heading += std::sqrt(0.002 * (3.0 * kDeg + 0.04)) * g(rng);
      dead = DifferentialDriveModel::predict(dead, noisy);
      QVERIFY(!slam.predict(1, noisy, k).has_value());
      const auto cloud = depthFrame(cam, toSensorFrame(world, truth, h), po.noise, 0.02, rng);
      std::vector<PlaneObservation> obs;
      for (const auto &p : ex.extract(cloud)) {
        // A floor of 1 cm / 0.5° for what the first-order fit does not know.
        Eigen::Matrix3d R = p.covariance;
        R.diagonal() += Eigen::Vector3d(1e-4, std::pow(0.5 * kDeg, 2), std::pow(0.5 * kDeg, 2));
        obs.push_back({p.params, R, p.boundary});
      }
      const auto outcome = slam.observePlanes(1, k, obs);
      if (k % 20 == 19)  // as the offline runners do: floor patches that grew together fuse
        slam.mergeDuplicates();
      QVERIFY(!outcome.updateFailed);
      matched += outcome.matched;
      const Eigen::Vector3d est = slam.robotPose(1);
      Eigen::Vector3d e = est - truth;
      e(2) = std::remainder(e(2), 2 * std::numbers::pi);
      if (k >= 120) {  // second lap: the map is built
        sq += e.head<2>().squaredNorm();
        Eigen::Vector3d ed = dead - truth;
        sqDead += ed.head<2>().squaredNorm();
        nees += e.dot(slam.robotCovariance(1).ldlt().solve(e));
        ++steps;
      }
    }
    const double rmse = std::sqrt(sq / steps), rmseDead = std::sqrt(sqDead / steps);
    nees /= steps;
    const auto snap = slam.snapshot();
    for (const auto &p : snap.planes)
      qInfo("plane %d: rho %.3f theta %.1f phi %.1f, %d observations, %zu corners, area %.1f m2", p.id, p.params(0),
            p.params(1) / kDeg, p.params(2) / kDeg, p.observations, p.boundary.size(), boundaryArea(p.boundary, p.params));
    for (const auto &[why, n] : snap.statistics.rejected) qInfo("rejected: %s %ld", why.c_str(), n);
    qInfo("planes %zu, tentative %d, matched %d, position RMSE %.3f m (dead reckoning %.3f m), NEES %.2f", snap.planes.size(),
          snap.tentativeFeatures, matched, rmse, rmseDead, nees);
    QVERIFY(!slam.checkConsistency().has_value());
    QVERIFY2(rmse < 0.05, qPrintable(QString::number(rmse)));
    QVERIFY(rmse * 3 < rmseDead);
    QVERIFY2(nees < 12.0, qPrintable(QString::number(nees)));
    // One feature per real plane in view (the 45° vertical view never reaches the ceiling,
    // the last of worldRoom()), each close to it, with an extent. The map inherits the
    // robot's heading error of the first steps, before its planes were validated (≈ 3°
    // here), so the map is compared within 5° and 8 cm.
    QCOMPARE(static_cast<int>(snap.planes.size()), static_cast<int>(world.size()) - 1);
    std::vector<int> seen(world.size(), 0);
    for (const auto &p : snap.planes) {
      const Eigen::Vector3d n = planeNormal(p.params);
      int which = -1;
      for (size_t w = 0; w < world.size(); ++w)
        if (normalAngle(n, world[w].normal) < 5 * kDeg && std::abs(p.params(0) - world[w].rho) < 0.08)
          which = static_cast<int>(w);
      QVERIFY2(which >= 0,
               qPrintable(QString("rho %1 theta %2 phi %3").arg(p.params(0)).arg(p.params(1) / kDeg).arg(p.params(2) / kDeg)));
      ++seen[static_cast<size_t>(which)];
      QVERIFY(p.boundary.size() >= 3);
    }
    for (size_t w = 0; w + 1 < world.size(); ++w) QCOMPARE(seen[w], 1);
  }
};

QTEST_GUILESS_MAIN(TestSlamPlanes)
#include "test_slam_planes.moc"
