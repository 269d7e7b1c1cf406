// Helper for test_store_crash: streams odometry reports into DB through a ReportWriter
// until it is killed. Row k carries v = k and time_s = the wall clock when it was
// submitted, so the test can tell which rows must have survived a SIGKILL.
//   store_crash_writer DBFILE FLUSH_INTERVAL_MS
#include "store/catalog.h"
#include "store/report_writer.h"
#include "store/schema.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QThread>

#include <cstdio>

using namespace cairn;

int main(int argc, char **argv) {
  QCoreApplication app(argc, argv);
  if (argc != 3) {
    std::fprintf(stderr, "usage: store_crash_writer DBFILE FLUSH_INTERVAL_MS\n");
    return 2;
  }
  const StoreSettings settings = StoreSettings::sqliteFile(QString::fromLocal8Bit(argv[1]));
  StoreConnection connection(settings);
  if (QString error = Schema::openAndMigrate(connection); !error.isEmpty()) {
    std::fprintf(stderr, "%s\n", qPrintable(error));
    return 1;
  }
  Catalog catalog(connection);
  RobotRecord robot;
  robot.name = QStringLiteral("crash robot");
  const qint64 session = catalog.createSession(QStringLiteral("crash"), QStringLiteral("test"), 0).id;
  const qint64 robotId = catalog.ensureRobot(robot).id;
  ReportWriterOptions options;
  options.flushIntervalMs = QByteArray(argv[2]).toInt();
  ReportWriter writer(settings, options);
  if (QString error = writer.start(); !error.isEmpty()) {
    std::fprintf(stderr, "%s\n", qPrintable(error));
    return 1;
  }
  std::printf("ready\n");
  std::fflush(stdout);
  for (qint64 k = 0;; k += 5) {
    ReportBatch batch;
    const double now = QDateTime::currentMSecsSinceEpoch() / 1000.0;
    for (qint64 i = 0; i < 5; ++i) {
      OdometryRow row;
      row.stamp = {session, robotId, 0, now};
      row.v = static_cast<double>(k + i);
      row.x = row.y = row.theta = 0;
      row.w = 0;
      batch.odometry.push_back(row);
    }
    if (!writer.submit(std::move(batch))) {
      std::fprintf(stderr, "writer refused rows at %lld\n", static_cast<long long>(k));
      return 1;
    }
    QThread::usleep(500);
  }
}
