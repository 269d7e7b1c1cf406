// Alignment of two local maps: pairs of coordinators' maps cut from the building world at
// random frames (any heading), the ambiguous cases (a corridor of parallel walls, a periodic
// row of rooms), too little overlap, hand-picked pairs, landmarks, and corrupt input.
#include "building_local_maps.h"
#include "globalmap/map_alignment.h"
#include "globalmap/map_transform.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <QRegularExpression>
#include <QtTest>

#include <algorithm>
#include <numbers>
#include <random>

using namespace cairn;
using namespace cairn::globalmap;
using namespace cairn::globalmap::testing;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Errors {
  double translation = 0.0;
  double headingDeg = 0.0;
};

Errors errorsOf(const Alignment &a, const Eigen::Vector3d &truth) {
  return {(a.transform.head<2>() - truth.head<2>()).norm(), std::abs(slam::normaliseAngle(a.transform.z() - truth.z())) / kDeg};
}

/// Walls of `world` inside the box, in the frame `frame`, with the building maps' noise but
/// no missed or spurious walls (the synthetic layouts test the rules, not the clutter).
slam::SlamSnapshot cut(const std::vector<eval::Wall> &world, const Region &box, const Eigen::Vector3d &frame, std::mt19937 &rng) {
  NoiseModel nm;
  nm.missedShare = 0.0;
  nm.spurious = 0;
  return makeLocalMap(world, box, frame, rng, nm);
}

}  // namespace

class TestMapAlignment : public QObject {
  Q_OBJECT

  std::vector<eval::Wall> walls_;

 private slots:
  void initTestCase() {
    walls_ = buildingWalls(CAIRN_SOURCE_DIR);
    QVERIFY2(walls_.size() > 40, "building_lines.xml not read");
  }

  void buildingNeighboursAnySeed() {
    // Seeds 1–10 (the benchmark runs 11–40); every pair of areas overlaps. An aligned pair
    // must be right; a refused one must say why; most must align.
    const auto regions = buildingRegions();
    std::vector<double> dt, dh;
    int pairs = 0, refused = 0;
    for (int seed = 1; seed <= 10; ++seed) {
      std::mt19937 rng(seed);
      std::vector<Eigen::Vector3d> frames;
      std::vector<slam::SlamSnapshot> maps;
      for (const auto &r : regions) frames.push_back(randomFrame(r, rng));
      for (size_t i = 0; i < regions.size(); ++i) maps.push_back(makeLocalMap(walls_, regions[i], frames[i], rng));
      for (const auto &[i, j] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{0, 2}}) {
        ++pairs;
        const Alignment a = alignMaps(maps[i], maps[j]);
        const Errors e = errorsOf(a, trueTransform(frames[i], frames[j]));
        qInfo("seed %d pair %d-%d: %s (%s) error %.3f m %.3f°, %d hypotheses", seed, i, j, statusName(a.status), a.reason.c_str(),
              e.translation, e.headingDeg, a.hypotheses);
        QVERIFY(!a.reason.empty());
        if (!a.aligned()) {
          ++refused;
          continue;
        }
        dt.push_back(e.translation);
        dh.push_back(e.headingDeg);
        QVERIFY2(e.translation <= 0.1 && e.headingDeg <= 0.5, "an aligned pair is off");
        QVERIFY(a.best.walls >= 5 && a.directionSpreadDeg >= 30.0);
        QVERIFY(a.covariance.llt().info() == Eigen::Success);
      }
    }
    QVERIFY2(refused <= pairs / 3, qPrintable(QStringLiteral("%1 of %2 pairs refused").arg(refused).arg(pairs)));
    std::sort(dt.begin(), dt.end());
    std::sort(dh.begin(), dh.end());
    qInfo("%d of %d pairs aligned; translation error median %.3f max %.3f m; heading median %.3f max %.3f°", int(dt.size()), pairs,
          dt[dt.size() / 2], dt.back(), dh[dh.size() / 2], dh.back());
    QVERIFY(dt[dt.size() / 2] <= 0.05);
  }

  void anyRelativeHeading() {
    // The same two areas with the second frame turned round the full circle, ±180° included.
    const auto regions = buildingRegions();
    std::mt19937 pick(6);
    const Eigen::Vector3d f0 = randomFrame(regions[0], pick);
    Eigen::Vector3d f1 = randomFrame(regions[1], pick);
    for (double deg = -180.0; deg <= 180.0; deg += 45.0) {
      f1.z() = slam::normaliseAngle(f0.z() + deg * kDeg);
      if (deg == 180.0) f1.z() = f0.z() + std::numbers::pi;  // exactly +180°, not wrapped to −180°
      std::mt19937 rng(6);
      const auto m0 = makeLocalMap(walls_, regions[0], f0, rng);
      const auto m1 = makeLocalMap(walls_, regions[1], f1, rng);
      const Alignment a = alignMaps(m0, m1);
      const Errors e = errorsOf(a, trueTransform(f0, f1));
      qInfo("relative heading %+.0f°: %s (%s) error %.3f m %.3f°", deg, statusName(a.status), a.reason.c_str(), e.translation, e.headingDeg);
      QVERIFY2(a.aligned(), qPrintable(QString::fromStdString(a.reason)));
      QVERIFY(e.translation <= 0.05 && e.headingDeg <= 0.5);
    }
  }

  void corridorOfParallelWalls() {
    // A corridor whose walls are broken by doors every 4 m: nothing fixes the position along it.
    std::vector<eval::Wall> world;
    for (double x = -20.0; x < 20.0; x += 4.0)
      for (double y : {-1.2, 1.2}) world.push_back({Eigen::Vector2d(x, y), Eigen::Vector2d(x + 3.0, y)});
    std::mt19937 rng(3);
    const Eigen::Vector3d fa(-10.0, 0.0, 0.7), fb(8.0, 0.3, -2.2);
    const auto a = cut(world, {-20.5, -3.0, 5.0, 3.0}, fa, rng);
    const auto b = cut(world, {-5.0, -3.0, 20.5, 3.0}, fb, rng);
    const Alignment r = alignMaps(a, b);
    qInfo("corridor: %s (%s)", statusName(r.status), r.reason.c_str());
    QCOMPARE(r.status, AlignmentStatus::Ambiguous);
    QCOMPARE(QString::fromStdString(r.reason), QStringLiteral("walls all parallel: position along them unknown"));
  }

  void periodicRooms() {
    // A row of identical rooms off a corridor: shifted by one room, everything fits again.
    std::vector<eval::Wall> world;
    world.push_back({{-20.0, -1.2}, {20.0, -1.2}});
    world.push_back({{-20.0, 5.0}, {20.0, 5.0}});
    for (double x = -20.0; x < 20.0; x += 4.0) {
      world.push_back({{x, 1.2}, {x + 2.8, 1.2}});  // corridor wall with a 1.2 m door per room
      world.push_back({{x, 1.2}, {x, 5.0}});        // the wall between two rooms
    }
    std::mt19937 rng(4);
    const Eigen::Vector3d fa(-12.0, 0.0, 2.0), fb(12.0, 0.0, -0.4);
    const auto a = cut(world, {-20.5, -2.0, 6.5, 6.0}, fa, rng);
    const auto b = cut(world, {-6.5, -2.0, 20.5, 6.0}, fb, rng);
    const Alignment r = alignMaps(a, b);
    qInfo("periodic: %s (%s), best %d second %d, %.1f m apart", statusName(r.status), r.reason.c_str(), r.best.net(), r.second.net(),
          r.secondDistance);
    QCOMPARE(r.status, AlignmentStatus::Ambiguous);
    QVERIFY(r.reason.starts_with("two hypotheses "));
    // The impostor is a whole number of rooms away.
    const double rooms = r.secondDistance / 4.0;
    QVERIFY(std::abs(rooms - std::round(rooms)) < 0.1 && std::round(rooms) >= 1.0);
  }

  void tooFewCommonWalls() {
    // One room seen whole by the reference; the other sees three of its walls and its own wing.
    std::vector<eval::Wall> world = {{{0, 0}, {6, 0}}, {{6, 0}, {6, 4}}, {{6, 4}, {0, 4}}, {{0, 4}, {0, 0}},
                                     {{10, -1}, {18, -1}}, {{14, -1}, {14, 3}}, {{10, 3}, {12, 3}}};
    std::mt19937 rng(9);
    const Eigen::Vector3d fa(3.0, 2.0, -1.0), fb(15.0, 1.0, 2.6);
    const auto a = cut(world, {-1.0, -1.5, 7.0, 5.0}, fa, rng);
    const auto b = cut(world, {-1.0, -1.5, 20.0, 3.5}, fb, rng);
    const Alignment r = alignMaps(a, b);
    qInfo("few: %s (%s)", statusName(r.status), r.reason.c_str());
    QCOMPARE(r.status, AlignmentStatus::NotEnoughOverlap);
    const auto m = QRegularExpression(QStringLiteral("^overlap (\\d) walls, need 5$")).match(QString::fromStdString(r.reason));
    QVERIFY2(m.hasMatch(), r.reason.c_str());
    QVERIFY(m.captured(1).toInt() == 3);
  }

  void landmarksOnly() {
    // Known landmark ids give direct correspondences; no walls at all.
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> u(-10.0, 10.0);
    std::normal_distribution<double> g(0.0, 0.02);
    const Eigen::Vector3d fa(1.0, -2.0, 0.3), fb(-4.0, 5.0, -2.9);
    slam::SlamSnapshot a, b;
    for (int id = 0; id < 8; ++id) {
      const Eigen::Vector3d w(u(rng), u(rng), 0.0);
      for (auto [m, f] : {std::pair{&a, fa}, std::pair{&b, fb}}) {
        slam::SlamSnapshot::Point p;
        p.id = id;
        p.signature = 100 + id;
        p.position = slam::relativePose(f, w).head<2>() + Eigen::Vector2d(g(rng), g(rng));
        p.covariance = Eigen::Matrix2d::Identity() * 0.02 * 0.02;
        m->points.push_back(p);
      }
    }
    const Alignment r = alignMaps(a, b);
    const Errors e = errorsOf(r, trueTransform(fa, fb));
    qInfo("landmarks: %s (%s) error %.3f m %.3f°", statusName(r.status), r.reason.c_str(), e.translation, e.headingDeg);
    QVERIFY(r.aligned());
    QCOMPARE(r.best.points, 8);
    QVERIFY(e.translation <= 0.05 && e.headingDeg <= 0.5);
  }

  void byHand() {
    // The operator picks two wall pairs; the pairs come from the truth here.
    const auto regions = buildingRegions();
    std::mt19937 rng(6);
    const Eigen::Vector3d f0 = randomFrame(regions[0], rng), f1 = randomFrame(regions[1], rng);
    const auto m0 = makeLocalMap(walls_, regions[0], f0, rng), m1 = makeLocalMap(walls_, regions[1], f1, rng);
    const Eigen::Vector3d T = trueTransform(f0, f1);
    std::vector<FeaturePair> picked;
    for (int j = 0; j < int(m1.lines.size()) && picked.size() < 2; ++j) {
      if (m1.lines[j].segment.length() < 3.0) continue;
      const auto moved = moveLine(T, m1.lines[j].params);
      for (int i = 0; i < int(m0.lines.size()); ++i)
        if (lineResidual(moved.params, m0.lines[i].params).r.norm() < 0.05 &&
            overlapAlong(m0.lines[i].segment, m1.lines[j].segment.transformed(T)) > 1.0 &&
            (picked.empty() || std::abs(std::sin(m1.lines[j].params(1) - m1.lines[picked[0].otherIndex].params(1))) > 0.7)) {
          picked.push_back({FeaturePair::Kind::Line, i, j});
          break;
        }
    }
    QCOMPARE(int(picked.size()), 2);
    const Alignment r = alignByPairs(m0, m1, picked[0], picked[1]);
    const Errors e = errorsOf(r, T);
    qInfo("by hand: %s (%s) error %.3f m %.3f°", statusName(r.status), r.reason.c_str(), e.translation, e.headingDeg);
    QVERIFY(r.aligned());
    QVERIFY(e.translation <= 0.15 && e.headingDeg <= 0.5);
    // Two parallel walls are refused with the reason.
    const Alignment par = alignByPairs(m0, m1, picked[0], picked[0]);
    QCOMPARE(par.status, AlignmentStatus::InvalidInput);
    QVERIFY(par.reason.find("parallel") != std::string::npos);
    QCOMPARE(alignByPairs(m0, m1, {FeaturePair::Kind::Line, 999, 0}, picked[1]).status, AlignmentStatus::InvalidInput);
  }

  void corruptInput() {
    const auto regions = buildingRegions();
    std::mt19937 rng(6);
    const Eigen::Vector3d f0 = randomFrame(regions[0], rng), f1 = randomFrame(regions[1], rng);
    const auto m0 = makeLocalMap(walls_, regions[0], f0, rng);
    auto m1 = makeLocalMap(walls_, regions[1], f1, rng);
    // A few broken features among good ones: dropped, the rest still aligns.
    m1.lines[0].params(0) = std::nan("");
    m1.lines[1].segment.b = m1.lines[1].segment.a;
    m1.lines[2].covariance(1, 1) = std::numeric_limits<double>::infinity();
    const Alignment r = alignMaps(m0, m1);
    QVERIFY2(r.aligned(), r.reason.c_str());
    // Only broken features: a clear status and reason.
    slam::SlamSnapshot broken = m1;
    for (auto &l : broken.lines) l.params(1) = std::nan("");
    const Alignment rb = alignMaps(m0, broken);
    QCOMPARE(rb.status, AlignmentStatus::InvalidInput);
    QVERIFY2(rb.reason.find("unusable") != std::string::npos, rb.reason.c_str());
    const Alignment re = alignMaps(slam::SlamSnapshot{}, m1);
    QCOMPARE(re.status, AlignmentStatus::NotEnoughOverlap);
    QCOMPARE(QString::fromStdString(re.reason), QStringLiteral("reference map has no walls or points yet"));
  }
};

QTEST_GUILESS_MAIN(TestMapAlignment)
#include "test_map_alignment.moc"
