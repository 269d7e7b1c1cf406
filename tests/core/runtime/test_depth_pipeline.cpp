// The depth-camera pipeline end to end (issues 4, 5, 8): a real `cairn-robot --sensors
// laser,depth` in the thesis office world on a pseudo-terminal → serial link → Coordinator
// (clouds reassembled from their fragments) → SessionRecorder (point_clouds rows in
// SQLite) and SlamWorker (PlaneExtractor, plane observations) → a SLAM snapshot with at
// least one plane lying on a true wall of the world (its LINEMAP).
#include "joined_slam_worker.h"
#include "runtime/slam_worker.h"

#include "maps/line_map_format.h"
#include "store/report_writer.h"
#include "recording/session_recorder.h"
#include "store/store_connection.h"
#include "support/team_harness.h"
#include "team/coordinator.h"

#include <QElapsedTimer>
#include <QSignalSpy>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

using namespace cairn;

namespace {
constexpr uint8_t kRobot = 2;
// Robot 2 of resources/scenarios/thesis-office.json: the east end of the corridor, facing west.
constexpr double kX = 19.0, kY = 6.0, kTheta = 3.14159265358979;
const QString kWorld = QStringLiteral(CAIRN_SOURCE_DIR "/resources/maps/office_lines.xml");

struct Wall {
  Eigen::Vector2d a, b;
};
}  // namespace

class TestDepthPipeline : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  std::vector<Wall> walls_;

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    QVERIFY2(testing::robotProgramProblem().isEmpty(), qPrintable(testing::robotProgramProblem()));
    const auto lines = maps::readLineMapFile(kWorld.toStdString());
    QVERIFY2(lines, lines ? "" : lines.error().c_str());
    const Eigen::Vector2d shift(lines->cornerFrameOffset().x, lines->cornerFrameOffset().y);
    for (const auto &s : lines->segments())
      walls_.push_back({Eigen::Vector2d(s.start.x, s.start.y) + shift, Eigen::Vector2d(s.end.x, s.end.y) + shift});
    QVERIFY(walls_.size() > 10);
  }

  void cloudsBecomeWallPlanes() {
    testing::TeamHarness team(kRobot,
                              {"--world", kWorld, "--pose", QStringLiteral("%1,%2,%3").arg(kX).arg(kY).arg(kTheta, 0, 'g', 12),
                               "--sensors", "laser,depth"},
                              QStringLiteral("depth.db"), QStringLiteral("depth pipeline"));
    QCOMPARE(team.start(), QString());
    Coordinator &coordinator = *team.coordinator();

    testing::JoinedSlamWorker joinedWorker(coordinator, kRobot, kX, kY, kTheta);
    runtime::SlamWorker &worker = joinedWorker.worker;
    const std::optional<slam::SlamSnapshot> &latest = joinedWorker.latest;
    std::vector<DepthCloud> clouds;
    connect(&coordinator, &Coordinator::depthCloudReceived, this, [&](const DepthCloud &c) {
      clouds.push_back(c);
      if (joinedWorker.joined) worker.depthCloud(c);
    });
    team.startLink();

    // The validation gate needs 4 sightings of a plane: a cloud a second, so 6–8 s.
    auto wallPlanes = [&] {
      int n = 0;
      if (!latest) return 0;
      for (const auto &p : latest->planes) {
        if (std::abs(std::cos(p.params(2))) > 0.1) continue;  // not vertical: the floor
        const Eigen::Vector2d normal(std::cos(p.params(1)), std::sin(p.params(1)));
        Eigen::Vector2d centre = Eigen::Vector2d::Zero();
        for (const auto &b : p.boundary) centre += b.head<2>();
        if (!p.boundary.empty()) centre /= double(p.boundary.size());
        for (const Wall &w : walls_) {
          const Eigen::Vector2d d = (w.b - w.a).normalized();
          const Eigen::Vector2d wn(-d.y(), d.x());
          const double angle = std::acos(std::min(1.0, std::abs(wn.dot(normal))));
          const double rhoWall = std::abs(wn.dot(w.a)), rhoPlane = p.params(0) * std::abs(wn.dot(normal));
          const double along = (centre - w.a).dot(d);
          if (angle < 5.0 * M_PI / 180.0 && std::abs(rhoWall - rhoPlane) < 0.15 && along > -0.3 &&
              along < (w.b - w.a).norm() + 0.3) {
            ++n;
            break;
          }
        }
      }
      return n;
    };
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < 25000 && wallPlanes() == 0) QTest::qWait(100);

    const DepthAssemblerStats &s = coordinator.depthStats();
    qInfo(
        "clouds: %llu complete, %llu dropped, %llu inconsistent, %llu fragments; worker: %ld clouds, %ld plane observations; "
        "snapshot: %zu planes, %zu lines",
        qulonglong(s.cloudsComplete), qulonglong(s.cloudsDropped), qulonglong(s.cloudsInconsistent), qulonglong(s.fragments),
        worker.counters().clouds, worker.counters().planeObservations, latest ? latest->planes.size() : 0,
        latest ? latest->lines.size() : 0);
    QVERIFY2(joinedWorker.problems.isEmpty(), qPrintable(joinedWorker.problems.join("; ")));
    QVERIFY(s.cloudsComplete >= 4);
    QCOMPARE(s.cloudsInconsistent, uint64_t(0));
    QVERIFY(!clouds.empty());
    QVERIFY2(clouds.back().pointCount() > 600, qPrintable(QString::number(clouds.back().pointCount())));
    QVERIFY(worker.counters().planeObservations > 0);
    QVERIFY2(wallPlanes() >= 1, "no SLAM plane lies on a true wall");

    // The recorder stored the clouds in point_clouds, sensor depth_camera.
    QVERIFY(team.writer()->flush(10000));
    QVERIFY(team.recorder()->statistics().pointClouds >= 4);
    {
      StoreConnection db(team.store());
      QVERIFY(db.open().isEmpty());
      QSqlQuery q(db.database());
      QVERIFY(q.exec(QStringLiteral("SELECT COUNT(*), MIN(point_count) FROM point_clouds")));
      QVERIFY(q.next());
      QVERIFY(q.value(0).toLongLong() >= 4);
      QVERIFY(q.value(1).toLongLong() > 600);
    }
    QVERIFY(team.stop());
  }
};

QTEST_GUILESS_MAIN(TestDepthPipeline)
#include "test_depth_pipeline.moc"
