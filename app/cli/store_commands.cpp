#include "cli/store_commands.h"

#include "store/carmen_importer.h"
#include "store/csv_exporter.h"
#include "store/mrclam_importer.h"
#include "store/schema.h"
#include "store/store_check.h"
#include "store/store_connection.h"

#include <QElapsedTimer>
#include <QFile>
#include <QTextStream>

#include <optional>

namespace cairn::cli {

namespace {

QTextStream &out() {
  static QTextStream s(stdout);
  return s;
}
QTextStream &err() {
  static QTextStream s(stderr);
  return s;
}

int usageError(const QString &message, const char *synopsis) {
  err() << "cairn: " << message << "\nusage: " << synopsis << Qt::endl;
  return 2;
}

// Takes "--name VALUE" out of args; nullopt when absent, sets *missing when VALUE is.
std::optional<QString> takeOption(QStringList &args, const QString &name, bool *missing) {
  const qsizetype i = args.indexOf(name);
  if (i < 0) return std::nullopt;
  if (i + 1 >= args.size()) {
    *missing = true;
    return std::nullopt;
  }
  const QString value = args.at(i + 1);
  args.remove(i, 2);
  return value;
}

std::optional<StoreSettings> parseDatabase(const QString &uri, bool readOnly) {
  QString error;
  auto settings = StoreSettings::fromUri(uri, &error);
  if (!settings) {
    err() << "cairn: " << error << Qt::endl;
    return std::nullopt;
  }
  settings->readOnly = readOnly;
  return settings;
}

constexpr const char *kImportSynopsis =
    "cairn import mrclam DIR --db DB [--session NAME]\n       cairn import carmen FILE.log[.gz] --db DB [--session NAME]";
constexpr const char *kExportSynopsis = "cairn export DB --table NAME --csv FILE|-";
constexpr const char *kDbSynopsis = "cairn db check DB";

}  // namespace

int runImportCommand(const QStringList &argsIn) {
  QStringList args = argsIn;
  if (args.contains(QStringLiteral("--help"))) {
    out() << "usage: " << kImportSynopsis << "\n"
          << "Imports a dataset as one session: MRCLAM (odometry, range-bearing by barcode, ground truth as reference\n"
          << "poses, landmarks, barcodes) or a CARMEN log (FLASER scans and poses, ODOM). All or nothing.\n";
    return 0;
  }
  bool missing = false;
  const auto db = takeOption(args, QStringLiteral("--db"), &missing);
  const auto session = takeOption(args, QStringLiteral("--session"), &missing);
  if (missing) return usageError(QStringLiteral("an option is missing its value"), kImportSynopsis);
  if (!db) return usageError(QStringLiteral("import needs --db DB"), kImportSynopsis);
  if (args.size() != 2) return usageError(QStringLiteral("import needs a format and a source"), kImportSynopsis);
  const QString format = args.at(0), source = args.at(1);
  if (format != QLatin1String("mrclam") && format != QLatin1String("carmen"))
    return usageError(QStringLiteral("unknown import format '%1' (mrclam, carmen)").arg(format), kImportSynopsis);
  const auto settings = parseDatabase(*db, false);
  if (!settings) return 2;
  StoreConnection connection(*settings);
  if (QString error = Schema::openAndMigrate(connection); !error.isEmpty()) {
    err() << "cairn: " << error << Qt::endl;
    return 1;
  }
  QElapsedTimer clock;
  clock.start();
  const ImportSummary summary = format == QLatin1String("mrclam")
                                    ? MrclamImporter(connection).run(source, session.value_or(QString()))
                                    : CarmenImporter(connection).run(source, session.value_or(QString()));
  if (!summary.ok()) {
    err() << "cairn: import failed, nothing was stored: " << summary.error << Qt::endl;
    return 1;
  }
  out() << "imported " << source << " into " << settings->describe() << " in " << clock.elapsed() / 1000.0 << " s\n"
        << summary.toText() << Qt::flush;
  return 0;
}

int runExportCommand(const QStringList &argsIn) {
  QStringList args = argsIn;
  if (args.contains(QStringLiteral("--help"))) {
    out() << "usage: " << kExportSynopsis << "\n"
          << "Writes one table as CSV; float32 arrays as space-separated values, raw frames as hex.\n";
    return 0;
  }
  bool missing = false;
  const auto table = takeOption(args, QStringLiteral("--table"), &missing);
  const auto csv = takeOption(args, QStringLiteral("--csv"), &missing);
  if (missing || !table || !csv || args.size() != 1)
    return usageError(QStringLiteral("export needs DB, --table NAME and --csv FILE"), kExportSynopsis);
  const auto settings = parseDatabase(args.at(0), true);
  if (!settings) return 2;
  StoreConnection connection(*settings);
  if (QString error = connection.open(); !error.isEmpty()) {
    err() << "cairn: " << error << Qt::endl;
    return 1;
  }
  if (QString error = Schema::inspect(connection, nullptr); !error.isEmpty()) {
    err() << "cairn: " << error << Qt::endl;
    return 1;
  }
  QFile file;
  const bool toStdout = *csv == QLatin1String("-");
  if (toStdout ? !file.open(stdout, QIODevice::WriteOnly) : (file.setFileName(*csv), !file.open(QIODevice::WriteOnly | QIODevice::Truncate))) {
    err() << "cairn: cannot write " << *csv << ": " << file.errorString() << Qt::endl;
    return 1;
  }
  qint64 rows = 0;
  if (QString error = CsvExporter::exportTable(connection, *table, file, &rows); !error.isEmpty()) {
    err() << "cairn: " << error << Qt::endl;
    return 1;
  }
  file.close();
  if (!toStdout) out() << "exported " << rows << " rows of " << *table << " to " << *csv << Qt::endl;
  return 0;
}

int runDbCommand(const QStringList &args) {
  if (args.contains(QStringLiteral("--help"))) {
    out() << "usage: " << kDbSynopsis << "\n"
          << "Prints the schema version, the integrity check and the rows per table; exit 1 when something is wrong.\n"
          << "DB: FILE, sqlite:FILE or postgresql://USER@HOST:PORT/DB. SQLite: PRAGMA integrity_check and foreign_key_check;\n"
          << "PostgreSQL: every foreign key of the schema present and validated, orphan rows, invalid indexes.\n";
    return 0;
  }
  if (args.size() != 2 || args.at(0) != QLatin1String("check"))
    return usageError(QStringLiteral("expected 'db check DB'"), kDbSynopsis);
  const auto settings = parseDatabase(args.at(1), true);
  if (!settings) return 2;
  StoreConnection connection(*settings);
  if (QString error = connection.open(); !error.isEmpty()) {
    err() << "cairn: " << error << Qt::endl;
    return 1;
  }
  const StoreCheckReport report = StoreCheck::run(connection);
  out() << settings->describe() << "\n" << report.toText() << Qt::flush;
  if (!report.error.isEmpty()) err() << "cairn: " << report.error << Qt::endl;
  return report.ok() ? 0 : 1;
}

}  // namespace cairn::cli
