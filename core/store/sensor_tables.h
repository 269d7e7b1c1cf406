#pragma once
// What a report table is, written once (SPEC §5: one table per sensor type). For each
// table: its name, the sensor type its rows are tagged with, the migration that created
// it, which decoded report fills it, and its columns — SQL type, unit, and the report
// field each column is taken from. Everything else follows from this list: the schema's
// CREATE TABLE statements on both engines (schema.cpp), the inserter's statements
// (batch_inserter.cpp), the recorder's report → row mapping (rowsFromReport), the CSV
// export's column list and array columns (csv_exporter.cpp).
//
// Every report table starts with id, session_id, robot_id, sensor_id, time_s (the stamp,
// report_rows.h); the columns listed here follow. Arrays are blobs of little-endian
// float32 (float_blob.h). A report no table takes is kept in generic_reports: its packet
// name and type and its decoded fields as JSON text ({"field": value or [values], …}).
//
// A table's columns are its schema: adding or changing one needs a new migration
// (ALTER TABLE) in schema.cpp and a new entry here with that migration's version.

#include "store/report_rows.h"

#include "protocol/payload_codec.h"

#include <QAnyStringView>
#include <QString>
#include <QStringList>
#include <QVariant>

#include <vector>

namespace cairn {

/// The SQL type of a column: the same names on SQLite and PostgreSQL, {blob} per dialect.
enum class ColumnType {
  Real,        ///< DOUBLE PRECISION; NaN is stored as NULL
  Integer,     ///< BIGINT
  SmallInt,    ///< SMALLINT: flags (0/1) and small enumerations
  Text,        ///< TEXT
  FloatArray,  ///< {blob}: little-endian float32, 4 bytes a value, no header (float_blob.h)
};

/// Where the recorder takes a column's value from in a decoded report.
enum class ColumnSource {
  Field,        ///< the first value of report field `field` (scaled by the layout)
  FieldFlag,    ///< 1 when report field `field` is non-zero, else 0
  FieldArray,   ///< every value of report field `field`, as a FloatArray
  ArrayLength,  ///< how many values report field `field` holds
  Derived,      ///< computed from other fields or the recorder's settings (see `note`)
  None,         ///< not filled from reports (importers, SLAM, an assembler)
};

struct ReportContext {
  double speedOfSound = 343.0;  ///< m/s, ultrasonic echo time → range (SPEC §3)
};

struct SensorColumn {
  const char *name;
  ColumnType type;
  bool notNull = false;
  const char *defaultSql = nullptr;  ///< SQL DEFAULT, nullptr for none
  const char *unit = "";             ///< SI unit ("m", "rad", "s", "m/s", …), "" for counts and flags
  ColumnSource source = ColumnSource::None;
  const char *field = nullptr;  ///< the report field (Field, FieldFlag, FieldArray, ArrayLength)
  const char *note = nullptr;   ///< for people: what a Derived or None column holds
  /// Derived columns: the value from the report and the recorder's settings.
  QVariant (*derive)(const DecodedPayload &payload, const ReportContext &context) = nullptr;
};

/// Who fills a table.
enum class TableFill {
  Report,     ///< one decoded report (packet `packet`) gives one row (range_bearing: one per sighting)
  Assembled,  ///< fragments of packet `packet`, reassembled by the coordinator, give one row
  Computed,   ///< importers and SLAM only (estimated and reference poses)
  Generic,    ///< generic_reports: every report no other table takes
};

struct SensorTable {
  const char *name;
  const char *sensorType;  ///< sensors.sensor_type of the rows the recorder writes, nullptr: no sensor row
  int sinceVersion;        ///< the schema migration that creates it
  TableFill fill;
  const char *packet;  ///< the decoded report that fills it (Report, Assembled), else nullptr
  std::vector<SensorColumn> columns;
  const char *description;
  /// Tables whose report gives other than one row (range_bearing: one per sighting): the
  /// rows' values in column order. nullptr: one row, column by column.
  std::vector<QVariantList> (*rowsOf)(const DecodedPayload &payload) = nullptr;

  int columnIndex(const char *column) const;  ///< -1 when there is none
  /// CREATE TABLE and its three indexes, with {pk}/{blob} placeholders (StoreConnection::dialect).
  QStringList createStatements() const;
  /// INSERT of one row: the stamp columns, then `columns`, as positional placeholders.
  QString insertSql() const;
  /// The columns a SELECT lists, stamp first: "id, session_id, robot_id, sensor_id, time_s, …".
  QStringList selectColumns() const;
  bool isFloatArray(const QString &column) const;
};

/// A report row of any table: the stamp and one value per column of `table`, in order
/// (a null QVariant for NULL). The recorder's rows and the generic table's are these.
struct SensorRow {
  const SensorTable *table = nullptr;
  ReportStamp stamp;
  QVariantList values;
};

namespace sensor_tables {

/// Every report table in creation order (by migration: generic_reports, of migration 5, before vision_heading, of 10).
const std::vector<SensorTable> &all();
/// nullptr when `name` is no report table.
const SensorTable *find(QAnyStringView name);
const SensorTable &generic();
/// Report tables (not generic_reports), in creation order.
QStringList reportTableNames();
/// The tables created by migration `version`, in order.
std::vector<const SensorTable *> createdBy(int version);

/// The first table filled by reports of this packet name (Report or Assembled), else nullptr.
const SensorTable *tableOfPacket(std::string_view packetName);
/// The rows a decoded report gives, stamp left empty: one per Report table of that packet
/// whose NOT NULL fields are all present (a DeadReckoningData without tick counts fills
/// odometry, not encoders). Empty when no table takes it (then: genericRow).
std::vector<SensorRow> rowsFromReport(std::string_view packetName, const DecodedPayload &payload,
                                      const ReportContext &context = {});
/// The generic_reports row of a report no table took.
SensorRow genericRow(std::string_view packetName, int packetType, const DecodedPayload &payload);
/// {"field": value or [values], …} in the layout's field order.
QString fieldsJson(const DecodedPayload &payload);

}  // namespace sensor_tables

}  // namespace cairn
