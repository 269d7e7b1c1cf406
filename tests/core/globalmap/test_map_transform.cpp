// The map transform: every feature kind's Jacobians (wrt the feature and wrt T) against
// central differences, over headings round the full circle and across the ρ sign flip; a
// whole snapshot moved there and back; composition; and what sanitise removes.
#include "globalmap/map_transform.h"
#include "slam/angle.h"
#include "slam/pose_composition.h"

#include <Eigen/Cholesky>
#include <QtTest>

#include <functional>
#include <numbers>
#include <random>

using namespace cairn;
using namespace cairn::globalmap;

namespace {

template <int N, int M>
Eigen::Matrix<double, N, M> numeric(const std::function<Eigen::Matrix<double, N, 1>(const Eigen::Matrix<double, M, 1> &)> &f,
                                    const Eigen::Matrix<double, M, 1> &x, const std::vector<int> &angleRows) {
  Eigen::Matrix<double, N, M> J;
  for (int i = 0; i < M; ++i) {
    const double h = 1e-6;
    Eigen::Matrix<double, M, 1> a = x, b = x;
    a(i) += h;
    b(i) -= h;
    Eigen::Matrix<double, N, 1> d = f(a) - f(b);
    for (int r : angleRows) d(r) = slam::normaliseAngle(d(r));
    J.col(i) = d / (2 * h);
  }
  return J;
}

void compare(const Eigen::MatrixXd &analytic, const Eigen::MatrixXd &num, const char *what) {
  const double err = (analytic - num).cwiseAbs().maxCoeff();
  QVERIFY2(err < 1e-6, qPrintable(QStringLiteral("%1: max difference %2").arg(what).arg(err)));
}

const std::vector<Eigen::Vector3d> &transforms() {
  static const std::vector<Eigen::Vector3d> t = {{1.3, -0.7, 0.4},   {-4.0, 2.5, 2.9},  {0.2, 8.0, -3.1},
                                                 {12.0, -3.0, -1.6}, {-0.5, -9.0, 1.7}, {3.0, 3.0, std::numbers::pi}};
  return t;
}

}  // namespace

class TestMapTransform : public QObject {
  Q_OBJECT

 private slots:
  void lineJacobians() {
    // Lines both far from and near the origin: the second kind flips ρ under some T.
    const std::vector<Eigen::Vector2d> lines = {{3.0, 0.3}, {0.4, -2.0}, {7.5, 2.8}, {0.05, 1.2}};
    int flips = 0;
    for (const auto &T : transforms())
      for (const auto &l : lines) {
        const auto m = moveLine(T, l);
        flips += m.flipped;
        const auto f = [&](const Eigen::Vector2d &q) { return moveLine(T, q).params; };
        const auto g = [&](const Eigen::Vector3d &t) { return moveLine(t, l).params; };
        // Numeric differences are taken on the branch of the nominal result (no flip inside).
        if (std::abs(m.params(0)) < 1e-3) continue;
        compare(m.wrtFeature, numeric<2, 2>(f, l, {1}), "line wrt line");
        compare(m.wrtTransform, numeric<2, 3>(g, T, {1}), "line wrt T");
        QVERIFY(m.params(0) >= 0.0);
      }
    QVERIFY2(flips > 0, "no case crossed the ρ sign flip");
  }

  void lineMovesWithItsPoints() {
    // The moved (ρ, α) must be the line through the moved points.
    for (const auto &T : transforms()) {
      const Eigen::Vector2d l(2.0, 0.8);
      const Eigen::Vector2d n(std::cos(l(1)), std::sin(l(1))), t(-n.y(), n.x());
      const auto m = moveLine(T, l);
      const Eigen::Vector2d n2(std::cos(m.params(1)), std::sin(m.params(1)));
      for (double s : {-3.0, 0.0, 5.0}) {
        const Eigen::Vector2d p = movePoint(T, l(0) * n + s * t).params;
        QVERIFY(std::abs(n2.dot(p) - m.params(0)) < 1e-9);
      }
    }
  }

  void pointPlanePoseJacobians() {
    int planeFlips = 0;
    for (const auto &T : transforms()) {
      const Eigen::Vector2d p(2.0, -1.5);
      const auto mp = movePoint(T, p);
      compare(mp.wrtFeature, numeric<2, 2>([&](const Eigen::Vector2d &q) { return movePoint(T, q).params; }, p, {}), "point wrt point");
      compare(mp.wrtTransform, numeric<2, 3>([&](const Eigen::Vector3d &t) { return movePoint(t, p).params; }, T, {}), "point wrt T");

      for (const Eigen::Vector3d &pl : {Eigen::Vector3d(4.0, 0.7, 1.2), Eigen::Vector3d(0.3, -2.4, 1.9), Eigen::Vector3d(2.0, 2.0, 0.4)}) {
        const auto m = movePlane(T, pl);
        planeFlips += m.flipped;
        compare(m.wrtFeature, numeric<3, 3>([&](const Eigen::Vector3d &q) { return movePlane(T, q).params; }, pl, {1}), "plane wrt plane");
        compare(m.wrtTransform, numeric<3, 3>([&](const Eigen::Vector3d &t) { return movePlane(t, pl).params; }, T, {1}), "plane wrt T");
        QVERIFY(m.params(0) >= 0.0);
        // The plane keeps its height structure: the normal's z is unchanged by a rotation about z.
        QVERIFY(std::abs(std::abs(std::cos(m.params(2))) - std::abs(std::cos(pl(2)))) < 1e-12);
      }

      const Eigen::Vector3d pose(1.0, 2.0, -0.6);
      const auto mr = movePose(T, pose);
      compare(mr.wrtFeature, numeric<3, 3>([&](const Eigen::Vector3d &q) { return movePose(T, q).params; }, pose, {2}), "pose wrt pose");
      compare(mr.wrtTransform, numeric<3, 3>([&](const Eigen::Vector3d &t) { return movePose(t, pose).params; }, T, {2}), "pose wrt T");
    }
    QVERIFY2(planeFlips > 0, "no plane case crossed the ρ sign flip");
  }

  void snapshotThereAndBack() {
    slam::SlamSnapshot map;
    slam::SlamSnapshot::Line l;
    l.params << 2.5, 0.9;
    l.covariance << 1e-4, 2e-5, 2e-5, 4e-5;
    l.segment.a = Eigen::Vector2d(2.5 * std::cos(0.9), 2.5 * std::sin(0.9)) + Eigen::Vector2d(-std::sin(0.9), std::cos(0.9));
    l.segment.b = l.segment.a + 3.0 * Eigen::Vector2d(-std::sin(0.9), std::cos(0.9));
    map.lines.push_back(l);
    slam::SlamSnapshot::Point p;
    p.position << 1.0, 4.0;
    p.covariance = Eigen::Matrix2d::Identity() * 1e-3;
    map.points.push_back(p);
    slam::SlamSnapshot::Plane pl;
    pl.params << 3.0, 0.4, 1.5;
    pl.covariance = Eigen::Matrix3d::Identity() * 1e-4;
    pl.boundary = {{3.0, 0.0, 0.0}, {3.0, 1.0, 0.0}, {3.0, 1.0, 2.0}};
    map.planes.push_back(pl);
    slam::SlamSnapshot::Robot r;
    r.pose << 0.5, 0.5, 0.2;
    r.covariance = Eigen::Matrix3d::Identity() * 1e-3;
    map.robots.push_back(r);

    const Eigen::Vector3d T(4.0, -2.0, 2.5);
    const Eigen::Matrix3d covT = Eigen::Vector3d(0.01, 0.02, 1e-3).asDiagonal();
    const auto moved = transformSnapshot(map, T, covT);
    // The moved segment still lies on the moved line.
    const Eigen::Vector2d n(std::cos(moved.lines[0].params(1)), std::sin(moved.lines[0].params(1)));
    QVERIFY(std::abs(n.dot(moved.lines[0].segment.a) - moved.lines[0].params(0)) < 1e-9);
    QVERIFY(std::abs(n.dot(moved.lines[0].segment.b) - moved.lines[0].params(0)) < 1e-9);
    // T's uncertainty is added: the moved covariance is larger than the rotated one alone.
    QVERIFY(moved.points[0].covariance.trace() > map.points[0].covariance.trace() + 0.02);
    QVERIFY(moved.robots[0].covariance(2, 2) > map.robots[0].covariance(2, 2) + 0.9e-3);

    const auto back = transformSnapshot(moved, slam::invertPose(T));
    QVERIFY((back.lines[0].params - map.lines[0].params).norm() < 1e-9);
    QVERIFY((back.points[0].position - map.points[0].position).norm() < 1e-9);
    QVERIFY((back.planes[0].params - map.planes[0].params).norm() < 1e-9);
    QVERIFY((back.planes[0].boundary[2] - map.planes[0].boundary[2]).norm() < 1e-9);
    QVERIFY((back.robots[0].pose - map.robots[0].pose).norm() < 1e-9);
    QVERIFY((back.lines[0].segment.b - map.lines[0].segment.b).norm() < 1e-9);
  }

  void composition() {
    const Eigen::Vector3d a(1.0, 2.0, 2.8), b(-3.0, 0.5, 1.1);
    const Eigen::Matrix3d ca = Eigen::Vector3d(0.01, 0.02, 0.003).asDiagonal(), cb = Eigen::Vector3d(0.04, 0.01, 0.002).asDiagonal();
    Eigen::Vector3d out;
    Eigen::Matrix3d cov;
    composeUncertain(a, ca, b, cb, out, cov);
    QVERIFY((out - slam::composePoses(a, b)).norm() < 1e-12);
    // Sampled covariance of the composition agrees with the first-order one.
    std::mt19937 rng(5);
    std::normal_distribution<double> g;
    const Eigen::Matrix3d La = ca.llt().matrixL(), Lb = cb.llt().matrixL();
    Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d ea(g(rng), g(rng), g(rng)), eb(g(rng), g(rng), g(rng));
      Eigen::Vector3d d = slam::composePoses(a + La * ea, b + Lb * eb) - out;
      d.z() = slam::normaliseAngle(d.z());
      sample += d * d.transpose() / n;
    }
    QVERIFY2((sample - cov).cwiseAbs().maxCoeff() < 0.1 * cov.diagonal().maxCoeff(),
             qPrintable(QStringLiteral("sampled vs first-order covariance differ by %1").arg((sample - cov).cwiseAbs().maxCoeff())));
  }

  void sanitiseRemovesUnusable() {
    slam::SlamSnapshot map;
    slam::SlamSnapshot::Line good;
    good.params << 1.0, 0.0;
    good.covariance = Eigen::Matrix2d::Identity() * 1e-4;
    good.segment.a << 1.0, 0.0;
    good.segment.b << 1.0, 2.0;
    map.lines = {good, good, good, good};
    map.lines[1].params(0) = std::nan("");
    map.lines[2].segment.b = map.lines[2].segment.a;  // zero length
    map.lines[3].covariance(0, 0) = -1.0;             // not positive definite
    slam::SlamSnapshot::Point pt;
    pt.covariance = Eigen::Matrix2d::Identity();
    map.points = {pt, pt};
    map.points[1].position.x() = std::numeric_limits<double>::infinity();
    SanitiseCounts removed;
    const auto clean = sanitise(map, &removed);
    QCOMPARE(int(clean.lines.size()), 1);
    QCOMPARE(removed.lines, 3);
    QCOMPARE(int(clean.points.size()), 1);
    QCOMPARE(removed.points, 1);
  }
};

QTEST_GUILESS_MAIN(TestMapTransform)
#include "test_map_transform.moc"
