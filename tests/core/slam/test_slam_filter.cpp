// The filter kernels against textbook dense formulas: prediction touches only the robot's
// rows and columns, the sparse batched update equals the dense Joseph update, P stays
// symmetric positive definite, augmentation and removal keep the right blocks.

#include "slam/ekf_slam.h"
#include "slam/ekf_state.h"
#include "slam/range_bearing_model.h"
#include "core/slam/slam_test_helpers.h"

#include <QtTest>

#include <numbers>

using namespace cairn::slam;
using namespace cairn::slam::test;

namespace {

// A state of `n` entries with a random dense SPD covariance.
EkfState randomState(int n, std::mt19937 &rng) {
  EkfState s;
  std::normal_distribution<double> g(0, 1);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = g(rng);
  s.appendUncorrelated(Eigen::VectorXd::Zero(0), Eigen::MatrixXd::Zero(0, 0));
  s.appendUncorrelated(x, randomSpd(n, rng));
  return s;
}

LinearisedObservation randomObservation(int a, int da, int b, int db, int m, std::mt19937 &rng) {
  std::normal_distribution<double> g(0, 1);
  LinearisedObservation o;
  o.innovation = Eigen::VectorXd::NullaryExpr(m, [&]() { return 0.3 * g(rng); });
  o.noise = randomSpd(m, rng, 0.1);
  o.blocks[0] = {a, Eigen::MatrixXd::NullaryExpr(m, da, [&]() { return g(rng); })};
  o.blocks[1] = {b, Eigen::MatrixXd::NullaryExpr(m, db, [&]() { return g(rng); })};
  o.blockCount = 2;
  return o;
}

Eigen::MatrixXd denseH(const std::vector<LinearisedObservation> &obs, int n) {
  int m = 0;
  for (const auto &o : obs) m += o.dimension();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, n);
  int row = 0;
  for (const auto &o : obs) {
    for (int k = 0; k < o.blockCount; ++k) H.block(row, o.blocks[k].offset, o.dimension(), o.blocks[k].H.cols()) += o.blocks[k].H;
    row += o.dimension();
  }
  return H;
}

}  // namespace

class TestSlamFilter : public QObject {
  Q_OBJECT
 private slots:
  void predictionTouchesOnlyRobotRowsAndColumns() {
    std::mt19937 rng(10);
    EkfSlam slam;
    slam.addRobot(1, {0, 0, 0}, Eigen::Matrix3d::Identity() * 0.01);
    slam.addFeature(FeatureKind::Point, Eigen::Vector2d(2, 1), Eigen::Matrix2d::Identity() * 0.1);
    slam.addRobot(2, {1, 1, 1}, Eigen::Matrix3d::Identity() * 0.02);
    slam.addFeature(FeatureKind::Line, Eigen::Vector2d(2, 0.5), Eigen::Matrix2d::Identity() * 0.1);
    // Correlate everything with a few updates.
    for (int k = 0; k < 5; ++k) {
      slam.observePoints(
          1, 0,
          {{RangeBearingModel::predict(slam.robotPose(1), Eigen::Vector2d(2, 1)).z, Eigen::Matrix2d::Identity() * 0.01, -1}});
      slam.observeRobots(2, 0, {{1, Eigen::Vector2d(1.4, -2.3), Eigen::Matrix2d::Identity() * 0.01}});
    }
    const Eigen::MatrixXd before = slam.state().fullCovariance();
    const Eigen::VectorXd xBefore = slam.state().mean();
    const int o = slam.robotOffset(2);
    const auto u = OdometryIncrement::fromVelocity(0.4, 0.3, 0.5);
    const auto J = DifferentialDriveModel::jacobians(slam.robotPose(2), u);
    QVERIFY(!slam.predict(2, u));
    const Eigen::MatrixXd after = slam.state().fullCovariance();
    const int n = slam.state().size();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const bool inRobot = (i >= o && i < o + 3) || (j >= o && j < o + 3);
        if (!inRobot) QCOMPARE(after(i, j), before(i, j));
      }
    for (int i = 0; i < n; ++i)
      if (i < o || i >= o + 3) QVERIFY((after.block(o, i, 3, 1) - J.Fx * before.block(o, i, 3, 1)).norm() < 1e-12);
    for (int i = 0; i < n; ++i)
      if (i < o || i >= o + 3) QCOMPARE(slam.state().mean()(i), xBefore(i));
    QVERIFY((after - after.transpose()).norm() == 0.0);
    QVERIFY(minEigenvalue(after) > 0);
  }

  void sparseUpdateMatchesDenseJoseph_data() {
    QTest::addColumn<int>("form");
    QTest::newRow("cholesky") << static_cast<int>(CovarianceUpdateForm::Cholesky);
    QTest::newRow("joseph") << static_cast<int>(CovarianceUpdateForm::Joseph);
  }
  void sparseUpdateMatchesDenseJoseph() {
    QFETCH(int, form);
    std::mt19937 rng(11);
    const int n = 40;
    EkfState s = randomState(n, rng);
    std::vector<LinearisedObservation> obs = {randomObservation(3, 3, 20, 2, 2, rng), randomObservation(3, 3, 30, 3, 3, rng),
                                              randomObservation(9, 3, 20, 2, 2, rng)};
    const Eigen::MatrixXd P = s.fullCovariance();
    const Eigen::VectorXd x = s.mean();
    const Eigen::MatrixXd H = denseH(obs, n);
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(H.rows(), H.rows());
    Eigen::VectorXd nu(H.rows());
    int row = 0;
    for (const auto &o : obs) {
      R.block(row, row, o.dimension(), o.dimension()) = o.noise;
      nu.segment(row, o.dimension()) = o.innovation;
      row += o.dimension();
    }
    const Eigen::MatrixXd S = H * P * H.transpose() + R;
    const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
    const Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(n, n) - K * H;
    const Eigen::MatrixXd Pj = IKH * P * IKH.transpose() + K * R * K.transpose();
    const auto result = s.update(obs, static_cast<CovarianceUpdateForm>(form), {});
    QVERIFY(result.ok);
    QVERIFY((s.mean() - (x + K * nu)).norm() < 1e-10);
    QVERIFY((s.fullCovariance() - Pj).norm() < 1e-10);
    QVERIFY(std::abs(result.mahalanobis2 - nu.dot(S.inverse() * nu)) < 1e-9);
  }

  void covarianceStaysSymmetricPositiveOverLongRuns_data() { sparseUpdateMatchesDenseJoseph_data(); }
  void covarianceStaysSymmetricPositiveOverLongRuns() {
    QFETCH(int, form);
    EkfSlamOptions opt;
    opt.covarianceForm = static_cast<CovarianceUpdateForm>(form);
    opt.association.method = AssociationMethod::KnownIds;
    EkfSlam slam(opt);
    slam.addRobot(1, {0, 0, 0}, Eigen::Matrix3d::Identity() * 1e-6);
    std::mt19937 rng(12);
    std::normal_distribution<double> g(0, 1);
    std::vector<Eigen::Vector2d> landmarks;
    for (int i = 0; i < 20; ++i) landmarks.emplace_back(8 * std::cos(i * 0.31), 8 * std::sin(i * 0.31) * 0.5);
    Eigen::Vector3d truth(0, 0, 0);
    for (int step = 0; step < 600; ++step) {
      const auto u = OdometryIncrement::fromVelocity(0.5, 0.1, 0.1);
      truth = DifferentialDriveModel::predict(truth, u);
      slam.predict(1, u);
      std::vector<PointObservation> z;
      for (int i = 0; i < 20; ++i) {
        auto p = RangeBearingModel::predict(truth, landmarks[static_cast<size_t>(i)]).z;
        // Very precise sightings stress the numerics of the update.
        p += Eigen::Vector2d(1e-4 * g(rng), 1e-4 * g(rng));
        z.push_back({p, Eigen::Matrix2d::Identity() * 1e-8, i});
      }
      slam.observePoints(1, step * 0.1, z);
    }
    const Eigen::MatrixXd P = slam.state().fullCovariance();
    QVERIFY((P - P.transpose()).norm() == 0.0);
    QVERIFY2(minEigenvalue(P) > -1e-12, qPrintable(QString::number(minEigenvalue(P))));
    QVERIFY(!slam.checkConsistency());
    QCOMPARE(slam.statistics().consistencyFailures, 0L);
    QCOMPARE(slam.statistics().failedUpdates, 0L);
  }

  void augmentationMatchesDenseFormula() {
    std::mt19937 rng(13);
    EkfState s = randomState(9, rng);
    const Eigen::MatrixXd P = s.fullCovariance();
    const Eigen::Vector3d robot = s.mean().segment<3>(3);
    const Eigen::Vector2d z(2.0, 0.4);
    const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * 0.02;
    const auto g = RangeBearingModel::inverse(robot, z);
    s.appendFromObservation(g.feature, 3, g.Gr, g.Gz * R * g.Gz.transpose());
    const Eigen::MatrixXd Pa = s.fullCovariance();
    QCOMPARE(Pa.rows(), 11L);
    QVERIFY((Pa.topLeftCorner(9, 9) - P).norm() == 0.0);
    QVERIFY((Pa.block(9, 0, 2, 9) - g.Gr * P.middleRows(3, 3)).norm() < 1e-12);
    const Eigen::MatrixXd Pff = g.Gr * P.block(3, 3, 3, 3) * g.Gr.transpose() + g.Gz * R * g.Gz.transpose();
    QVERIFY((Pa.block(9, 9, 2, 2) - Pff).norm() < 1e-12);
    QVERIFY(minEigenvalue(Pa) > 0);
  }

  void removeBlockKeepsTheRest() {
    std::mt19937 rng(14);
    EkfState s = randomState(12, rng);
    s.reserve(64);
    const Eigen::MatrixXd P = s.fullCovariance();
    const Eigen::VectorXd x = s.mean();
    s.removeBlock(4, 3);
    std::vector<int> keep;
    for (int i = 0; i < 12; ++i)
      if (i < 4 || i >= 7) keep.push_back(i);
    const Eigen::MatrixXd Pr = s.fullCovariance();
    for (size_t i = 0; i < keep.size(); ++i) {
      QCOMPARE(s.mean()(static_cast<int>(i)), x(keep[i]));
      for (size_t j = 0; j < keep.size(); ++j) QCOMPARE(Pr(static_cast<int>(i), static_cast<int>(j)), P(keep[i], keep[j]));
    }
  }

  void negativeLineRhoIsReparametrised() {
    EkfState s;
    s.appendUncorrelated(Eigen::Vector3d(0, 0, 0), Eigen::Matrix3d::Identity());
    s.appendUncorrelated(Eigen::Vector2d(-1.0, 0.2), Eigen::Matrix2d::Identity());
    const Eigen::MatrixXd before = s.fullCovariance();
    s.negateEntry(3);
    QCOMPARE(s.mean()(3), 1.0);
    QCOMPARE(s.fullCovariance()(3, 3), before(3, 3));
  }

  void joiningRobotIsUncorrelated() {
    EkfSlam slam;
    QVERIFY(!slam.addRobot(1, {0, 0, 0}, Eigen::Matrix3d::Identity() * 0.01));
    QVERIFY(slam.addRobot(1, {0, 0, 0}, Eigen::Matrix3d::Identity() * 0.01).has_value());
    for (int k = 0; k < 10; ++k) slam.predict(1, OdometryIncrement::fromVelocity(0.3, 0.0, 0.1));
    QVERIFY(!slam.addRobot(7, {5, 5, 1}, Eigen::Matrix3d::Identity() * 0.04));
    const int o = slam.robotOffset(7);
    QCOMPARE(slam.state().covarianceBlock(0, 3, o, 3).norm(), 0.0);
    QVERIFY(std::abs(slam.robotPose(7)(0) - 5.0) < 1e-15);
  }

  void relativeSightingsLocaliseARobotFromAnother() {
    // Robot 1 (the ground robot) is known well; robot 2 (the quad-rotor) only roughly. Its
    // camera sees robot 1 right below and a little ahead, with the heading marker.
    std::mt19937 rng(21);
    std::normal_distribution<double> g(0.0, 1.0);
    EkfSlam slam;
    const Eigen::Vector3d ground(2.0, 1.0, 0.3), quadTruth(1.9, 1.05, 0.1);
    slam.addRobot(1, ground, Eigen::Matrix3d::Identity() * 1e-6);
    slam.addRobot(2, Eigen::Vector3d(2.3, 0.8, 0.25), Eigen::Vector3d(0.25, 0.25, 0.04).asDiagonal());
    const double c = std::cos(quadTruth(2)), s = std::sin(quadTruth(2));
    const Eigen::Vector2d rel(c * (ground(0) - quadTruth(0)) + s * (ground(1) - quadTruth(1)),
                              -s * (ground(0) - quadTruth(0)) + c * (ground(1) - quadTruth(1)));
    const double sigma = 0.02, headingSigma = 0.05;
    int used = 0;
    for (int k = 0; k < 40; ++k) {
      RobotObservation o;
      o.targetRobot = 1;
      o.kind = RobotObservation::Kind::RelativePosition;
      o.z = rel + sigma * Eigen::Vector2d(g(rng), g(rng));
      o.noise = Eigen::Matrix2d::Identity() * sigma * sigma;
      o.hasHeading = true;
      o.heading = ground(2) - quadTruth(2) + headingSigma * g(rng);
      o.headingVariance = headingSigma * headingSigma;
      used += slam.observeRobots(2, 0, {o}).matched;
    }
    // The 95 % gate drops about one in twenty, a few more while the first updates settle.
    QVERIFY2(used >= 34, qPrintable(QString::number(used)));
    const Eigen::Vector3d e = slam.robotPose(2) - quadTruth;
    QVERIFY2(e.head<2>().norm() < 0.02 && std::abs(e(2)) < 0.03,
             qPrintable(QString("error %1 %2 %3").arg(e(0)).arg(e(1)).arg(e(2))));
    QVERIFY(slam.robotCovariance(2)(0, 0) < 1e-3);
    QVERIFY(!slam.checkConsistency());
    // The snapshot lists the sightings used in the last second before its time.
    const auto recent = slam.snapshot(0.5).robotSightings;
    QVERIFY(!recent.empty());
    QCOMPARE(recent.front().observer, 2);
    QCOMPARE(recent.front().target, 1);
    QVERIFY(slam.snapshot(5.0).robotSightings.empty());
    // A sighting 3 m off what both poses predict is gated out; a heading without a
    // variance is refused.
    RobotObservation far;
    far.targetRobot = 1;
    far.kind = RobotObservation::Kind::RelativePosition;
    far.z = rel + Eigen::Vector2d(3.0, 0.0);
    far.noise = Eigen::Matrix2d::Identity() * sigma * sigma;
    QCOMPARE(slam.observeRobots(2, 0, {far}).rejected, 1);
    RobotObservation noVariance = far;
    noVariance.z = rel;
    noVariance.hasHeading = true;
    QCOMPARE(slam.observeRobots(2, 0, {noVariance}).rejected, 1);
  }

  void bodyMotionPredictsSidewaysAndGrowsTheCovariance() {
    EkfSlam slam;
    slam.addRobot(2, Eigen::Vector3d(0, 0, std::numbers::pi / 2), Eigen::Matrix3d::Identity() * 1e-4);
    BodyMotionIncrement u;
    u.delta = Eigen::Vector3d(0.0, 0.5, 0.1);  // half a metre to its left: world −x
    u.covariance = Eigen::Vector3d(1e-3, 4e-3, 1e-4).asDiagonal();
    QVERIFY(!slam.predictBody(2, u));
    QVERIFY((slam.robotPose(2) - Eigen::Vector3d(-0.5, 0.0, std::numbers::pi / 2 + 0.1)).norm() < 1e-9);
    // Facing +y, the body's lateral variance is the world's x variance.
    QVERIFY(std::abs(slam.robotCovariance(2)(0, 0) - (1e-4 + 4e-3)) < 1e-9);
    QVERIFY(slam.predictBody(7, u).has_value());
    BodyMotionIncrement bad = u;
    bad.delta(0) = std::nan("");
    QVERIFY(slam.predictBody(2, bad).has_value());
  }
};

QTEST_APPLESS_MAIN(TestSlamFilter)
#include "test_slam_filter.moc"
