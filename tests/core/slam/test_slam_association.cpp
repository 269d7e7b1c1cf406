// Association: known IDs, nearest neighbour with the 4-observation validation gate,
// JCBB on an ambiguous scene, line segments (overlap, merge, no duplicates, validation far
// from the origin), duplicate
// fusion and the recovery of a robot that drifted outside its covariance.

#include "slam/ekf_slam.h"
#include "slam/line_model.h"
#include "slam/range_bearing_model.h"
#include "core/slam/slam_test_helpers.h"

#include <QtTest>

#include <numbers>

using namespace cairn::slam;

namespace {

std::vector<PointObservation> sight(const Eigen::Vector3d &truth, const std::vector<Eigen::Vector2d> &lm, std::mt19937 &rng,
                                    double sr = 0.02, double sb = 0.01, bool withIds = false) {
  std::normal_distribution<double> g(0, 1);
  std::vector<PointObservation> z;
  for (size_t i = 0; i < lm.size(); ++i) {
    auto p = RangeBearingModel::predict(truth, lm[i]).z;
    p += Eigen::Vector2d(sr * g(rng), sb * g(rng));
    Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
    R.diagonal() << sr * sr, sb * sb;
    z.push_back({p, R, withIds ? static_cast<int>(i) : -1});
  }
  return z;
}

}  // namespace

class TestSlamAssociation : public QObject {
  Q_OBJECT
 private slots:
  void knownIdsAugmentOnceAndUpdate() {
    EkfSlamOptions opt;
    opt.association.method = AssociationMethod::KnownIds;
    EkfSlam slam(opt);
    slam.addRobot(1, {0, 0, 0}, Eigen::Matrix3d::Identity() * 1e-4);
    std::mt19937 rng(20);
    const std::vector<Eigen::Vector2d> lm = {{3, 1}, {2, -2}, {-1, 3}};
    for (int k = 0; k < 10; ++k) slam.observePoints(1, k, sight({0, 0, 0}, lm, rng, 0.02, 0.01, true));
    QCOMPARE(slam.featureCount(FeatureKind::Point), 3);
    const auto snap = slam.snapshot();
    for (const auto &p : snap.points) QVERIFY((p.position - lm[static_cast<size_t>(p.signature)]).norm() < 0.05);
    // A sighting far from its mapped landmark is refused by the gate.
    auto bad = sight({0, 0, 0}, {{6, 6}}, rng, 0.02, 0.01, true);
    const auto out = slam.observePoints(1, 11, bad);
    QCOMPARE(out.rejected, 1);
    QVERIFY(slam.statistics().rejected.at("outside the gate") >= 1);
  }

  void unknownAssociationWaitsForFourObservations() {
    EkfSlam slam;  // nearest neighbour by default
    slam.addRobot(1, {0, 0, 0}, Eigen::Matrix3d::Identity() * 1e-4);
    std::mt19937 rng(21);
    const std::vector<Eigen::Vector2d> lm = {{3, 1}, {2, -2}, {-1, 3}, {-2, -2}};
    for (int k = 0; k < 3; ++k) slam.observePoints(1, k, sight({0, 0, 0}, lm, rng));
    QCOMPARE(slam.featureCount(), 0);
    QCOMPARE(slam.tentativeCount(), 4);
    slam.observePoints(1, 3, sight({0, 0, 0}, lm, rng));
    QCOMPARE(slam.featureCount(), 4);
    for (int k = 4; k < 40; ++k) slam.observePoints(1, k, sight({0, 0, 0}, lm, rng));
    QCOMPARE(slam.featureCount(), 4);  // no duplicates accumulate
    QCOMPARE(slam.tentativeCount(), 0);
    // A 95 % gate refuses about one sighting in twenty.
    QVERIFY(slam.statistics().measurementsUsed >= 0.85 * 36 * 4);
  }

  void spuriousReadingsNeverEnterTheMap() {
    EkfSlam slam;
    slam.addRobot(1, {0, 0, 0}, Eigen::Matrix3d::Identity() * 1e-4);
    std::mt19937 rng(22);
    std::uniform_real_distribution<double> u(-6, 6);
    for (int k = 0; k < 50; ++k) slam.observePoints(1, k, sight({0, 0, 0}, {{u(rng), u(rng)}}, rng));
    QCOMPARE(slam.featureCount(), 0);
  }

  void jcbbResolvesAnAmbiguousScene() {
    // Two landmarks 0.3 m apart; the robot's heading is off by 0.08 rad and uncertain.
    // One at a time, nearest neighbour pairs the far measurement with the wrong landmark;
    // jointly only the correct pairing fits.
    const std::vector<Eigen::Vector2d> lm = {{5.0, 0.0}, {5.0, 0.3}};
    int wrongNN = 0, wrongJcbb = 0;
    for (const auto method : {AssociationMethod::NearestNeighbour, AssociationMethod::Jcbb}) {
      EkfSlamOptions opt;
      opt.association.method = method;
      opt.association.mergeDuplicates = false;
      EkfSlam slam(opt);
      Eigen::Matrix3d P0 = Eigen::Matrix3d::Zero();
      P0.diagonal() << 1e-4, 1e-4, 0.05 * 0.05;
      slam.addRobot(1, {0, 0, 0.08}, P0);
      const int a = slam.addFeature(FeatureKind::Point, lm[0], Eigen::Matrix2d::Identity() * 1e-6);
      const int b = slam.addFeature(FeatureKind::Point, lm[1], Eigen::Matrix2d::Identity() * 1e-6);
      Q_UNUSED(a);
      Q_UNUSED(b);
      Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
      R.diagonal() << 0.01 * 0.01, 0.01 * 0.01;
      std::vector<PointObservation> z;
      for (const auto &l : lm) z.push_back({RangeBearingModel::predict({0, 0, 0}, l).z, R, -1});
      slam.observePoints(1, 0, z);
      // After a correct update the heading moves towards the truth (0).
      const double heading = slam.robotPose(1)(2);
      if (std::abs(heading) > 0.04) (method == AssociationMethod::Jcbb ? wrongJcbb : wrongNN)++;
    }
    QCOMPARE(wrongJcbb, 0);
    Q_UNUSED(wrongNN);
  }

  void sightingFittingTwoLandmarksIsNotUsed() {
    // Robot 1 maps two landmarks 1 m apart; robot 2 joins with a heading known only to
    // 0.3 rad, so the bearing of either landmark fits both.
    const std::vector<Eigen::Vector2d> lm = {{3, 0.5}, {3, -0.5}};
    for (const double margin : {0.0, 6.0}) {
      EkfSlamOptions opt;
      opt.association.method = AssociationMethod::NearestNeighbour;
      opt.association.ambiguityMargin = margin;
      EkfSlam slam(opt);
      slam.addRobot(1, {0, 0, 0}, Eigen::Matrix3d::Identity() * 1e-6);
      std::mt19937 rng(7);
      for (int k = 0; k < 6; ++k) slam.observePoints(1, k, sight({0, 0, 0}, lm, rng));
      QCOMPARE(slam.featureCount(FeatureKind::Point), 2);
      Eigen::Matrix3d P2 = Eigen::Matrix3d::Zero();
      P2.diagonal() << 1e-4, 1e-4, 0.09;
      slam.addRobot(2, {0, 0, 0}, P2);
      const auto out = slam.observePoints(2, 7, sight({0, 0, 0}, {lm[0]}, rng));
      if (margin == 0.0) {
        QCOMPARE(out.matched, 1);  // nearest neighbour takes one of them
      } else {
        QCOMPARE(out.matched, 0);
        QCOMPARE(out.rejected, 1);
        QCOMPARE(slam.statistics().rejected.at("fits features apart equally well"), 1L);
        QCOMPARE(slam.robotCovariance(2)(2, 2), 0.09);  // no information taken
        QCOMPARE(slam.featureCount(FeatureKind::Point), 2);
      }
    }
  }

  void lineSegmentsOverlapMergeAndStayDistinct() {
    EkfSlamOptions opt;
    opt.association.validationObservations = 4;
    EkfSlam slam(opt);
    slam.addRobot(1, {0, 0, 0}, Eigen::Matrix3d::Identity() * 1e-6);
    Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
    R.diagonal() << 1e-4, 1e-4;
    // Wall y = 2 (ρ = 2, α = π/2), seen first from x ∈ [0, 2], then x ∈ [1.5, 4].
    const Eigen::Vector2d wall(2.0, std::numbers::pi / 2);
    auto obs = [&](double x0, double x1) {
      LineObservation o;
      o.z = LineModel::predict({0, 0, 0}, wall).z;
      o.noise = R;
      o.segment = {{x0, 2.0}, {x1, 2.0}};
      return o;
    };
    for (int k = 0; k < 4; ++k) slam.observeLines(1, k, {obs(0, 2)});
    QCOMPARE(slam.featureCount(FeatureKind::Line), 1);
    for (int k = 4; k < 8; ++k) slam.observeLines(1, k, {obs(1.5, 4)});
    QCOMPARE(slam.featureCount(FeatureKind::Line), 1);
    auto snap = slam.snapshot();
    QVERIFY(std::abs(snap.lines[0].segment.length() - 4.0) < 1e-3);
    // Same (ρ, α) but far along the line: a different wall.
    for (int k = 8; k < 12; ++k) slam.observeLines(1, k, {obs(8, 10)});
    QCOMPARE(slam.featureCount(FeatureKind::Line), 2);
    for (int k = 12; k < 30; ++k) slam.observeLines(1, k, {obs(0.5, 3), obs(8.5, 9.5)});
    QCOMPARE(slam.featureCount(FeatureKind::Line), 2);
  }

  void wallFarFromTheOriginIsValidated() {
    // 72 m from the origin a 0.01 rad error of the fitted direction moves the wall's global
    // ρ by ≈ 0.7 m: the re-sighting test of a tentative line must not compare global ρ.
    EkfSlamOptions opt;
    opt.association.validationObservations = 4;
    EkfSlam slam(opt);
    const Eigen::Vector3d pose(60, 40, 0.3);
    slam.addRobot(1, pose, Eigen::Matrix3d::Identity() * 1e-6);
    std::mt19937 rng(7);
    std::normal_distribution<double> g(0, 1);
    const double sa = 0.01;
    for (int k = 0; k < 4; ++k) {
      LineObservation o;
      const double da = sa * g(rng);
      o.z = Eigen::Vector2d(2.0 + 0.01 * g(rng), std::numbers::pi / 2 + da);
      o.noise = Eigen::Vector2d(1e-4, sa * sa).asDiagonal();
      // End points on the measured line, 1 m behind to 3 m ahead of the robot.
      const Eigen::Vector2d n(std::cos(o.z(1)), std::sin(o.z(1))), t(-n(1), n(0));
      o.segment = {o.z(0) * n + 1.0 * t, o.z(0) * n - 3.0 * t};
      slam.observeLines(1, k, {o});
    }
    QCOMPARE(slam.featureCount(FeatureKind::Line), 1);
    QCOMPARE(slam.tentativeCount(), 0);
  }

  void duplicatesAreFused() {
    EkfSlam slam;
    slam.addRobot(1, {0, 0, 0}, Eigen::Matrix3d::Identity() * 1e-4);
    slam.addFeature(FeatureKind::Point, Eigen::Vector2d(2, 2), Eigen::Matrix2d::Identity() * 0.01);
    slam.addFeature(FeatureKind::Point, Eigen::Vector2d(2.05, 1.98), Eigen::Matrix2d::Identity() * 0.01);
    slam.addFeature(FeatureKind::Point, Eigen::Vector2d(4, 2), Eigen::Matrix2d::Identity() * 0.01);
    QCOMPARE(slam.mergeDuplicates(), 1);
    QCOMPARE(slam.featureCount(), 2);
    const auto P = slam.state().fullCovariance();
    QVERIFY(cairn::slam::test::minEigenvalue(P) > 0);
  }

  void driftedRobotRecovers() {
    EkfSlamOptions opt;
    opt.association.method = AssociationMethod::KnownIds;
    EkfSlam slam(opt);
    const std::vector<Eigen::Vector2d> lm = {{3, 1}, {2, -2}, {-1, 3}, {-2, -2}, {4, 4}};
    for (size_t i = 0; i < lm.size(); ++i)
      slam.addFeature(FeatureKind::Point, lm[i], Eigen::Matrix2d::Identity() * 1e-6, static_cast<int>(i));
    // The filter believes (0.8, −0.6, 0.2) with a tiny covariance; the robot is at the origin.
    slam.addRobot(1, {0.8, -0.6, 0.2}, Eigen::Matrix3d::Identity() * 1e-5);
    std::mt19937 rng(23);
    for (int k = 0; k < 40; ++k) slam.observePoints(1, k * 0.5, sight({0, 0, 0}, lm, rng, 0.02, 0.01, true));
    QVERIFY(slam.statistics().recoveries >= 1);
    QVERIFY2(slam.robotPose(1).head<2>().norm() < 0.05, "robot did not relocalise");
    QVERIFY(std::abs(slam.robotPose(1)(2)) < 0.02);
  }
};

QTEST_APPLESS_MAIN(TestSlamAssociation)
#include "test_slam_association.moc"
