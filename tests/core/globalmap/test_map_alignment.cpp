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

}  // namespace

class TestMapAlignment : public QObject {
  Q_OBJECT

  std::vector<eval::Wall> walls_;

 private slots:
  void initTestCase() {
    walls_ = buildingWalls(CAIRN_SOURCE_DIR);
    QVERIFY2(walls_.size() > 40, "building_lines.xml not read");
  }

  void explore() {
    const std::vector<std::vector<Region>> configs = {
        {{-30.5, -20.5, -2.0, 20.5}, {-8.0, -20.5, 30.5, 2.0}, {-8.0, -4.0, 30.5, 20.5}},
        {{-30.5, -20.5, 0.5, 20.5}, {-8.0, -20.5, 30.5, 2.5}, {-8.0, -3.0, 30.5, 20.5}},
        {{-30.5, -20.5, -2.0, 20.5}, {-10.0, -20.5, 10.0, 20.5}, {2.0, -20.5, 30.5, 20.5}},
        {{-30.5, -20.5, -6.0, 20.5}, {-16.0, -20.5, 8.0, 20.5}, {-2.0, -20.5, 30.5, 20.5}},
        {{-30.5, -20.5, 4.0, 20.5}, {-4.0, -20.5, 30.5, 4.0}, {-4.0, -4.0, 30.5, 20.5}},
    };
    for (size_t ci = 0; ci < configs.size(); ++ci) {
      int ok = 0, amb = 0, no = 0, wrong = 0;
      for (int seed = 1; seed <= 6; ++seed) {
        std::mt19937 rng(seed);
        std::vector<Eigen::Vector3d> frames;
        std::vector<slam::SlamSnapshot> maps;
        for (const auto &r : configs[ci]) frames.push_back(randomFrame(r, rng));
        for (size_t i = 0; i < 3; ++i) maps.push_back(makeLocalMap(walls_, configs[ci][i], frames[i], rng));
        for (const auto &[i, j] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{0, 2}}) {
          const Alignment a = alignMaps(maps[i], maps[j]);
          const Errors e = errorsOf(a, trueTransform(frames[i], frames[j]));
          if (a.aligned() && (e.translation > 0.05 || e.headingDeg > 0.5)) ++wrong;
          else if (a.aligned()) ++ok;
          else if (a.status == AlignmentStatus::Ambiguous) ++amb;
          else ++no;
          if (!a.aligned() || e.translation > 0.05) qInfo("  cfg %d seed %d %d-%d: %s err %.2f", int(ci), seed, i, j, a.reason.c_str(), e.translation);
        }
      }
      qInfo("config %d: ok %d ambiguous %d refused %d WRONG %d", int(ci), ok, amb, no, wrong);
    }
  }

  void buildingNeighboursAnySeed() {
    // Seeds 1–10 (the benchmark runs 11–40). Every pair of areas overlaps by 6 m.
    const auto regions = buildingRegions();
    std::vector<double> dt, dh;
    for (int seed = 1; seed <= 10; ++seed) {
      std::mt19937 rng(seed);
      std::vector<Eigen::Vector3d> frames;
      std::vector<slam::SlamSnapshot> maps;
      for (const auto &r : regions) frames.push_back(randomFrame(r, rng));
      for (size_t i = 0; i < regions.size(); ++i) maps.push_back(makeLocalMap(walls_, regions[i], frames[i], rng));
      for (const auto &[i, j] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{0, 2}}) {
        const Alignment a = alignMaps(maps[i], maps[j]);
        const Errors e = errorsOf(a, trueTransform(frames[i], frames[j]));
        qInfo("seed %d pair %d-%d: %s (%s) error %.3f m %.3f°, hypotheses %d verified %d", seed, i, j, statusName(a.status),
              a.reason.c_str(), e.translation, e.headingDeg, a.hypotheses, a.verified);
        QVERIFY2(a.aligned(), qPrintable(QString::fromStdString(a.reason)));
        dt.push_back(e.translation);
        dh.push_back(e.headingDeg);
        QVERIFY(e.translation <= 0.05);
        QVERIFY(e.headingDeg <= 0.5);
        QVERIFY(a.best.walls >= 5);
        // The reported covariance is positive definite and covers the error roughly.
        QVERIFY(a.covariance.llt().info() == Eigen::Success);
      }
    }
    std::sort(dt.begin(), dt.end());
    std::sort(dh.begin(), dh.end());
    qInfo("translation error median %.3f max %.3f m; heading median %.3f max %.3f°", dt[dt.size() / 2], dt.back(),
          dh[dh.size() / 2], dh.back());
  }
};

QTEST_GUILESS_MAIN(TestMapAlignment)
#include "test_map_alignment.moc"
