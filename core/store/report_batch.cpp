#include "store/report_batch.h"

#include <iterator>

namespace cairn {

namespace {
template <typename T>
void moveAppend(std::vector<T> &to, std::vector<T> &from) {
  if (to.empty()) {
    to.swap(from);
  } else {
    to.insert(to.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
  }
  from.clear();
}
}  // namespace

std::size_t ReportBatch::rowCount() const {
  return rawPackets.size() + odometry.size() + encoders.size() + laserScans.size() + ultrasonic.size() + infrared.size() +
         bumpers.size() + compass.size() + imu.size() + gps.size() + battery.size() + pointClouds.size() + rangeBearing.size() +
         estimatedPoses.size() + referencePoses.size() + sensorRows.size() + mapSnapshots.size() + operatorActions.size();
}

void ReportBatch::append(ReportBatch &&o) {
  moveAppend(rawPackets, o.rawPackets);
  moveAppend(odometry, o.odometry);
  moveAppend(encoders, o.encoders);
  moveAppend(laserScans, o.laserScans);
  moveAppend(ultrasonic, o.ultrasonic);
  moveAppend(infrared, o.infrared);
  moveAppend(bumpers, o.bumpers);
  moveAppend(compass, o.compass);
  moveAppend(imu, o.imu);
  moveAppend(gps, o.gps);
  moveAppend(battery, o.battery);
  moveAppend(pointClouds, o.pointClouds);
  moveAppend(rangeBearing, o.rangeBearing);
  moveAppend(estimatedPoses, o.estimatedPoses);
  moveAppend(referencePoses, o.referencePoses);
  moveAppend(sensorRows, o.sensorRows);
  moveAppend(mapSnapshots, o.mapSnapshots);
  moveAppend(operatorActions, o.operatorActions);
}

}  // namespace cairn
