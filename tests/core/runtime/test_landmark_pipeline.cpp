// The range-bearing landmark sensor end to end (issue 5): a real `cairn-robot --sensors
// laser,landmarks --landmarks office_landmarks.txt` in the office world on a
// pseudo-terminal → serial link → Coordinator (RangeBearingData of the cairn-robot layout
// decoded as sightings) → SessionRecorder (range_bearing rows in SQLite) and SlamWorker
// (point observations) → map points on the true tags. The sightings are compared with the
// simulator's truth: the robot stands still at a known pose, so every tag's true range and
// bearing, and which tags a wall hides, follow from the landmark file and the world. Then
// a short `cairn run` of a scenario with landmarks (runScenario, as the CLI) reports the
// landmark error: map points near the true tags, by signature, with their RMSE.
#include "runtime/scenario.h"
#include "runtime/scenario_run.h"
#include "joined_slam_worker.h"
#include "runtime/slam_worker.h"

#include "sim/world.h"
#include "store/report_writer.h"
#include "recording/session_recorder.h"
#include "store/store_connection.h"
#include "support/team_harness.h"
#include "team/coordinator.h"

#include <QElapsedTimer>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <map>
#include <set>

using namespace cairn;

namespace {
constexpr uint8_t kRobot = 2;
// Robot 2 of resources/scenarios/thesis-office.json: the east end of the corridor, facing west.
constexpr double kX = 19.0, kY = 6.0, kTheta = 3.14159265358979;
constexpr double kReach = 8.0;  // the firmware range_bearing module's default max_range
const QString kRobotProgram = testing::robotProgram();
const QString kMaps = QStringLiteral(CAIRN_SOURCE_DIR "/resources/maps");
const QString kWorld = kMaps + QStringLiteral("/office_lines.xml");
const QString kLandmarks = kMaps + QStringLiteral("/office_landmarks.txt");

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }
}  // namespace

class TestLandmarkPipeline : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QVERIFY(dir_.isValid());
    QVERIFY2(testing::robotProgramProblem().isEmpty(), qPrintable(testing::robotProgramProblem()));
  }

  // The shipped worlds' tags hang on walls: each within 15 cm of a wall of its line map,
  // none inside one (so the reader's wall check does not hide it), every ID once.
  void shippedLandmarkFilesHangOnWalls_data() {
    QTest::addColumn<QString>("world");
    QTest::addColumn<QString>("tags");
    QTest::addColumn<int>("count");
    QTest::newRow("office") << kMaps + "/office_lines.xml" << kMaps + "/office_landmarks.txt" << 20;
    QTest::newRow("building") << kMaps + "/building_lines.xml" << kMaps + "/building_landmarks.txt" << 32;
  }
  void shippedLandmarkFilesHangOnWalls() {
    QFETCH(QString, world);
    QFETCH(QString, tags);
    QFETCH(int, count);
    const auto w = sim::World::load(world.toStdString());
    QVERIFY2(w, w ? "" : w.error().c_str());
    const auto l = sim::World::loadLandmarks(tags.toStdString());
    QVERIFY2(l, l ? "" : l.error().c_str());
    QCOMPARE(int(l->size()), count);
    for (const auto &t : l.value()) {
      const double d = w->nearestWall(t.x, t.y, 1.0).distance;
      QVERIFY2(d > 0.02 && d < 0.15,
               qPrintable(QString("tag %1 at (%2, %3) is %4 m from the nearest wall").arg(t.id).arg(t.x).arg(t.y).arg(d)));
    }
  }

  void landmarkFileErrorsNameTheLine() {
    QFile f(dir_.filePath(QStringLiteral("bad.txt")));
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("# tags\n1 2.0 3.0\n1 4.0 5.0\n");
    f.close();
    const auto twice = sim::World::loadLandmarks(f.fileName().toStdString());
    QVERIFY(!twice);
    QVERIFY2(twice.error().find("line 3") != std::string::npos && twice.error().find("twice") != std::string::npos,
             twice.error().c_str());
    QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
    f.write("7 2.0\n");
    f.close();
    const auto shortLine = sim::World::loadLandmarks(f.fileName().toStdString());
    QVERIFY(!shortLine);
    QVERIFY2(shortLine.error().find("line 1") != std::string::npos, shortLine.error().c_str());
    // A scenario naming a broken landmark file is refused by field and file.
    const QByteArray scenario =
        QJsonDocument(QJsonObject{{"world", "office_lines.xml"},
                                  {"landmarks", f.fileName()},
                                  {"robots", QJsonArray{QJsonObject{{"id", 1}, {"start", QJsonArray{1.0, 6.0, 0.0}}}}}})
            .toJson();
    QString error;
    QVERIFY(!runtime::parseScenario(scenario, kMaps, QStringLiteral("s.json"), &error));
    QVERIFY2(error.contains(QStringLiteral("landmarks")) && error.contains(QStringLiteral("line 1")), qPrintable(error));
  }

  void sightingsMatchTheSimulatorsTruth() {
    const auto world = sim::World::load(kWorld.toStdString());
    QVERIFY2(world, world ? "" : world.error().c_str());
    const auto tags = sim::World::loadLandmarks(kLandmarks.toStdString());
    QVERIFY2(tags, tags ? "" : tags.error().c_str());
    // What the reader must see from the pose: in reach, no wall in between.
    std::map<int, Eigen::Vector2d> truth;
    std::set<int> visible;
    for (const auto &l : tags.value()) {
      truth[l.id] = Eigen::Vector2d(l.x, l.y);
      const double d = std::hypot(l.x - kX, l.y - kY);
      const double wall = world->castRay(kX, kY, std::atan2(l.y - kY, l.x - kX), d);
      if (d <= kReach && (wall < 0.0 || wall >= d - 0.05)) visible.insert(l.id);
    }
    QVERIFY2(visible.size() >= 4, "the pose sees too few tags for a meaningful test");
    QVERIFY2(visible.size() < truth.size(), "no tag is hidden or out of reach: the visibility check is not tested");

    testing::TeamHarness team(kRobot,
                              {"--world", kWorld, "--pose", QStringLiteral("%1,%2,%3").arg(kX).arg(kY).arg(kTheta, 0, 'g', 12),
                               "--sensors", "laser,landmarks", "--landmarks", kLandmarks},
                              QStringLiteral("landmarks.db"), QStringLiteral("landmark pipeline"));
    QCOMPARE(team.start(), QString());
    Coordinator &coordinator = *team.coordinator();

    testing::JoinedSlamWorker joinedWorker(coordinator, kRobot, kX, kY, kTheta);
    runtime::SlamWorker &worker = joinedWorker.worker;
    const std::optional<slam::SlamSnapshot> &latest = joinedWorker.latest;
    std::vector<RangeBearingSightings> reports;
    connect(&coordinator, &Coordinator::rangeBearingReceived, this, [&](const RangeBearingSightings &s) {
      reports.push_back(s);
      if (joinedWorker.joined) worker.rangeBearing(s);
    });
    team.startLink();

    QElapsedTimer t;
    t.start();  // 5 scans a second; the validation gate needs 4 sightings of a tag
    while (t.elapsed() < 20000 && (reports.size() < 25 || !latest || latest->points.size() < visible.size())) QTest::qWait(100);

    const auto info = coordinator.robot(kRobot);
    QVERIFY(info);
    QVERIFY2(info->moduleMask & (1u << 16), "BootUp does not list the range_bearing module (16)");
    QCOMPARE(info->decodeErrors, quint64(0));
    QVERIFY2(reports.size() >= 25, qPrintable(QString::number(reports.size())));

    // Every sighting: a visible tag, barcode = subject = its ID, range and bearing within 4 σ
    // of the truth (σ 0.03 m, 1°), and no visible tag left out of a scan.
    std::map<int, std::vector<double>> rangeErrors, bearingErrors;
    int scansWithTags = 0;
    for (const auto &r : reports) {
      if (r.readings.empty()) continue;  // a report without a fresh scan
      ++scansWithTags;
      std::set<int> ids;
      for (const auto &s : r.readings) {
        QVERIFY2(visible.count(s.barcode),
                 qPrintable(QString("tag %1 was reported but is hidden or out of reach").arg(s.barcode)));
        QCOMPARE(s.subject, s.barcode);
        ids.insert(s.barcode);
        const Eigen::Vector2d d = truth[s.barcode] - Eigen::Vector2d(kX, kY);
        const double range = d.norm(), bearing = wrap(std::atan2(d.y(), d.x()) - kTheta);
        rangeErrors[s.barcode].push_back(s.range - range);
        bearingErrors[s.barcode].push_back(wrap(s.bearing - bearing));
        QVERIFY2(std::abs(s.range - range) < 0.12,
                 qPrintable(QString("tag %1: range %2, true %3").arg(s.barcode).arg(s.range).arg(range)));
        QVERIFY2(std::abs(wrap(s.bearing - bearing)) < 4.0 * M_PI / 180.0,
                 qPrintable(QString("tag %1: bearing %2, true %3").arg(s.barcode).arg(s.bearing).arg(bearing)));
      }
      QCOMPARE(ids.size(), visible.size());
    }
    QVERIFY(scansWithTags >= 20);
    // Noise without bias: the mean error over the scans is far below one σ.
    for (const auto &[id, e] : rangeErrors) {
      double mr = 0, mb = 0;
      for (double v : e) mr += v;
      for (double v : bearingErrors[id]) mb += v;
      mr /= double(e.size());
      mb /= double(e.size());
      QVERIFY2(std::abs(mr) < 0.015 && std::abs(mb) < 0.6 * M_PI / 180.0,
               qPrintable(
                   QString("tag %1: mean range error %2 m, bearing %3 rad over %4 scans").arg(id).arg(mr).arg(mb).arg(e.size())));
    }

    // SLAM: a point on every visible tag, signed with its ID, within 10 cm of the truth.
    qInfo("%zu reports, %d with tags, %zu tags visible; worker: %ld sightings; snapshot: %zu points", reports.size(),
          scansWithTags, visible.size(), worker.counters().landmarkSightings, latest ? latest->points.size() : 0);
    QVERIFY2(joinedWorker.problems.isEmpty(), qPrintable(joinedWorker.problems.join("; ")));
    QVERIFY(latest);
    QCOMPARE(latest->points.size(), visible.size());
    for (const auto &p : latest->points) {
      QVERIFY2(visible.count(p.signature), qPrintable(QString("map point %1 has signature %2").arg(p.id).arg(p.signature)));
      const double e = (p.position - truth[p.signature]).norm();
      QVERIFY2(e < 0.10, qPrintable(QString("tag %1 mapped %2 m off").arg(p.signature).arg(e)));
    }

    // The recorder stored one range_bearing row per sighting, barcode and subject the tag.
    QVERIFY(team.writer()->flush(10000));
    {
      StoreConnection db(team.store());
      QVERIFY(db.open().isEmpty());
      QSqlQuery q(db.database());
      QVERIFY(q.exec(
          QStringLiteral("SELECT COUNT(*), SUM(barcode = subject), COUNT(DISTINCT barcode), MIN(range_m) FROM range_bearing")));
      QVERIFY(q.next());
      QVERIFY(q.value(0).toLongLong() >= qint64(visible.size()) * 20);
      QCOMPARE(q.value(1).toLongLong(), q.value(0).toLongLong());
      QCOMPARE(q.value(2).toLongLong(), qint64(visible.size()));
      QVERIFY(q.value(3).toDouble() > 0.5);
    }
    QVERIFY(team.stop());
  }

  // `cairn run` of a scenario with landmarks: both robots read the tags while they drive,
  // the map holds a point on each tag seen, and the report gives the landmark error.
  void scenarioRunReportsTheLandmarkError() {
    qputenv("CAIRN_ROBOT_BIN", kRobotProgram.toLocal8Bit());
    QString error;
    auto scenario = runtime::loadScenario(QStringLiteral(CAIRN_SOURCE_DIR "/resources/scenarios/thesis-office.json"), &error);
    QVERIFY2(scenario, qPrintable(error));
    QCOMPARE(scenario->landmarks.size(), 20);
    runtime::ScenarioRunOptions options;
    options.scenario = *scenario;
    options.duration = 25;
    options.databaseUri = dir_.filePath(QStringLiteral("run.sqlite"));
    const runtime::ScenarioRunResult r = runtime::runScenario(options);
    QVERIFY2(r.ok, qPrintable(r.error));
    const eval::LandmarkFigures &l = r.report.landmarks;
    qInfo("landmarks: %d points for %d tags (%d seen), %d mapped, %d missed, %d spurious, %d duplicates, RMSE %.3f m, max %.3f m",
          l.points, l.landmarks, l.seen, l.mapped, l.missed, l.spurious, l.duplicates, l.rmse, l.maxError);
    QCOMPARE(l.landmarks, 20);
    QVERIFY2(l.seen >= 10, qPrintable(QString::number(l.seen)));
    QVERIFY2(l.mapped >= l.seen - 2, "tags in view were not mapped");
    QCOMPARE(l.spurious, 0);
    QCOMPARE(l.duplicates, 0);
    QVERIFY2(l.rmse < 0.10, qPrintable(QString::number(l.rmse)));
    const QJsonObject j = r.json.value(QStringLiteral("landmarks")).toObject();
    QCOMPARE(j.value(QStringLiteral("mapped")).toInt(), l.mapped);
    QCOMPARE(j.value(QStringLiteral("pairs")).toArray().size(), l.mapped);
    QVERIFY(std::abs(j.value(QStringLiteral("rmse")).toDouble() - l.rmse) < 1e-9);
    QCOMPARE(r.json.value(QStringLiteral("features")).toObject().value(QStringLiteral("points")).toInt(), l.points);
    QVERIFY(r.json.value(QStringLiteral("diagnostics")).toObject().value(QStringLiteral("landmark_sightings")).toInt() > 100);
  }
};

QTEST_GUILESS_MAIN(TestLandmarkPipeline)
#include "test_landmark_pipeline.moc"
