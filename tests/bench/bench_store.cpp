// Team database throughput (issue 3). Prints rows/s (items_per_second) for:
//   odometry rows and 361-beam laser scans written in batched transactions, on SQLite
//   (WAL, synchronous=NORMAL) and, when CAIRN_BENCH_PG_URL=postgresql://USER@HOST:PORT/DB
//   names a server, on PostgreSQL; the same through the ReportWriter thread; and the time
//   of "all laser scans of the team in a 60 s window" on a table of 1,000,000 scans.
// Targets on SQLite, one core: ≥ 50,000 odometry rows/s, ≥ 10,000 scans/s.
#include "store/batch_inserter.h"
#include "store/catalog.h"
#include "store/report_queries.h"
#include "store/report_writer.h"
#include "store/schema.h"

#include <QCoreApplication>
#include <QTemporaryDir>

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

using namespace cairn;

namespace {

constexpr int kRobots = 5;

// A migrated database with a session and a team of robots, kept for the whole run.
struct BenchDatabase {
  StoreSettings settings;
  std::unique_ptr<StoreConnection> connection;
  qint64 session = 0;
  qint64 robots[kRobots] = {};
  QString error;

  explicit BenchDatabase(StoreSettings s) : settings(std::move(s)), connection(std::make_unique<StoreConnection>(settings)) {
    error = Schema::openAndMigrate(*connection);
    if (!error.isEmpty()) return;
    Catalog catalog(*connection);
    session = catalog.createSession(QStringLiteral("bench"), QStringLiteral("bench"), 0).id;
    for (int r = 0; r < kRobots; ++r) {
      RobotRecord record;
      record.name = QStringLiteral("bench robot %1").arg(r + 1);
      robots[r] = catalog.ensureRobot(record).id;
    }
  }
};

QTemporaryDir &tempDir() {
  static QTemporaryDir dir;
  return dir;
}

BenchDatabase &sqliteDb() {
  static BenchDatabase db(StoreSettings::sqliteFile(tempDir().filePath(QStringLiteral("ingest.db"))));
  return db;
}

BenchDatabase *postgresDb() {
  static std::unique_ptr<BenchDatabase> db = []() -> std::unique_ptr<BenchDatabase> {
    const QString url = qEnvironmentVariable("CAIRN_BENCH_PG_URL");
    if (url.isEmpty()) return nullptr;
    auto settings = StoreSettings::fromUri(url);
    if (!settings) return nullptr;
    return std::make_unique<BenchDatabase>(*settings);
  }();
  return db.get();
}

ReportBatch odometryBatch(const BenchDatabase &db, int rows, double t0) {
  ReportBatch b;
  b.odometry.reserve(static_cast<std::size_t>(rows));
  for (int i = 0; i < rows; ++i) {
    OdometryRow r;
    r.stamp = {db.session, db.robots[i % kRobots], 0, t0 + i * 0.01};
    r.x = 0.001 * i;
    r.y = -0.002 * i;
    r.theta = std::fmod(0.0001 * i, 3.0);
    r.v = 0.3;
    r.w = -0.1;
    r.deviceTimeS = 0.01 * i;
    b.odometry.push_back(r);
  }
  return b;
}

ReportBatch laserBatch(const BenchDatabase &db, int scans, int beams, double t0, double dt) {
  ReportBatch b;
  b.laserScans.reserve(static_cast<std::size_t>(scans));
  for (int i = 0; i < scans; ++i) {
    LaserScanRow r;
    r.stamp = {db.session, db.robots[i % kRobots], 0, t0 + i * dt};
    r.angleMin = -M_PI / 2;
    r.angleStep = M_PI / (beams - 1);
    r.ranges.resize(static_cast<std::size_t>(beams));
    for (int k = 0; k < beams; ++k) r.ranges[static_cast<std::size_t>(k)] = 1.0f + 0.01f * static_cast<float>((i + k) % 400);
    b.laserScans.push_back(std::move(r));
  }
  return b;
}

void ingest(benchmark::State &state, BenchDatabase *db, bool laser) {
  if (!db) {
    state.SkipWithError("set CAIRN_BENCH_PG_URL=postgresql://USER@HOST:PORT/DATABASE to measure PostgreSQL");
    return;
  }
  if (!db->error.isEmpty()) {
    state.SkipWithError(db->error.toStdString().c_str());
    return;
  }
  const int rows = static_cast<int>(state.range(0));
  BatchInserter inserter(*db->connection);
  double t0 = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const ReportBatch batch = laser ? laserBatch(*db, rows, 361, t0, 0.02) : odometryBatch(*db, rows, t0);
    t0 += rows;
    state.ResumeTiming();
    if (QString error = inserter.write(batch); !error.isEmpty()) {
      state.SkipWithError(error.toStdString().c_str());
      return;
    }
  }
  state.SetItemsProcessed(state.iterations() * rows);
}

void BM_SqliteOdometryIngest(benchmark::State &state) { ingest(state, &sqliteDb(), false); }
void BM_SqliteLaserScanIngest(benchmark::State &state) { ingest(state, &sqliteDb(), true); }
void BM_PostgresOdometryIngest(benchmark::State &state) { ingest(state, postgresDb(), false); }
void BM_PostgresLaserScanIngest(benchmark::State &state) { ingest(state, postgresDb(), true); }
BENCHMARK(BM_SqliteOdometryIngest)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SqliteLaserScanIngest)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PostgresOdometryIngest)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PostgresLaserScanIngest)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();

// The whole path a live session takes: submit() from the caller, commit on the writer thread.
void BM_SqliteWriterThreadOdometry(benchmark::State &state) {
  BenchDatabase &db = sqliteDb();
  ReportWriter writer(db.settings);
  if (QString error = writer.start(); !error.isEmpty()) {
    state.SkipWithError(error.toStdString().c_str());
    return;
  }
  const int rows = 100000;
  for (auto _ : state) {
    for (int i = 0; i < rows; i += 100) writer.submit(odometryBatch(db, 100, i));
    if (!writer.flush(60000)) state.SkipWithError("writer did not finish");
  }
  state.SetItemsProcessed(state.iterations() * rows);
  state.counters["refused_rows"] = static_cast<double>(writer.statistics().rejectedRows);
}
BENCHMARK(BM_SqliteWriterThreadOdometry)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// 1,000,000 scans of 32 beams (5 robots at 10 Hz for 20,000 s): the row count drives the
// index lookup; 361 beams would make a 1.5 GB file for the same query plan.
void BM_SqliteTeamLaserWindowQuery(benchmark::State &state) {
  static BenchDatabase db(StoreSettings::sqliteFile(tempDir().filePath(QStringLiteral("million.db"))));
  static const QString built = [] {
    if (!db.error.isEmpty()) return db.error;
    BatchInserter inserter(*db.connection);
    for (int chunk = 0; chunk < 100; ++chunk)
      if (QString e = inserter.write(laserBatch(db, 10000, 32, chunk * 10000 * 0.02, 0.02)); !e.isEmpty()) return e;
    return QString();
  }();
  if (!built.isEmpty()) {
    state.SkipWithError(built.toStdString().c_str());
    return;
  }
  ReportQueries queries(*db.connection);
  std::vector<LaserScanRow> scans;
  double from = 1000;
  for (auto _ : state) {
    ReportFilter window;
    window.sessionId = db.session;
    window.fromS = from;
    window.toS = from + 60;
    from = std::fmod(from + 977, 19000);
    if (QString e = queries.laserScans(window, &scans); !e.isEmpty()) state.SkipWithError(e.toStdString().c_str());
    benchmark::DoNotOptimize(scans.data());
  }
  state.counters["scans_returned"] = static_cast<double>(scans.size());
}
BENCHMARK(BM_SqliteTeamLaserWindowQuery)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char **argv) {
  QCoreApplication app(argc, argv);  // Qt Sql drivers need an application object
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
