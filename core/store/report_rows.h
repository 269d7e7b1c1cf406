#pragma once
// One struct per report table (schema.cpp), in SI units: metres, radians, seconds.
// A value not measured is NaN and is stored as NULL.

#include <QByteArray>
#include <QString>

#include <cstdint>
#include <limits>
#include <vector>

namespace cairn {

constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

/// What every report row carries: session, robot, sensor and time (SPEC §5).
struct ReportStamp {
  qint64 sessionId = 0;
  qint64 robotId = 0;
  qint64 sensorId = 0;  ///< 0: no sensor row (stored as NULL)
  double timeS = 0;     ///< seconds since the Unix epoch

  bool operator==(const ReportStamp &) const = default;
};

struct OdometryRow {
  ReportStamp stamp;
  double x = kNotMeasured, y = kNotMeasured, theta = kNotMeasured;  ///< dead-reckoned pose
  double v = kNotMeasured, w = kNotMeasured;                        ///< m/s, rad/s
  double deviceTimeS = kNotMeasured;                                ///< the robot's own clock
};

struct EncoderRow {
  ReportStamp stamp;
  qint64 leftTicks = 0, rightTicks = 0;
};

struct LaserScanRow {
  ReportStamp stamp;
  double angleMin = 0, angleStep = 0;  ///< radians, robot frame
  std::vector<float> ranges;           ///< metres; NaN: no return or a lost fragment
  double maxRange = kNotMeasured;
  bool complete = true;
};

struct UltrasonicRow {
  ReportStamp stamp;
  std::vector<float> echoUs;  ///< round-trip echo times as sent, 0 = no echo
  std::vector<float> ranges;  ///< metres, from the echo and the speed of sound; NaN = no echo
  double speedOfSound = 343.0;
};

struct InfraredRow {
  ReportStamp stamp;
  std::vector<float> ranges;
};

struct BumperRow {
  ReportStamp stamp;
  int sensorCount = 0;
  qint64 pressedMask = 0;  ///< bit i set while bumper i is pressed
};

struct CompassRow {
  ReportStamp stamp;
  double headingDeg = 0;
  double mx = kNotMeasured, my = kNotMeasured, mz = kNotMeasured, field = kNotMeasured;  ///< µT
  bool accepted = true;
};

struct ImuRow {
  ReportStamp stamp;
  double deviceTimeS = kNotMeasured;
  double ax = 0, ay = 0, az = 0;  ///< m/s²
  double gx = 0, gy = 0, gz = 0;  ///< rad/s
};

struct GpsRow {
  ReportStamp stamp;
  double latitudeDeg = 0, longitudeDeg = 0, altitudeM = kNotMeasured;
  int fix = 0;
  int satellites = 0;
};

struct BatteryRow {
  ReportStamp stamp;
  double voltage = 0, current = kNotMeasured, chargePercent = kNotMeasured;
};

struct PointCloudRow {
  ReportStamp stamp;
  std::vector<float> xyz;  ///< x0 y0 z0 x1 y1 z1 …, sensor frame, metres
};

struct RangeBearingRow {
  ReportStamp stamp;
  qint64 barcode = 0;
  qint64 subject = 0;  ///< 0: the barcode names no known subject (stored as NULL)
  double rangeM = 0, bearingRad = 0;
};

/// An estimated or a reference (ground-truth) pose; reference rows never carry covariance.
struct PoseRow {
  ReportStamp stamp;
  double x = 0, y = 0, theta = 0;
  std::vector<float> covariance;  ///< 3×3 row-major (x, y, θ), empty when unknown
  QString source;                 ///< who produced it: "ekf", "mrclam_groundtruth", "carmen_flaser"
};

/// One row of map_snapshots: the team's map (robot 0, stored as NULL) or one robot's at a
/// time. The contents of features_json and cells depend on map_kind; the format of the
/// kinds the runtime records is defined in runtime/map_snapshot_format.h (README.md).
struct MapSnapshotRow {
  qint64 sessionId = 0;
  qint64 robotId = 0;  ///< 0: the team's map (NULL)
  double timeS = 0;    ///< seconds since the Unix epoch
  QString kind;        ///< map_kind: "features", "occupancy_grid", …
  qint64 featureCount = 0;
  QString featuresJson;
  QByteArray cells;  ///< empty: NULL (a kind without cells)
};

/// One row of operator_actions: a hazardous command an operator confirmed (issue 21).
struct OperatorActionRow {
  qint64 sessionId = 0;
  qint64 robotId = 0;  ///< the robots row of the robot it was for
  double timeS = 0;    ///< seconds since the Unix epoch
  QString operatorName;
  QString command;  ///< the packet's name ("UpdateCommunicationSettings", "Mode", …)
  QString hazard;   ///< what the console warned of, in its words
  QString outcome;  ///< "sent", or why it was not sent
};

/// The raw packet log: every frame as it crossed a link.
struct RawPacketRow {
  qint64 sessionId = 0;
  QString link;
  double timeS = 0;
  bool outgoing = false;  ///< false: a report from a robot; true: a command to it
  int robotNetworkId = 0;
  int packetType = 0;
  QByteArray frame;  ///< header to checksum
};

}  // namespace cairn
