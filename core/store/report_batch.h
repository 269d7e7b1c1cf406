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
  void clear() { *this = ReportBatch{}; }
};

}  // namespace cairn
