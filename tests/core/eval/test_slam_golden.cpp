// Golden figures of MRCLAM dataset 6: every robot's SE(2)-aligned ATE with known IDs, nearest
// neighbour and JCBB association, all robots in one filter, with the options `cairn slam
// --mrclam DIR --association known|unknown|jcbb` uses (MrclamOptions defaults). The values are
// pinned to 1e-6 m: a refactor of core/slam must leave them bit-identical (same floating-point
// operation order). Skips when the dataset is absent ($CAIRN_DATA/mrclam6).

#include "eval/mrclam_runner.h"

#include <QDir>
#include <QtTest>

#include <array>
#include <cmath>

using namespace cairn::slam;
using namespace cairn::eval;

namespace {

struct Golden {
  const char *name;
  AssociationMethod method;
  std::array<double, 5> ate;  ///< robots 1 to 5 [m]
  int points;
  int duplicates;
};

// Recorded on the code before the core/slam restructuring (commit 8a1ef73).
const Golden kGolden[] = {
    {"known", AssociationMethod::KnownIds, {0.111905656, 0.135167753, 0.166778696, 0.167803851, 0.157734090}, 15, 0},
    {"unknown", AssociationMethod::NearestNeighbour, {0.140830759, 0.164167293, 0.176018081, 0.199329545, 0.201868334}, 11, 2},
    {"jcbb", AssociationMethod::Jcbb, {0.137769756, 0.165268406, 0.183547963, 0.195757139, 0.197692591}, 11, 1},
};

constexpr double kTolerance = 1e-6;  // [m]

}  // namespace

class TestSlamGolden : public QObject {
  Q_OBJECT
  std::optional<MrclamDataset> data_;

  static QString folder() {
    const QByteArray env = qgetenv("CAIRN_DATA");
    const QString root = env.isEmpty() ? QStringLiteral(CAIRN_SOURCE_DIR "/../shared/data") : QString::fromLocal8Bit(env);
    return QDir::cleanPath(root + "/mrclam6");
  }

 private slots:
  void initTestCase() {
    if (!QDir(folder()).exists("Robot1_Odometry.dat"))
      QSKIP(qPrintable("MRCLAM dataset 6 not found at " + folder() +
                       " (set CAIRN_DATA to the folder holding mrclam6), golden test skipped"));
    const auto loaded = loadMrclam(folder().toStdString(), {1, 2, 3, 4, 5});
    QVERIFY2(loaded.dataset, loaded.error.c_str());
    data_ = loaded.dataset;
  }

  void ateMatchesGolden_data() {
    QTest::addColumn<int>("mode");
    for (int m = 0; m < 3; ++m) QTest::newRow(kGolden[m].name) << m;
  }

  void ateMatchesGolden() {
    QFETCH(int, mode);
    const Golden &g = kGolden[mode];
    // What `cairn slam --mrclam` does for --association known|unknown|jcbb.
    MrclamOptions options;
    options.association = g.method;
    const RunReport r = runMrclam(*data_, options);
    QVERIFY2(r.ok, r.error.c_str());
    QCOMPARE(r.robots.size(), size_t(5));
    std::printf("golden %-8s", g.name);
    for (const auto &[id, rr] : r.robots) std::printf("  r%d %.9f", id, rr.ateRmse);
    std::printf("  points %d  duplicates %d\n", r.features.points, r.features.duplicates);
    std::fflush(stdout);
    for (const auto &[id, rr] : r.robots) {
      QVERIFY(id >= 1 && id <= 5);
      const double pinned = g.ate[static_cast<size_t>(id - 1)];
      QVERIFY2(std::abs(rr.ateRmse - pinned) <= kTolerance, qPrintable(QString("%1 robot %2: ATE %3 m, golden %4 m")
                                                                           .arg(g.name)
                                                                           .arg(id)
                                                                           .arg(rr.ateRmse, 0, 'f', 9)
                                                                           .arg(pinned, 0, 'f', 9)));
    }
    QCOMPARE(r.features.points, g.points);
    QCOMPARE(r.features.duplicates, g.duplicates);
  }
};

QTEST_APPLESS_MAIN(TestSlamGolden)
#include "test_slam_golden.moc"
