// Team database throughput (issues 3 and 17). Prints rows/s (items_per_second), each the
// median of 5 repetitions with mean, stddev and cv beside it, for:
//   odometry rows and 361-beam laser scans written in batched transactions, on SQLite
//   (WAL, synchronous=NORMAL) and on PostgreSQL — a throwaway server the benchmark starts
//   itself as the tests do (tests/core/store/postgres_fixture.sh, fsync off), or the one
//   CAIRN_BENCH_PG_URL=postgresql://USER@HOST:PORT/DB names;
//   three coordinators writing into one PostgreSQL database at once (each its own
//   session tagged with its name, connection and writer thread): the aggregate rate, and
//   every row counted back per coordinator (lost_rows must be 0);
//   the SQLite path through the ReportWriter thread; and the time of "all laser scans of
//   the team in a 60 s window" on a table of 1,000,000 scans.
// Targets: SQLite ≥ 50,000 odometry rows/s, ≥ 10,000 scans/s; PostgreSQL ≥ 100,000 rows/s,
// ≥ 20,000 scans/s (issue 17).
#include "core/store/coordinator_team.h"
#include "store/batch_inserter.h"
#include "store/report_queries.h"
#include "store/report_writer.h"
#include "store/schema.h"

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

using namespace cairn;
using test::CoordinatorTeam;

namespace {

constexpr int kRobots = 5;
constexpr int kRepetitions = 5;

// A migrated database with a session and a team of robots, kept for the whole run.
struct BenchDatabase {
  std::unique_ptr<StoreConnection> connection;
  CoordinatorTeam team;
  QString error;

  explicit BenchDatabase(const StoreSettings &s) {
    error = test::makeCoordinatorTeam(s, QStringLiteral("bench"), kRobots, &team);
    if (!error.isEmpty()) return;
    connection = std::make_unique<StoreConnection>(team.settings);
    error = connection->open();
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

// The PostgreSQL server: CAIRN_BENCH_PG_URL's, else one started here on a spare port and
// stopped at the end (stopPostgres). Empty `url` with the reason in `error` when none.
struct PostgresServer {
  QString url, error;
  QString fixtureDir;  ///< non-empty: started here
};

const QString kFixture = QStringLiteral(CAIRN_SOURCE_DIR "/tests/core/store/postgres_fixture.sh");

PostgresServer &postgres() {
  static PostgresServer server = [] {
    PostgresServer s;
    s.url = qEnvironmentVariable("CAIRN_BENCH_PG_URL");
    if (!s.url.isEmpty()) return s;
    s.fixtureDir = tempDir().filePath(QStringLiteral("postgres"));
    // The server runs as the postgres user (as root), who must reach its folder in ours.
    QFile::setPermissions(tempDir().path(), QFile::permissions(tempDir().path()) | QFile::ExeGroup | QFile::ExeOther);
    QProcess start;
    start.start(QStringLiteral("sh"), {kFixture, QStringLiteral("start"), s.fixtureDir});
    start.waitForFinished(60000);
    QFile reason(QDir(s.fixtureDir).filePath(QStringLiteral("skip_reason")));
    QFile port(QDir(s.fixtureDir).filePath(QStringLiteral("port")));
    if (reason.open(QIODevice::ReadOnly) || !port.open(QIODevice::ReadOnly)) {
      s.error = QStringLiteral("no PostgreSQL server: %1").arg(QString::fromUtf8(reason.readAll() + start.readAll()).trimmed());
      return s;
    }
    StoreSettings admin;
    admin.engine = StoreEngine::Postgres;
    admin.port = QString::fromUtf8(port.readAll()).trimmed().toInt();
    admin.database = QStringLiteral("postgres");
    StoreConnection c(admin);
    s.error = c.open();
    if (s.error.isEmpty()) s.error = c.exec(QStringLiteral("CREATE DATABASE cairn_bench"));
    if (s.error.isEmpty()) s.url = QStringLiteral("postgresql://postgres@127.0.0.1:%1/cairn_bench").arg(admin.port);
    return s;
  }();
  return server;
}

void stopPostgres() {
  if (postgres().fixtureDir.isEmpty()) return;
  QProcess::execute(QStringLiteral("sh"), {kFixture, QStringLiteral("stop"), postgres().fixtureDir});
}

std::optional<StoreSettings> postgresSettings(QString *error) {
  if (postgres().url.isEmpty()) {
    *error = postgres().error;
    return std::nullopt;
  }
  return StoreSettings::fromUri(postgres().url, error);
}

BenchDatabase *postgresDb() {
  static std::unique_ptr<BenchDatabase> db = []() -> std::unique_ptr<BenchDatabase> {
    QString error;
    const auto settings = postgresSettings(&error);
    return settings ? std::make_unique<BenchDatabase>(*settings) : nullptr;
  }();
  return db.get();
}

void ingest(benchmark::State &state, BenchDatabase *db, bool laser) {
  if (!db) {
    state.SkipWithError(postgres().error.toStdString().c_str());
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
    const ReportBatch batch = laser ? test::teamLaserScans(db->team, rows, 361, t0) : test::teamOdometry(db->team, rows, t0);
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
// Median of kRepetitions with the spread (stddev, cv) beside it.
void repeated(benchmark::internal::Benchmark *b) {
  b->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
}
BENCHMARK(BM_SqliteOdometryIngest)->Arg(10000)->Apply(repeated);
BENCHMARK(BM_SqliteLaserScanIngest)->Arg(1000)->Apply(repeated);
BENCHMARK(BM_PostgresOdometryIngest)->Arg(10000)->Apply(repeated);
BENCHMARK(BM_PostgresLaserScanIngest)->Arg(1000)->Apply(repeated);

// Three coordinators at once into one PostgreSQL database (issue 17): each submits its
// rows to its own ReportWriter in batches of `chunk`, as a live session does; the time
// runs from the first submit until all three writers have committed everything. Then
// every row is counted back by the coordinator its session names.
void threeCoordinators(benchmark::State &state, bool laser) {
  constexpr int kCoordinators = 3;
  static std::vector<CoordinatorTeam> teams;
  static QString made = [] {
    QString error;
    const auto settings = postgresSettings(&error);
    if (!settings) return error;
    teams.resize(kCoordinators);
    for (int c = 0; c < kCoordinators; ++c)
      if (error = test::makeCoordinatorTeam(*settings, QStringLiteral("coordinator %1").arg(c + 1), 2, &teams[c]);
          !error.isEmpty())
        return error;
    return QString();
  }();
  if (!made.isEmpty()) {
    state.SkipWithError(made.toStdString().c_str());
    return;
  }
  const int rows = static_cast<int>(state.range(0));  // per coordinator and iteration
  const int chunk = laser ? 50 : 500;
  const QString table = laser ? QStringLiteral("laser_scans") : QStringLiteral("odometry");
  StoreConnection counter(teams[0].settings);
  std::map<QString, qint64> before, after;
  if (QString e = counter.open(); !e.isEmpty() || !(e = test::rowsByCoordinator(counter, table, &before)).isEmpty()) {
    state.SkipWithError(e.toStdString().c_str());
    return;
  }
  double t0 = 0;
  for (auto _ : state) {
    std::vector<std::vector<ReportBatch>> batches(kCoordinators);
    std::vector<std::unique_ptr<ReportWriter>> writers;
    for (int c = 0; c < kCoordinators; ++c) {
      for (int first = 0; first < rows; first += chunk)
        batches[c].push_back(laser ? test::teamLaserScans(teams[c], chunk, 361, t0 + first * 0.02)
                                   : test::teamOdometry(teams[c], chunk, t0 + first * 0.01));
      writers.push_back(std::make_unique<ReportWriter>(teams[c].settings));
      if (QString e = writers.back()->start(); !e.isEmpty()) state.SkipWithError(e.toStdString().c_str());
    }
    t0 += rows;
    QElapsedTimer clock;
    clock.start();
    for (std::size_t b = 0; b < batches[0].size(); ++b)
      for (int c = 0; c < kCoordinators; ++c) writers[c]->submit(std::move(batches[c][b]));
    for (auto &w : writers)
      if (!w->flush(120000)) state.SkipWithError("a writer did not finish");
    state.SetIterationTime(static_cast<double>(clock.nsecsElapsed()) / 1e9);
    for (auto &w : writers) {
      const WriterStatistics s = w->stop();
      if (s.rejectedRows || s.lostRows) state.SkipWithError("a writer refused or lost rows");
    }
  }
  if (QString e = test::rowsByCoordinator(counter, table, &after); !e.isEmpty()) state.SkipWithError(e.toStdString().c_str());
  qint64 lost = 0;
  for (const CoordinatorTeam &team : teams) {
    const qint64 arrived = after[team.name] - before[team.name];
    lost += static_cast<qint64>(state.iterations()) * rows - arrived;
    state.counters[(team.name + QStringLiteral(" rows")).toStdString()] = static_cast<double>(arrived);
  }
  state.counters["lost_rows"] = static_cast<double>(lost);
  if (lost != 0) state.SkipWithError("rows were lost: see lost_rows");
  state.SetItemsProcessed(state.iterations() * rows * kCoordinators);
}
void BM_PostgresThreeCoordinatorsOdometry(benchmark::State &state) { threeCoordinators(state, false); }
void BM_PostgresThreeCoordinatorsLaserScans(benchmark::State &state) { threeCoordinators(state, true); }
void threeAtOnce(benchmark::internal::Benchmark *b) {
  b->Unit(benchmark::kMillisecond)->UseManualTime()->Repetitions(kRepetitions)->ReportAggregatesOnly(true)->Iterations(2);
}
BENCHMARK(BM_PostgresThreeCoordinatorsOdometry)->Arg(60000)->Apply(threeAtOnce);
BENCHMARK(BM_PostgresThreeCoordinatorsLaserScans)->Arg(3000)->Apply(threeAtOnce);

// The whole path a live session takes: submit() from the caller, commit on the writer thread.
void BM_SqliteWriterThreadOdometry(benchmark::State &state) {
  BenchDatabase &db = sqliteDb();
  ReportWriter writer(db.team.settings);
  if (QString error = writer.start(); !error.isEmpty()) {
    state.SkipWithError(error.toStdString().c_str());
    return;
  }
  const int rows = 100000;
  for (auto _ : state) {
    for (int i = 0; i < rows; i += 100) writer.submit(test::teamOdometry(db.team, 100, i));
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
      if (QString e = inserter.write(test::teamLaserScans(db.team, 10000, 32, chunk * 10000 * 0.02)); !e.isEmpty()) return e;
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
    window.sessionId = db.team.session;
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
  stopPostgres();
  return 0;
}
