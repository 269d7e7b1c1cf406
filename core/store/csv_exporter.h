#pragma once
// `cairn export DB --table NAME --csv FILE`: one table as CSV (RFC 4180 quoting), a
// header of column names, NULL as an empty field. Float32 array blobs (ranges, echo_us,
// points, covariance) become their values separated by spaces; other blobs (raw frames)
// become lowercase hex.

#include "store_connection.h"

#include <QIODevice>
#include <QString>

namespace cairn {

class CsvExporter {
 public:
  /// Writes the whole table ordered by its first column; returns an error message.
  static QString exportTable(StoreConnection &connection, const QString &table, QIODevice &out, qint64 *rows = nullptr);
};

}  // namespace cairn
