#include "store/csv_exporter.h"

#include "store/float_blob.h"
#include "store/schema.h"
#include "store/sensor_tables.h"

#include <QLocale>
#include <QSqlError>
#include <QSqlQuery>
#include <QSqlRecord>
#include <QVariant>

namespace cairn {

namespace {

QByteArray csvField(const QString &text) {
  if (!text.contains(QLatin1Char(',')) && !text.contains(QLatin1Char('"')) && !text.contains(QLatin1Char('\n')) &&
      !text.contains(QLatin1Char('\r')))
    return text.toUtf8();
  QString quoted = text;
  quoted.replace(QLatin1String("\""), QLatin1String("\"\""));
  return '"' + quoted.toUtf8() + '"';
}

}  // namespace

QString CsvExporter::exportTable(StoreConnection &connection, const QString &table, QIODevice &out, qint64 *rows) {
  if (rows) *rows = 0;
  if (!Schema::tables().contains(table))
    return QStringLiteral("'%1' is not a table of the Cairn schema; tables: %2")
        .arg(table, Schema::tables().join(QStringLiteral(", ")));
  QSqlQuery q(connection.database());
  q.setForwardOnly(true);
  const QString order = table == QLatin1String("module_settings")  ? QStringLiteral("robot_id, module")
                        : table == QLatin1String("schema_version") ? QStringLiteral("version")
                                                                   : QStringLiteral("id");
  // A report table lists its columns as its description does (sensor_tables.h); the others all of theirs.
  const SensorTable *described = sensor_tables::find(table);
  const QString columns = described ? described->selectColumns().join(QStringLiteral(", ")) : QStringLiteral("*");
  if (!q.exec(QStringLiteral("SELECT %1 FROM %2 ORDER BY %3").arg(columns, table, order)))
    return QStringLiteral("cannot read %1: %2").arg(table, q.lastError().text());
  const QSqlRecord record = q.record();
  QByteArray line;
  for (int c = 0; c < record.count(); ++c) line += (c ? "," : "") + csvField(record.fieldName(c));
  if (out.write(line + '\n') < 0) return QStringLiteral("cannot write the CSV file: %1").arg(out.errorString());
  qint64 count = 0;
  while (q.next()) {
    line.clear();
    for (int c = 0; c < record.count(); ++c) {
      if (c) line += ',';
      const QVariant v = q.value(c);
      if (v.isNull()) continue;
      if (v.typeId() == QMetaType::QByteArray) {
        line += described && described->isFloatArray(record.fieldName(c)) ? floatBlobToText(v.toByteArray()).toUtf8()
                                                                          : v.toByteArray().toHex();
      } else if (v.typeId() == QMetaType::Double) {
        line += QByteArray::number(v.toDouble(), 'g', QLocale::FloatingPointShortest);
      } else {
        line += csvField(v.toString());
      }
    }
    if (out.write(line + '\n') < 0) return QStringLiteral("cannot write the CSV file: %1").arg(out.errorString());
    ++count;
  }
  if (rows) *rows = count;
  return {};
}

}  // namespace cairn
