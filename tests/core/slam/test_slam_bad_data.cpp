// Bad data is rejected with a counted reason and never crashes: NaN and negative ranges,
// timestamps going backwards, unknown robots and barcodes, a missing dataset folder.

#include "slam/ekf_slam.h"
#include "slam/mrclam_dataset.h"
#include "eval/mrclam_runner.h"

#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>

using namespace cairn::slam;
using namespace cairn::eval;

namespace {

void write(const QString &path, const std::string &text) { std::ofstream(path.toStdString()) << text; }

}  // namespace

class TestSlamBadData : public QObject {
  Q_OBJECT
 private slots:
  void filterRejectsBadMeasurements() {
    EkfSlam slam;
    slam.addRobot(1, {0, 0, 0}, Eigen::Matrix3d::Identity() * 1e-4);
    const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * 0.01;
    const auto out = slam.observePoints(1, 0,
                                        {{Eigen::Vector2d(std::nan(""), 0.1), R, -1},
                                         {Eigen::Vector2d(-1.0, 0.1), R, -1},
                                         {Eigen::Vector2d(2.0, INFINITY), R, -1}});
    QCOMPARE(out.rejected, 3);
    QCOMPARE(slam.statistics().rejected.at("measurement not finite or negative range"), 3L);
    QCOMPARE(slam.featureCount() + slam.tentativeCount(), 0);

    QVERIFY(slam.predict(9, OdometryIncrement::fromVelocity(1, 0, 0.1)).has_value());
    QCOMPARE(slam.statistics().rejected.at("odometry of an unknown robot"), 1L);
    QVERIFY(slam.predict(1, OdometryIncrement::fromVelocity(std::nan(""), 0, 0.1)).has_value());
    QCOMPARE(slam.statistics().rejected.at("odometry not finite"), 1L);

    QCOMPARE(slam.observePoints(4, 0, {{Eigen::Vector2d(1, 0), R, -1}}).rejected, 1);
    QCOMPARE(slam.statistics().rejected.at("observation by an unknown robot"), 1L);
    QCOMPARE(slam.observeRobots(1, 0, {{7, Eigen::Vector2d(1, 0), R}}).rejected, 1);
    QCOMPARE(slam.statistics().rejected.at("sighting of an unknown robot"), 1L);
    QCOMPARE(slam.observeRobots(1, 0, {{1, Eigen::Vector2d(1, 0), R}}).rejected, 1);
    QVERIFY(!slam.checkConsistency());
    QVERIFY(slam.state().mean().allFinite());
  }

  void loaderCountsEveryRejectedLine() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString d = dir.path();
    write(d + "/Barcodes.dat", "# header\n 1 5\n 2 14\n 6 63\n");
    write(d + "/Landmark_Groundtruth.dat", "# header\n 6 1.0 2.0 0 0\n");
    write(d + "/Robot1_Odometry.dat", "# t v w\n10.0 0.1 0.0\n10.1 nan 0.0\n10.2 0.1 0.0\n10.15 0.1 0.0\n10.3 0.1\n");
    write(d + "/Robot1_Measurement.dat",
          "# t b r b\n10.0 63 2.0 0.1\n10.1 99 2.0 0.1\n10.2 63 -1 0.1\n10.22 5 1.0 0.0\n10.3 63 2.1 0.1\n10.25 14 1.0 0.0\n");
    write(d + "/Robot1_Groundtruth.dat", "# t x y th\n9.9 0 0 0\n10.5 0.05 0 0\n");
    const auto r = loadMrclam(d.toStdString(), {1});
    QVERIFY2(r.dataset.has_value(), r.error.c_str());
    const auto &rej = r.dataset->rejected;
    QCOMPARE(rej.at("Robot1_Odometry.dat: malformed or not finite"), 2L);  // nan, short line
    QCOMPARE(rej.at("Robot1_Odometry.dat: timestamp going backwards"), 1L);
    QCOMPARE(rej.at("Robot1_Measurement.dat: unknown barcode"), 1L);
    QCOMPARE(rej.at("Robot1_Measurement.dat: negative range"), 1L);
    QCOMPARE(rej.at("Robot1_Measurement.dat: robot sees itself"), 1L);
    QCOMPARE(rej.at("Robot1_Measurement.dat: timestamp going backwards"), 1L);
    QCOMPARE(r.dataset->robots[0].odometry.size(), size_t(2));
    QCOMPARE(r.dataset->robots[0].measurements.size(), size_t(2));

    MrclamOptions opt;
    opt.robots = {1};
    const RunReport report = runMrclam(*r.dataset, opt);
    QVERIFY2(report.ok, report.error.c_str());
    QVERIFY(report.rejected.count("Robot1_Measurement.dat: unknown barcode"));
  }

  void missingDatasetIsAnError() {
    MrclamOptions opt;
    opt.dataDirectory = "/nonexistent/mrclam";
    const RunReport report = runMrclam(opt);
    QVERIFY(!report.ok);
    QVERIFY(report.error.find("Barcodes.dat") != std::string::npos);
    const auto bad = loadMrclam("/nonexistent", {6});
    QVERIFY(!bad.dataset);
  }
};

QTEST_APPLESS_MAIN(TestSlamBadData)
#include "test_slam_bad_data.moc"
