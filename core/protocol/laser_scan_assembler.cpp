#include "protocol/laser_scan_assembler.h"

#include <cmath>
#include <numbers>

namespace cairn {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr std::size_t kMaxRanges = 4096;
}  // namespace

LaserScan LaserScanAssembler::finish(Pending &p) {
  LaserScan scan = std::move(p.scan);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i)
    if (i >= p.rangeFilled.size() || !p.rangeFilled[i]) scan.complete = false;
  for (bool got : p.received)
    if (!got) scan.complete = false;
  if (scan.complete)
    ++stats_.scansComplete;
  else
    ++stats_.scansPartial;
  return scan;
}

std::vector<LaserScan> LaserScanAssembler::add(uint8_t robot, const DecodedPayload &f, double stampS, double arrivalS) {
  std::vector<LaserScan> done;
  ++stats_.fragments;
  const FieldValue *rangeField = f.find("range");
  if (!f.ok() || !rangeField) {
    ++stats_.scansInconsistent;
    return done;
  }
  const auto scanId = static_cast<uint16_t>(f.value("scan_id"));
  const auto index = static_cast<std::size_t>(f.value("fragment"));
  const auto count = static_cast<std::size_t>(f.value("fragment_count"));
  const auto first = static_cast<std::size_t>(f.value("first_index"));
  const double angleMin = f.value("angle_min") * kDegToRad;
  const double angleStep = f.value("angle_step") * kDegToRad;
  const auto &ranges = rangeField->values;
  if (count == 0 || index >= count || first + ranges.size() > kMaxRanges) {
    ++stats_.scansInconsistent;
    return done;
  }

  auto it = pending_.find(robot);
  if (it != pending_.end() && it->second.scan.scanId != scanId) {
    done.push_back(finish(it->second));  // a newer scan started: the old one lost a fragment
    pending_.erase(it);
    it = pending_.end();
  }
  if (it == pending_.end()) {
    Pending p;
    p.scan.robot = robot;
    p.scan.scanId = scanId;
    p.scan.angleMin = angleMin;
    p.scan.angleStep = angleStep;
    p.scan.receivedAt = stampS;
    p.scan.deviceTime = f.deviceTime();
    p.arrivalS = arrivalS;
    p.fragmentCount = static_cast<uint8_t>(count);
    p.received.assign(count, false);
    it = pending_.emplace(robot, std::move(p)).first;
  }
  Pending &p = it->second;
  const bool contradicts = p.fragmentCount != count || std::abs(p.scan.angleMin - angleMin) > 1e-9 ||
                           std::abs(p.scan.angleStep - angleStep) > 1e-9 || !sameDeviceTime(p.scan.deviceTime, f.deviceTime());
  if (contradicts) {
    ++stats_.scansInconsistent;
    pending_.erase(it);
    return done;
  }
  if (p.received[index]) {
    ++stats_.duplicates;
    return done;
  }
  if (p.scan.ranges.size() < first + ranges.size()) {
    p.scan.ranges.resize(first + ranges.size(), std::nan(""));
    p.rangeFilled.resize(first + ranges.size(), false);
  }
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    if (p.rangeFilled[first + i]) {  // overlapping fragments: the sender is confused
      ++stats_.scansInconsistent;
      pending_.erase(it);
      return done;
    }
    p.rangeFilled[first + i] = true;
    p.scan.ranges[first + i] = ranges[i] > 0 ? ranges[i] : std::nan("");  // 0 = no return
  }
  p.received[index] = true;
  bool all = true;
  for (bool got : p.received) all = all && got;
  if (all) {
    done.push_back(finish(p));
    pending_.erase(it);
  }
  return done;
}

std::vector<LaserScan> LaserScanAssembler::expire(double arrivalS) {
  std::vector<LaserScan> done;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (arrivalS - it->second.arrivalS > timeout_) {
      done.push_back(finish(it->second));
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
  return done;
}

}  // namespace cairn
