// The SLAM feed on a replayed import (issue 20, item 12): an imported MRCLAM session has
// velocity-only odometry (v, w; no dead-reckoned pose) and times of the dataset's clock,
// years before the wall clock. Replayed through a real replay link into a coordinator,
// it must feed SLAM: every robot joins, its dead reckoning integrates v and w (the command
// in force until the next report) and moves as the dataset's ground truth does, no
// report is refused as not finite; the robots' sightings of each other (issue 18) reach
// the filter as robot observations, not as landmarks. Skipped when the data folder is absent.
#include "support/dataset_files.h"

#include "fleet/robot_catalog.h"
#include "links/link.h"
#include "protocol/layout_loader.h"
#include "runtime/slam_feed.h"
#include "slam/mrclam_dataset.h"
#include "store/mrclam_importer.h"
#include "store/replay_reader.h"
#include "store/schema.h"
#include "store/store_connection.h"
#include "team/coordinator.h"

#include <QDateTime>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

using namespace cairn;

namespace {

// Path length of a trajectory (x, y), metres.
double pathLength(const std::vector<runtime::TimedPose> &track) {
  double length = 0;
  for (std::size_t i = 1; i < track.size(); ++i) length += (track[i].pose.head<2>() - track[i - 1].pose.head<2>()).norm();
  return length;
}

// Path length of a robot's ground truth up to `endS` (columns: time x y theta).
double truthPathLength(const QString &file, double endS) {
  QFile f(file);
  if (!f.open(QIODevice::ReadOnly)) return -1;
  double length = 0, px = 0, py = 0;
  bool first = true;
  while (!f.atEnd()) {
    const QList<QByteArray> cols = f.readLine().simplified().split(' ');
    if (cols.size() < 3 || cols[0].startsWith('#')) continue;
    if (cols[0].toDouble() >= endS) break;
    const double x = cols[1].toDouble(), y = cols[2].toDouble();
    if (!first) length += std::hypot(x - px, y - py);
    px = x, py = y, first = false;
  }
  return length;
}

}  // namespace

class TestSlamFeed : public QObject {
  Q_OBJECT
 private slots:
  void aReplayedMrclamImportFeedsSlam() {
    const QString source = cairn::testing::datasetDir() + QStringLiteral("/mrclam6");
    if (!QDir(source).exists()) QSKIP(qPrintable(QStringLiteral("dataset not found at %1, skipped").arg(source)));
    QTemporaryDir tmp;
    const QString slice = tmp.filePath(QStringLiteral("slice"));
    QVERIFY(QDir().mkpath(slice));
    const double t0 = cairn::testing::firstDatasetTime(source + QStringLiteral("/Robot1_Odometry.dat"));
    QVERIFY(t0 > 1e9);  // the dataset's clock: 2009, not the wall clock
    const double spanS = 40.0;
    QVERIFY(cairn::testing::sliceMrclam(source, slice, t0 + spanS));
    const QString db = tmp.filePath(QStringLiteral("team.db"));
    qint64 session = 0;
    {
      StoreConnection c(StoreSettings::sqliteFile(db));
      QCOMPARE(Schema::openAndMigrate(c), QString());
      const ImportSummary s = MrclamImporter(c).run(slice, QStringLiteral("mrclam6 slice"));
      QVERIFY2(s.ok(), qPrintable(s.error));
      session = s.sessionId;
    }
    QHash<int, ProtocolLayoutPtr> layouts;
    QCOMPARE(ReplayReader::robotLayouts(StoreSettings::sqliteFile(db), session, &layouts), QString());
    Coordinator coordinator(builtinRobotLayout());
    for (auto it = layouts.cbegin(); it != layouts.cend(); ++it) coordinator.setRobotLayout(uint8_t(it.key()), it.value());
    runtime::SlamFeed feed(&coordinator, runtime::SlamWorkerOptions{}, true);
    // The robots' own barcodes (subjects 1–5) are robot sightings, not landmarks.
    QHash<int, int> subjects;
    QCOMPARE(ReplayReader::robotSubjects(StoreSettings::sqliteFile(db), session, &subjects), QString());
    QCOMPARE(subjects.size(), 5);
    for (int robot = 1; robot <= 5; ++robot) QCOMPARE(subjects.value(robot), robot);
    feed.setRobotSubjects(subjects);
    // Started where the ground truth has them (the session's first reference poses), the
    // robots' sightings of each other fit.
    QHash<int, std::array<double, 3>> starts;
    QCOMPARE(ReplayReader::startPoses(StoreSettings::sqliteFile(db), session, &starts), QString());
    QCOMPARE(starts.size(), 5);
    const auto truth = slam::loadMrclam(slice.toStdString(), {1, 2, 3, 4, 5});
    QVERIFY2(truth.dataset, truth.error.c_str());
    for (const auto &log : truth.dataset->robots) {
      const auto &first = log.groundTruth.front();
      QVERIFY(std::abs(starts.value(log.robot)[0] - first.x) < 1e-9 && std::abs(starts.value(log.robot)[2] - first.theta) < 1e-9);
    }
    for (auto it = starts.cbegin(); it != starts.cend(); ++it)
      feed.setStartPose(it.key(), Eigen::Vector3d(it.value()[0], it.value()[1], it.value()[2]));
    QStringList notFinite;
    connect(&feed, &runtime::SlamFeed::problem, this, [&](const QString &m) {
      if (m.contains(QLatin1String("not finite"))) notFinite << m;
    });
    feed.start(QDateTime::currentMSecsSinceEpoch());
    QString error;
    const auto settings = LinkSettings::fromUri(QStringLiteral("replay:%1#%2@max").arg(db).arg(session), &error);
    QVERIFY2(settings, qPrintable(error));
    Link link(*settings);
    bool ended = false;
    connect(&link, &Link::stateChanged, this, [&](LinkState s, const QString &why) {
      ended = ended || (s == LinkState::Closed && why.startsWith(QLatin1String("end of session")));
    });
    coordinator.addLink(&link);
    link.start();
    QTRY_VERIFY_WITH_TIMEOUT(ended, 60000);
    QTest::qWait(200);  // the last batches reach the coordinator
    feed.stop();

    QVERIFY2(notFinite.isEmpty(), qPrintable(notFinite.join(QLatin1Char('\n'))));
    QVERIFY(feed.counters().odometryReports > 5 * 1000);
    QVERIFY(feed.latestSnapshot());
    QCOMPARE(feed.latestSnapshot()->robots.size(), std::size_t{5});
    QVERIFY(feed.counters().robotSightings > 0);
    qInfo("robot sightings %ld, refused %ld", feed.counters().robotSightings, feed.counters().robotSightingsRejected);
    QVERIFY(feed.counters().robotSightingsRejected < feed.counters().robotSightings / 4);
    for (const auto &point : feed.latestSnapshot()->points) QVERIFY2(point.signature > 5, "a robot mapped as a landmark");
    QVERIFY(!feed.latestSnapshot()->points.empty());
    // Integrated v, w travel as far as the robots did (the dataset's odometry is biased,
    // not wrong: within 25 % of the truth's path over 40 s).
    for (int robot = 1; robot <= 5; ++robot) {
      const auto track = feed.deadReckoningTrajectories().find(robot);
      QVERIFY(track != feed.deadReckoningTrajectories().end());
      const double travelled = pathLength(track->second);
      const double truth = truthPathLength(slice + QStringLiteral("/Robot%1_Groundtruth.dat").arg(robot), t0 + spanS);
      qInfo("robot %d: dead reckoning %.2f m, ground truth %.2f m", robot, travelled, truth);
      QVERIFY(truth > 1.0);
      QVERIFY2(std::abs(travelled - truth) < 0.25 * truth, qPrintable(QStringLiteral("robot %1").arg(robot)));
    }
  }
};

QTEST_GUILESS_MAIN(TestSlamFeed)
#include "test_slam_feed.moc"
