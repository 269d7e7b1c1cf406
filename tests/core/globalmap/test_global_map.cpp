// The global map of three coordinators in the building world: placed by alignment (or by
// known frames, or by hand), fused against the true walls, grown over versions without a
// fusion before the placement is unambiguous, and robust to stale versions and corrupt maps.
#include "building_local_maps.h"
#include "globalmap/global_map.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <QtTest>

#include <numbers>
#include <random>

using namespace cairn;
using namespace cairn::globalmap;
using namespace cairn::globalmap::testing;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct World {
  std::vector<Region> regions = buildingRegions();
  std::vector<Eigen::Vector3d> frames;
  std::vector<slam::SlamSnapshot> maps;
};

World makeWorld(const std::vector<eval::Wall> &walls, int seed, double share = 1.0) {
  World w;
  std::mt19937 rng(seed);
  for (const auto &r : w.regions) w.frames.push_back(randomFrame(r, rng));
  for (size_t i = 0; i < w.regions.size(); ++i)
    w.maps.push_back(makeLocalMap(walls, w.regions[i].grown(share), w.frames[i], rng));
  return w;
}

/// A placed coordinator's frame against the truth (global frame = coordinator 0's).
void checkPlacement(const GlobalMap &g, const World &w, int c) {
  const Placement p = g.placement(c);
  if (!p.placed()) return;
  const Eigen::Vector3d truth = trueTransform(w.frames[0], w.frames[c]);
  const double dt = (p.pose.head<2>() - truth.head<2>()).norm();
  const double dh = std::abs(slam::normaliseAngle(p.pose.z() - truth.z())) / kDeg;
  QVERIFY2(dt <= 0.1 && dh <= 0.5,
           qPrintable(QStringLiteral("coordinator %1 placed %2 m %3° off (%4)").arg(c).arg(dt).arg(dh).arg(p.reason.c_str())));
}

void checkFused(const GlobalMap &g, const World &w, const std::vector<eval::Wall> &walls) {
  const auto seen = wallsInRegions(walls, w.regions, 0.5);
  for (size_t c = 0; c < w.maps.size(); ++c)
    qInfo("local map %d alone: rmse %.4f m", int(c), evaluateInWorld(w.maps[c], w.frames[c], walls, seen).lineRmse);
  const auto &f = g.fused();
  for (const auto &l : f.lines) QVERIFY(l.covariance.llt().info() == Eigen::Success);
  for (const auto &p : f.points) QVERIFY(p.covariance.llt().info() == Eigen::Success);
  const auto figures = evaluateInWorld(f, w.frames[0], walls, seen);
  qInfo("fused: %d lines, %d on walls, rmse %.4f m, %d duplicates, %d spurious, %d of %d walls mapped", figures.lines,
        figures.matchedLines, figures.lineRmse, figures.duplicates, figures.spuriousLines, figures.wallsMapped,
        figures.wallsSeen);
  QVERIFY(figures.lineRmse <= 0.03);
  QCOMPARE(figures.duplicates, 0);
}

/// The line through a and b (map frame) with σ of its offset at the middle and of its
/// direction, exactly on it (no noise drawn).
slam::SlamSnapshot::Line lineBetween(const Eigen::Vector2d &a, const Eigen::Vector2d &b, double sigmaOffset, double sigmaAlpha,
                                     int observations = 20) {
  const Eigen::Vector2d dir = (b - a).normalized(), mid = 0.5 * (a + b);
  Eigen::Vector2d n(-dir.y(), dir.x());
  if (n.dot(mid) < 0) n = -n;
  slam::SlamSnapshot::Line l;
  l.params << n.dot(mid), std::atan2(n.y(), n.x());
  Eigen::Matrix2d J;  // (offset at the middle, α) → (ρ, α): ∂ρ/∂α = t·m
  J << 1.0, Eigen::Vector2d(-n.y(), n.x()).dot(mid), 0.0, 1.0;
  l.covariance = J * Eigen::Vector2d(sigmaOffset * sigmaOffset, sigmaAlpha * sigmaAlpha).asDiagonal() * J.transpose();
  l.segment = {a, b};
  l.observations = observations;
  return l;
}

slam::SlamSnapshot mapOf(const std::vector<slam::SlamSnapshot::Line> &lines) {
  slam::SlamSnapshot m;
  for (const auto &l : lines) {
    m.lines.push_back(l);
    m.lines.back().id = int(m.lines.size()) - 1;
  }
  return m;
}

/// `map` as the one coordinator of a global map (the reference), fused.
slam::SlamSnapshot fusedAlone(const slam::SlamSnapshot &map, GlobalMap &g) {
  g.setLocalMap(1, map, 1);
  g.update();
  return g.fused();
}

}  // namespace

class TestGlobalMap : public QObject {
  Q_OBJECT

  std::vector<eval::Wall> walls_;

 private slots:
  void initTestCase() {
    walls_ = buildingWalls(CAIRN_SOURCE_DIR);
    QVERIFY(walls_.size() > 40);
  }

  void threeCoordinatorsByAlignment() {
    int fullyPlaced = 0;
    for (int seed = 1; seed <= 3; ++seed) {
      const World w = makeWorld(walls_, seed);
      GlobalMap g;
      for (int c = 0; c < 3; ++c) QVERIFY(g.setLocalMap(c, w.maps[c], 1));
      g.update();
      QCOMPARE(g.referenceCoordinator(), 0);
      QCOMPARE(g.placement(0).kind, PlacementKind::Reference);
      int placed = 0;
      for (int c = 0; c < 3; ++c) {
        const Placement p = g.placement(c);
        qInfo("seed %d coordinator %d: %s — %s", seed, c, placementName(p.kind), p.reason.c_str());
        QVERIFY(!p.reason.empty());
        checkPlacement(g, w, c);
        placed += p.placed();
        if (!p.placed()) QVERIFY(g.localMap(c) != nullptr);
      }
      fullyPlaced += placed == 3;
      QVERIFY(!g.pairStates().empty());
      checkFused(g, w, walls_);
      QVERIFY(g.lastUpdateSeconds() > 0.0);
      // Nothing changed: no alignment is tried again.
      const long tried = g.alignmentsTried();
      g.update();
      QCOMPARE(g.alignmentsTried(), tried);
      QCOMPARE(g.updateCount(), 2L);
    }
    QVERIFY(fullyPlaced >= 2);
  }

  void knownFrames() {
    const World w = makeWorld(walls_, 2);
    GlobalMap g;
    for (int c = 0; c < 3; ++c) {
      g.setLocalMap(c, w.maps[c], 1);
      g.setKnownFrame(c, trueTransform(w.frames[0], w.frames[c]), Eigen::Matrix3d::Identity() * 1e-6);
    }
    g.update();
    for (int c = 0; c < 3; ++c) QCOMPARE(g.placement(c).kind, PlacementKind::Known);
    QCOMPARE(g.alignmentsTried(), 0L);
    QVERIFY(g.mergedLines() > 0);
    checkFused(g, w, walls_);
  }

  void ownDuplicateMerged() {
    // One coordinator's SLAM mapped the wall y = 3 twice (copies 2 cm apart, overlapping over
    // 2 m), beside a wall across it: the global map holds the wall once, fused.
    const double sigma = 0.01, sigmaA = 0.2 * kDeg;
    const auto first = lineBetween({0.0, 3.0}, {4.0, 3.0}, sigma, sigmaA, 30);
    const auto second = lineBetween({2.0, 3.02}, {6.0, 3.02}, sigma, sigmaA, 10);
    const auto across = lineBetween({7.0, -1.0}, {7.0, 4.0}, sigma, sigmaA);
    GlobalMap g;
    const auto f = fusedAlone(mapOf({first, second, across}), g);
    QCOMPARE(int(f.lines.size()), 2);
    QCOMPARE(g.mergedLines(), 1L);
    QCOMPARE(g.ownMergedLines(), 1L);
    // The local map stays as received: alignment and the operator's picks work on it.
    QCOMPARE(int(g.localMap(1)->lines.size()), 3);
    const auto &wall = f.lines[0];
    QCOMPARE(wall.observations, 40);
    // Between both copies, more certain than either; the extent both together.
    QVERIFY(wall.params(0) > 3.001 && wall.params(0) < 3.019);
    QVERIFY(wall.covariance.determinant() < 0.5 * std::min(first.covariance.determinant(), second.covariance.determinant()));
    QVERIFY(std::abs(wall.segment.length() - 6.0) < 1e-3);
    QVERIFY(std::abs(f.lines[1].params(0) - 7.0) < 1e-9);
  }

  void ownDuplicatesInTheBuilding() {
    // Every local map of known frames with a third of its long walls mapped a second time,
    // off by a draw from the wall's covariance and over part of its length: the fused map has
    // no duplicate walls.
    World w = makeWorld(walls_, 2);
    std::mt19937 rng(5);
    std::normal_distribution<double> g1(0.0, 1.0);
    size_t copies = 0;
    for (auto &m : w.maps) {
      const size_t n = m.lines.size();
      for (size_t i = 0; i < n; i += 3) {
        const auto &l = m.lines[i];
        if (l.segment.length() < 2.0) continue;
        auto copy = l;
        copy.id = int(m.lines.size());
        copy.params += l.covariance.llt().matrixL() * Eigen::Vector2d(g1(rng), g1(rng));
        copy.segment =
            slam::LineSegment{l.segment.a, 0.4 * l.segment.a + 0.6 * l.segment.b}.projectedOnto(copy.params(0), copy.params(1));
        m.lines.push_back(copy);
        ++copies;
      }
    }
    QVERIFY(copies > 10);
    GlobalMap g;
    for (int c = 0; c < 3; ++c) {
      g.setLocalMap(c, w.maps[c], 1);
      g.setKnownFrame(c, trueTransform(w.frames[0], w.frames[c]), Eigen::Matrix3d::Identity() * 1e-6);
    }
    g.update();
    qInfo("%zu copies, %ld merged within a map, %ld in all", copies, g.ownMergedLines(), g.mergedLines());
    QVERIFY(g.ownMergedLines() >= long(copies));
    checkFused(g, w, walls_);
  }

  void parallelWallsStayApart() {
    // Walls one map really has twice side by side stay two: both faces of a thin wall 0.15 m
    // apart with tight covariances, and a corridor's walls 2.4 m apart even when their
    // positions are poorly known (σ 0.2 m, a drifted SLAM).
    const double sigmaA = 0.2 * kDeg;
    for (const auto &[gap, sigma] : {std::pair{0.15, 0.01}, std::pair{1.0, 0.1}, std::pair{2.4, 0.2}}) {
      GlobalMap g;
      const auto f = fusedAlone(mapOf({lineBetween({0.0, 3.0}, {5.0, 3.0}, sigma, sigmaA),
                                       lineBetween({1.0, 3.0 + gap}, {6.0, 3.0 + gap}, sigma, sigmaA)}),
                                g);
      QVERIFY2(f.lines.size() == 2, qPrintable(QStringLiteral("walls %1 m apart (σ %2 m) merged").arg(gap).arg(sigma)));
      QCOMPARE(g.mergedLines(), 0L);
    }
    // A wall mapped twice beside the other face of a thin wall: the copies merge with each
    // other, not with the other face, and the fused wall stays on its own side.
    GlobalMap g;
    const double sigma = 0.02;
    const auto f = fusedAlone(
        mapOf({lineBetween({0.0, 3.0}, {5.0, 3.0}, sigma, sigmaA), lineBetween({0.0, 3.15}, {5.0, 3.15}, sigma, sigmaA),
               lineBetween({1.0, 3.03}, {4.0, 3.03}, sigma, sigmaA)}),
        g);
    QCOMPARE(int(f.lines.size()), 2);
    QCOMPARE(g.ownMergedLines(), 1L);
    QVERIFY(std::abs(f.lines[0].params(0) - 3.015) < 0.01);
    QVERIFY(std::abs(f.lines[1].params(0) - 3.15) < 1e-9);
    // Two collinear pieces of one map with a gap between (a doorway) are two walls.
    GlobalMap d;
    QCOMPARE(
        int(fusedAlone(
                mapOf({lineBetween({0.0, 3.0}, {2.0, 3.0}, 0.01, sigmaA), lineBetween({2.1, 3.0}, {5.0, 3.0}, 0.01, sigmaA)}), d)
                .lines.size()),
        2);
  }

  void growingMapsNoEarlyFusion() {
    // Versions 1–4: each map covers 30, 55, 80, 100 % of its area. A placement, once made,
    // must be right; the fused map holds only placed coordinators' lines.
    GlobalMap g;
    World w;
    int version = 0;
    for (double share : {0.3, 0.55, 0.8, 1.0}) {
      ++version;
      w = makeWorld(walls_, 3, share);
      for (int c = 0; c < 3; ++c) QVERIFY(g.setLocalMap(c, w.maps[c], version));
      g.update();
      size_t placedLines = 0;
      for (int c = 0; c < 3; ++c) {
        const Placement p = g.placement(c);
        qInfo("version %d coordinator %d: %s — %s", version, c, placementName(p.kind), p.reason.c_str());
        checkPlacement(g, w, c);
        if (p.placed()) placedLines += w.maps[c].lines.size();
      }
      // Merging only shrinks the union; unplaced maps are not in it.
      QVERIFY(g.fused().lines.size() <= placedLines);
      if (version == 1) QVERIFY2(!g.placement(2).placed() || !g.placement(1).placed(), "placed before any overlap existed");
    }
    QCOMPARE(int(g.unplaced().size()), 0);
    checkFused(g, w, walls_);
    // A stale version is ignored and counted.
    QVERIFY(!g.setLocalMap(1, makeWorld(walls_, 3, 0.3).maps[1], 2));
    QCOMPARE(g.ignoredVersions(), 1L);
  }

  void corruptMaps() {
    const World w = makeWorld(walls_, 1);
    GlobalMap g;
    slam::SlamSnapshot bad = w.maps[1];
    for (auto &l : bad.lines) l.params(0) = std::nan("");
    g.setLocalMap(0, w.maps[0], 1);
    g.setLocalMap(1, bad, 1);
    g.setLocalMap(2, slam::SlamSnapshot{}, 1);
    g.update();
    QVERIFY(g.rejectedFeatures() >= long(bad.lines.size()));
    QVERIFY(!g.placement(1).placed());
    QVERIFY(!g.placement(2).placed());
    const auto &state = g.pairStates().at({0, 2});
    QCOMPARE(state.alignment.status, AlignmentStatus::NotEnoughOverlap);
    QCOMPARE(QString::fromStdString(state.alignment.reason), QStringLiteral("other map has no walls or points yet"));
    QCOMPARE(g.fused().lines.size(), w.maps[0].lines.size());
  }

  void anchoredByHand() {
    const World w = makeWorld(walls_, 6);
    GlobalMap g;
    g.setLocalMap(0, w.maps[0], 1);
    g.setLocalMap(1, w.maps[1], 1);
    const auto picked = pickedByTruth(w.maps[0], w.maps[1], trueTransform(w.frames[0], w.frames[1]));
    QCOMPARE(int(picked.size()), 2);
    const Alignment a = g.anchorByHand(0, 1, picked[0], picked[1]);
    QVERIFY2(a.aligned(), a.reason.c_str());
    g.update();
    QCOMPARE(g.placement(1).kind, PlacementKind::Manual);
    checkPlacement(g, w, 1);
    QCOMPARE(g.anchorByHand(0, 7, picked[0], picked[1]).status, AlignmentStatus::InvalidInput);
  }
};

QTEST_GUILESS_MAIN(TestGlobalMap)
#include "test_global_map.moc"
