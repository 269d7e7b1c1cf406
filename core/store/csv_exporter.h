#pragma once
// `cairn export DB --table NAME --csv FILE`: one table as CSV (RFC 4180 quoting), a
// header of column names, NULL as an empty field. A report table's columns and which of
// them are float32 array blobs come from its description (sensor_tables.h): arrays become
// their values separated by spaces; other blobs (raw frames) become lowercase hex.
// generic_reports exports like any table: fields_json is one (quoted) JSON text field.

#include "store/store_connection.h"

#include <QIODevice>
#include <QString>

namespace cairn {

class CsvExporter {
 public:
  /// Writes the whole table ordered by its first column; returns an error message.
  static QString exportTable(StoreConnection &connection, const QString &table, QIODevice &out, qint64 *rows = nullptr);
};

}  // namespace cairn
