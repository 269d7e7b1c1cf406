#pragma once
// Range-bearing landmark sightings out of a RangeBearingData report. Two layouts carry it
// with the same field names: mrclam-robot's camera sends one sighting a packet (barcode,
// subject, range, bearing as single values), cairn-robot's range_bearing module sends a
// count and counted arrays of those names (an RFID reader's tags in view). One reader
// serves both, so the recorder, the coordinator and the SLAM see them alike.

#include "protocol/payload_codec.h"

#include <string>
#include <vector>

namespace cairn {

struct RangeBearingReading {
  int barcode = 0;       ///< tag or barcode read
  int subject = 0;       ///< landmark (or robot) the barcode names, 0 = unknown
  double range = 0.0;    ///< metres
  double bearing = 0.0;  ///< radians, robot frame, counter-clockwise
};

/// The packet name both layouts give the report ("RangeBearingData").
inline constexpr const char *kRangeBearingPacket = "RangeBearingData";

/// Every sighting of a decoded RangeBearingData payload. Empty with *error set when the
/// arrays disagree in length or range/bearing is missing; an empty report (count 0) is
/// no error. A layout without "subject" reads as subject = barcode.
std::vector<RangeBearingReading> rangeBearingReadings(const DecodedPayload &payload, std::string *error = nullptr);

}  // namespace cairn
