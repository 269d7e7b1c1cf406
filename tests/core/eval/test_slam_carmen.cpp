// CARMEN runner: the odometry-noise syntax, the log loader with its counted skips, the
// duplicate-line rule, and one run on the Intel corrected log (skipped without the data).

#include "slam/carmen_log.h"
#include "eval/carmen_runner.h"

#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>

using namespace cairn::slam;
using namespace cairn::eval;

namespace {

QString dataRoot() {
  const QByteArray env = qgetenv("CAIRN_DATA");
  return env.isEmpty() ? QStringLiteral("/work/shared/data") : QString::fromLocal8Bit(env);
}

SlamSnapshot::Line line(double rho, double alpha, double t0, double t1) {
  SlamSnapshot::Line l;
  l.params = {rho, alpha};
  const Eigen::Vector2d n(std::cos(alpha), std::sin(alpha)), d(-n(1), n(0));
  l.segment.a = rho * n + t0 * d;
  l.segment.b = rho * n + t1 * d;
  return l;
}

}  // namespace

class TestSlamCarmen : public QObject {
  Q_OBJECT
 private slots:
  void noiseSpecSyntax() {
    auto s = OdometryNoiseSpec::parse("0.05,0.02");
    QVERIFY(s);
    QCOMPARE(s->distanceSigma, 0.05);
    QCOMPARE(s->headingSigma, 0.02);
    QCOMPARE(s->distanceBias, 0.0);
    s = OdometryNoiseSpec::parse("0.05,0.02,0.01,-0.005");
    QVERIFY(s);
    QCOMPARE(s->headingBias, -0.005);
    std::string why;
    QVERIFY(!OdometryNoiseSpec::parse("0.05", &why));
    QVERIFY(why.find("2 or 4 numbers") != std::string::npos);
    QVERIFY(!OdometryNoiseSpec::parse("0.05,x", &why));
    QVERIFY(!OdometryNoiseSpec::parse("-0.1,0.02", &why));
    QVERIFY(!OdometryNoiseSpec::parse("0.05,0.02,0.01", &why));
  }

  void loaderCountsWhatItSkips() {
    QTemporaryDir dir;
    const std::string path = (dir.path() + "/tiny.log").toStdString();
    std::ofstream(path) << "# comment\n"
                           "PARAM robot_frontlaser_offset 0.0 nohost 0\n"
                           "ODOM 0 0 0 0 0 0 0.5 pippo 0.5\n"
                           "FLASER 5 1 1 1 1 1 0 0 0 0 0 0 1.0 pippo 1.0\n"
                           "FLASER 5 1 1 x 1 1 0 0 0 0 0 0 1.1 pippo 1.1\n"
                           "FLASER 5 1 1 1\n"
                           "FLASER 4 1 1 1 1 0 0 0 0 0 0 1.2 pippo 1.2\n"
                           "FLASER 5 2 2 2 2 2 0.5 0 0.1 0.5 0 0.1 2.0 pippo 2.0\n"
                           "FLASER 5 2 2 2 2 2 0.5 0 0.1 0.5 0 0.1 1.5 pippo 1.5\n"
                           "TRUEPOS 1 2 3\n";
    CarmenLog log;
    QVERIFY(!loadCarmenLog(path, log).has_value());
    QCOMPARE(static_cast<int>(log.scans.size()), 2);
    QCOMPARE(log.odometryMessages, 1L);
    QCOMPARE(log.otherMessages, 1L);
    QCOMPARE(QString::fromStdString(log.params.at("robot_frontlaser_offset")), QString("0.0"));
    QCOMPARE(log.skipped.at("FLASER number not readable"), 1L);
    QCOMPARE(log.skipped.at("FLASER line too short or bad beam count"), 1L);
    QCOMPARE(log.skipped.at("FLASER beam count differs from the first scan"), 1L);
    QCOMPARE(log.skipped.at("FLASER timestamp goes backwards"), 1L);
    QCOMPARE(log.scans[1].pose, Eigen::Vector3d(0.5, 0, 0.1));
    QCOMPARE(log.angleMin, -M_PI / 2);
    QVERIFY(std::abs(log.angleStep - M_PI / 4) < 1e-12);  // 5 beams over 180°, both ends

    QVERIFY(loadCarmenLog((dir.path() + "/missing.log.gz").toStdString(), log).has_value());
    const std::string empty = (dir.path() + "/empty.log").toStdString();
    std::ofstream(empty) << "ODOM 0 0 0 0 0 0 0.5 pippo 0.5\n";
    const auto err = loadCarmenLog(empty, log);
    QVERIFY(err && err->find("no FLASER") != std::string::npos);
    CarmenOptions o;
    o.logPath = empty;
    QVERIFY(!runCarmen(o).ok);
  }

  void duplicateRule() {
    const double deg = M_PI / 180;
    std::vector<SlamSnapshot::Line> lines = {line(2.0, 0.3, 0, 2), line(2.05, 0.3 + 2 * deg, 1, 3),
                                             line(2.05, 0.3, 5, 6),             // same wall, apart
                                             line(2.3, 0.3, 0, 2),              // a parallel wall
                                             line(2.0, 0.3 + 10 * deg, 0, 2)};  // another direction
    QCOMPARE(countDuplicateLines(lines, 0.1, 3 * deg), 1);
  }

  void intelLog() {
    const QString path = dataRoot() + "/carmen/intel-corrected.log.gz";
    if (!QFileInfo::exists(path)) QSKIP(qPrintable("dataset not found at " + path + ", skipped"));
    CarmenOptions o;
    o.logPath = path.toStdString();
    o.noise = {0.05, 0.02, 0.01, 0.005};
    o.seed = 1;
    const RunReport r = runCarmen(o);
    QVERIFY2(r.ok, r.error.c_str());
    const RobotFigures &rr = r.robots.at(1);
    qInfo("Intel, seed 1: ATE %.3f m, dead reckoning %.3f m, %d lines, %d duplicate pairs", rr.ateRmse, rr.deadReckoningAteRmse,
          r.features.lines, r.features.duplicates);
    // One fixed seed: a regression check, not the statistics (README: other seeds fail).
    QVERIFY(rr.ateRmse * 5 <= rr.deadReckoningAteRmse);
    QCOMPARE(r.features.duplicates, 0);
    QVERIFY(r.features.lines > 50);
    QVERIFY(rr.trajectory.size() >= 900);  // 910 scans, 4 with a timestamp going backwards
    QCOMPARE(r.consistencyFailures, 0L);
    const QByteArray json = reportText(r, false);
    for (const char *key : {"\"ate_rmse\"", "\"dead_reckoning_ate_rmse\"", "\"lines\"", "\"duplicates\"", "\"counters\"",
                            "\"beams_beyond_max_range\""})
      QVERIFY2(json.contains(key), key);
  }
};

QTEST_GUILESS_MAIN(TestSlamCarmen)
#include "test_slam_carmen.moc"
