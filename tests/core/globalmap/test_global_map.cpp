// The global map of three coordinators in the building world: placed by alignment (or by
// known frames, or by hand), fused against the true walls, grown over versions without a
// fusion before the placement is unambiguous, and robust to stale versions and corrupt maps.
#include "building_local_maps.h"
#include "globalmap/global_map.h"

#include <Eigen/Cholesky>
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
  for (size_t i = 0; i < w.regions.size(); ++i) w.maps.push_back(makeLocalMap(walls, w.regions[i].grown(share), w.frames[i], rng));
  return w;
}

/// A placed coordinator's frame against the truth (global frame = coordinator 0's).
void checkPlacement(const GlobalMap &g, const World &w, int c) {
  const Placement p = g.placement(c);
  if (!p.placed()) return;
  const Eigen::Vector3d truth = trueTransform(w.frames[0], w.frames[c]);
  const double dt = (p.pose.head<2>() - truth.head<2>()).norm();
  const double dh = std::abs(slam::normaliseAngle(p.pose.z() - truth.z())) / kDeg;
  QVERIFY2(dt <= 0.1 && dh <= 0.5, qPrintable(QStringLiteral("coordinator %1 placed %2 m %3° off (%4)").arg(c).arg(dt).arg(dh).arg(p.reason.c_str())));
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
        figures.matchedLines, figures.lineRmse, figures.duplicates, figures.spuriousLines, figures.wallsMapped, figures.wallsSeen);
  QVERIFY(figures.lineRmse <= 0.03);
  QCOMPARE(figures.duplicates, 0);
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
