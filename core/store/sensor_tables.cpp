#include "store/sensor_tables.h"

#include "store/float_blob.h"

#include "protocol/range_bearing_report.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cmath>

namespace cairn {

namespace {

using T = ColumnType;
using S = ColumnSource;
constexpr bool kNotNull = true, kNullable = false;

SensorColumn col(const char *name, ColumnType type, bool notNull, const char *unit, ColumnSource source,
                 const char *field = nullptr, const char *defaultSql = nullptr, const char *note = nullptr) {
  SensorColumn c{name, type, notNull, defaultSql, unit, source, field, note};
  return c;
}

SensorColumn derived(const char *name, ColumnType type, const char *unit, const char *note,
                     QVariant (*derive)(const DecodedPayload &, const ReportContext &)) {
  SensorColumn c = col(name, type, kNotNull, unit, S::Derived, nullptr, nullptr, note);
  c.derive = derive;
  return c;
}

QVariant nullOf(ColumnType type) {
  switch (type) {
    case T::Real: return QVariant(QMetaType(QMetaType::Double));
    case T::Integer:
    case T::SmallInt: return QVariant(QMetaType(QMetaType::LongLong));
    case T::Text: return QVariant(QMetaType(QMetaType::QString));
    case T::FloatArray: return QVariant(QMetaType(QMetaType::QByteArray));
  }
  return {};
}

std::vector<float> floatsOf(const FieldValue &f) {
  std::vector<float> out;
  out.reserve(f.values.size());
  for (double v : f.values) out.push_back(static_cast<float>(v));
  return out;
}

// Round trip: half the echo time at the speed of sound; an echo of 0 means none (NaN).
QVariant ultrasonicRanges(const DecodedPayload &d, const ReportContext &context) {
  std::vector<float> ranges;
  if (const FieldValue *echo = d.find("echo"))
    for (double e : echo->values)
      ranges.push_back(e > 0 ? static_cast<float>(e * 1e-6 * context.speedOfSound / 2) : std::nanf(""));
  return encodeFloatBlob(ranges);
}

QVariant speedOfSound(const DecodedPayload &, const ReportContext &context) { return context.speedOfSound; }

// One row per sighting: mrclam-robot sends one a packet, cairn-robot a counted list
// (range_bearing_report.h); a subject of 0 (unknown) is stored as NULL.
std::vector<QVariantList> rangeBearingRows(const DecodedPayload &d) {
  std::vector<QVariantList> rows;
  for (const RangeBearingReading &s : rangeBearingReadings(d))
    rows.push_back({qint64{s.barcode}, s.subject ? QVariant(qint64{s.subject}) : nullOf(T::Integer), s.range, s.bearing});
  return rows;
}

// Migration 2, motion: dead reckoning and wheel encoders.
void addMotionTables(std::vector<SensorTable> &t) {
  t.push_back({"odometry",
               "odometry",
               2,
               TableFill::Report,
               "DeadReckoningData",
               {col("x", T::Real, kNullable, "m", S::Field, "x"), col("y", T::Real, kNullable, "m", S::Field, "y"),
                col("theta", T::Real, kNullable, "rad", S::Field, "theta"), col("v", T::Real, kNullable, "m/s", S::Field, "v"),
                col("w", T::Real, kNullable, "rad/s", S::Field, "w"),
                col("device_time_s", T::Real, kNullable, "s", S::Field, "time", nullptr, "the robot's own clock")},
               "dead-reckoned pose and velocities"});
  t.push_back({"encoders",
               "encoders",
               2,
               TableFill::Report,
               "DeadReckoningData",
               {col("left_ticks", T::Integer, kNotNull, "", S::Field, "left_ticks"),
                col("right_ticks", T::Integer, kNotNull, "", S::Field, "right_ticks")},
               "wheel encoder counts, when the dead-reckoning report carries them"});
}

// Migration 2, ranges: laser, ultrasonic, infrared, bumpers.
void addRangeTables(std::vector<SensorTable> &t) {
  t.push_back({"laser_scans",
               "laser",
               2,
               TableFill::Assembled,
               "LaserData",
               {col("angle_min", T::Real, kNotNull, "rad", S::None, nullptr, nullptr, "robot frame"),
                col("angle_step", T::Real, kNotNull, "rad", S::None),
                col("range_count", T::Integer, kNotNull, "", S::None, nullptr, nullptr, "values in ranges"),
                col("ranges", T::FloatArray, kNotNull, "m", S::None, nullptr, nullptr, "NaN: no return or a lost fragment"),
                col("max_range", T::Real, kNullable, "m", S::None),
                col("complete", T::SmallInt, kNotNull, "", S::None, nullptr, "1", "0: a fragment was lost")},
               "whole scans, reassembled from LaserData fragments by the coordinator"});
  t.push_back({"ultrasonic",
               "ultrasonic",
               2,
               TableFill::Report,
               "UltrasonicData",
               {col("sensor_count", T::Integer, kNotNull, "", S::ArrayLength, "echo"),
                col("echo_us", T::FloatArray, kNotNull, "us", S::FieldArray, "echo", nullptr,
                    "round-trip echo times as sent, 0: no echo"),
                derived("ranges", T::FloatArray, "m", "echo × speed of sound / 2; NaN: no echo", ultrasonicRanges),
                derived("speed_of_sound", T::Real, "m/s", "the coordinator's setting (SPEC §3)", speedOfSound)},
               "echo times and the ranges the coordinator made of them"});
  t.push_back({"infrared",
               "infrared",
               2,
               TableFill::Report,
               "InfraredData",
               {col("sensor_count", T::Integer, kNotNull, "", S::ArrayLength, "range"),
                col("ranges", T::FloatArray, kNotNull, "m", S::FieldArray, "range")},
               "infrared ranges"});
  t.push_back({"bumpers",
               "bumpers",
               2,
               TableFill::Report,
               "BumpersData",
               {col("sensor_count", T::Integer, kNotNull, "", S::Field, "count"),
                col("pressed_mask", T::Integer, kNotNull, "", S::Field, "pressed", nullptr, "bit i: bumper i pressed")},
               "bumper states"});
}

// Migration 2, heading, inertial, position and power: compass, IMU, GPS, battery.
void addHeadingAndStateTables(std::vector<SensorTable> &t) {
  t.push_back({"compass",
               "compass",
               2,
               TableFill::Report,
               "CompassData",
               {col("heading_deg", T::Real, kNotNull, "deg", S::Field, "heading"),
                col("mx", T::Real, kNullable, "uT", S::Field, "mx"), col("my", T::Real, kNullable, "uT", S::Field, "my"),
                col("mz", T::Real, kNullable, "uT", S::Field, "mz"), col("field", T::Real, kNullable, "uT", S::Field, "field"),
                col("accepted", T::SmallInt, kNotNull, "", S::FieldFlag, "accepted", "1",
                    "the field passed the acceptance threshold (SPEC §8)")},
               "compass heading and magnetic field"});
  t.push_back({"imu",
               "imu",
               2,
               TableFill::Report,
               "ImuData",
               {col("device_time_s", T::Real, kNullable, "s", S::Field, "time"),
                col("ax", T::Real, kNotNull, "m/s2", S::Field, "ax"), col("ay", T::Real, kNotNull, "m/s2", S::Field, "ay"),
                col("az", T::Real, kNotNull, "m/s2", S::Field, "az"), col("gx", T::Real, kNotNull, "rad/s", S::Field, "gx"),
                col("gy", T::Real, kNotNull, "rad/s", S::Field, "gy"), col("gz", T::Real, kNotNull, "rad/s", S::Field, "gz")},
               "accelerations and turn rates"});
  t.push_back({"gps",
               "gps",
               2,
               TableFill::Report,
               "GpsData",
               {col("latitude_deg", T::Real, kNotNull, "deg", S::Field, "lat"),
                col("longitude_deg", T::Real, kNotNull, "deg", S::Field, "lon"),
                col("altitude_m", T::Real, kNullable, "m", S::Field, "alt"),
                col("fix", T::SmallInt, kNotNull, "", S::Field, "fix", nullptr, "0 none, 1 2D, 2 3D"),
                col("satellites", T::Integer, kNotNull, "", S::Field, "satellites")},
               "GPS fixes"});
  t.push_back(
      {"battery",
       "battery",
       2,
       TableFill::Report,
       "BatteryData",
       {col("voltage", T::Real, kNotNull, "V", S::Field, "voltage"), col("current", T::Real, kNullable, "A", S::Field, "current"),
        col("charge_percent", T::Real, kNullable, "%", S::Field, "charge")},
       "battery state"});
}

// Migration 2, depth clouds and landmark sightings.
void addCloudAndLandmarkTables(std::vector<SensorTable> &t) {
  t.push_back({"point_clouds",
               "depth_camera",
               2,
               TableFill::Assembled,
               "DepthCameraData",
               {col("point_count", T::Integer, kNotNull, "", S::None),
                col("points", T::FloatArray, kNotNull, "m", S::None, nullptr, nullptr, "x0 y0 z0 x1 y1 z1 …, sensor frame")},
               "depth clouds, reassembled from DepthCameraData fragments by the coordinator"});
  SensorTable rangeBearing{
      "range_bearing",
      "range_bearing",
      2,
      TableFill::Report,
      kRangeBearingPacket,
      {col("barcode", T::Integer, kNotNull, "", S::Field, "barcode"),
       col("subject", T::Integer, kNullable, "", S::Field, "subject", nullptr, "NULL: the barcode names no known subject"),
       col("range_m", T::Real, kNotNull, "m", S::Field, "range"),
       col("bearing_rad", T::Real, kNotNull, "rad", S::Field, "bearing", nullptr, "robot frame, counter-clockwise")},
      "landmark sightings, one row per sighting"};
  rangeBearing.rowsOf = rangeBearingRows;
  t.push_back(rangeBearing);
}

// Migrations 3 and 5: poses (SLAM's estimates, the datasets' ground truth) and what no table takes.
void addPoseAndGenericTables(std::vector<SensorTable> &t) {
  // Migration 3: poses (SLAM's estimates, the datasets' ground truth).
  t.push_back({"estimated_poses",
               nullptr,
               3,
               TableFill::Computed,
               nullptr,
               {col("x", T::Real, kNotNull, "m", S::None), col("y", T::Real, kNotNull, "m", S::None),
                col("theta", T::Real, kNotNull, "rad", S::None),
                col("covariance", T::FloatArray, kNullable, "", S::None, nullptr, nullptr, "3×3 row-major (x, y, θ)"),
                col("source", T::Text, kNotNull, "", S::None, nullptr, nullptr, "who estimated it: ekf, …")},
               "estimated poses"});
  t.push_back({"reference_poses",
               nullptr,
               3,
               TableFill::Computed,
               nullptr,
               {col("x", T::Real, kNotNull, "m", S::None), col("y", T::Real, kNotNull, "m", S::None),
                col("theta", T::Real, kNotNull, "rad", S::None),
                col("source", T::Text, kNotNull, "", S::None, nullptr, nullptr, "mrclam_groundtruth, carmen_flaser, …")},
               "reference (ground-truth) poses"});
  // Migration 5: what no table above takes.
  t.push_back(
      {"generic_reports",
       nullptr,
       5,
       TableFill::Generic,
       nullptr,
       {col("packet_name", T::Text, kNotNull, "", S::None, nullptr, nullptr, "the layout's packet name"),
        col("packet_type", T::Integer, kNotNull, "", S::None),
        col("fields_json", T::Text, kNotNull, "", S::None, nullptr, nullptr, "{\"field\": value or [values], …}, scaled")},
       "every report no table above takes, with its decoded fields"});
}

// Migration 10, pose fusion (issue 16): the vision heading (firmware 1.3's module 17) and
// the filter's estimates.
void addPoseFusionTables(std::vector<SensorTable> &t) {
  t.push_back({"vision_heading",
               "vision_heading",
               10,
               TableFill::Report,
               "VisionHeadingData",
               {col("device_time_s", T::Real, kNullable, "s", S::Field, "time", nullptr,
                    "robot clock when the frame was taken (time_s is the report's arrival)"),
                col("heading_deg", T::Real, kNotNull, "deg", S::Field, "heading", nullptr, "clockwise from north"),
                col("latency_s", T::Real, kNullable, "s", S::Field, "latency", nullptr, "from the frame to its report")},
               "absolute headings from vision, stamped with their frame's time"});
  // The pose-fusion filter's estimates of the robot's sensor errors (core/fusion/fusion_state.h);
  // its pose goes to estimated_poses with source 'pose_fusion'.
  const std::vector<SensorColumn> errors{
      col("left_scale", T::Real, kNullable, "", S::None),
      col("left_scale_sigma", T::Real, kNullable, "", S::None, nullptr, nullptr, "its standard deviation"),
      col("right_scale", T::Real, kNullable, "", S::None),
      col("right_scale_sigma", T::Real, kNullable, "", S::None, nullptr, nullptr, "its standard deviation"),
      col("base_error", T::Real, kNullable, "", S::None),
      col("base_error_sigma", T::Real, kNullable, "", S::None, nullptr, nullptr, "its standard deviation"),
      col("gyro_scale", T::Real, kNullable, "", S::None),
      col("gyro_scale_sigma", T::Real, kNullable, "", S::None, nullptr, nullptr, "its standard deviation"),
      col("gyro_bias", T::Real, kNullable, "rad/s", S::None),
      col("gyro_bias_sigma", T::Real, kNullable, "rad/s", S::None, nullptr, nullptr, "its standard deviation"),
      col("accel_scale", T::Real, kNullable, "", S::None),
      col("accel_scale_sigma", T::Real, kNullable, "", S::None, nullptr, nullptr, "its standard deviation"),
      col("accel_bias", T::Real, kNullable, "m/s2", S::None),
      col("accel_bias_sigma", T::Real, kNullable, "m/s2", S::None, nullptr, nullptr, "its standard deviation"),
      col("compass_bias", T::Real, kNullable, "rad", S::None),
      col("compass_bias_sigma", T::Real, kNullable, "rad", S::None, nullptr, nullptr, "its standard deviation")};
  t.push_back({"pose_fusion", nullptr, 10, TableFill::Computed, nullptr, errors,
               "the pose-fusion filter's sensor-error estimates (true = reading corrected by them), each with its σ"});
}

std::vector<SensorTable> describe() {
  std::vector<SensorTable> t;
  // Migration 2: one report table per sensor type.
  addMotionTables(t);
  addRangeTables(t);
  addHeadingAndStateTables(t);
  addCloudAndLandmarkTables(t);
  addPoseAndGenericTables(t);
  addPoseFusionTables(t);
  return t;
}

const char *sqlType(ColumnType type) {
  switch (type) {
    case T::Real: return "DOUBLE PRECISION";
    case T::Integer: return "BIGINT";
    case T::SmallInt: return "SMALLINT";
    case T::Text: return "TEXT";
    case T::FloatArray: return "{blob}";
  }
  return "";
}

constexpr auto kStampColumns =
    "id {pk}, "
    "session_id BIGINT NOT NULL REFERENCES sessions(id), "
    "robot_id BIGINT NOT NULL REFERENCES robots(id), "
    "sensor_id BIGINT REFERENCES sensors(id), "
    "time_s DOUBLE PRECISION NOT NULL";  // seconds since the Unix epoch, console clock or dataset clock

// The value of one column from a report; false when a NOT NULL column has nothing to take.
bool columnValue(const SensorColumn &c, const DecodedPayload &d, const ReportContext &context, QVariant *out) {
  const FieldValue *f = c.field ? d.find(c.field) : nullptr;
  const bool present = f && !f->values.empty();
  switch (c.source) {
    case S::Derived: *out = c.derive ? c.derive(d, context) : nullOf(c.type); return true;
    case S::None: *out = nullOf(c.type); return !c.notNull;
    case S::ArrayLength:
      if (!f) break;
      *out = static_cast<qint64>(f->values.size());
      return true;
    case S::FieldArray:
      if (!f) break;
      *out = encodeFloatBlob(floatsOf(*f));
      return true;
    case S::FieldFlag:
      if (!present) break;
      *out = qint64{f->values.front() != 0 ? 1 : 0};
      return true;
    case S::Field:
      if (!present) break;
      if (c.type == T::Real)
        *out = std::isnan(f->values.front()) ? nullOf(T::Real) : QVariant(f->values.front());
      else if (c.type == T::Text)
        *out = QString::number(f->values.front());
      else
        *out = static_cast<qint64>(f->values.front());
      return true;
  }
  // Missing: the column's default, NULL, or (NOT NULL without default) no row at all.
  if (c.defaultSql) {
    *out = QString::fromLatin1(c.defaultSql).toLongLong();
    return true;
  }
  *out = nullOf(c.type);
  return !c.notNull;
}

}  // namespace

int SensorTable::columnIndex(const char *column) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (qstrcmp(columns[i].name, column) == 0) return static_cast<int>(i);
  return -1;
}

QStringList SensorTable::createStatements() const {
  QStringList defs;
  for (const SensorColumn &c : columns) {
    QString def = QStringLiteral("%1 %2").arg(QLatin1String(c.name), QLatin1String(sqlType(c.type)));
    if (c.notNull) def += QLatin1String(" NOT NULL");
    if (c.defaultSql) def += QLatin1String(" DEFAULT ") + QLatin1String(c.defaultSql);
    defs << def;
  }
  const QString n = QLatin1String(name);
  // The indexes its queries use: the team in a time window, one robot over time, one session over time.
  return {QStringLiteral("CREATE TABLE %1 (%2, %3)").arg(n, QLatin1String(kStampColumns), defs.join(QStringLiteral(", "))),
          QStringLiteral("CREATE INDEX idx_%1_time ON %1 (time_s)").arg(n),
          QStringLiteral("CREATE INDEX idx_%1_robot_time ON %1 (robot_id, time_s)").arg(n),
          QStringLiteral("CREATE INDEX idx_%1_session_time ON %1 (session_id, time_s)").arg(n)};
}

QString SensorTable::insertSql() const {
  QStringList names{QStringLiteral("session_id"), QStringLiteral("robot_id"), QStringLiteral("sensor_id"),
                    QStringLiteral("time_s")};
  for (const SensorColumn &c : columns) names << QLatin1String(c.name);
  QStringList marks;
  for (qsizetype i = 0; i < names.size(); ++i) marks << QStringLiteral("?");
  return QStringLiteral("INSERT INTO %1 (%2) VALUES (%3)")
      .arg(QLatin1String(name), names.join(QStringLiteral(", ")), marks.join(QStringLiteral(", ")));
}

QStringList SensorTable::selectColumns() const {
  QStringList names{QStringLiteral("id"), QStringLiteral("session_id"), QStringLiteral("robot_id"), QStringLiteral("sensor_id"),
                    QStringLiteral("time_s")};
  for (const SensorColumn &c : columns) names << QLatin1String(c.name);
  return names;
}

bool SensorTable::isFloatArray(const QString &column) const {
  for (const SensorColumn &c : columns)
    if (c.type == T::FloatArray && column == QLatin1String(c.name)) return true;
  return false;
}

namespace sensor_tables {

const std::vector<SensorTable> &all() {
  static const std::vector<SensorTable> tables = describe();
  return tables;
}

const SensorTable *find(QAnyStringView name) {
  for (const SensorTable &t : all())
    if (QAnyStringView::compare(name, QLatin1String(t.name)) == 0) return &t;
  return nullptr;
}

const SensorTable &generic() {
  static const SensorTable *t = find(QLatin1String("generic_reports"));
  return *t;
}

QStringList reportTableNames() {
  QStringList names;
  for (const SensorTable &t : all())
    if (t.fill != TableFill::Generic) names << QLatin1String(t.name);
  return names;
}

std::vector<const SensorTable *> createdBy(int version) {
  std::vector<const SensorTable *> out;
  for (const SensorTable &t : all())
    if (t.sinceVersion == version) out.push_back(&t);
  return out;
}

const SensorTable *tableOfPacket(std::string_view packetName) {
  for (const SensorTable &t : all())
    if (t.packet && packetName == t.packet) return &t;
  return nullptr;
}

std::vector<SensorRow> rowsFromReport(std::string_view packetName, const DecodedPayload &payload, const ReportContext &context) {
  std::vector<SensorRow> rows;
  for (const SensorTable &t : all()) {
    if (t.fill != TableFill::Report || !t.packet || packetName != t.packet) continue;
    if (t.rowsOf) {
      for (QVariantList &values : t.rowsOf(payload)) rows.push_back({&t, {}, std::move(values)});
      continue;
    }
    SensorRow row{&t, {}, {}};
    row.values.reserve(static_cast<qsizetype>(t.columns.size()));
    bool complete = true;
    for (const SensorColumn &c : t.columns) {
      QVariant v;
      complete = columnValue(c, payload, context, &v) && complete;
      row.values.push_back(std::move(v));
    }
    if (complete) rows.push_back(std::move(row));
  }
  return rows;
}

QString fieldsJson(const DecodedPayload &payload) {
  QJsonObject o;
  for (const FieldValue &f : payload.fields) {
    const QString key = QString::fromStdString(f.name);
    if (f.repeated || f.values.size() != 1) {
      QJsonArray values;
      for (double v : f.values) values.append(v);
      o.insert(key, values);
    } else {
      o.insert(key, f.values.front());
    }
  }
  return QString::fromUtf8(QJsonDocument(o).toJson(QJsonDocument::Compact));
}

SensorRow genericRow(std::string_view packetName, int packetType, const DecodedPayload &payload) {
  return {
      &generic(),
      {},
      {QString::fromUtf8(packetName.data(), static_cast<qsizetype>(packetName.size())), qint64{packetType}, fieldsJson(payload)}};
}

}  // namespace sensor_tables

}  // namespace cairn
