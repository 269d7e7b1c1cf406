#include "team/depth_cloud_assembler.h"

#include <algorithm>

namespace cairn {

namespace {
constexpr std::size_t kMaxPoints = 65535;  // first_index is a u16
}  // namespace

bool DepthCloudAssembler::isFragment(const DecodedPayload &p) {
  return p.find("cloud_id") && p.find("fragment_count") && p.find("first_index") && p.find("point.x") && p.find("point.y") &&
         p.find("point.z");
}

std::vector<DepthCloud> DepthCloudAssembler::add(uint8_t robot, const DecodedPayload &f, double stampS, double arrivalS) {
  std::vector<DepthCloud> done;
  ++stats_.fragments;
  const FieldValue *xs = f.find("point.x");
  const FieldValue *ys = f.find("point.y");
  const FieldValue *zs = f.find("point.z");
  if (!f.ok() || !xs || !ys || !zs || xs->values.size() != ys->values.size() || xs->values.size() != zs->values.size()) {
    ++stats_.cloudsInconsistent;
    return done;
  }
  const auto cloudId = static_cast<uint16_t>(f.value("cloud_id"));
  const auto index = static_cast<std::size_t>(f.value("fragment"));
  const auto count = static_cast<std::size_t>(f.value("fragment_count"));
  const auto first = static_cast<std::size_t>(f.value("first_index"));
  const std::size_t n = xs->values.size();
  if (count == 0 || index >= count || first + n > kMaxPoints) {
    ++stats_.cloudsInconsistent;
    return done;
  }

  auto it = pending_.find(robot);
  if (it != pending_.end() && it->second.cloud.cloudId != cloudId) {
    ++stats_.cloudsDropped;  // a newer cloud started: the old one lost a fragment
    pending_.erase(it);
    it = pending_.end();
  }
  if (it == pending_.end()) {
    Pending p;
    p.cloud.robot = robot;
    p.cloud.cloudId = cloudId;
    p.cloud.receivedAt = stampS;
    p.cloud.deviceTime = f.deviceTime();
    p.arrivalS = arrivalS;
    p.fragmentCount = static_cast<uint8_t>(count);
    p.received.assign(count, false);
    it = pending_.emplace(robot, std::move(p)).first;
  }
  Pending &p = it->second;
  if (p.fragmentCount != count || !sameDeviceTime(p.cloud.deviceTime, f.deviceTime())) {
    ++stats_.cloudsInconsistent;
    pending_.erase(it);
    return done;
  }
  if (p.received[index]) {
    ++stats_.duplicates;
    return done;
  }
  if (p.filled.size() < first + n) {
    p.filled.resize(first + n, false);
    p.cloud.xyz.resize(3 * (first + n), 0.0f);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (p.filled[first + i]) {  // overlapping fragments: the sender is confused
      ++stats_.cloudsInconsistent;
      pending_.erase(it);
      return done;
    }
    p.filled[first + i] = true;
    p.cloud.xyz[3 * (first + i)] = static_cast<float>(xs->values[i]);
    p.cloud.xyz[3 * (first + i) + 1] = static_cast<float>(ys->values[i]);
    p.cloud.xyz[3 * (first + i) + 2] = static_cast<float>(zs->values[i]);
  }
  p.received[index] = true;
  if (std::all_of(p.received.begin(), p.received.end(), [](bool b) { return b; })) {
    // Every fragment is in; a gap in the indices would still be a malformed cloud.
    if (std::all_of(p.filled.begin(), p.filled.end(), [](bool b) { return b; })) {
      ++stats_.cloudsComplete;
      done.push_back(std::move(p.cloud));
    } else {
      ++stats_.cloudsInconsistent;
    }
    pending_.erase(it);
  }
  return done;
}

void DepthCloudAssembler::expire(double arrivalS) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (arrivalS - it->second.arrivalS > timeout_) {
      ++stats_.cloudsDropped;
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace cairn
