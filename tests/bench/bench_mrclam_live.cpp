// MRCLAM through the live path (issue 18's must-show): dataset 6 imported into a fresh
// SQLite file, replayed at full speed through a real replay link into the coordinator and
// the SLAM feed — the console's own path — with its robot-to-robot sightings as robot
// observations, then the same dataset through the offline runner (core/eval/mrclam_runner)
// with robot observations. Printed per robot: the SE(2)-aligned ATE of both at the same
// instants, and of the live path as it was before robot sightings reached it (the robots'
// markers taken for landmarks); the sightings the live filter used. Both use the MRCLAM noise settings of the
// offline runner (MrclamOptions), known landmark IDs, and start at the ground-truth pose.
// --data DIR (default $CAIRN_DATA/mrclam6), --end S (the first S seconds only). Exits 0
// with a note when the dataset is absent. Figures, no assertions.
#include "eval/mrclam_runner.h"
#include "eval/trajectory_error.h"
#include "protocol/layout_loader.h"
#include "links/link.h"
#include "runtime/slam_feed.h"
#include "slam/mrclam_dataset.h"
#include "store/mrclam_importer.h"
#include "store/replay_reader.h"
#include "store/schema.h"
#include "store/store_connection.h"
#include "support/dataset_files.h"
#include "team/coordinator.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QTemporaryDir>
#include <QTimer>

#include <array>
#include <cmath>
#include <map>
#include <cstdio>
#include <cstring>

using namespace cairn;

namespace {

struct LiveRun {
  std::map<int, std::vector<eval::TimedPose>> tracks;  ///< SLAM poses at the snapshots, seconds since the start
  runtime::SlamWorkerCounters counters;
  double seconds = 0;  ///< wall time of the replay
};

/// One replay of the session through a coordinator and the SLAM feed.
QString replayLive(const QString &uri, const QHash<int, ProtocolLayoutPtr> &layouts, const QHash<int, int> &robotSubjects,
                   const runtime::SlamWorkerOptions &options, const slam::MrclamDataset &data, double start, LiveRun *run) {
  Coordinator coordinator(builtinRobotLayout());
  for (auto it = layouts.cbegin(); it != layouts.cend(); ++it) coordinator.setRobotLayout(uint8_t(it.key()), it.value());
  runtime::SlamFeed feed(&coordinator, options, true);
  feed.setRobotSubjects(robotSubjects);
  for (const auto &log : data.robots)
    if (!log.odometry.empty())
      if (const auto p = slam::MrclamDataset::interpolate(log.groundTruth, log.odometry.front().time))
        feed.setStartPose(log.robot, Eigen::Vector3d(p->x, p->y, p->theta));
  feed.start(std::llround(start * 1000.0));
  QString error;
  const auto settings = LinkSettings::fromUri(uri, &error);
  if (!settings) return error;
  Link link(*settings);
  QEventLoop loop;
  QObject::connect(&link, &Link::stateChanged, &loop, [&](LinkState s, const QString &why) {
    if (s == LinkState::Closed && why.startsWith(QLatin1String("end of session")))
      QTimer::singleShot(300, &loop, &QEventLoop::quit);
  });
  coordinator.addLink(&link);
  QElapsedTimer clock;
  clock.start();
  link.start();
  loop.exec();
  feed.stop();
  run->seconds = clock.elapsed() / 1000.0;
  run->tracks = feed.slamTrajectories();
  run->counters = feed.counters();
  return {};
}

/// The offline trajectory (t, x, y, θ; dataset time) at the times of a live track (eval::truthAt
/// interpolates), so both are judged at the same instants.
std::vector<eval::TimedPose> atTimesOf(const std::vector<std::array<double, 4>> &offline,
                                       const std::vector<eval::TimedPose> &live, double start) {
  std::vector<eval::TruthSample> samples;
  samples.reserve(offline.size());
  for (const auto &s : offline) samples.push_back({s[0] - start, Eigen::Vector3d(s[1], s[2], s[3])});
  std::vector<eval::TimedPose> out;
  for (const eval::TimedPose &p : live)
    if (const auto pose = eval::truthAt(samples, p.time)) out.push_back({p.time, *pose, Eigen::Matrix3d::Zero()});
  return out;
}

}  // namespace

int main(int argc, char **argv) {
  QCoreApplication app(argc, argv);
  QString source = cairn::testing::datasetDir() + QStringLiteral("/mrclam6");
  double endS = 0.0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--data") && i + 1 < argc)
      source = QString::fromLocal8Bit(argv[++i]);
    else if (!std::strcmp(argv[i], "--end") && i + 1 < argc)
      endS = std::atof(argv[++i]);
    else if (!std::strncmp(argv[i], "--benchmark", 11))
      continue;  // test-all's Google Benchmark flag
    else {
      std::fprintf(stderr, "usage: %s [--data DIR] [--end SECONDS]\n", argv[0]);
      return 2;
    }
  }
  if (!QDir(source).exists()) {
    std::printf("MRCLAM live path: dataset not found at %s, skipped\n", qPrintable(source));
    return 0;
  }
  QTemporaryDir tmp;
  QString dataDir = source;
  const double t0 = cairn::testing::firstDatasetTime(source + QStringLiteral("/Robot1_Odometry.dat"));
  if (endS > 0) {
    dataDir = tmp.filePath(QStringLiteral("slice"));
    QDir().mkpath(dataDir);
    if (!cairn::testing::sliceMrclam(source, dataDir, t0 + endS)) return 1;
  }
  const auto loaded = slam::loadMrclam(dataDir.toStdString(), {1, 2, 3, 4, 5});
  if (!loaded.dataset) {
    std::fprintf(stderr, "%s\n", loaded.error.c_str());
    return 1;
  }
  const slam::MrclamDataset &data = *loaded.dataset;

  // Import.
  QElapsedTimer clock;
  clock.start();
  const QString db = tmp.filePath(QStringLiteral("team.db"));
  qint64 session = 0;
  {
    StoreConnection c(StoreSettings::sqliteFile(db));
    if (const QString e = Schema::openAndMigrate(c); !e.isEmpty()) return std::fprintf(stderr, "%s\n", qPrintable(e)), 1;
    const ImportSummary s = MrclamImporter(c).run(dataDir, QStringLiteral("mrclam6"));
    if (!s.ok()) return std::fprintf(stderr, "%s\n", qPrintable(s.error)), 1;
    session = s.sessionId;
  }
  const double importS = clock.elapsed() / 1000.0;

  // The live path: a replay link into the coordinator, the SLAM feed on its own thread.
  const StoreSettings store = StoreSettings::sqliteFile(db);
  QHash<int, ProtocolLayoutPtr> layouts;
  QHash<int, int> robotSubjects;
  if (const QString e = ReplayReader::robotLayouts(store, session, &layouts); !e.isEmpty())
    return std::fprintf(stderr, "%s\n", qPrintable(e)), 1;
  if (const QString e = ReplayReader::robotSubjects(store, session, &robotSubjects); !e.isEmpty())
    return std::fprintf(stderr, "%s\n", qPrintable(e)), 1;
  double start = 0;
  for (const auto &log : data.robots)
    if (!log.odometry.empty() && (start == 0 || log.odometry.front().time < start)) start = log.odometry.front().time;
  // The offline runner's noise settings, so the runs differ by their path alone.
  const runtime::SlamWorkerOptions options = runtime::mrclamWorkerOptions();
  const QString uri = QStringLiteral("replay:%1#%2@max").arg(db).arg(session);
  LiveRun withSightings, withoutSightings;
  if (const QString e = replayLive(uri, layouts, robotSubjects, options, data, start, &withSightings); !e.isEmpty())
    return std::fprintf(stderr, "%s\n", qPrintable(e)), 1;
  if (const QString e = replayLive(uri, layouts, {}, options, data, start, &withoutSightings); !e.isEmpty())
    return std::fprintf(stderr, "%s\n", qPrintable(e)), 1;

  // The offline runner on the same data.
  eval::MrclamOptions o;
  o.dataDirectory = dataDir.toStdString();
  clock.restart();
  const eval::RunReport report = eval::runMrclam(data, o);
  const double offlineS = clock.elapsed() / 1000.0;

  std::printf("MRCLAM dataset 6%s: import %.1f s, live replay %.1f s, offline %.1f s\n",
              endS > 0 ? qPrintable(QStringLiteral(" (first %1 s)").arg(endS)) : "", importS, withSightings.seconds, offlineS);
  const auto &c = withSightings.counters;
  std::printf("  live: %ld odometry reports, %ld landmark sightings, %ld robot sightings (%ld refused by the gate)\n",
              c.odometryReports, c.landmarkSightings, c.robotSightings, c.robotSightingsRejected);
  std::printf("  ATE [m], SE(2)-aligned, at the live snapshots' times (offline: interpolated there)\n");
  std::printf("  %-6s %14s %14s %22s\n", "robot", "live", "offline", "live, robots as landmarks");
  for (const auto &log : data.robots) {
    std::vector<eval::TruthSample> truth;
    for (const auto &p : log.groundTruth) truth.push_back({p.time - start, Eigen::Vector3d(p.x, p.y, p.theta)});
    const auto live = withSightings.tracks.find(log.robot);
    const auto old = withoutSightings.tracks.find(log.robot);
    const auto off = report.robots.find(log.robot);
    if (live == withSightings.tracks.end() || off == report.robots.end()) continue;
    const auto liveErrors = eval::errorsOf(live->second, truth);
    const auto oldErrors = old != withoutSightings.tracks.end() ? eval::errorsOf(old->second, truth) : eval::TrajectoryErrors{};
    const auto offErrors = eval::errorsOf(atTimesOf(off->second.trajectory, live->second, start), truth);
    std::printf("  %-6d %14.3f %14.3f %22.3f\n", log.robot, liveErrors.ateAligned, offErrors.ateAligned, oldErrors.ateAligned);
  }
  return 0;
}
