#include "center/map_transfer.h"

#include "protocol/payload_codec.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace cairn::center {

namespace {

using Snapshot = slam::SlamSnapshot;

template <class T>
void sortById(std::vector<T> &v) {
  std::sort(v.begin(), v.end(), [](const T &a, const T &b) { return a.id < b.id; });
}

void sortMap(Snapshot &map) {
  sortById(map.lines);
  sortById(map.points);
  sortById(map.planes);
}

/// Evenly spaced corners of a convex polygon: still convex, inside the original.
std::vector<Eigen::Vector3d> cutBoundary(const std::vector<Eigen::Vector3d> &corners) {
  if (corners.size() <= kMaxPlaneCorners) return corners;
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < kMaxPlaneCorners; ++i) out.push_back(corners[i * corners.size() / kMaxPlaneCorners]);
  return out;
}

/// One record through the codec and back: exactly what the receiver will hold.
std::optional<LocalMapFragment> roundTrip(const LocalMapFragment &single, std::string &error) {
  const EncodeResult encoded = encodeMessage(single, 1, kCenterId);
  if (!encoded.ok()) {
    error = encoded.error;
    return std::nullopt;
  }
  DecodeResult decoded = decodeMessage(encoded.packet);
  if (!decoded.ok()) {
    error = decoded.error;
    return std::nullopt;
  }
  return std::get<LocalMapFragment>(std::move(*decoded.message));
}

void applyRecords(Snapshot &map, const LocalMapFragment &f) {
  auto replace = [](auto &features, const auto &incoming) {
    for (const auto &feature : incoming) {
      auto it = std::find_if(features.begin(), features.end(), [&](const auto &x) { return x.id == feature.id; });
      if (it == features.end())
        features.push_back(feature);
      else
        *it = feature;
    }
  };
  for (const RemovedFeature &r : f.removed) {
    auto drop = [&](auto &features) { std::erase_if(features, [&](const auto &x) { return x.id == r.id; }); };
    if (r.kind == slam::FeatureKind::Line) drop(map.lines);
    if (r.kind == slam::FeatureKind::Point) drop(map.points);
    if (r.kind == slam::FeatureKind::Plane) drop(map.planes);
  }
  replace(map.lines, f.lines);
  replace(map.points, f.points);
  replace(map.planes, f.planes);
}

/// Greedy packing by bytes under the frame's payload limit; an empty delta is one empty fragment.
std::vector<LocalMapFragment> packFragments(uint32_t version, uint32_t base, const LocalMapFragment &records) {
  std::vector<LocalMapFragment> out(1);
  auto room = [&](std::size_t bytes) {
    if (fragmentPayloadBytes(out.back()) + bytes > frame::kMaxPayload) out.emplace_back();
  };
  for (const auto &r : records.removed) {
    room(removedRecordBytes());
    out.back().removed.push_back(r);
  }
  for (const auto &l : records.lines) {
    room(lineRecordBytes());
    out.back().lines.push_back(l);
  }
  for (const auto &p : records.points) {
    room(pointRecordBytes());
    out.back().points.push_back(p);
  }
  for (const auto &p : records.planes) {
    room(planeRecordBytes(p.boundary.size()));
    out.back().planes.push_back(p);
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].version = version;
    out[i].baseVersion = base;
    out[i].fragment = static_cast<uint16_t>(i);
    out[i].fragmentCount = static_cast<uint16_t>(out.size());
  }
  return out;
}

struct Tolerance {
  const MapTransferOptions &o;

  template <class M>
  bool covarianceChanged(const M &a, const M &b) const {
    const double scale = std::max(a.diagonal().cwiseAbs().maxCoeff(), b.diagonal().cwiseAbs().maxCoeff());
    return (a - b).cwiseAbs().maxCoeff() > o.covarianceTolerance * scale;
  }
  bool near(const Eigen::Vector2d &a, const Eigen::Vector2d &b) const { return (a - b).norm() <= o.positionTolerance; }
  bool nearAngle(double a, double b) const { return std::abs(std::remainder(a - b, 2 * std::numbers::pi)) <= o.angleTolerance; }

  bool changed(const Snapshot::Line &a, const Snapshot::Line &b) const {
    return std::abs(a.params.x() - b.params.x()) > o.positionTolerance || !nearAngle(a.params.y(), b.params.y()) ||
           !near(a.segment.a, b.segment.a) || !near(a.segment.b, b.segment.b) || covarianceChanged(a.covariance, b.covariance);
  }
  bool changed(const Snapshot::Point &a, const Snapshot::Point &b) const {
    return a.signature != b.signature || !near(a.position, b.position) || covarianceChanged(a.covariance, b.covariance);
  }
  bool changed(const Snapshot::Plane &a, const Snapshot::Plane &b) const {
    if (std::abs(a.params.x() - b.params.x()) > o.positionTolerance || !nearAngle(a.params.y(), b.params.y()) ||
        !nearAngle(a.params.z(), b.params.z()) || covarianceChanged(a.covariance, b.covariance) ||
        a.boundary.size() != b.boundary.size())
      return true;
    for (std::size_t i = 0; i < a.boundary.size(); ++i)
      if ((a.boundary[i] - b.boundary[i]).norm() > o.positionTolerance) return true;
    return false;
  }
};

/// Features of `now` new or changed against `then`, and the ids of `then` gone from `now`.
template <class T>
void diff(const std::vector<T> &then, const std::vector<T> &now, slam::FeatureKind kind, const Tolerance &tol,
          std::vector<T> &changed, std::vector<RemovedFeature> &removed) {
  std::unordered_map<int, const T *> old;
  for (const T &f : then) old[f.id] = &f;
  for (const T &f : now) {
    auto it = old.find(f.id);
    if (it == old.end() || tol.changed(*it->second, f)) changed.push_back(f);
    if (it != old.end()) old.erase(it);
  }
  for (const auto &[id, f] : old) removed.push_back({kind, id});
}

/// Everything that turns `base` into `now`, beyond the tolerances; removals sorted by id.
LocalMapFragment deltaOf(const Snapshot &base, const Snapshot &now, const Tolerance &tol) {
  LocalMapFragment delta;
  diff(base.lines, now.lines, slam::FeatureKind::Line, tol, delta.lines, delta.removed);
  diff(base.points, now.points, slam::FeatureKind::Point, tol, delta.points, delta.removed);
  diff(base.planes, now.planes, slam::FeatureKind::Plane, tol, delta.planes, delta.removed);
  std::sort(delta.removed.begin(), delta.removed.end(),
            [](const auto &a, const auto &b) { return std::pair(a.kind, a.id) < std::pair(b.kind, b.id); });
  return delta;
}

bool isEmpty(const LocalMapFragment &f) { return f.lines.empty() && f.points.empty() && f.planes.empty() && f.removed.empty(); }

std::size_t maxAckBits() {
  std::size_t header = 0;
  for (const auto &f : builtinCenterLayout()->findByName("MapAck")->fields)
    if (!f.isRepeated()) header += f.elementSize();
  return (frame::kMaxPayload - header) * 8;
}

}  // namespace

Snapshot wireQuantized(const Snapshot &map, std::vector<std::string> *problems) {
  Snapshot out;
  out.time = map.time;
  std::string error;
  auto take = [&](LocalMapFragment single) {
    single.version = 1;
    if (auto back = roundTrip(single, error)) {
      applyRecords(out, *back);
    } else if (problems) {
      problems->push_back(error);
    }
  };
  for (const auto &l : map.lines) take(LocalMapFragment{1, 0, 0, 1, {l}, {}, {}, {}});
  for (const auto &p : map.points) take(LocalMapFragment{1, 0, 0, 1, {}, {p}, {}, {}});
  for (auto p : map.planes) {
    p.boundary = cutBoundary(p.boundary);
    take(LocalMapFragment{1, 0, 0, 1, {}, {}, {p}, {}});
  }
  for (auto &l : out.lines) l.observations = 0;
  for (auto &p : out.points) p.observations = 0;
  for (auto &p : out.planes) p.observations = 0;
  sortMap(out);
  return out;
}

LocalMapSender::LocalMapSender(MapTransferOptions options, uint32_t firstVersion)
    : options_(options), nextVersion_(std::max<uint32_t>(firstVersion, 1)) {}

bool LocalMapSender::setMap(const Snapshot &map) {
  std::vector<std::string> problems;
  newest_ = wireQuantized(map, &problems);
  counters_.featuresRefused += problems.size();
  if (!problems.empty()) lastError_ = problems.back();
  // One version in flight: replacing it with every new map could starve a lossy link of
  // any complete version. The next one is made from the newest map when this one is held.
  if (current_) return false;
  return makeVersion();
}

bool LocalMapSender::makeVersion() {
  const bool full = wantFull_ || ackedVersion_ == 0;
  const Snapshot empty;
  const Snapshot &base = full ? empty : acked_;
  const Tolerance tol{options_};
  const LocalMapFragment delta = deltaOf(base, newest_, tol);
  if (!full && isEmpty(delta)) return false;
  // A full map already on its way carries the same features: no need to start over.
  if (full && current_ && current_->base == 0 && isEmpty(deltaOf(current_->map, newest_, tol))) return false;
  Version v;
  v.version = nextVersion_;
  v.base = full ? 0 : ackedVersion_;
  auto fragments = packFragments(v.version, v.base, delta);
  if (fragments.size() > UINT16_MAX) {
    lastError_ = "the map needs " + std::to_string(fragments.size()) + " fragments, more than 65535";
    return false;
  }
  ++nextVersion_;
  v.map = base;
  for (const auto &f : fragments) {
    applyRecords(v.map, f);
    v.fragments.push_back({f, false, 0, 0.0});
  }
  sortMap(v.map);
  if (current_) ++counters_.superseded;
  ++counters_.versions;
  if (full) ++counters_.fullVersions;
  sentMaps_[v.version] = v.map;
  current_ = std::move(v);
  return true;
}

std::vector<LocalMapFragment> LocalMapSender::packetsToSend(double now) {
  std::vector<LocalMapFragment> due;
  if (!current_) return due;
  // All held yet not applied: the center dropped the reassembly (timeout, restart); resend all.
  const bool allHeld = std::all_of(current_->fragments.begin(), current_->fragments.end(), [](const Outgoing &o) { return o.held; });
  for (Outgoing &o : current_->fragments) {
    if (o.held && !allHeld) continue;
    if (o.sends > 0) {
      const double wait = std::min(options_.resendTimeout * std::pow(2.0, o.sends - 1), options_.maxResendTimeout);
      if (now - o.lastSent < wait) continue;
      ++counters_.fragmentsResent;
    } else {
      ++counters_.fragmentsSent;
    }
    ++o.sends;
    o.lastSent = now;
    due.push_back(o.fragment);
  }
  return due;
}

void LocalMapSender::onAck(const MapAck &ack) {
  ++counters_.acks;
  const uint32_t h = ack.heldVersion;
  if (h < ackedVersion_) {
    ++counters_.staleAcks;  // an old ack overtaken by newer ones; a center that lost its map asks for a full one
    return;
  }
  if (h > ackedVersion_) {
    if (auto it = sentMaps_.find(h); it != sentMaps_.end()) {
      acked_ = it->second;
      ackedVersion_ = h;
      wantFull_ = false;
      sentMaps_.erase(sentMaps_.begin(), sentMaps_.upper_bound(h));
      if (current_ && current_->version <= h) current_.reset();
      // A delta in flight against a base the center has left behind can never apply; with
      // nothing in flight the newest map may still have moved on since the version held.
      if (current_ && current_->base != 0 && current_->base != h) {
        ++counters_.superseded;
        current_.reset();
      }
      if (!current_) makeVersion();
      return;
    }
    // The center holds a version this sender never made (a sender restarted with lower
    // numbers): number past it and send the whole map.
    if (h >= nextVersion_) nextVersion_ = h + 1;
    if (!(current_ && current_->base == 0 && current_->version > h)) {
      wantFull_ = true;
      current_.reset();
      makeVersion();
    }
    return;
  }
  if (!current_ || ack.version != current_->version) return;
  // The bitmap is the center's whole state of this version: a fragment it no longer holds
  // (its reassembly timed out and began again) is unmarked and resent.
  for (std::size_t i = 0; i < current_->fragments.size(); ++i) {
    if (i < ack.firstFragment)
      current_->fragments[i].held = true;
    else if (i - ack.firstFragment < ack.held.size())
      current_->fragments[i].held = ack.held[i - ack.firstFragment];
  }
}

void LocalMapSender::onFullMapRequested() {
  ++counters_.fullRequests;
  if (current_ && current_->base == 0) {
    // Already sending a full map: the center may have lost what it held of it, so send it all again.
    for (Outgoing &o : current_->fragments) o.held = false;
    return;
  }
  wantFull_ = true;
  makeVersion();
}

ReceiverReply LocalMapReceiver::accept(const LocalMapFragment &f, double now) {
  expire(now);
  ++counters_.fragments;
  ReceiverReply reply;
  if (f.version <= held_) {
    ++counters_.stale;
    reply.ack = ackFor(f.version);
    return reply;
  }
  if (f.baseVersion != 0 && f.baseVersion != held_) {
    if (f.baseVersion < held_) {
      ++counters_.stale;  // the sender learns the newer base from the ack
    } else if (!lastFullRequest_ || now - *lastFullRequest_ >= options_.fullRequestInterval) {
      ++counters_.fullRequests;
      lastFullRequest_ = now;
      reply.fullMap = RequestFullMap{FullMapReason::Gap};
    }
    reply.ack = ackFor(0);
    return reply;
  }
  if (!pending_.contains(f.version) && pending_.size() >= std::max<std::size_t>(options_.maxPendingVersions, 1)) {
    // Bounded memory whatever a peer sends: the oldest incomplete version goes, or this
    // fragment if its version is older still.
    ++counters_.reassemblyTimeouts;
    if (f.version < pending_.begin()->first) {
      reply.ack = ackFor(0);
      return reply;
    }
    pending_.erase(pending_.begin());
  }
  auto [it, fresh] = pending_.try_emplace(f.version);
  Reassembly &r = it->second;
  if (fresh) {
    r.base = f.baseVersion;
    r.count = f.fragmentCount;
    r.started = now;
    r.fragments.resize(f.fragmentCount);
  }
  if (r.count != f.fragmentCount || r.base != f.baseVersion || f.fragment >= r.count) {
    ++counters_.inconsistent;
  } else if (r.fragments[f.fragment]) {
    ++counters_.duplicates;
  } else {
    r.fragments[f.fragment] = f;
    if (++r.have == r.count) {
      apply(f.version, r);
      pending_.erase(pending_.begin(), pending_.upper_bound(f.version));
    }
  }
  reply.ack = ackFor(f.version);
  return reply;
}

void LocalMapReceiver::apply(uint32_t version, const Reassembly &r) {
  if (r.base == 0) {
    map_ = Snapshot{};
    lastFullRequest_.reset();
  }
  for (const auto &f : r.fragments) applyRecords(map_, *f);
  sortMap(map_);
  held_ = version;
  ++counters_.versionsApplied;
}

MapAck LocalMapReceiver::ackFor(uint32_t version) const {
  MapAck ack;
  ack.heldVersion = held_;
  auto it = pending_.find(version);
  if (it == pending_.end()) return ack;
  const Reassembly &r = it->second;
  ack.version = version;
  std::size_t first = 0;
  while (first < r.fragments.size() && r.fragments[first]) ++first;
  ack.firstFragment = static_cast<uint16_t>(first);
  const std::size_t end = std::min(r.fragments.size(), first + maxAckBits());
  for (std::size_t i = first; i < end; ++i) ack.held.push_back(r.fragments[i].has_value());
  return ack;
}

void LocalMapReceiver::expire(double now) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (now - it->second.started > options_.reassemblyTimeout) {
      ++counters_.reassemblyTimeouts;
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
}

void LocalMapReceiver::reset() {
  map_ = Snapshot{};
  held_ = 0;
  pending_.clear();
  lastFullRequest_.reset();
}

}  // namespace cairn::center
