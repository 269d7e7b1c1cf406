#include "protocol/range_bearing_report.h"

namespace cairn {

std::vector<RangeBearingReading> rangeBearingReadings(const DecodedPayload &payload, std::string *error) {
  auto fail = [error](std::string why) {
    if (error) *error = std::move(why);
    return std::vector<RangeBearingReading>{};
  };
  const FieldValue *barcode = payload.find("barcode");
  const FieldValue *subject = payload.find("subject");
  const FieldValue *range = payload.find("range");
  const FieldValue *bearing = payload.find("bearing");
  if (!range || !bearing) return fail("a RangeBearingData report needs range and bearing fields");
  const std::size_t n = range->values.size();
  if (bearing->values.size() != n || (barcode && barcode->values.size() != n) || (subject && subject->values.size() != n))
    return fail("RangeBearingData: barcode, subject, range and bearing differ in length");
  if (error) error->clear();
  std::vector<RangeBearingReading> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    RangeBearingReading r;
    r.barcode = barcode ? static_cast<int>(barcode->values[i]) : 0;
    r.subject = subject ? static_cast<int>(subject->values[i]) : r.barcode;
    r.range = range->values[i];
    r.bearing = bearing->values[i];
    out.push_back(r);
  }
  return out;
}

}  // namespace cairn
