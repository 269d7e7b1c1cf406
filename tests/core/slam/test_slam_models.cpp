// Analytic Jacobians of every model against numeric ones, the odometry adapters, segments
// and the χ² quantiles.

#include "slam/body_motion_model.h"
#include "slam/chi_square.h"
#include "slam/differential_drive_model.h"
#include "slam/line_model.h"
#include "slam/line_segment.h"
#include "slam/plane_model.h"
#include "slam/range_bearing_model.h"
#include "slam/robot_range_bearing_model.h"
#include "slam/robot_relative_pose_model.h"
#include "core/slam/slam_test_helpers.h"

#include <QtTest>

#include <numbers>

using namespace cairn::slam;
using cairn::slam::test::numericJacobian;

namespace {

bool close(const Eigen::MatrixXd &a, const Eigen::MatrixXd &b, double tol = 1e-6) {
  if ((a - b).cwiseAbs().maxCoeff() <= tol * (1.0 + b.cwiseAbs().maxCoeff())) return true;
  qWarning().noquote() << "analytic vs numeric differ by" << (a - b).cwiseAbs().maxCoeff();
  return false;
}

Eigen::VectorXd cat(const Eigen::VectorXd &a, const Eigen::VectorXd &b) {
  Eigen::VectorXd v(a.size() + b.size());
  v << a, b;
  return v;
}

}  // namespace

class TestSlamModels : public QObject {
  Q_OBJECT
 private slots:
  void normaliseAngleRange() {
    QCOMPARE(normaliseAngle(std::numbers::pi), std::numbers::pi);
    QCOMPARE(normaliseAngle(-std::numbers::pi), std::numbers::pi);
    QVERIFY(std::abs(normaliseAngle(3 * std::numbers::pi + 0.1) - (-std::numbers::pi + 0.1)) < 1e-12);
    QVERIFY(std::abs(normaliseAngle(-0.2) + 0.2) < 1e-15);
  }

  void motionJacobians() {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-2, 2);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d pose(u(rng), u(rng), u(rng) * 1.5);
      const OdometryIncrement inc = OdometryIncrement::fromPoseIncrement(0.3 * u(rng), 0.4 * u(rng));
      const auto J = DifferentialDriveModel::jacobians(pose, inc);
      auto fx = [&](const Eigen::VectorXd &x) -> Eigen::VectorXd { return DifferentialDriveModel::predict(x, inc); };
      auto fu = [&](const Eigen::VectorXd &v) -> Eigen::VectorXd {
        return DifferentialDriveModel::predict(pose, OdometryIncrement::fromPoseIncrement(v(0), v(1)));
      };
      QVERIFY(close(J.Fx, numericJacobian(fx, pose, {2})));
      QVERIFY(close(J.Fu, numericJacobian(fu, Eigen::Vector2d(inc.distance, inc.heading), {2})));
    }
  }

  void odometryAdapters() {
    const auto v = OdometryIncrement::fromVelocity(0.5, 0.2, 0.1);
    QCOMPARE(v.distance, 0.05);
    QVERIFY(std::abs(v.heading - 0.02) < 1e-15);
    EncoderCalibration c;
    c.wheelDiameter = 0.1;
    c.gearRatio = 2.0;
    c.pulsesPerRevolution = 500;
    c.leftFactor = 0.99;
    c.rightFactor = 1.01;
    c.wheelBase = 0.4;
    c.wheelBaseFactor = 1.02;
    const double cm = std::numbers::pi * 0.1 / (2.0 * 500);
    QVERIFY(std::abs(c.metresPerPulse() - cm) < 1e-15);
    const auto t = OdometryIncrement::fromEncoderTicks(1000, 1200, c);
    const double dl = 0.99 * cm * 1000, dr = 1.01 * cm * 1200;
    QVERIFY(std::abs(t.distance - (dl + dr) / 2) < 1e-12);
    QVERIFY(std::abs(t.heading - (dr - dl) / (1.02 * 0.4)) < 1e-12);
    const auto w = wheelSpeedsForCommand(0.5, 1.0, 0.4);
    QCOMPARE(w.left, 0.3);
    QCOMPARE(w.right, 0.7);
  }

  void motionNoiseIsRateIndependent() {
    // Ten small steps must add the same variance as one big one.
    DifferentialDriveModel model;
    const auto big = model.incrementCovariance(OdometryIncrement::fromVelocity(0.5, 0.3, 1.0));
    const auto small = model.incrementCovariance(OdometryIncrement::fromVelocity(0.5, 0.3, 0.1));
    QVERIFY(close(big, 10 * small, 1e-12));
  }

  void rangeBearingJacobians() {
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-5, 5);
    for (int k = 0; k < 100; ++k) {
      const Eigen::Vector3d robot(u(rng), u(rng), u(rng) * 0.6);
      const Eigen::Vector2d point(u(rng), u(rng));
      const auto p = RangeBearingModel::predict(robot, point);
      auto h = [&](const Eigen::VectorXd &x) -> Eigen::VectorXd {
        return RangeBearingModel::predict(x.head<3>(), x.tail<2>()).z;
      };
      const Eigen::MatrixXd J = numericJacobian(h, cat(robot, point), {1});
      QVERIFY(close(p.Hr, J.leftCols(3)));
      QVERIFY(close(p.Hf, J.rightCols(2)));

      const Eigen::Vector2d z(std::abs(u(rng)) + 0.2, u(rng) * 0.6);
      const auto g = RangeBearingModel::inverse(robot, z);
      auto gi = [&](const Eigen::VectorXd &x) -> Eigen::VectorXd {
        return RangeBearingModel::inverse(x.head<3>(), x.tail<2>()).feature;
      };
      const Eigen::MatrixXd G = numericJacobian(gi, cat(robot, z));
      QVERIFY(close(g.Gr, G.leftCols(3)));
      QVERIFY(close(g.Gz, G.rightCols(2)));
      // The inverse really inverts the model.
      QVERIFY(close(RangeBearingModel::predict(robot, g.feature).z, z, 1e-9));
    }
  }

  // A sighting by a mounted sensor, as from the robot's origin: the same point, and the
  // noise through the numeric Jacobian of that change of frame.
  void rangeBearingFromAMount() {
    const Eigen::Vector3d mount(0.3, 0.1, 10.0 * M_PI / 180.0);
    const Eigen::Vector2d point(3.0, 1.0);  // robot frame
    const Eigen::Vector2d z = RangeBearingModel::predict(mount, point).z;
    const Eigen::Matrix2d noise = Eigen::Vector2d(0.03 * 0.03, 0.0175 * 0.0175).asDiagonal();
    const auto onRobot = RangeBearingModel::fromMount(mount, z, noise);
    QVERIFY(onRobot);
    QVERIFY(close(onRobot->z, Eigen::Vector2d(std::sqrt(10.0), std::atan2(1.0, 3.0)), 1e-12));
    auto f = [&](const Eigen::VectorXd &x) -> Eigen::VectorXd { return RangeBearingModel::fromMount(mount, x, noise)->z; };
    const Eigen::MatrixXd J = numericJacobian(f, z, {1});
    QVERIFY(close(onRobot->noise, J * noise * J.transpose()));
    // An unmounted sensor changes nothing; a point on the robot's origin has no bearing.
    const auto same = RangeBearingModel::fromMount(Eigen::Vector3d::Zero(), z, noise);
    QVERIFY(close(same->z, z, 1e-12) && close(same->noise, noise, 1e-15));
    QVERIFY(!RangeBearingModel::fromMount(mount, Eigen::Vector2d(mount.head<2>().norm(), M_PI + std::atan2(0.1, 0.3) - mount.z()),
                                          noise));
  }

  void robotRangeBearingJacobians() {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-4, 4);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d a(u(rng), u(rng), u(rng) * 0.7), b(u(rng), u(rng), u(rng) * 0.7);
      const auto p = RobotRangeBearingModel::predict(a, b);
      auto h = [&](const Eigen::VectorXd &x) -> Eigen::VectorXd {
        return RobotRangeBearingModel::predict(x.head<3>(), x.tail<3>()).z;
      };
      const Eigen::MatrixXd J = numericJacobian(h, cat(a, b), {1});
      QVERIFY(close(p.Hobserver, J.leftCols(3)));
      QVERIFY(close(p.Htarget, J.rightCols(3)));
    }
  }

  void robotRelativePoseJacobians() {
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-4, 4);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d a(u(rng), u(rng), u(rng) * 0.7), b(u(rng), u(rng), u(rng) * 0.7);
      const auto p = RobotRelativePoseModel::predict(a, b);
      auto h = [&](const Eigen::VectorXd &x) -> Eigen::VectorXd {
        return RobotRelativePoseModel::predict(x.head<3>(), x.tail<3>()).z;
      };
      const Eigen::MatrixXd J = numericJacobian(h, cat(a, b), {2});
      QVERIFY(close(p.Hobserver, J.leftCols(3)));
      QVERIFY(close(p.Htarget, J.rightCols(3)));
    }
    // Right above the target, where a bearing is undefined, the model is still smooth.
    const auto above = RobotRelativePoseModel::predict(Eigen::Vector3d(1, 2, 0.3), Eigen::Vector3d(1, 2, 0.5));
    QVERIFY(above.z.head<2>().norm() < 1e-12);
    QVERIFY(std::abs(above.z(2) - 0.2) < 1e-12);
    QVERIFY(above.Hobserver.allFinite());
  }

  void bodyMotionJacobians() {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-2, 2);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d pose(u(rng), u(rng), u(rng) * 1.5);
      BodyMotionIncrement inc;
      inc.delta = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 0.2 * u(rng));
      inc.covariance = Eigen::Vector3d(1e-4, 2e-4, 1e-5).asDiagonal();
      const auto J = BodyMotionModel::jacobians(pose, inc);
      auto fx = [&](const Eigen::VectorXd &x) -> Eigen::VectorXd { return BodyMotionModel::predict(x, inc); };
      auto fu = [&](const Eigen::VectorXd &v) -> Eigen::VectorXd {
        BodyMotionIncrement w = inc;
        w.delta = v;
        return BodyMotionModel::predict(pose, w);
      };
      QVERIFY(close(J.Fx, numericJacobian(fx, pose, {2})));
      QVERIFY(close(J.Fu, numericJacobian(fu, inc.delta, {2})));
      QVERIFY(close(BodyMotionModel::poseNoise(pose, inc), J.Fu * inc.covariance * J.Fu.transpose()));
    }
    // A sideways step of a robot facing +y moves it along −x.
    BodyMotionIncrement side;
    side.delta = Eigen::Vector3d(0, 1, 0);
    const Eigen::Vector3d moved = BodyMotionModel::predict(Eigen::Vector3d(0, 0, std::numbers::pi / 2), side);
    QVERIFY((moved.head<2>() - Eigen::Vector2d(-1, 0)).norm() < 1e-12);
  }

  void lineJacobiansBothBranches() {
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-3, 3);
    int flipped = 0;
    for (int k = 0; k < 200; ++k) {
      const Eigen::Vector3d robot(u(rng), u(rng), u(rng));
      const Eigen::Vector2d line(std::abs(u(rng)) + 0.1, u(rng));
      const auto p = LineModel::predict(robot, line);
      if (std::abs(p.z(0)) < 1e-3) continue;  // numeric derivative across the flip is meaningless
      flipped += p.flipped ? 1 : 0;
      auto h = [&](const Eigen::VectorXd &x) -> Eigen::VectorXd { return LineModel::predict(x.head<3>(), x.tail<2>()).z; };
      const Eigen::MatrixXd J = numericJacobian(h, cat(robot, line), {1});
      QVERIFY(close(p.Hr, J.leftCols(3)));
      QVERIFY(close(p.Hf, J.rightCols(2)));
      QVERIFY(p.z(0) >= 0.0);

      const Eigen::Vector2d z(std::abs(u(rng)) + 0.1, u(rng));
      const auto g = LineModel::inverse(robot, z);
      auto gi = [&](const Eigen::VectorXd &x) -> Eigen::VectorXd { return LineModel::inverse(x.head<3>(), x.tail<2>()).feature; };
      if (g.feature(0) < 1e-3) continue;
      const Eigen::MatrixXd G = numericJacobian(gi, cat(robot, z), {1});
      QVERIFY(close(g.Gr, G.leftCols(3)));
      QVERIFY(close(g.Gz, G.rightCols(2)));
      QVERIFY(g.feature(0) >= 0.0);
      const auto back = LineModel::predict(robot, g.feature).z;
      QVERIFY(close(LineModel::residual(back, z), Eigen::Vector2d::Zero(), 1e-9));
    }
    QVERIFY2(flipped > 20, "the normalisation branch was not exercised");
  }

  void planeJacobiansBothBranches() {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-3, 3);
    std::uniform_real_distribution<double> phi(0.2, std::numbers::pi - 0.2);
    const PlaneModel model(0.4);
    int flipped = 0;
    for (int k = 0; k < 200; ++k) {
      const Eigen::Vector3d robot(u(rng), u(rng), u(rng));
      const Eigen::Vector3d plane(std::abs(u(rng)) + 0.1, u(rng), phi(rng));
      const auto p = model.predict(robot, plane);
      if (p.z(0) < 1e-3) continue;
      flipped += p.flipped ? 1 : 0;
      auto h = [&](const Eigen::VectorXd &x) -> Eigen::VectorXd { return model.predict(x.head<3>(), x.tail<3>()).z; };
      const Eigen::MatrixXd J = numericJacobian(h, cat(robot, plane), {1});
      QVERIFY(close(p.Hr, J.leftCols(3)));
      QVERIFY(close(p.Hf, J.rightCols(3)));

      const Eigen::Vector3d z(std::abs(u(rng)) + 0.1, u(rng), phi(rng));
      const auto g = model.inverse(robot, z);
      if (g.feature(0) < 1e-3) continue;
      auto gi = [&](const Eigen::VectorXd &x) -> Eigen::VectorXd { return model.inverse(x.head<3>(), x.tail<3>()).feature; };
      const Eigen::MatrixXd G = numericJacobian(gi, cat(robot, z), {1});
      QVERIFY(close(g.Gr, G.leftCols(3)));
      QVERIFY(close(g.Gz, G.rightCols(3)));
      const auto back = model.predict(robot, g.feature).z;
      QVERIFY(close(PlaneModel::residual(back, z), Eigen::Vector3d::Zero(), 1e-9));
    }
    QVERIFY2(flipped > 20, "the normalisation branch was not exercised");
  }

  void segmentOverlapAndMerge() {
    LineSegment a{{0, 1}, {2, 1}};
    LineSegment b{{1.5, 1}, {4, 1}};
    LineSegment c{{2.5, 1}, {4, 1}};
    QVERIFY(a.overlaps(b));
    QVERIFY(b.overlaps(a));
    QVERIFY(!a.overlaps(c));
    QVERIFY(a.overlaps(c, 0.6));
    LineSegment inner{{0.5, 1}, {1.0, 1}};
    QVERIFY(a.overlaps(inner) && inner.overlaps(a));
    const LineSegment m = LineSegment::merged(a, b, 1.0, std::numbers::pi / 2);
    QVERIFY(std::abs(m.length() - 4.0) < 1e-12);
    QCOMPARE(a.projectionParameter({1, 5}), 0.5);
  }

  void chiSquareQuantiles() {
    QVERIFY(std::abs(chiSquareQuantile(2, 0.95) - 5.991) < 0.01);
    QVERIFY(std::abs(chiSquareQuantile(3, 0.95) - 7.815) < 0.05);
    QVERIFY(std::abs(chiSquareQuantile(1, 0.95) - 3.841) < 0.01);
    QVERIFY(std::abs(chiSquareQuantile(10, 0.95) - 18.307) < 0.1);
    QVERIFY(std::abs(chiSquareQuantile(60, 0.975) - 83.30) < 0.3);
  }
};

QTEST_APPLESS_MAIN(TestSlamModels)
#include "test_slam_models.moc"
