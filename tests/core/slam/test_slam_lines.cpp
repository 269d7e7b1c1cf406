// The laser line pipeline: break rules, the three line algorithms on synthetic rooms,
// skipped beams with counted reasons, outliers, and the fit covariance against Monte Carlo.

#include "slam/laser_line_extractor.h"
#include "core/slam/laser_test_helpers.h"
#include "slam/line_fit.h"
#include "slam/line_model.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <QtTest>

#include <cmath>
#include <random>

using namespace cairn::slam;
using namespace cairn::slam::test;

Q_DECLARE_METATYPE(cairn::slam::BreakRule)
Q_DECLARE_METATYPE(cairn::slam::LineAlgorithm)

namespace {

constexpr double kDeg = M_PI / 180.0;

// A room seen from the origin with open corners: every wall is its own cluster.
std::vector<LineSegment> openCornerRoom() { return {wall(4, -1.5, 4, 2.5), wall(-1, 3, 3.5, 3), wall(-1, -2, 3.5, -2)}; }

// The same walls meeting at corners: one cluster, split by the line algorithm.
std::vector<LineSegment> closedRoom() { return {wall(4, -2, 4, 3), wall(-1, 3, 4, 3), wall(-1, -2, 4, -2)}; }

// Matches every expected wall to one extracted line (sensor frame = world at the origin).
int countRecovered(const std::vector<ExtractedLine> &lines, const std::vector<LineSegment> &walls, const Eigen::Vector3d &pose,
                   double rhoTol, double alphaTol) {
  int found = 0;
  for (const auto &w : walls) {
    const Eigen::Vector2d expected = LineModel::predict(pose, lineOf(w)).z;
    for (const auto &l : lines) {
      if (std::abs(l.params(0) - expected(0)) < rhoTol && std::abs(normaliseAngle(l.params(1) - expected(1))) < alphaTol) {
        ++found;
        break;
      }
    }
  }
  return found;
}

struct Moments2 {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
};

}  // namespace

class TestSlamLines : public QObject {
  Q_OBJECT
 private slots:
  void breakRules() {
    LineExtractionOptions o;
    o.breakRule = BreakRule::Dietmayer;
    o.dietmayerC0 = 0.1;
    const double step = 0.5 * kDeg;
    LaserLineExtractor dietmayer(o);
    QVERIFY(!dietmayer.isBreak(5.0, 5.05, step));  // 5 cm at 5 m: same wall
    QVERIFY(dietmayer.isBreak(5.0, 5.3, step));    // 30 cm jump
    o.breakRule = BreakRule::Lee;
    o.leeThreshold = 0.02;
    LaserLineExtractor lee(o);
    QVERIFY(!lee.isBreak(2.0, 2.05, step));  // 1.2 %
    QVERIFY(lee.isBreak(2.0, 2.2, step));    // 4.8 %
    o.breakRule = BreakRule::AdaptiveBreakpoint;
    o.rangeSigma = 0.01;
    LaserLineExtractor abd(o);
    // D_max = r sin Δα / sin(λ − Δα) + 3σ: 5 sin 0.5° / sin 9.5° + 0.03 ≈ 0.288 m at 5 m.
    QVERIFY(!abd.isBreak(5.0, 5.25, step));
    QVERIFY(abd.isBreak(5.0, 5.35, step));
    QVERIFY(abd.isBreak(5.0, 5.0, 11 * kDeg));  // Δα ≥ λ always breaks
  }

  void wallsRecovered_data() {
    QTest::addColumn<BreakRule>("rule");
    QTest::addColumn<LineAlgorithm>("algorithm");
    QTest::addColumn<bool>("closed");
    for (const auto rule : {BreakRule::Dietmayer, BreakRule::Lee, BreakRule::AdaptiveBreakpoint}) {
      for (const auto alg : {LineAlgorithm::SuccessiveEdgeFollowing, LineAlgorithm::LineTracking, LineAlgorithm::SplitAndMerge}) {
        for (const bool closed : {false, true}) {
          if (closed && alg == LineAlgorithm::SuccessiveEdgeFollowing)
            continue;  // one cluster per room: covered by sefRejectsCorners
          const QByteArray name = QByteArray(toString(rule)) + "/" + toString(alg) + (closed ? "/closed" : "/open");
          QTest::newRow(name.constData()) << rule << alg << closed;
        }
      }
    }
  }

  void wallsRecovered() {
    QFETCH(BreakRule, rule);
    QFETCH(LineAlgorithm, algorithm);
    QFETCH(bool, closed);
    std::mt19937 rng(7);
    const auto walls = closed ? closedRoom() : openCornerRoom();
    const Eigen::Vector3d pose(0.3, 0.2, 0.15);
    LineExtractionOptions o;
    o.breakRule = rule;
    o.algorithm = algorithm;
    o.rangeSigma = 0.01;
    o.leeThreshold = 0.05;
    LaserLineExtractor ex(o);
    for (int trial = 0; trial < 20; ++trial) {
      const auto scan = makeScan(walls, pose, 0.01, rng);
      const auto &lines = ex.extract(scan.ranges, scan.angleMin, scan.angleStep);
      QCOMPARE(static_cast<int>(lines.size()), 3);
      QCOMPARE(countRecovered(lines, walls, pose, 0.02, 1.0 * kDeg), 3);
      for (const auto &l : lines) {
        QVERIFY(l.covariance(0, 0) > 0 && l.covariance(1, 1) > 0);
        QVERIFY(l.covariance.determinant() > 0);
        QVERIFY(l.segment.length() > 1.0);
        QVERIFY(l.rms < 0.02);
      }
    }
    QVERIFY(ex.stats().beyondMaxRange > 0 || closed);
  }

  void sefRejectsCorners() {
    std::mt19937 rng(3);
    LineExtractionOptions o;
    o.algorithm = LineAlgorithm::SuccessiveEdgeFollowing;
    LaserLineExtractor ex(o);
    const auto scan = makeScan(closedRoom(), {0, 0, 0}, 0.01, rng);
    QCOMPARE(static_cast<int>(ex.extract(scan.ranges, scan.angleMin, scan.angleStep).size()), 0);
    QVERIFY(ex.stats().poorFits >= 1);  // too many points off one line: not a wall
  }

  void segmentEndPoints() {
    std::mt19937 rng(5);
    LaserLineExtractor ex;
    const auto walls = openCornerRoom();
    const auto scan = makeScan(walls, {0, 0, 0}, 0.0, rng);
    const auto &lines = ex.extract(scan.ranges, scan.angleMin, scan.angleStep);
    QCOMPARE(static_cast<int>(lines.size()), 3);
    // Every segment end lies within a beam spacing of the end of the wall's visible part
    // (the side walls are cut by the ±90° beams at x = 0).
    const std::vector<LineSegment> visible = {wall(4, -1.5, 4, 2.5), wall(0, 3, 3.5, 3), wall(0, -2, 3.5, -2)};
    for (const auto &l : lines) {
      double bestEnd = 1e9;
      for (const auto &w : visible) {
        const double d = std::min((l.segment.a - w.a).norm() + (l.segment.b - w.b).norm(),
                                  (l.segment.a - w.b).norm() + (l.segment.b - w.a).norm());
        bestEnd = std::min(bestEnd, d);
      }
      QVERIFY2(bestEnd < 0.1, qPrintable(QString::number(bestEnd)));
    }
  }

  void invalidBeamsCounted() {
    std::mt19937 rng(11);
    LineExtractionOptions o;
    o.maxRange = 30.0;
    LaserLineExtractor ex(o);
    auto scan = makeScan(openCornerRoom(), {0, 0, 0}, 0.005, rng);
    scan.ranges[100] = std::nan("");
    scan.ranges[101] = INFINITY;
    scan.ranges[200] = 0.0;  // below the minimum range
    scan.ranges[201] = -1.0;
    const auto &lines = ex.extract(scan.ranges, scan.angleMin, scan.angleStep);
    QCOMPARE(static_cast<int>(lines.size()), 3);  // two missing beams do not cut a wall
    QCOMPARE(ex.stats().notFinite, 2L);
    QCOMPARE(ex.stats().belowMinRange, 2L);
    QVERIFY(ex.stats().beyondMaxRange > 20);  // the open corners
    QCOMPARE(ex.stats().beams, 361L);
    QCOMPARE(ex.stats().validBeams + ex.stats().notFinite + ex.stats().belowMinRange + ex.stats().beyondMaxRange, 361L);

    std::vector<double> none(361, std::nan(""));
    QVERIFY(ex.extract(none, scan.angleMin, scan.angleStep).empty());
    QCOMPARE(ex.stats().emptyScans, 1L);
    QVERIFY(ex.extract(nullptr, 0, 0.0, 0.01).empty());
    QVERIFY(ex.extract(scan.ranges, scan.angleMin, std::nan("")).empty());
    QCOMPARE(ex.stats().emptyScans, 3L);
  }

  void outliersHandled() {
    std::mt19937 rng(13);
    for (const auto alg : {LineAlgorithm::SuccessiveEdgeFollowing, LineAlgorithm::LineTracking, LineAlgorithm::SplitAndMerge}) {
      LineExtractionOptions o;
      o.algorithm = alg;
      LaserLineExtractor ex(o);
      auto scan = makeScan(openCornerRoom(), {0, 0, 0}, 0.005, rng);
      scan.ranges[180] -= 1.0;   // a spurious echo in front of the front wall
      scan.ranges[175] += 0.04;  // a bump that the residual test removes
      const auto &lines = ex.extract(scan.ranges, scan.angleMin, scan.angleStep);
      QCOMPARE(static_cast<int>(lines.size()), 3);
      QCOMPARE(countRecovered(lines, openCornerRoom(), {0, 0, 0}, 0.01, 0.5 * kDeg), 3);
      QCOMPARE(ex.stats().isolatedReturns, 1L);
      QVERIFY2(ex.stats().outlierPoints >= 1, toString(alg));
    }
  }

  void lineObservationFloor() {
    ExtractedLine l;
    l.params = {2.0, 0.3};
    l.covariance << 1e-6, 0, 0, 1e-6;
    const auto o = toLineObservation(l, 0.03, 0.02);
    QCOMPARE(o.z, l.params);
    QVERIFY(std::abs(o.noise(0, 0) - (1e-6 + 9e-4)) < 1e-12);
    QVERIFY(std::abs(o.noise(1, 1) - (1e-6 + 4e-4)) < 1e-12);
  }

  // A scanner 0.20 m ahead, 0.10 m left and turned 5°: the walls it extracts, put into the
  // robot frame, are the walls the robot's origin sees (issue 15: mounts in the filter).
  void mountedScannerLinesComeBackInTheRobotFrame() {
    const Eigen::Vector3d mount(0.20, 0.10, 5.0 * M_PI / 180.0);
    const Eigen::Vector2d t = mount.head<2>();
    struct Wall {
      double rho, alpha;  // robot frame
    };
    // A far wall, one behind the scanner's origin line, and one the robot's origin and the
    // scanner lie on opposite sides of (ρ_s and ρ_r of opposite normals).
    for (const Wall w : {Wall{2.0, 0.3}, Wall{1.5, 2.8}, Wall{0.05, 0.3}}) {
      const Eigen::Vector2d n(std::cos(w.alpha), std::sin(w.alpha));
      double rhoS = w.rho - t.dot(n), alphaS = w.alpha - mount.z();
      if (rhoS < 0) rhoS = -rhoS, alphaS += M_PI;
      LineObservation s;
      s.z = Eigen::Vector2d(rhoS, cairn::normaliseAngle(alphaS));
      s.noise << 4e-4, 1e-5, 1e-5, 1e-4;
      s.segment.a = Eigen::Vector2d(1, 0);
      s.segment.b = Eigen::Vector2d(1, 1);
      const LineObservation r = lineInRobotFrame(s, mount);
      QVERIFY2(std::abs(r.z(0) - w.rho) < 1e-12, qPrintable(QString::number(r.z(0))));
      QVERIFY(std::abs(cairn::normaliseAngle(r.z(1) - w.alpha)) < 1e-12);
      // The covariance through the Jacobian, checked by central differences.
      Eigen::Matrix2d J;
      for (int k = 0; k < 2; ++k) {
        LineObservation plus = s, minus = s;
        plus.z(k) += 1e-7;
        minus.z(k) -= 1e-7;
        const Eigen::Vector2d a = lineInRobotFrame(plus, mount).z, b = lineInRobotFrame(minus, mount).z;
        J.col(k) = Eigen::Vector2d(a(0) - b(0), cairn::normaliseAngle(a(1) - b(1))) / 2e-7;
      }
      QVERIFY(((J * s.noise * J.transpose()) - r.noise).cwiseAbs().maxCoeff() < 1e-10);
      // End points move rigidly: (1, 0) in the scanner frame.
      const Eigen::Vector2d a = Eigen::Rotation2Dd(mount.z()) * Eigen::Vector2d(1, 0) + t;
      QVERIFY((r.segment.a - a).norm() < 1e-12);
    }
  }

  void fitCovarianceMatchesMonteCarlo_data() {
    QTest::addColumn<double>("rangeSigma");
    QTest::addColumn<double>("perMetre");
    QTest::addColumn<double>("bearingSigma");
    QTest::addColumn<double>("rho");
    QTest::addColumn<double>("alpha");
    QTest::newRow("range noise, oblique wall") << 0.02 << 0.0 << 0.0 << 3.0 << 0.4;
    QTest::newRow("range-dependent noise, far wall") << 0.01 << 0.01 << 0.0 << 6.0 << -1.2;
    QTest::newRow("range and bearing noise") << 0.01 << 0.0 << 0.005 << 2.0 << 2.5;
  }

  void fitCovarianceMatchesMonteCarlo() {
    QFETCH(double, rangeSigma);
    QFETCH(double, perMetre);
    QFETCH(double, bearingSigma);
    QFETCH(double, rho);
    QFETCH(double, alpha);
    // Beams from −15° to +55° around the wall's normal, 0.5° apart (asymmetric, so ρ and α
    // are correlated).
    std::mt19937 rng(2024);
    std::normal_distribution<double> g(0.0, 1.0);
    const int n = 141;
    const int trials = 4000;
    std::vector<ScanPoint> pts(n);
    std::vector<Eigen::Vector2d> samples;
    Eigen::Matrix2d predicted = Eigen::Matrix2d::Zero();
    double chi2 = 0.0;
    int dof = 0;
    for (int t = 0; t < trials; ++t) {
      for (int i = 0; i < n; ++i) {
        const double phi = alpha + (-15.0 + 0.5 * i) * kDeg;
        const double r = rho / std::cos(phi - alpha);
        const double s = rangeSigma + perMetre * r;
        const double rn = r + s * g(rng);
        const double pn = phi + bearingSigma * g(rng);
        ScanPoint &p = pts[static_cast<size_t>(i)];
        p.range = rn;
        p.cosBearing = std::cos(phi);  // the sensor reports the nominal bearing
        p.sinBearing = std::sin(phi);
        p.x = rn * std::cos(pn);
        p.y = rn * std::sin(pn);
        p.rangeVariance = s * s;
      }
      const LineFit fit = fitLine(pts.data(), n, bearingSigma * bearingSigma);
      QVERIFY(fit.ok);
      samples.push_back(fit.params);
      predicted += fit.covariance;
      chi2 += fit.chi2;
      dof = fit.dof;
    }
    predicted /= trials;
    Moments2 m;
    for (const auto &s : samples) m.mean += s;
    m.mean /= trials;
    for (const auto &s : samples) {
      Eigen::Vector2d d = s - m.mean;
      d(1) = normaliseAngle(d(1));
      m.cov += d * d.transpose();
    }
    m.cov /= trials - 1;
    const double ratioRho = m.cov(0, 0) / predicted(0, 0);
    const double ratioAlpha = m.cov(1, 1) / predicted(1, 1);
    const double corrEmp = m.cov(0, 1) / std::sqrt(m.cov(0, 0) * m.cov(1, 1));
    const double corrPred = predicted(0, 1) / std::sqrt(predicted(0, 0) * predicted(1, 1));
    qInfo("var ρ empirical/predicted %.3f, var α %.3f, correlation %.3f vs %.3f, mean χ²/dof %.3f", ratioRho, ratioAlpha, corrEmp,
          corrPred, chi2 / trials / dof);
    QVERIFY(std::abs(ratioRho - 1.0) < 0.15);
    QVERIFY(std::abs(ratioAlpha - 1.0) < 0.15);
    QVERIFY(std::abs(corrEmp - corrPred) < 0.1);
    QVERIFY(std::abs(m.mean(0) - rho) < 3.0 * std::sqrt(predicted(0, 0)));
    QVERIFY(std::abs(normaliseAngle(m.mean(1) - alpha)) < 3.0 * std::sqrt(predicted(1, 1)));
    QVERIFY(std::abs(chi2 / trials / dof - 1.0) < 0.1);
  }

  void momentsAgreeWithFit() {
    std::mt19937 rng(1);
    std::normal_distribution<double> g(0.0, 0.01);
    std::vector<ScanPoint> pts;
    LineMoments m;
    for (int i = 0; i < 50; ++i) {
      ScanPoint p;
      p.x = 1.0 + 0.05 * i;
      p.y = -2.0 + 0.03 * i + g(rng);
      p.rangeVariance = 1e-4 * (1 + i % 3);
      pts.push_back(p);
      m.add(p.x, p.y, 1.0 / p.rangeVariance);
    }
    double rho = 0, alpha = 0;
    QVERIFY(m.line(rho, alpha));
    const LineFit fit = fitLine(pts.data(), 50);
    QVERIFY(std::abs(fit.params(0) - rho) < 1e-9);
    QVERIFY(std::abs(normaliseAngle(fit.params(1) - alpha)) < 1e-9);
    QVERIFY(fit.params(0) >= 0.0);
    QVERIFY(!fitLine(pts.data(), 1).ok);
  }
};

QTEST_GUILESS_MAIN(TestSlamLines)
#include "test_slam_lines.moc"
