// Arbitrary bytes as dataset files through MrclamImporter and CarmenImporter. An import
// either stores a session whose row counts are consistent, or fails with a message naming
// a file and stores nothing at all (the sessions table is as before).
#include "fuzz/dataset_import_fuzz.h"

#include "store/carmen_importer.h"
#include "store/mrclam_importer.h"
#include "store/schema.h"

#include <QDir>
#include <QFile>
#include <QSqlQuery>
#include <QTemporaryDir>

#include <cstdlib>
#include <string_view>

using namespace cairn;

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

// Files written per input go here; one folder per process.
const QTemporaryDir &scratch() {
  static QTemporaryDir dir;
  check(dir.isValid());
  return dir;
}

void writeFile(const QString &path, std::string_view bytes) {
  QFile f(path);
  check(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
  check(f.write(bytes.data(), static_cast<qint64>(bytes.size())) == static_cast<qint64>(bytes.size()));
}

// In memory: a file's fsyncs would make each input cost milliseconds. Started afresh every
// 500 stored sessions, so the database does not grow with the run. Never destroyed at exit:
// Qt Sql's own statics may be gone by then.
StoreConnection &database() {
  static StoreConnection *connection = nullptr;
  static int sessions = 0;
  if (!connection || ++sessions > 500) {
    delete connection;
    connection = new StoreConnection(StoreSettings::sqliteFile(QStringLiteral(":memory:")));
    check(Schema::openAndMigrate(*connection).isEmpty());
    sessions = 0;
  }
  return *connection;
}

qint64 sessionCount(StoreConnection &c) {
  QSqlQuery q(c.database());
  check(q.exec(QStringLiteral("SELECT COUNT(*) FROM sessions")) && q.next());
  return q.value(0).toLongLong();
}

void checkOutcome(StoreConnection &c, const ImportSummary &s, qint64 sessionsBefore, const QString &named) {
  if (!s.ok()) {
    check(s.error.contains(named));
    check(sessionCount(c) == sessionsBefore);  // all or nothing
    return;
  }
  check(s.sessionId > 0 && sessionCount(c) == sessionsBefore + 1);
  for (auto it = s.rows.cbegin(); it != s.rows.cend(); ++it) check(it.value() >= 0);
}

}  // namespace

int cairnFuzzMrclamImport(const uint8_t *data, size_t size) {
  static const char *const kFiles[] = {"Barcodes.dat", "Landmark_Groundtruth.dat", "Robot1_Odometry.dat",
                                       "Robot1_Measurement.dat", "Robot1_Groundtruth.dat"};
  const QString dir = scratch().filePath(QStringLiteral("mrclam"));
  QDir().mkpath(dir);
  std::string_view rest(reinterpret_cast<const char *>(data), size);
  constexpr std::string_view kSplit = "\n====\n";
  for (const char *name : kFiles) {
    const std::size_t split = rest.find(kSplit);
    writeFile(dir + QLatin1Char('/') + QLatin1String(name), rest.substr(0, split));
    rest = split == std::string_view::npos ? std::string_view() : rest.substr(split + kSplit.size());
  }
  StoreConnection &c = database();
  const qint64 before = sessionCount(c);
  static int run = 0;
  const ImportSummary s = MrclamImporter(c).run(dir, QStringLiteral("fuzz %1").arg(++run));
  checkOutcome(c, s, before, QStringLiteral(".dat"));
  if (s.ok()) {
    // One robot: every odometry and range-bearing line is also one raw packet.
    check(s.rows.value(QStringLiteral("raw_packets")) ==
          s.rows.value(QStringLiteral("odometry")) + s.rows.value(QStringLiteral("range_bearing")));
  }
  return 0;
}

int cairnFuzzCarmenImport(const uint8_t *data, size_t size) {
  const QString path = scratch().filePath(QStringLiteral("fuzz.log"));
  writeFile(path, std::string_view(reinterpret_cast<const char *>(data), size));
  StoreConnection &c = database();
  const qint64 before = sessionCount(c);
  static int run = 0;
  const ImportSummary s = CarmenImporter(c).run(path, QStringLiteral("fuzz %1").arg(++run));
  checkOutcome(c, s, before, path);
  if (s.ok()) {
    check(!s.rows.isEmpty());  // a log without ODOM or FLASER is refused
    check(s.rows.value(QStringLiteral("laser_scans")) == s.rows.value(QStringLiteral("estimated_poses")));
  }
  return 0;
}
