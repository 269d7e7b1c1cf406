#pragma once
// Rows waiting to be written together in one transaction, grouped by table: the typed
// rows of report_rows.h (importers, SLAM, tests) and rows of any table by its
// description (the recorder's, sensor_tables.h).

#include "store/report_rows.h"
#include "store/sensor_tables.h"

#include <cstddef>
#include <vector>

namespace cairn {

struct ReportBatch {
  std::vector<RawPacketRow> rawPackets;
  std::vector<OdometryRow> odometry;
  std::vector<EncoderRow> encoders;
  std::vector<LaserScanRow> laserScans;
  std::vector<UltrasonicRow> ultrasonic;
  std::vector<InfraredRow> infrared;
  std::vector<BumperRow> bumpers;
  std::vector<CompassRow> compass;
  std::vector<ImuRow> imu;
  std::vector<GpsRow> gps;
  std::vector<BatteryRow> battery;
  std::vector<PointCloudRow> pointClouds;
  std::vector<RangeBearingRow> rangeBearing;
  std::vector<PoseRow> estimatedPoses;
  std::vector<PoseRow> referencePoses;
  std::vector<SensorRow> sensorRows;  ///< any report table, generic_reports included
  std::vector<MapSnapshotRow> mapSnapshots;
  std::vector<OperatorActionRow> operatorActions;

  std::size_t rowCount() const;
  bool empty() const { return rowCount() == 0; }
  /// Moves every row of `other` to the end of this batch; `other` is left empty.
  void append(ReportBatch &&other);
  /// Moves the last `rows` rows (of the tables in member order, the last table first) into
  /// a batch of their own: a writer halves a batch with this to find the rows a database
  /// refuses.
  ReportBatch takeBack(std::size_t rows);
  void clear() { *this = ReportBatch{}; }

  /// Calls `f(a.table, b.table)` for every table's rows of two batches (const or not), in member order: the
  /// one list of the tables (rowCount, append and takeBack use it).
  template <typename A, typename B, typename F>
  static void forEachTable(A &a, B &b, F &&f) {
    f(a.rawPackets, b.rawPackets);
    f(a.odometry, b.odometry);
    f(a.encoders, b.encoders);
    f(a.laserScans, b.laserScans);
    f(a.ultrasonic, b.ultrasonic);
    f(a.infrared, b.infrared);
    f(a.bumpers, b.bumpers);
    f(a.compass, b.compass);
    f(a.imu, b.imu);
    f(a.gps, b.gps);
    f(a.battery, b.battery);
    f(a.pointClouds, b.pointClouds);
    f(a.rangeBearing, b.rangeBearing);
    f(a.estimatedPoses, b.estimatedPoses);
    f(a.referencePoses, b.referencePoses);
    f(a.sensorRows, b.sensorRows);
    f(a.mapSnapshots, b.mapSnapshots);
    f(a.operatorActions, b.operatorActions);
  }
};

}  // namespace cairn
