#include "cli/store_commands.h"

#include "cli/option_parser.h"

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

const CommandSpec &importSpec() {
  static const CommandSpec spec{
      "import",
      "mrclam DIR --db DB [--session NAME] | carmen FILE.log[.gz] --db DB [--session NAME]",
      "Imports a dataset as one session: MRCLAM (odometry, range-bearing by barcode, ground truth as reference\n"
      "poses, landmarks, barcodes) or a CARMEN log (FLASER scans and poses, ODOM). All or nothing.",
      {{"db", "DB", "the team database: FILE, sqlite:FILE or postgresql://USER@HOST:PORT/DB"},
       {"session", "NAME", "the session's name (default: the dataset's)"}},
      {{"FORMAT", "mrclam or carmen"}, {"SOURCE", "the MRCLAM folder or the CARMEN log"}}};
  return spec;
}

const CommandSpec &exportSpec() {
  static const CommandSpec spec{
      "export",
      "DB --table NAME --csv FILE|-",
      "Writes one table as CSV; float32 arrays as space-separated values, raw frames as hex.",
      {{"table", "NAME", "the table (cairn db check DB lists them)"}, {"csv", "FILE", "where to write; - for standard output"}},
      {{"DB", "the team database"}}};
  return spec;
}

const CommandSpec &dbSpec() {
  static const CommandSpec spec{
      "db",
      "check DB",
      "Prints the schema version, the integrity check and the rows per table; exit 1 when something is wrong.\n"
      "DB: FILE, sqlite:FILE or postgresql://USER@HOST:PORT/DB. SQLite: PRAGMA integrity_check and foreign_key_check;\n"
      "PostgreSQL: every foreign key of the schema present and validated, orphan rows, invalid indexes.",
      {},
      {{"check", "the check to run (the only one: check)"}, {"DB", "the team database"}}};
  return spec;
}

}  // namespace

int runImportCommand(const QStringList &args) {
  OptionParser parser(importSpec());
  if (const auto code = parser.parse(args)) return *code;
  if (!parser.isSet("db")) return parser.usageError(QStringLiteral("import needs --db DB"));
  if (parser.positionals().size() != 2) return parser.usageError(QStringLiteral("import needs a format and a source"));
  const QString format = parser.positionals().at(0), source = parser.positionals().at(1);
  if (format != QLatin1String("mrclam") && format != QLatin1String("carmen"))
    return parser.usageError(QStringLiteral("unknown import format '%1' (mrclam, carmen)").arg(format));
  const std::optional<QString> session = parser.isSet("session") ? std::optional(parser.value("session")) : std::nullopt;
  const auto settings = parseDatabase(parser.value("db"), false);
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
  for (const QString &warning : summary.warnings) err() << "cairn: warning: " << warning << Qt::endl;
  out() << "imported " << source << " into " << settings->describe() << " in " << clock.elapsed() / 1000.0 << " s\n"
        << summary.toText() << Qt::flush;
  return 0;
}

int runExportCommand(const QStringList &args) {
  OptionParser parser(exportSpec());
  if (const auto code = parser.parse(args)) return *code;
  if (!parser.isSet("table") || !parser.isSet("csv") || parser.positionals().size() != 1)
    return parser.usageError(QStringLiteral("export needs DB, --table NAME and --csv FILE"));
  const std::optional<QString> table = parser.value("table"), csv = parser.value("csv");
  const auto settings = parseDatabase(parser.positionals().at(0), true);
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
  if (toStdout ? !file.open(stdout, QIODevice::WriteOnly)
               : (file.setFileName(*csv), !file.open(QIODevice::WriteOnly | QIODevice::Truncate))) {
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
  OptionParser parser(dbSpec());
  if (const auto code = parser.parse(args)) return *code;
  if (parser.positionals().size() != 2 || parser.positionals().at(0) != QLatin1String("check"))
    return parser.usageError(QStringLiteral("expected 'db check DB'"));
  const auto settings = parseDatabase(parser.positionals().at(1), true);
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
